"""The issues' targets for a finished result set, each with its number and verdict (issues 24, 25, 26, 38, 39).

Reads what the pipeline wrote (nothing is rolled out or trained here):
- ``walk_check/summary.json``: the seeds that pass walk-check's flat criterion;
- ``train/<mode>/seed<n>/provenance.json``: attempts, the returned one and its generation, ``init`` (scratch or
  shared_legs), trainer minutes, time to walk; ``train/fixed/seed<n>/parent/provenance.json`` (shared legs'
  from-scratch parents) for the training's total;
- ``stability/{flat_60s,relief_ladder,step_tolerance,push_tolerance,sensitivity}.parquet`` (gathered), else
  ``stability/<mode>/seed<n>/…``; the fixed parents' relief ladder, if any, from
  ``stability/fixed/seed<n>/parent/relief_ladder.parquet`` or ``--parents-ladder`` (not in the default pipeline:
  without it a swinging mode is compared with the set's fixed mode, and the row says so);
- ``stats/numbers.json``: the arm phase per seed and the shoulder ranges;
- issue 39's frozen gait-sensitivity baseline (``--baseline``, default ``paper/baselines/sensitivity_before.parquet``).

Prints one markdown row per target and mode: the issues it comes from, the measured value, the target, and
met / missed / – (– where an input is missing or the target does not apply to the set, e.g. a continuation's
target on a from-scratch set). The targets are the issues' own, restated in ``TARGETS`` below.

    .venv/bin/python bench/diag/targets.py --results results [--baseline FILE] [--parents-ladder FILE] [--out F]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd

from armswing.analysis.stability import load_stability

REPO = Path(__file__).resolve().parents[2]
DEFAULT_BASELINE = REPO / "paper" / "baselines" / "sensitivity_before.parquet"
MODES = ("normal", "anti_normal", "fixed")
SWINGING = ("normal", "anti_normal")
#: the issues' targets (24: stable gaits; 25: arm modes; 26: faster runs; 38: shared legs; 39: small disturbances)
TARGETS = {
    "flat_seeds": 4,              # ≥ 4 of 5 seeds per mode pass walk-check (issue 24; anti-normal: issue 38)
    "fixed_flat_seeds": 5,        # fixed passes walk-check 5 of 5 (issue 38)
    "flat_60s_starts": 14,        # each passing policy walks 60 s from ≥ 14 of 16 fresh starts (issue 24)
    # the relief ladder, pairs covering 20 m pooled per mode: (RMS m, fraction, stretch?, issues)
    "relief": ((0.0025, 0.9, False, "39"), (0.005, 0.9, False, "39"), (0.01, 0.6, False, "24, 39"),
               (0.02, 0.3, False, "39"), (0.02, 0.6, True, "24, 39")),
    "relief_parent_rms_m": 0.01,  # at 1 cm no swinging mode > 10 points below its fixed parents (issue 38)
    "relief_parent_gap": 0.10,
    "step_down_m": 0.02,          # median step-down tolerance ≥ 2 cm per mode (issue 24)
    "phase_corr": 0.5,            # each walking seed's shoulders in the mode's phase at ≥ 0.5, both sides (issue 25)
    "in_phase_seeds": {"anti_normal": 4, "normal": 5},  # walk-check seeds in phase, both sides (issue 38)
    "rom_rad": 0.6,               # anti-normal's median shoulder range ≥ 0.6 rad (issue 38)
    "rom_ratio": 0.6,             # and ≥ 0.6 × normal's (issues 25, 38)
    "min_generation": 20,         # each swinging policy returned from generation ≥ 20 of its continuation (issue 38)
    "run_min": 20.0,              # one run ≤ 20 min on one core (issue 26)
    "continuation_min": 20.0,     # a swinging mode's continuation ≤ 20 trainer minutes, median (issue 38)
    "training_h": 4.0,            # all runs' trainer minutes (parents included) / cores ≤ 4 h (issues 38, 39)
    "training_cores": 2,
    "time_to_walk_min": 5.0,      # normal: median time to walk of 5 seeds ≤ 5 min (issue 26)
    "sensitivity_drop": 0.2,      # per-mode median gait sensitivity ≥ 20 % below the frozen baseline (issue 39)
    "push_lateral_ns": 10.0,      # lateral push tolerance, median of seed medians ≥ 10 N·s per mode (issue 39)
}
EPS = 1e-9  # fractions compared with a goal: 0.3 − 0.1 is 0.19999…


def _read_parquets(root: Path, measure: str, gathered: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One measure's rows: the gathered ``stability/<measure>.parquet`` (a released set's, and the
    pipeline's after ``gather``; ``gathered`` is ``load_stability``'s), else the per-run files."""
    if measure in gathered:
        return gathered[measure]
    files = sorted(root.glob(f"stability/*/seed*/{measure}.parquet"))
    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True) if files else pd.DataFrame()


