"""Pilot P17's rule (paper/notebook/stability.md), against P16's runs (the released set of session 16):
    .venv/bin/python paper/notebook/pilots/p17_verdict.py P17.csv P16.csv P17_GSN.parquet P16_GSN.parquet P17_TRAIN
P17.csv / P16.csv: pilots/p16_eval.py rows; *_GSN.parquet: `armswing stability --measure sensitivity` rows (one per
policy; the released set's is paper/results/stability/sensitivity.parquet); P17_TRAIN/{mode}/seed{s}/provenance.json."""
import statistics
import sys
from pathlib import Path

import pandas as pd
from p16_verdict import (  # beside this script (sys.path[0])
    in_phase,
    print_verdict,
    provenance,
    trainer_minutes,
)

MAX_FLAT_DROP, MIN_GAIN, MAX_MIN = 8, 0.10, 20.0
NEED_WALKS = {"normal": 5, "anti_normal": 4, "fixed": 5}


def main() -> None:
    new, old = pd.read_csv(sys.argv[1]), pd.read_csv(sys.argv[2])
    gsn_new, gsn_old = pd.read_parquet(sys.argv[3]), pd.read_parquet(sys.argv[4])
    train, clauses = Path(sys.argv[5]), {}
    for mode, need in NEED_WALKS.items():
        n, o = new[new["mode"] == mode], old[old["mode"] == mode]
        ok = n.walk_check.astype(bool) if mode == "fixed" else in_phase(n)
        g_new = float(gsn_new[gsn_new["mode"] == mode].gait_sensitivity.median())
        g_old = float(gsn_old[gsn_old["mode"] == mode].gait_sensitivity.median())
        print(f"{mode}: walk-check in phase {int(ok.sum())} of 5 (P16 {int(o.walk_check.sum())}); development starts "
              f"{int(n.dev_flat_walks.sum())} of 80 (P16 {int(o.dev_flat_walks.sum())}); 5 mm {int(n.covers_5mm.sum())} "
              f"(P16 {int(o.covers_5mm.sum())}), 1 cm {int(n.covers_10mm.sum())} (P16 {int(o.covers_10mm.sum())}) of 50; "
              f"gait sensitivity median {g_new:.0f} (P16 {g_old:.0f})")
        clauses[f"1 {mode} walk-check in phase >= {need}"] = int(ok.sum()) >= need
        clauses[f"2 {mode} development starts >= P16 - {MAX_FLAT_DROP}"] = (
            n.dev_flat_walks.sum() >= o.dev_flat_walks.sum() - MAX_FLAT_DROP)
        clauses[f"4 {mode} gait sensitivity median <= P16's"] = g_new <= g_old
    for col, name in (("covers_5mm", "5 mm"), ("covers_10mm", "1 cm")):
        a, b = new[col].sum() / new.tracks.sum(), old[col].sum() / old.tracks.sum()
        print(f"pooled {name}: {int(new[col].sum())} of {int(new.tracks.sum())} ({a:.0%}) against P16 {int(old[col].sum())} ({b:.0%})")
        clauses[f"3 pooled {name} >= P16 + 10 points"] = a >= b + MIN_GAIN
    minutes = [trainer_minutes(provenance(train, m, s)) for m, s in zip(new["mode"], new["seed"], strict=True)]
    med = statistics.median(minutes)
    clauses[f"5 median continuation <= {MAX_MIN:.0f} trainer min ({med:.1f})"] = med <= MAX_MIN
    print_verdict(clauses)


if __name__ == "__main__":
    main()
