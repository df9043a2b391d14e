"""Can the body stand with its set-points held at the initial pose? (issue 4 diagnosis)

Holds every joint's set-point at the initial pose (hip −30°, knee 30°, ankle −10°, shoulders 0°)
for 10 s and prints, per stiffness K (damping K/40), how many control steps pass before the
episode ends and why.

    OMP_NUM_THREADS=1 .venv/bin/python bench/stand_probe.py --stiffness 80 300
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import armswing  # noqa: F401  (registers the env)
from armswing.sim.model import INITIAL_JOINT_DEG, joint_type


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--stiffness", type=float, nargs="+", default=[80.0, 300.0])
    p.add_argument("--mode", default="normal")
    args = p.parse_args()
    for k in args.stiffness:
        env = gym.make("armswing/Walker-v0", arm_mode=args.mode, terrain="flat", max_episode_steps=400,
                       setpoint_stiffness_nm_per_rad=k, setpoint_damping_nms_per_rad=k / 40)
        core = env.unwrapped.core
        target = np.radians([INITIAL_JOINT_DEG[joint_type(j)] for j in env.unwrapped.joint_names])
        action = np.clip((target - core._ctrl_offset) / core._ctrl_scale, -1, 1).astype(np.float32)
        env.reset(seed=0)
        t, done = 0, False
        while not done:
            _, _, term, trunc, info = env.step(action)
            t, done = t + 1, term or trunc
        print(f"K={k:g} N·m/rad: {t} control steps ({t * env.unwrapped.dt:.2f} s), "
              f"end: {info['termination_reason'] or 'time limit'}, torso euler {np.round(info['torso_euler_rad'], 2)}")


if __name__ == "__main__":
    main()