def _concat(files: list[Path]) -> pd.DataFrame:
    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True) if files else pd.DataFrame()


def _verdict(ok) -> str:
    return "–" if ok is None else ("met" if ok else "missed")


def _median(values) -> float:
    return float(pd.Series(values, dtype=float).median())


def _provenance(path: Path) -> dict:
    """provenance.json, with ``wall_s_all_attempts`` from the learning curve's clock where an older run lacks it."""
    doc = json.loads(path.read_text())
    curve = path.parent / "learning_curve.parquet"
    if "wall_s_all_attempts" not in doc and curve.is_file():  # one attempt: its curve's clock
        doc["wall_s_all_attempts"] = float(pd.read_parquet(curve, columns=["wall_s"])["wall_s"].max())
    return doc


def _minutes(doc: dict) -> float | None:
    w = doc.get("wall_s_all_attempts")
    return w / 60 if isinstance(w, (int, float)) else None


def _is_continuation(doc: dict) -> bool:
    return (doc.get("init") or {}).get("from") == "shared_legs"


def _seed(folder: Path) -> int:
    return int(folder.name.removeprefix("seed"))


def load_inputs(root: Path, baseline: Path | None = None, parents_ladder: Path | None = None) -> dict:
    """Every pipeline output the targets read, each empty where it is missing."""
    summary_path = root / "walk_check" / "summary.json"
    numbers_path = root / "stats" / "numbers.json"
    arm = json.loads(numbers_path.read_text()).get("arm_phase", {}) if numbers_path.is_file() else {}
    provs = {(p.parent.parent.name, _seed(p.parent)): _provenance(p)
             for p in sorted(root.glob("train/*/seed*/provenance.json"))}
    parents = {_seed(p.parent.parent): _provenance(p)
               for p in sorted(root.glob("train/fixed/seed*/parent/provenance.json"))}
    gathered = load_stability(root / "stability")
    stab = {m: _read_parquets(root, m, gathered)
            for m in ("flat_60s", "relief_ladder", "step_tolerance", "push_tolerance", "sensitivity")}
    parent_files = ([parents_ladder] if parents_ladder is not None
                    else sorted(root.glob("stability/fixed/seed*/parent/relief_ladder.parquet")))
    return {"summary": json.loads(summary_path.read_text())["modes"] if summary_path.is_file() else {},
            "provs": provs, "parents": parents, **stab, "arm": arm, "arm_rows": pd.DataFrame(arm.get("rows", [])),
            "parents_ladder": _concat([f for f in parent_files if f.is_file()]),
            "baseline": pd.read_parquet(baseline) if baseline is not None and baseline.is_file() else pd.DataFrame(),
            "baseline_path": baseline}


class Rows(list):
    """The table: one dict per (target, mode) with issue, target, mode, value, goal, verdict."""

    def add(self, issue, target, mode, value, goal, ok):
        self.append({"issue": issue, "target": target, "mode": mode, "value": value, "goal": goal,
                     "verdict": _verdict(ok)})


def _of(df: pd.DataFrame, mode: str) -> pd.DataFrame:
    return df[df["mode"] == mode] if not df.empty else df


def _covers(ladder: pd.DataFrame, rms: float) -> tuple[int, int] | None:
    """(pairs covering 20 m, pairs) at ``rms``, or None where the ladder has no such level."""
    g = ladder[(ladder["rms_m"] - rms).abs() < EPS] if not ladder.empty else ladder
    return (int(g["covers"].sum()), len(g)) if not g.empty else None


def _pct(c: tuple[int, int]) -> str:
    return f"{c[0]} of {c[1]} ({c[0] / c[1]:.0%})"


