"""Pilot P13's budget (issue 38: choose train.shared_legs.generations on development start states and tracks,
never walk-check's or the evaluation's): θ_c of each continuation at generations G (its centre_history) rolled
out 20 s on flat ground from the development resets 2000–2003 and on the development tracks 1000–1009 at 1 cm.

    OMP_NUM_THREADS=1 .venv/bin/python paper/notebook/pilots/p13_budget.py CONFIG OUT.csv CKPT_ROOT MODE:SEED ...
CKPT_ROOT/{mode}/seed{s}/parent-*/checkpoint.pt is each continuation's checkpoint."""
import copy
import sys
from pathlib import Path

import pandas as pd

from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.population import make_batch_walker
from armswing.agent.trainer import Trainer
from armswing.analysis.stability import relief_ladder
from armswing.config import continuation_config, load_config
from armswing.gait import flat_passes, rollout_policy

GENERATIONS = (19, 49, 99)  # the snapshots after 20, 50 and 100 generations
DEV_RESETS, DEV_TRACKS = (2000, 2001, 2002, 2003), list(range(1000, 1010))


def main() -> None:
    cfg = continuation_config(load_config(sys.argv[1]))
    ladder_cfg = copy.deepcopy(cfg)
    ladder_cfg["terrain_seeds"], ladder_cfg["evaluate"]["relief_ladder_m"] = DEV_TRACKS, [0.01]
    crit, rows = cfg["walk_check"], []
    for spec in sys.argv[4:]:
        mode, seed = spec.split(":")
        (folder,) = Path(sys.argv[3], mode, f"seed{seed}").glob("parent-*")
        state = load_checkpoint(folder)
        trainer = Trainer(cfg, mode, int(seed), make_batch_walker(cfg, mode))
        for h in state["centre_history"]:
            if h["generation"] not in GENERATIONS:
                continue
            pol = trainer.candidate_policy(h["params"], h["obs_mean"], h["obs_var"])
            flats = [rollout_policy(pol, mode, r, "flat", 0, dict(cfg["env"]), crit["flat_horizon_s"],
                                    contact_debounce_s=cfg["metrics"]["contact_debounce_s"])[0] for r in DEV_RESETS]
            ladder = relief_ladder(pol, mode, int(seed), ladder_cfg, log=lambda line: None)
            row = {"mode": mode, "seed": int(seed), "generation": h["generation"] + 1,
                   "flat_walks": sum(flat_passes(r, crit, 0.5) for r in flats), "flat_starts": len(flats),
                   "covers_10mm": int(ladder["covers"].sum()), "tracks": len(ladder)}
            rows.append(row)
            print(row, flush=True)
            pd.DataFrame(rows).to_csv(sys.argv[2], index=False)


if __name__ == "__main__":
    main()
