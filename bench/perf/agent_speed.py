"""Agent speed: population control steps/s (24 members, batched mlp/lstm actors + BatchWalker)
and SAC updates/s (mlp batch 256; lstm batch 256 × sequence 8). Prints medians of a few repeats.

    OMP_NUM_THREADS=1 .venv/bin/python bench/perf/agent_speed.py [--repeats 3] [--threads 1]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from armswing.agent.networks import Actor, PopulationActor, TwinCritic, get_flat_params
from armswing.agent.population import reset_env, rollout
from armswing.agent.sac import SACLearner
from armswing.config import load_config
from armswing.sim.batch import BatchWalker


def population_rate(config, network: str, n: int, steps: int) -> tuple[float, float]:
    """(population control steps/s with the actor, physics-only steps/s with fixed zero actions)."""
    env = BatchWalker(n, arm_mode="normal", max_episode_steps=steps, seed=0, **config["env"])
    actor = Actor(env.obs_dim, env.act_dim, 256, 256, network)
    pop = PopulationActor(actor, get_flat_params(actor).repeat(n, 1) + 0.01 * torch.randn(n, 1))
    t0 = time.perf_counter()
    roll = rollout(
        env,
        0,
        steps,
        env.act_dim,
        pop,
        np.zeros(env.obs_dim, np.float32),
        np.ones(env.obs_dim, np.float32),
        np.eye(1, n, dtype=bool)[0],
        torch.Generator().manual_seed(0),
    )
    t_actor = time.perf_counter() - t0
    n_steps = roll.obs.shape[0]
    reset_env(env, 0)
    zero = np.zeros((n, env.act_dim), np.float32)
    t0 = time.perf_counter()
    for _ in range(n_steps):
        env.step(zero)
    t_phys = time.perf_counter() - t0
    return n_steps / t_actor, n_steps / t_phys


def sac_rate(network: str, batch: int, seq: int, updates: int) -> float:
    torch.manual_seed(0)
    actor, critic = Actor(37, 8, 256, 256, network), TwinCritic(37, 8, 256, 256, network)
    learner = SACLearner(
        actor,
        critic,
        gamma=0.99,
        polyak_tau=0.005,
        actor_lr=1e-4,
        critic_lr=5e-4,
        alpha_lr=3e-4,
        grad_clip_norm=1.0,
        weight_decay=1e-5,
        initial_alpha=0.2,
        target_entropy=-8.0,
        generator=torch.Generator().manual_seed(0),
    )
    b = {
        "obs_seq": torch.randn(batch, seq + 1, 37),
        "actions": torch.rand(batch, seq, 8) * 2 - 1,
        "rewards": torch.randn(batch, seq),
        "terminated": torch.zeros(batch, seq),
        "mask": torch.ones(batch, seq),
    }
    learner.update(b)  # warm-up
    t0 = time.perf_counter()
    for _ in range(updates):
        learner.update(b)
    return updates / (time.perf_counter() - t0)


def load_bench_config(path: str) -> dict:
    """The config at ``path`` with early termination off, so every member runs all its steps (a fair
    per-step rate)."""
    config = load_config(path)
    config["env"].update(min_dz_m=-10.0, max_tilt_rad=3.14, max_abs_x_m=100.0, no_progress_window_s=100.0)
    return config


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--config", default="config.yaml")
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    config = load_bench_config(args.config)
    for network in ("mlp", "lstm"):
        rates = [population_rate(config, network, 24, 200) for _ in range(args.repeats)]
        pop_r, phys_r = statistics.median(r[0] for r in rates), statistics.median(r[1] for r in rates)
        print(
            f"population n=24 {network:4s}: {pop_r:7.1f} population steps/s = {24 * pop_r:8.0f} member steps/s "
            f"(physics alone {phys_r:7.1f}/s; ratio {pop_r / phys_r:.2f})"
        )
    mlp = statistics.median(sac_rate("mlp", 256, 1, 30) for _ in range(args.repeats))
    print(f"SAC update mlp  batch 256:            {mlp:6.1f} updates/s ({1000 / mlp:.1f} ms)")
    lstm = statistics.median(sac_rate("lstm", 256, 8, 3) for _ in range(args.repeats))
    print(f"SAC update lstm batch 256 x seq 8:    {lstm:6.2f} updates/s ({1000 / lstm:.0f} ms)")


if __name__ == "__main__":
    main()