# ---------------------------------------------------------------------------------------------- per mode
def walk_rows(rows: Rows, d: dict, mode: str) -> None:
    """Walk-check seeds (issues 24, 38; fixed 5 of 5 by 38) and 60 s flat from fresh starts (24)."""
    s = d["summary"].get(mode)
    passing = s["flat_passing_seeds"] if s else []
    value = "–"
    if s:
        first = [seed for seed in passing
                 if ((d["provs"].get((mode, seed)) or {}).get("returned_policy") or {}).get("attempt", 0) == 0]
        value = f"{len(passing)} of {len(s['flat_trained_seeds'])} (first attempt: {len(first)})"
    goal = TARGETS["fixed_flat_seeds"] if mode == "fixed" else TARGETS["flat_seeds"]  # 5 of 5 meets 24's 4 too
    rows.add("24" if mode == "normal" else "24, 38", "walk-check, 20 s flat", mode, value, f"≥ {goal}",
             len(passing) >= goal if s else None)
    f = d["flat_60s"]
    f = f[(f["mode"] == mode) & f["seed"].isin(passing)] if not f.empty else f
    goal = f"each ≥ {TARGETS['flat_60s_starts']}"
    if s and not f.empty:
        per_seed = f.groupby("seed")["survives"].sum().astype(int)
        rows.add("24", "60 s flat, fresh starts (passing seeds)", mode,
                 ", ".join(f"seed {k}: {v}" for k, v in per_seed.items()), goal,
                 bool((per_seed >= TARGETS["flat_60s_starts"]).all()))
    else:
        rows.add("24", "60 s flat, fresh starts (passing seeds)", mode, "–", goal, None)


def relief_rows(rows: Rows, d: dict, mode: str) -> None:
    """The relief ladder's pooled coverage at each level with a target (issues 24, 39)."""
    ladder = _of(d["relief_ladder"], mode)
    for rms, goal, stretch, issue in TARGETS["relief"]:
        c = _covers(ladder, rms)
        rows.add(issue, f"relief ladder{' (stretch)' if stretch else ''}: pairs covering 20 m at {rms * 1000:g} mm RMS",
                 mode, "–" if c is None else _pct(c), f"≥ {goal:.0%}",
                 None if c is None else c[0] / c[1] >= goal - EPS)


def relief_parent_row(rows: Rows, d: dict, mode: str) -> None:
    """Issue 38: at 1 cm a swinging mode no more than 10 points below its fixed parents (pooled), or, without
    the parents' ladder, the set's fixed mode."""
    rms, gap = TARGETS["relief_parent_rms_m"], TARGETS["relief_parent_gap"]
    c = _covers(_of(d["relief_ladder"], mode), rms)
    ref_name, ref = "fixed parents", _covers(d["parents_ladder"], rms)
    if ref is None:
        ref_name, ref = "the set's fixed mode (no parents' ladder)", _covers(_of(d["relief_ladder"], "fixed"), rms)
    label = f"relief at {rms * 1000:g} mm vs {ref_name}"
    if c is None or ref is None:
        rows.add("38", label, mode, "–", f"≥ fixed − {gap * 100:g} pts", None)
        return
    diff = c[0] / c[1] - ref[0] / ref[1]
    rows.add("38", label, mode, f"{_pct(c)} vs {_pct(ref)}: {diff * 100:+.0f} pts", f"≥ fixed − {gap * 100:g} pts",
             diff >= -gap - EPS)


def step_push_rows(rows: Rows, d: dict, mode: str) -> None:
    """Step-down tolerance (issue 24) and lateral push tolerance, the report's measure: the median of the seed
    medians (issue 39)."""
    steps = d["step_tolerance"]
    g = steps[(steps["mode"] == mode) & (steps["direction"] == "down")] if not steps.empty else steps
    med = float(g["tolerance_m"].median()) if not g.empty else None
    rows.add("24", "step down, median over seeds × phases", mode, "–" if med is None else f"{med * 1000:.0f} mm",
             f"≥ {TARGETS['step_down_m'] * 1000:g} mm", None if med is None else med >= TARGETS["step_down_m"])
    push = d["push_tolerance"]
    g = push[(push["mode"] == mode) & (push["direction"] == "lateral")] if not push.empty else push
    med = _median(g.groupby("seed")["tolerance_ns"].median()) if not g.empty else None
    rows.add("39", "lateral push tolerance, median of seed medians", mode,
             "–" if med is None else f"{med:.1f} N·s", f"≥ {TARGETS['push_lateral_ns']:g} N·s",
             None if med is None else med >= TARGETS["push_lateral_ns"] - EPS)


