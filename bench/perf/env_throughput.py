"""Throughput of the walker: raw MuJoCo vs WalkerEnv.step vs BatchWalker vs Gymnasium's Walker2d-v5.

Run: ``OMP_NUM_THREADS=1 .venv/bin/python bench/perf/env_throughput.py [--steps N] [--terrain flat|rough]``.
Each rate is the median of ``--repeats`` timed blocks of ``--steps`` control steps with actions drawn
once in advance (uniform in [−1, 1], seed 0); episodes that end are reset inside the timing. The raw
rate is the time spent inside the core's physics call (``mujoco.batch.Batch.step``, ``nstep`` =
frame_skip; patched with a clock for the measurement) during the very same ``WalkerEnv`` run, so both
rates see the same states, contacts and solver warm starts. Prints one line per measurement.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

from armswing.sim.batch import BatchWalker
from armswing.sim.env import WalkerEnv


def _median_rate(fn, steps: int, repeats: int) -> float:
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn(steps)
        rates.append(steps / (time.perf_counter() - start))
    return float(np.median(rates))


def raw_and_env_rate(env: WalkerEnv, actions: np.ndarray, steps: int, repeats: int) -> tuple[float, float]:
    """(raw, env) control steps/s on the same trajectory: ``env.step`` in a loop (resetting on
    termination), with the time spent inside the core's ``Batch.step`` (nstep = frame_skip per control
    step) clocked separately; the clock's own cost falls on the env side."""
    batch = env.core.batch
    step = batch.step
    clock = {"physics_s": 0.0}

    def timed_step(ids=None, nstep=1, **kw):
        start = time.perf_counter()
        step(ids, nstep, **kw)
        clock["physics_s"] += time.perf_counter() - start

    batch.step = timed_step
    raw_rates, env_rates = [], []
    try:
        for _ in range(repeats):
            env.reset(seed=0)
            clock["physics_s"] = 0.0
            start = time.perf_counter()
            for k in range(steps):
                _, _, terminated, truncated, _ = env.step(actions[k % len(actions)])
                if terminated or truncated:
                    env.reset()
            env_rates.append(steps / (time.perf_counter() - start))
            raw_rates.append(steps / clock["physics_s"])
    finally:
        del batch.step  # the class's method again
    return float(np.median(raw_rates)), float(np.median(env_rates))


def env_rate(env: gym.Env, actions: np.ndarray, steps: int, repeats: int) -> float:
    def run(n: int) -> None:
        env.reset(seed=0)
        for k in range(n):
            _, _, terminated, truncated, _ = env.step(actions[k % len(actions)])
            if terminated or truncated:
                env.reset()

    return _median_rate(run, steps, repeats)


def batch_rate(batch: BatchWalker, actions: np.ndarray, steps: int, repeats: int) -> float:
    """Individual control steps/s (n members × batch steps / s)."""
    n = batch.n
    batch_steps = max(steps // n, 1)

    def run(_: int) -> None:
        batch.reset()
        for k in range(batch_steps):
            batch.step(actions[k % len(actions)])
            done = np.nonzero(batch.terminated | batch.truncated)[0]
            if done.size:
                batch.reset(done)

    return _median_rate(run, batch_steps, repeats) * n


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=4000, help="control steps per timed block")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--terrain", choices=["flat", "rough"], default="flat")
    parser.add_argument("--arm-mode", default="normal")
    parser.add_argument("--batch-size", type=int, default=24)
    args = parser.parse_args(argv)

    env = WalkerEnv(arm_mode=args.arm_mode, terrain=args.terrain)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (1000, env.action_space.shape[0]))
    raw, ours = raw_and_env_rate(env, actions, args.steps, args.repeats)
    print(f"model: arm_mode={args.arm_mode} terrain={args.terrain} frame_skip={env.params.frame_skip}")
    print(f"raw physics control steps/s      : {raw:10.0f}   (time inside Batch.step, same trajectory)")
    print(f"WalkerEnv.step steps/s           : {ours:10.0f}")
    print(f"ratio env/raw                    : {ours / raw:10.2f}")

    batch = BatchWalker(args.batch_size, args.arm_mode, args.terrain, seed=0, max_episode_steps=400)
    batch_actions = rng.uniform(-1, 1, (200, args.batch_size, env.action_space.shape[0]))
    rate = batch_rate(batch, batch_actions, args.steps, args.repeats)
    print(f"BatchWalker(n={args.batch_size}) individual steps/s: {rate:10.0f}")

    walker2d = gym.make("Walker2d-v5").unwrapped
    w_actions = rng.uniform(-1, 1, (1000, walker2d.action_space.shape[0])).astype(np.float32)
    print(
        f"Gymnasium Walker2d-v5 steps/s    : {env_rate(walker2d, w_actions, args.steps, args.repeats):10.0f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
