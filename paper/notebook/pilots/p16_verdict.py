"""Pilot P16's adoption rule (paper/notebook/arms.md), from p16_eval.py's rows and each run's provenance:
    .venv/bin/python paper/notebook/pilots/p16_verdict.py PILOT.csv BASELINE.csv TRAIN_DIR
PILOT.csv: the 15 pilot continuations; BASELINE.csv: the released continuations (label released) and the parents
(label parent), the same starts and tracks; TRAIN_DIR/{mode}/seed{s}/provenance.json: returned generation, minutes."""
import json
import statistics
import sys
from pathlib import Path

import pandas as pd

BAR, MIN_RANGE, RANGE_RATIO, MIN_GEN, MAX_DROP, MAX_FLAT_DROP, MAX_MIN = 0.5, 0.6, 0.6, 20, 0.10, 8, 20.0
MODES = ("normal", "anti_normal", "fixed")


def in_phase(rows: pd.DataFrame) -> pd.Series:
    """Per row: walk-check passes with both shoulders >= BAR in the mode's phase (a fixed row's NaN phase: False)."""
    return rows.walk_check.astype(bool) & (rows[["arm_R", "arm_L"]].min(axis=1) >= BAR)


def provenance(train: Path, mode: str, seed: int) -> dict:
    """TRAIN/{mode}/seed{seed}/provenance.json."""
    return json.loads((train / mode / f"seed{seed}" / "provenance.json").read_text())


def trainer_minutes(prov: dict) -> float:
    """A run's trainer minutes, all attempts (its provenance's wall_s_all_attempts; NaN if absent)."""
    wall = prov.get("wall_s_all_attempts")
    return wall / 60.0 if wall is not None else float("nan")


def print_verdict(clauses: dict[str, bool]) -> None:
    """Each clause, met or missed, then the rule's verdict."""
    for name, ok in sorted(clauses.items()):
        print(f"  {'met   ' if ok else 'MISSED'} {name}")
    print("->", "ADOPT" if all(clauses.values()) else "NOT ADOPTED")


def main() -> None:
    pilot, base, train = pd.read_csv(sys.argv[1]), pd.read_csv(sys.argv[2]), Path(sys.argv[3])
    released, parents = base[base.label == "released"], base[base.label == "parent"]
    parent_1cm = parents.covers_10mm.sum() / parents.tracks.sum()
    print(f"parents: walk-check {int(parents.walk_check.sum())} of 5, development starts "
          f"{int(parents.dev_flat_walks.sum())} of 80, 1 cm {int(parents.covers_10mm.sum())} of 50 ({parent_1cm:.0%})")
    clauses, minutes, ranges, phase_walks = {}, [], {}, {}
    for mode in MODES:
        rows, old = pilot[pilot["mode"] == mode].sort_values("seed"), released[released["mode"] == mode]
        gens = []
        for r in rows.itertuples():
            prov = provenance(train, mode, r.seed)
            info = prov["returned_policy"]
            gens.append(info["generation"])
            minutes.append(trainer_minutes(prov))
            print(f"{mode} {r.seed}: walk-check {'pass' if r.walk_check else 'fail'}, R/L {r.arm_R:.2f}/{r.arm_L:.2f}, "
                  f"range {r.range_rad:.2f} rad; development starts {r.dev_flat_walks} of 16; 5 mm / 1 cm "
                  f"{r.covers_5mm} / {r.covers_10mm} of 10; returned generation {info['generation']} ({info['chosen']}); "
                  f"{minutes[-1]:.1f} trainer min")
        walks = rows.walk_check.astype(bool)
        phase_walks[mode] = int(in_phase(rows).sum())
        ranges[mode] = float(rows[walks].range_rad.median()) if walks.any() else float("nan")
        flat, flat_old = int(rows.dev_flat_walks.sum()), int(old.dev_flat_walks.sum())
        cov = rows.covers_10mm.sum() / rows.tracks.sum()
        print(f"{mode}: walk-check {int(walks.sum())} of 5, in phase {phase_walks[mode]}; development starts {flat} "
              f"of 80 (released {flat_old}); 1 cm {int(rows.covers_10mm.sum())} of 50 ({cov:.0%}; released "
              f"{int(old.covers_10mm.sum())}); 5 mm {int(rows.covers_5mm.sum())} of 50 (released "
              f"{int(old.covers_5mm.sum())}); median range {ranges[mode]:.2f} rad; earliest generation {min(gens)}")
        if mode == "fixed":
            clauses["1 fixed walk-check 5 of 5"] = int(walks.sum()) == 5
            clauses["2 fixed development starts >= released"] = flat >= flat_old
        else:
            clauses[f"2 {mode} development starts >= released - {MAX_FLAT_DROP}"] = flat >= flat_old - MAX_FLAT_DROP
            clauses[f"3 {mode} returned generation >= {MIN_GEN}"] = min(gens) >= MIN_GEN
            clauses[f"4 {mode} 1 cm within {MAX_DROP:.0%} of the parents"] = cov >= parent_1cm - MAX_DROP
    clauses["3 anti-normal >= 4 of 5 walking in phase"] = phase_walks["anti_normal"] >= 4
    clauses["3 anti-normal range >= 0.6 rad and 0.6 x normal's"] = (
        ranges["anti_normal"] >= MIN_RANGE and ranges["anti_normal"] >= RANGE_RATIO * ranges["normal"])
    clauses["3 normal 5 of 5 in phase"] = phase_walks["normal"] == 5
    med = statistics.median(minutes)
    clauses[f"5 median continuation <= {MAX_MIN:.0f} trainer min ({med:.1f})"] = med <= MAX_MIN
    print_verdict(clauses)


if __name__ == "__main__":
    main()
