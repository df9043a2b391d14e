"""Pilot P16 (paper/notebook/arms.md): each returned policy's walk-check rollout, flat 20 s from the development
resets 5000–5015 and the development tracks 1000–1009 at 5 mm and 1 cm (never the evaluation's starts or tracks).

    OMP_NUM_THREADS=1 .venv/bin/python paper/notebook/pilots/p16_eval.py OUT.csv LABEL:MODE:SEED:POLICY_PT ...

One row per policy: walk-check's pass (reset seed = policy seed), its shoulder phase R/L and range, the number of
development starts that meet walk-check's flat criterion (the arm clause included), and the tracks covered per level.
"""

import copy
import sys

import pandas as pd

from armswing.agent.policy import load_policy
from armswing.analysis.stability import relief_ladder
from armswing.config import load_config
from armswing.gait import flat_passes, rollout_policy

DEV_RESETS = list(range(5000, 5016))  # 2000–2999 are flat_60s's evaluation starts
DEV_TRACKS = list(range(1000, 1010))
LEVELS_M = [0.005, 0.01]


def main() -> None:
    cfg = copy.deepcopy(load_config("paper/results/config.yaml"))
    cfg["terrain_seeds"], cfg["evaluate"]["relief_ladder_m"] = DEV_TRACKS, LEVELS_M
    crit, env, debounce = cfg["walk_check"], dict(cfg["env"]), cfg["metrics"]["contact_debounce_s"]
    rows = []
    for spec in sys.argv[2:]:
        label, mode, seed, path = spec.split(":", 3)
        pol, seed = load_policy(path), int(seed)
        wc, _ = rollout_policy(pol, mode, seed, "flat", 0, env, crit["flat_horizon_s"], contact_debounce_s=debounce)
        dev = [rollout_policy(pol, mode, r, "flat", 0, env, crit["flat_horizon_s"], contact_debounce_s=debounce)[0]
               for r in DEV_RESETS]
        ladder = relief_ladder(pol, mode, seed, cfg, log=lambda line: None)
        covers = ladder.groupby("rms_m").covers.sum()
        row = {"label": label, "mode": mode, "seed": seed, "walk_check": flat_passes(wc, crit),
               "arm_R": wc.arm_phase_corr_right, "arm_L": wc.arm_phase_corr_left, "range_rad": wc.shoulder_range_rad,
               "dev_flat_walks": sum(flat_passes(r, crit) for r in dev), "dev_flat_starts": len(dev),
               "covers_5mm": int(covers.get(0.005, 0)), "covers_10mm": int(covers.get(0.01, 0)),
               "tracks": len(DEV_TRACKS)}
        rows.append(row)
        print(row, flush=True)
        pd.DataFrame(rows).to_csv(sys.argv[1], index=False)


if __name__ == "__main__":
    main()
