"""Pilots P6 and P7 (paper/notebook/stability.md): walk-check's flat pass and the relief ladder on
development tracks (terrain seeds 1000–1009, never the configured 0–4) at 5, 10 and 20 mm RMS.

    .venv/bin/python paper/notebook/pilots/evalp.py OUT.csv LABEL:MODE:SEED:POLICY_PT ...   (from the repo root)

``EVALP_ENV='{"physics_dt_s": 0.0125}'`` sets env keys for every policy (a pilot trained at other dynamics,
pilot P11, is evaluated at its own).
"""

import copy
import json
import os
import sys

import pandas as pd

from armswing.agent.policy import load_policy
from armswing.analysis.stability import relief_ladder
from armswing.config import load_config
from armswing.gait import flat_passes, rollout_policy

DEV_TRACKS = list(range(1000, 1010))
LEVELS_M = [0.005, 0.01, 0.02]


def main() -> None:
    cfg = copy.deepcopy(load_config("paper/results/config.yaml"))
    cfg["env"].update(json.loads(os.environ.get("EVALP_ENV", "{}")))
    cfg["terrain_seeds"] = DEV_TRACKS
    cfg["evaluate"]["relief_ladder_m"] = LEVELS_M
    crit = cfg["walk_check"]
    frames = []
    for spec in sys.argv[2:]:
        label, mode, seed, path = spec.split(":", 3)
        pol = load_policy(path)
        r, _ = rollout_policy(pol, mode, int(seed), "flat", 0, dict(cfg["env"]), crit["flat_horizon_s"],
                              contact_debounce_s=cfg["metrics"]["contact_debounce_s"])
        df = relief_ladder(pol, mode, int(seed), cfg, log=lambda line: None)
        df["label"], df["flat_pass"] = label, flat_passes(r, crit)
        df["arm_R"], df["arm_L"], df["flat_vy"] = r.arm_phase_corr_right, r.arm_phase_corr_left, r.mean_vy_mps
        df["shoulder_range"] = r.shoulder_range_rad
        frames.append(df)
        print(label, mode, seed, "flat_pass", flat_passes(r, crit), f"arm R {r.arm_phase_corr_right:.2f} "
              f"L {r.arm_phase_corr_left:.2f}", "covers", df.groupby("rms_m").covers.sum().to_dict(),
              "median m", df.groupby("rms_m").distance_m.median().round(1).to_dict(), flush=True)
        pd.concat(frames).to_csv(sys.argv[1], index=False)


if __name__ == "__main__":
    main()
