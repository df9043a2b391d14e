"""Pilot P15's adoption rule (paper/notebook/stability.md), from evalp.py's rows, the gait sensitivity and provenance:
    .venv/bin/python paper/notebook/pilots/p15_verdict.py EVALP.csv SENSITIVITY.parquet SHIPPED_SENSITIVITY.parquet TRAIN_DIR
EVALP.csv: evalp.py rows of the five parents (label P15, mode fixed); SENSITIVITY.parquet: `armswing stability-gather` of
their sensitivity; SHIPPED_SENSITIVITY.parquet: the same for the shipped fixed policies, on the same CPU;
TRAIN_DIR/fixed/seed{s}/parent/provenance.json: each parent's minutes, all attempts."""
import json
import sys
from pathlib import Path

import pandas as pd

MIN_WALKING, MIN_5MM, MIN_10MM, MAX_MEDIAN_MIN = 4, 0.52, 0.14, 45.0


def main() -> None:
    rows, gsn, shipped = pd.read_csv(sys.argv[1]), pd.read_parquet(sys.argv[2]), pd.read_parquet(sys.argv[3])
    train = Path(sys.argv[4])
    at = lambda df, mm: df[(df.rms_m - mm / 1000).abs() < 1e-9].covers  # noqa: E731  (one relief level's rows)
    walking = int(rows.groupby("seed").flat_pass.first().sum())
    cover = {mm: at(rows, mm) for mm in (5, 10, 20)}
    minutes = {s: json.loads((train / "fixed" / f"seed{s}" / "parent" / "provenance.json").read_text())
               ["wall_s_all_attempts"] / 60 for s in sorted(rows.seed.unique())}
    median_min = pd.Series(minutes).median()
    checks = {
        f"(1) walk-check {walking} of {rows.seed.nunique()} (need {MIN_WALKING})": walking >= MIN_WALKING,
        f"(2) 5 mm {int(cover[5].sum())} of {len(cover[5])} ({cover[5].mean():.0%}, need {MIN_5MM:.0%}), "
        f"10 mm {int(cover[10].sum())} of {len(cover[10])} ({cover[10].mean():.0%}, need {MIN_10MM:.0%}); "
        f"20 mm {int(cover[20].sum())} of {len(cover[20])}": cover[5].mean() >= MIN_5MM and cover[10].mean() >= MIN_10MM,
        f"(3) gait sensitivity median {gsn.gait_sensitivity.median():.1f} against the shipped parents' "
        f"{shipped.gait_sensitivity.median():.1f}": gsn.gait_sensitivity.median() < shipped.gait_sensitivity.median(),
        f"(4) trainer min per run, all attempts: median {median_min:.1f} (need <= {MAX_MEDIAN_MIN:.0f}); "
        + ", ".join(f"seed {s} {m:.1f}" for s, m in minutes.items()): median_min <= MAX_MEDIAN_MIN,
    }
    for seed, df in rows.groupby("seed"):
        g = gsn[gsn.seed == seed].iloc[0] if (gsn.seed == seed).any() else None
        print(f"seed {seed}: walk-check {bool(df.flat_pass.iloc[0])}, covers "
              + " / ".join(str(int(at(df, mm).sum())) for mm in (5, 10, 20))
              + " of 10" + (f", gait sensitivity {g.gait_sensitivity:.1f} ({g.status})" if g is not None else ""))
    for text, ok in checks.items():
        print(("met    " if ok else "missed ") + text)
    print("P15: " + ("all four met: adopt `high`" if all(checks.values()) else "rule missed: the lever stays off"))


if __name__ == "__main__":
    main()
