"""Where a trained policy's return comes from: each Eq 3.6 term summed over one deterministic
training-length episode on flat ground (train.max_episode_steps control steps, reset seed = the
policy's seed), and the mean ± std of every joint angle over that episode (degrees).

A policy that earns the arm term r_a1 (Eq 3.7) from a held posture, not from a swing, shows a
large ``arm_antiphase`` sum with small joint-angle stds: the split stance of DEVIATIONS D-walk-12.

    OMP_NUM_THREADS=1 .venv/bin/python bench/diag/reward_breakdown.py --config config.yaml \
        --train-dir results/train [--modes normal,anti_normal] [--seeds 0,1,2,3,4]
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from _policies import policy_parser, trained_policies

import armswing  # noqa: F401  (registers the env)
from armswing.gait import episode_steps
from armswing.sim.reward import TERM_NAMES


def breakdown(policy, mode: str, seed: int, config: dict) -> tuple[int, dict[str, float], list[str], np.ndarray]:
    """(steps, term sums, joint names, joint angles (steps, joints) in rad) of one episode."""
    steps = int(config["train"]["max_episode_steps"])
    env = gym.make("armswing/Walker-v0", arm_mode=mode, terrain="flat", terrain_seed=0,
                   max_episode_steps=steps, **config["env"])
    sums = dict.fromkeys(TERM_NAMES, 0.0)
    angles = []
    for _, _, _, info in episode_steps(env, policy, steps, seed):
        for name in TERM_NAMES:
            sums[name] += float(info[name])
        angles.append(np.asarray(info["joint_angle_rad"], dtype=float))
    names = list(env.unwrapped.joint_names)
    env.close()
    return len(angles), sums, names, np.array(angles)


def main(argv: list[str] | None = None) -> int:
    args = policy_parser(__doc__).parse_args(argv)
    config, policies = trained_policies(args)
    for mode, seed, policy in policies:
        n, sums, names, q = breakdown(policy, mode, seed, config)
        total = sum(sums.values())
        terms = " ".join(f"{k.removeprefix('reward_')} {v:7.1f}" for k, v in sums.items())
        print(f"{mode:<12} seed {seed}: {n:3d} steps  return {total:7.1f} | {terms}")
        pose = " ".join(f"{j} {np.degrees(q[:, i].mean()):+4.0f}±{np.degrees(q[:, i].std()):2.0f}"
                        for i, j in enumerate(names))
        print(f"{'':<12}   joint angles (deg, mean±std): {pose}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
