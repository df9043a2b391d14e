"""Side-view gait filmstrip (like the paper's Figure 2) rendered from saved qpos states.

Run as a child process (``python -m armswing.analysis.filmstrip``) so OpenGL never shares a
process with torch. Frames are taken every ``--every-s`` seconds from the start of the steady
window and placed side by side in one PNG.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m armswing.analysis.filmstrip", description=__doc__)
    parser.add_argument("--states", required=True, type=Path, help="npz with a qpos array (T, nq)")
    parser.add_argument("--mode", required=True)
    parser.add_argument("--env-kwargs", default="{}", help="JSON of WalkerEnv keyword arguments")
    parser.add_argument("--every-s", type=float, default=0.15)
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--start-s", type=float, default=2.0)
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.environ.setdefault("MUJOCO_GL", "egl")  # as WalkerEnv.render
    import mujoco

    from armswing.sim.env import WalkerEnv

    qpos = np.load(args.states)["qpos"]
    kwargs = json.loads(args.env_kwargs)
    env = WalkerEnv(arm_mode=args.mode, terrain="flat", **kwargs)
    env.reset(seed=0)
    dt = env.dt
    renderer = mujoco.Renderer(env.model, env.render_height, env.render_width)
    data = mujoco.MjData(env.model)
    stride = max(1, int(round(args.every_s / dt)))
    # start at --start-s, or earlier when the rollout is too short to fill the strip (e.g. it fell)
    start = max(0, min(int(args.start_s / dt), len(qpos) - 1 - stride * (args.frames - 1)))
    idx = list(range(start, len(qpos), stride))[: args.frames] or [len(qpos) - 1]
    frames = []
    for i in idx:
        data.qpos[:] = qpos[i]
        data.qvel[:] = 0.0
        mujoco.mj_forward(env.model, data)
        renderer.update_scene(data, camera="side")
        frames.append(renderer.render())
    renderer.close()
    env.close()
    fig, axes = plt.subplots(1, len(frames), figsize=(2.2 * len(frames), 3.2))
    for ax, frame, i in zip(np.atleast_1d(axes), frames, idx, strict=False):
        ax.imshow(frame)
        ax.set_title(f"t = {i * dt:.2f} s", fontsize=8)
        ax.axis("off")
    fig.suptitle(f"{args.mode}: side view from the robot's left, every {stride * dt:.2f} s")
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