def sensitivity_row(rows: Rows, d: dict, mode: str) -> None:
    """Issue 39: the per-mode median of ``gait_sensitivity`` ≥ 20 % below the frozen baseline's."""
    cur, base = _of(d["sensitivity"], mode), _of(d["baseline"], mode)
    cur = _median(cur["gait_sensitivity"]) if not cur.empty else None
    base = _median(base["gait_sensitivity"]) if not base.empty else None
    goal = f"≤ {1 - TARGETS['sensitivity_drop']:g} × before"
    if cur is None or base is None:
        missing = "no sensitivity rows" if cur is None else f"no baseline ({d['baseline_path'] or 'none given'})"
        rows.add("39", "gait sensitivity, median of policies", mode,
                 missing if cur is None else f"{cur:.3g}; {missing}", goal, None)
        return
    rows.add("39", "gait sensitivity, median of policies", mode, f"{cur:.3g} vs before {base:.3g} ({cur / base - 1:+.0%})",
             goal, cur <= (1 - TARGETS["sensitivity_drop"]) * base + EPS)


def arm_rows(rows: Rows, d: dict, mode: str) -> None:
    """The arm phase of every walking seed (issue 25) and the walk-check seeds in phase on both sides (38)."""
    a, bar = d["arm_rows"], TARGETS["phase_corr"]
    in_phase = ((a["arm_phase_corr_right"] >= bar) & (a["arm_phase_corr_left"] >= bar)) if not a.empty else a
    a = a.assign(in_phase=in_phase) if not a.empty else a
    w = a[(a["mode"] == mode) & a["walked"]] if not a.empty else a
    if not w.empty:
        value = ", ".join(f"seed {int(r.seed)}: {r.arm_phase_corr_right:+.2f} / {r.arm_phase_corr_left:+.2f}"
                          for r in w.itertuples())
        rows.add("25", "arm phase R / L, walking seeds", mode, value, f"both ≥ {bar}", bool(w["in_phase"].all()))
    else:
        rows.add("25", "arm phase R / L, walking seeds", mode, "–", f"both ≥ {bar}", None)
    s, need = d["summary"].get(mode), TARGETS["in_phase_seeds"][mode]
    label = f"walk-check seeds in phase, both shoulders ≥ {bar}"
    if not s or a.empty:
        rows.add("38", label, mode, "–", f"≥ {need}", None)
        return
    m = a[(a["mode"] == mode) & a["seed"].isin(s["flat_passing_seeds"]) & a["in_phase"]]
    rows.add("38", label, mode, f"{len(m)} of {len(s['flat_trained_seeds'])}", f"≥ {need}", len(m) >= need)


def generation_row(rows: Rows, d: dict, mode: str) -> None:
    """Issue 38: each returned swinging policy from generation ≥ 20 of its continuation (init shared_legs)."""
    runs = sorted((seed, p) for (m, seed), p in d["provs"].items() if m == mode)
    goal = f"each ≥ {TARGETS['min_generation']}"
    label = "returned policy's generation in its continuation"
    if not any(_is_continuation(p) for _, p in runs):
        rows.add("38", label, mode, "– (no continuation: from scratch)" if runs else "–", goal, None)
        return
    gen = {seed: (p.get("returned_policy") or {}).get("generation") if _is_continuation(p) else None
           for seed, p in runs}
    value = ", ".join(f"seed {s}: {g if g is not None else 'from scratch'}" for s, g in gen.items())
    rows.add("38", label, mode, value, goal,
             all(g is not None and g >= TARGETS["min_generation"] for g in gen.values()))


