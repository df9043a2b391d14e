"""Is MuJoCo's height field flat where every height is 0? A frictionless sphere of the foot's radius
(2 cm, `model.FOOT_SPHERE_RADIUS_M`) slides at 1 m/s over a plane and over zero-height fields of
several grid spacings for 3 s at the model's 5 ms physics step (DEVIATIONS D-walk-14). Prints the
fraction of the speed kept, contacts per step and the most tilted contact normal (|n_z|; 1 = vertical).
On a plane nothing is lost; a height field loses speed where its cell edges snag the sphere.

    OMP_NUM_THREADS=1 .venv/bin/python bench/heightfield_slide.py [--grids 0.01,0.02,0.05,0.1,0.2]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from armswing.sim.model import FOOT_SPHERE_RADIUS_M


def slide_model(ground: str, grid_m: float, radius_m: float, length_m: float = 10.0) -> mujoco.MjModel:
    if ground == "plane":
        asset, geom = "", '<geom type="plane" size="0 0 0.05" condim="3" friction="0 0 0"/>'
    else:
        rows, cols = int(round(length_m / grid_m)) + 1, int(round(3.0 / grid_m)) + 1
        zeros = " ".join(["0"] * (rows * cols))
        asset = (f'<asset><hfield name="t" nrow="{rows}" ncol="{cols}" size="1.5 {length_m / 2} 0.000001 0.1" '
                 f'elevation="{zeros}"/></asset>')
        geom = '<geom type="hfield" hfield="t" condim="3" friction="0 0 0"/>'
    return mujoco.MjModel.from_xml_string(
        f'<mujoco><option timestep="0.005"/>{asset}<worldbody>{geom}<body><freejoint/>'
        f'<geom type="sphere" size="{radius_m}" mass="1" condim="3" friction="0 0 0"/></body></worldbody></mujoco>')


def slide(model: mujoco.MjModel, radius_m: float, steps: int = 600) -> tuple[float, float, float]:
    data = mujoco.MjData(model)
    data.qpos[:3] = [0.013, -3.0, radius_m - 0.0004]
    data.qvel[:3] = [0.3, 1.0, 0.0]
    for _ in range(20):  # settle onto the ground
        mujoco.mj_step(model, data)
    v0 = float(np.linalg.norm(data.qvel[:2]))
    contacts, nz = [], [1.0]
    for _ in range(steps):
        mujoco.mj_step(model, data)
        contacts.append(data.ncon)
        nz += [abs(float(data.contact[i].frame[2])) for i in range(data.ncon)]
    return float(np.linalg.norm(data.qvel[:2])) / v0, float(np.mean(contacts)), min(nz)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grids", default="0.01,0.02,0.05,0.1,0.2", help="grid spacings in metres")
    parser.add_argument("--radius", type=float, default=FOOT_SPHERE_RADIUS_M)
    args = parser.parse_args(argv)
    cases = [("plane", 0.05)] + [("heightfield", float(g)) for g in args.grids.split(",")]
    for ground, grid in cases:
        kept, ncon, nz = slide(slide_model(ground, grid, args.radius), args.radius)
        label = "plane" if ground == "plane" else f"height field, {grid * 100:g} cm grid"
        print(f"{label:<28} speed kept {kept:.2f} | contacts/step {ncon:.2f} | min |n_z| {nz:.3f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
