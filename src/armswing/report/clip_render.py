"""Render one gait clip (animated WebP) from saved qpos states with MuJoCo's offscreen renderer.

Run as a child process (``python -m armswing.report.clip_render``) so OpenGL never shares a process with
torch, as the walk-check filmstrips (``armswing.analysis.filmstrip``). Every clip uses the model's ``side``
camera, which tracks the torso from the robot's left (the paper's Figure 2), so the arms are in view;
the ground under the robot is the rollout's own (flat, or the relief level's heightfield). Written with
imageio's Pillow plugin: lossy animated WebP, one frame per saved state, looped, played in real time.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np


def render_frames(qpos: np.ndarray, mode: str, terrain: str, terrain_seed: int, env_kwargs: dict,
                  width: int, height: int) -> np.ndarray:
    """(frames, height, width, 3) uint8 images of ``qpos`` (frames, nq) from the ``side`` camera."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # as WalkerEnv.render
    import mujoco

    from armswing.sim.env import WalkerEnv

    env = WalkerEnv(arm_mode=mode, terrain=terrain, terrain_seed=terrain_seed, **env_kwargs)
    env.reset(seed=0)
    renderer = mujoco.Renderer(env.model, height, width)
    data = mujoco.MjData(env.model)
    frames = []
    try:
        for q in qpos:
            data.qpos[:] = q
            data.qvel[:] = 0.0
            mujoco.mj_forward(env.model, data)
            renderer.update_scene(data, camera="side")
            frames.append(renderer.render().copy())
    finally:
        renderer.close()
        env.close()
    return np.stack(frames)


def write_webp(frames: np.ndarray, out: Path, fps: float, quality: int) -> None:
    """``frames`` as a looping lossy animated WebP, ``1/fps`` s per frame (imageio's Pillow plugin)."""
    import imageio.v3 as iio

    from armswing.io import atomic_write

    def write(tmp: Path) -> None:
        iio.imwrite(tmp, frames, plugin="pillow", extension=".webp", is_batch=True,
                    duration=int(round(1000 / fps)), loop=0, quality=int(quality), method=6)

    atomic_write(out, write)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m armswing.report.clip_render", description=__doc__)
    parser.add_argument("--states", required=True, type=Path, help="npz with a qpos array (frames, nq)")
    parser.add_argument("--mode", required=True)
    parser.add_argument("--terrain", default="flat", choices=("flat", "rough"))
    parser.add_argument("--terrain-seed", type=int, default=0)
    parser.add_argument("--env-kwargs", default="{}", help="JSON of WalkerEnv keyword arguments")
    parser.add_argument("--width", type=int, required=True)
    parser.add_argument("--height", type=int, required=True)
    parser.add_argument("--fps", type=float, required=True)
    parser.add_argument("--quality", type=int, required=True)
    parser.add_argument("--out", required=True, type=Path)
    args = parser.parse_args(argv)
    qpos = np.load(args.states)["qpos"]
    frames = render_frames(qpos, args.mode, args.terrain, args.terrain_seed, json.loads(args.env_kwargs),
                           args.width, args.height)
    write_webp(frames, args.out, args.fps, args.quality)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