def minutes_rows(rows: Rows, d: dict, mode: str) -> None:
    """Trainer minutes per run (issue 26), a continuation's median (38) and normal's time to walk (26)."""
    runs = [p for (m, _), p in d["provs"].items() if m == mode]
    minutes = sorted(x for x in map(_minutes, runs) if x is not None)
    if minutes:
        rows.add("26", "trainer minutes per run, all attempts (max)", mode,
                 f"{minutes[-1]:.1f} (median {minutes[len(minutes) // 2]:.1f})", f"≤ {TARGETS['run_min']:g}",
                 minutes[-1] <= TARGETS["run_min"])
    if mode in SWINGING:
        cont = [x for x in (_minutes(p) for p in runs if _is_continuation(p)) if x is not None]
        goal = f"≤ {TARGETS['continuation_min']:g}"
        if cont:
            rows.add("38", "continuation trainer minutes, median of runs", mode,
                     f"{_median(cont):.1f} ({len(cont)} runs)", goal, _median(cont) <= TARGETS["continuation_min"])
        else:
            rows.add("38", "continuation trainer minutes, median of runs", mode,
                     "– (no continuation: from scratch)" if runs else "–", goal, None)
    if mode == "normal" and runs:
        ttw = sorted(p["time_to_walk"]["wall_s"] / 60 for p in runs if p.get("time_to_walk"))
        med = ttw[len(ttw) // 2] if len(ttw) == len(runs) and ttw else None
        rows.add("26", "time to walk, median of seeds (min)", mode,
                 f"{med:.1f}" if med is not None else f"{len(ttw)} of {len(runs)} walked",
                 f"≤ {TARGETS['time_to_walk_min']:g}", None if med is None else med <= TARGETS["time_to_walk_min"])


# ---------------------------------------------------------------------------------------------- the set
def range_rows(rows: Rows, d: dict) -> None:
    """Anti-normal's median shoulder range: ≥ 0.6 rad (issue 38) and ≥ 0.6 × normal's (25, 38)."""
    rom = (d["arm"].get("median_rom_rad") or {}).get("anti_normal")
    rows.add("38", "shoulder range, anti-normal (median of seeds)", "anti_normal",
             "–" if rom is None else f"{rom:.2f} rad", f"≥ {TARGETS['rom_rad']} rad",
             None if rom is None else rom >= TARGETS["rom_rad"])
    ratio = d["arm"].get("rom_ratio_anti_normal_to_normal")
    rows.add("25, 38", "shoulder range, anti-normal / normal (medians)", "anti_normal",
             "–" if ratio is None else f"{ratio:.2f}", f"≥ {TARGETS['rom_ratio']}",
             None if ratio is None else ratio >= TARGETS["rom_ratio"])


def training_row(rows: Rows, d: dict) -> None:
    """Issues 38, 39: the whole training, every run's trainer minutes (all attempts, fixed parents included)
    over the cores, ≤ 4 h."""
    runs = [_minutes(p) for p in d["provs"].values()]
    parents = [_minutes(p) for p in d["parents"].values()]
    cores, goal = TARGETS["training_cores"], f"≤ {TARGETS['training_h']:g} h"
    label = f"training, all runs' trainer minutes / {cores} cores"
    if not runs or None in runs + parents:
        rows.add("38, 39", label, "all", "–" if not runs else "a run without trainer minutes", goal, None)
        return
    total = sum(runs) + sum(parents)
    rows.add("38, 39", label, "all", f"{total / cores / 60:.1f} h ({len(runs)} runs + {len(parents)} parents, "
             f"{total:.0f} min)", goal, total / cores / 60 <= TARGETS["training_h"])


def target_rows(root: Path, baseline: Path | None = None, parents_ladder: Path | None = None) -> list[dict]:
    """One dict per (target, mode): issue, target, mode, value, goal, verdict."""
    d = load_inputs(root, baseline, parents_ladder)
    rows = Rows()
    for mode in MODES:
        walk_rows(rows, d, mode)
        relief_rows(rows, d, mode)
        if mode in SWINGING:
            relief_parent_row(rows, d, mode)
        step_push_rows(rows, d, mode)
        sensitivity_row(rows, d, mode)
        if mode in SWINGING:
            arm_rows(rows, d, mode)
            generation_row(rows, d, mode)
        minutes_rows(rows, d, mode)
    range_rows(rows, d)
    training_row(rows, d)
    return list(rows)


def markdown(rows: list[dict]) -> str:
    lines = ["| issue | target | mode | value | goal | verdict |", "|---|---|---|---|---|---|"]
    lines += [f"| {r['issue']} | {r['target']} | {r['mode']} | {r['value']} | {r['goal']} | {r['verdict']} |"
              for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=Path("results"), help="the pipeline's results folder")
    parser.add_argument("--baseline", type=Path, default=DEFAULT_BASELINE,
                        help="issue 39's frozen gait-sensitivity baseline (Parquet; '–' where it does not exist)")
    parser.add_argument("--parents-ladder", type=Path, default=None,
                        help="the fixed parents' relief ladder (Parquet); default: "
                             "<results>/stability/fixed/seed*/parent/relief_ladder.parquet")
    parser.add_argument("--out", type=Path, default=None, help="also write the table here")
    args = parser.parse_args(argv)
    if not args.results.is_dir():
        parser.error(f"--results {str(args.results)!r} is not a folder")
    if args.parents_ladder is not None and not args.parents_ladder.is_file():
        parser.error(f"--parents-ladder {str(args.parents_ladder)!r} is not a file")
    text = markdown(target_rows(args.results, args.baseline, args.parents_ladder))
    print(text)
    if args.out is not None:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
