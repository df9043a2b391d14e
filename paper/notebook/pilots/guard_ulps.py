"""The CI guard's tolerance (D-pipeline-7): how far the shipped guard seeds' first seconds spread when the
start state moves by a few ulps (the stand-in for a last-bit CPU difference), and how far a change of the
leg damping moves them. Run from the repository root:

    OMP_NUM_THREADS=1 PYTHONPATH=src python paper/notebook/pilots/guard_ulps.py [--draws 8] [--windows 1 2]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tests"))

from armswing.agent.policy import load_policy  # noqa: E402
from armswing.config import load_config  # noqa: E402
from armswing.sim import model as model_mod  # noqa: E402
from test_shipped_gaits import (  # noqa: E402
    MODES,
    RELEASE,
    early_deviation,
    early_rollout,
    shipped_guard_seed,
)


def nudged(ulps: int, rng: np.random.Generator):
    """A wrapper class whose reset moves every qpos and qvel entry by ``ulps`` ulps, each up or down at random."""

    class Nudged(gym.Wrapper):
        def reset(self, **kwargs):
            _, info = self.env.reset(**kwargs)
            core = self.env.unwrapped.core
            for state in (core.qpos[0], core.qvel[0]):
                sign = rng.choice([-np.inf, np.inf], state.shape)
                for _ in range(ulps):
                    state[:] = np.nextafter(state, sign)
            core.batch.forward([0])
            core._y_ring[0, 0] = core.qpos[0, 1]
            return core.reset_obs(0), info

    return Nudged


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--draws", type=int, default=8)
    parser.add_argument("--ulps", type=int, nargs="+", default=[1, 2, 4])
    parser.add_argument("--windows", type=float, nargs="+", default=[1.0, 2.0])
    parser.add_argument("--dampings", type=float, nargs="+", default=[2.6, 3.0, 3.5])
    args = parser.parse_args()
    config = load_config(ROOT / "config.yaml")
    summary = json.loads((RELEASE / "walk_check" / "summary.json").read_text())
    rows = []
    for mode in MODES:
        seed, _ = shipped_guard_seed(summary, mode)
        policy = load_policy(RELEASE / "train" / mode / f"seed{seed}" / "policy.pt")
        theirs = pd.read_parquet(RELEASE / "eval" / mode / f"seed{seed}" / "flat.parquet")
        for window in args.windows:
            base = early_deviation(early_rollout(config, policy, mode, window, wrap=nudged(0, np.random.default_rng(0))), theirs)
            rows.append({"mode": mode, "seed": seed, "window_s": window, "case": "0 ulps (wrapper only)", **base})
            rng = np.random.default_rng(0)
            for ulps in args.ulps:
                devs = [early_deviation(early_rollout(config, policy, mode, window, wrap=nudged(ulps, rng)), theirs)
                        for _ in range(args.draws)]
                rows.append({"mode": mode, "seed": seed, "window_s": window, "case": f"{ulps} ulps (max of {args.draws})",
                             **{g: max(d[g] for d in devs) for g in devs[0]}})
            for damping in args.dampings:
                old, model_mod.LEG_DAMPING_NMS_PER_RAD = model_mod.LEG_DAMPING_NMS_PER_RAD, damping
                try:
                    dev = early_deviation(early_rollout(config, policy, mode, window), theirs)
                finally:
                    model_mod.LEG_DAMPING_NMS_PER_RAD = old
                rows.append({"mode": mode, "seed": seed, "window_s": window, "case": f"leg damping {damping}", **dev})
    table = pd.DataFrame(rows)
    with pd.option_context("display.width", 160, "display.float_format", "{:.3g}".format):
        print(table.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
