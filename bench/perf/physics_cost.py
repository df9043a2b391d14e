"""Physics cost per control step on a walking trajectory, and the population's share of it (issue 26).

A shipped policy, copied into every member of the trainer's ``PopulationActor``, drives ``--robots``
walkers in one ``BatchWalker`` through the trainer's own population rollout (``population.rollout``,
reset seed 0) for ``--steps`` control steps on flat ground, once per physics step in ``--physics-dt`` (ms; the control
step stays ``env.control_dt_s``). For each it prints, per robot-control-step: µs of raw ``mujoco.mj_step``
(the same trajectory replayed afterwards through one MjData per robot, ``mj_step(nstep=substeps)`` in a
loop, time inside mj_step only: the raw physics of issue 26), µs inside the core's batched physics call
(``mujoco.batch.Batch.step``, one C call for all robots, D-sim-14) and µs of the whole population
rollout (actor, env step, buffers); the ratio raw / whole (issue 26's target: ≥ 0.9), and what happened to the robots (falls,
median forward distance), so that a cheaper physics setting is checked for walking, not only speed.
Medians of ``--repeats`` runs; use one thread on a quiet machine:

    OMP_NUM_THREADS=1 .venv/bin/python bench/perf/physics_cost.py \
        --policy paper/results/train/normal/seed4/policy.pt --physics-dt 5,8.333333333
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from armswing.agent.networks import PopulationActor, get_flat_params
from armswing.agent.policy import load_policy
from armswing.agent.population import rollout
from armswing.config import load_config
from armswing.sim.batch import BatchWalker


def measure(policy, config: dict, physics_dt_s: float, robots: int, steps: int) -> dict:
    """One timed run: µs per robot-control-step inside raw mj_step (replayed), inside the batch's step
    and in total; falls, median distance."""
    env_kwargs = {**config["env"], "physics_dt_s": physics_dt_s}
    mode = policy.arm_mode
    env = BatchWalker(robots, mode, "flat", 0, max_episode_steps=steps, analysis=False, **env_kwargs)
    actor = PopulationActor(policy.actor, get_flat_params(policy.actor).repeat(robots, 1))
    core, clock, calls = env.core, {"s": 0.0}, []
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    replay = [mujoco.MjData(core.model) for _ in range(robots)]
    batch_step = core.batch.step

    def timed(ids=None, nstep=1, **kw):
        calls.append((list(ids), core._ctrl[ids].copy(), nstep))
        start = time.perf_counter()
        batch_step(ids, nstep, **kw)
        clock["s"] += time.perf_counter() - start

    core.batch.step = timed
    try:
        start = time.perf_counter()
        roll = rollout(env, 0, steps, env.act_dim, actor, policy.obs_mean, policy.obs_var)
        wall = time.perf_counter() - start
    finally:
        del core.batch.step  # the class's method again
    robot_steps = int(roll.lengths.sum())
    final_xy = core.qpos[:, :2].copy()
    fell = int(env.terminated.sum())
    env.seed(0)
    env.reset()  # the rollout's starts again (reset_env), each copied into its robot's own MjData
    for i, d in enumerate(replay):
        mujoco.mj_setState(core.model, d, core.batch.state[i], spec)
    raw_s, model, step = 0.0, core.model, mujoco.mj_step
    for ids, ctrl, nstep in calls:
        for k, i in enumerate(ids):
            d = replay[i]
            d.ctrl[:] = ctrl[k]
            start = time.perf_counter()
            step(model, d, nstep=nstep)
            raw_s += time.perf_counter() - start
    same = bool(np.array_equal(np.array([d.qpos[:2] for d in replay]), final_xy))
    y = final_xy[:, 1]
    return {"raw_us": 1e6 * raw_s / robot_steps, "physics_us": 1e6 * clock["s"] / robot_steps,
            "total_us": 1e6 * wall / robot_steps, "same": same,
            "fell": fell, "median_y_m": float(np.median(y))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", required=True)
    parser.add_argument("--config", default="config.yaml")
    parser.add_argument("--physics-dt", default="5,8.333333333", help="comma-separated physics steps in ms")
    parser.add_argument("--robots", type=int, default=65)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config, policy = load_config(args.config), load_policy(args.policy)
    base = None
    for dt_ms in (float(v) for v in args.physics_dt.split(",")):
        runs = [measure(policy, config, dt_ms / 1000.0, args.robots, args.steps) for _ in range(args.repeats)]
        raw = statistics.median(r["raw_us"] for r in runs)
        phys = statistics.median(r["physics_us"] for r in runs)
        total = statistics.median(r["total_us"] for r in runs)
        base = base or raw
        substeps = round(config["env"]["control_dt_s"] / (dt_ms / 1000.0))
        print(f"physics dt {dt_ms:.3f} ms ({substeps} substeps): raw mj_step {raw:.1f} µs, Batch.step {phys:.1f} µs, "
              f"whole step {total:.1f} µs per robot-control-step; ratio raw/whole {raw / total:.2f} (target ≥ 0.9), "
              f"Batch.step/whole {phys / total:.2f}; raw physics {base / raw:.2f}× the first; replay bit-identical: "
              f"{all(r['same'] for r in runs)}; fell {runs[0]['fell']}/{args.robots}, median y {runs[0]['median_y_m']:.2f} m")


if __name__ == "__main__":
    main()
