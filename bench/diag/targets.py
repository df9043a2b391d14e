"""The issues' targets for a finished result set, each with its number and verdict (issues 24, 25, 26).

Reads what the pipeline wrote (nothing is rolled out or trained here):
- ``walk_check/summary.json``: the seeds that pass walk-check's flat criterion;
- ``train/<mode>/seed<n>/provenance.json``: attempts, the returned one, minutes, time to walk;
- ``stability/{flat_60s,relief_ladder,step_tolerance}.parquet`` (gathered), else ``stability/<mode>/seed<n>/…``;
- ``stats/numbers.json``: the arm phase per seed and the range-of-motion ratio.

Prints one markdown row per target and mode: the measured value, the target, and met / missed / –
(– where an input is missing). The targets are the issues' own, restated in ``TARGETS`` below.

    .venv/bin/python bench/diag/targets.py --results results [--out /tmp/targets.md]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd

from armswing.analysis.stability import load_stability

MODES = ("normal", "anti_normal", "fixed")
#: the issues' targets (issue 24: stable gaits; 25: arm modes; 26: faster runs)
TARGETS = {
    "flat_seeds": 4,              # ≥ 4 of 5 seeds per mode pass walk-check (issue 24)
    "flat_60s_starts": 14,        # each passing policy walks 60 s from ≥ 14 of 16 fresh starts (issue 24)
    "relief_fraction": 0.6,       # ≥ 60 % of a mode's pairs cover 20 m at 1 cm RMS (issue 24; stretch at 2 cm)
    "relief_rms_m": 0.01,
    "stretch_rms_m": 0.02,
    "step_down_m": 0.02,          # median step-down tolerance ≥ 2 cm per mode (issue 24)
    "phase_corr": 0.5,            # each walking seed's shoulders in the mode's phase at ≥ 0.5, both sides (issue 25)
    "rom_ratio": 0.6,             # anti-normal's median shoulder range ≥ 0.6 × normal's (issue 25)
    "run_min": 20.0,              # one run ≤ 20 min on one core (issue 26)
    "time_to_walk_min": 5.0,      # normal: median time to walk of 5 seeds ≤ 5 min (issue 26)
}


def _read_parquets(root: Path, measure: str, gathered: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One measure's rows: the gathered ``stability/<measure>.parquet`` (a released set's, and the
    pipeline's after ``gather``; ``gathered`` is ``load_stability``'s), else the per-run files."""
    if measure in gathered:
        return gathered[measure]
    files = sorted(root.glob(f"stability/*/seed*/{measure}.parquet"))
    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True) if files else pd.DataFrame()


def _verdict(ok) -> str:
    return "–" if ok is None else ("met" if ok else "missed")


def target_rows(root: Path) -> list[dict]:
    """One dict per (target, mode): target, mode, value, goal, verdict."""
    rows: list[dict] = []

    def add(target, mode, value, goal, ok):
        rows.append({"target": target, "mode": mode, "value": value, "goal": goal, "verdict": _verdict(ok)})

    summary_path = root / "walk_check" / "summary.json"
    summary = json.loads(summary_path.read_text())["modes"] if summary_path.is_file() else {}
    provs = {}
    for path in sorted(root.glob("train/*/seed*/provenance.json")):
        doc = json.loads(path.read_text())
        curve = path.parent / "learning_curve.parquet"
        if "wall_s_all_attempts" not in doc and curve.is_file():  # one attempt: its curve's clock
            doc["wall_s_all_attempts"] = float(pd.read_parquet(curve, columns=["wall_s"])["wall_s"].max())
        provs[(path.parent.parent.name, int(path.parent.name.removeprefix("seed")))] = doc
    gathered = load_stability(root / "stability")
    flat60, ladder, steps = (_read_parquets(root, m, gathered) for m in ("flat_60s", "relief_ladder", "step_tolerance"))
    numbers_path = root / "stats" / "numbers.json"
    arm = json.loads(numbers_path.read_text()).get("arm_phase", {}) if numbers_path.is_file() else {}
    arm_rows = pd.DataFrame(arm.get("rows", []))

    for mode in MODES:
        s = summary.get(mode)
        passing = s["flat_passing_seeds"] if s else []
        if s:
            first = [seed for seed in passing
                     if ((provs.get((mode, seed)) or {}).get("returned_policy") or {}).get("attempt", 0) == 0]
            add("walk-check, 20 s flat", mode, f"{len(passing)} of {len(s['flat_trained_seeds'])} "
                f"(first attempt: {len(first)})", f"≥ {TARGETS['flat_seeds']}", len(passing) >= TARGETS["flat_seeds"])
        else:
            add("walk-check, 20 s flat", mode, "–", f"≥ {TARGETS['flat_seeds']}", None)
        f = flat60[(flat60["mode"] == mode) & flat60["seed"].isin(passing)] if not flat60.empty else flat60
        if s and not f.empty:
            per_seed = f.groupby("seed")["survives"].sum().astype(int)
            add("60 s flat, fresh starts (passing seeds)", mode, ", ".join(f"seed {k}: {v}" for k, v in per_seed.items()),
                f"each ≥ {TARGETS['flat_60s_starts']}", bool((per_seed >= TARGETS["flat_60s_starts"]).all()))
        else:
            add("60 s flat, fresh starts (passing seeds)", mode, "–", f"each ≥ {TARGETS['flat_60s_starts']}", None)
        for key, label in (("relief_rms_m", "relief ladder"), ("stretch_rms_m", "relief ladder (stretch)")):
            rms = TARGETS[key]
            g = ladder[(ladder["mode"] == mode) & ((ladder["rms_m"] - rms).abs() < 1e-9)] if not ladder.empty else ladder
            frac = float(g["covers"].mean()) if not g.empty else None
            add(f"{label}: pairs covering 20 m at {rms * 1000:g} mm RMS", mode,
                "–" if frac is None else f"{int(g['covers'].sum())} of {len(g)} ({frac:.0%})",
                f"≥ {TARGETS['relief_fraction']:.0%}", None if frac is None else frac >= TARGETS["relief_fraction"])
        d = steps[(steps["mode"] == mode) & (steps["direction"] == "down")] if not steps.empty else steps
        med = float(d["tolerance_m"].median()) if not d.empty else None
        add("step down, median over seeds × phases", mode, "–" if med is None else f"{med * 1000:.0f} mm",
            f"≥ {TARGETS['step_down_m'] * 1000:g} mm", None if med is None else med >= TARGETS["step_down_m"])
        if mode != "fixed":
            a = arm_rows[(arm_rows["mode"] == mode) & arm_rows["walked"]] if not arm_rows.empty else arm_rows
            if not a.empty:
                ok = bool(((a["arm_phase_corr_right"] >= TARGETS["phase_corr"])
                           & (a["arm_phase_corr_left"] >= TARGETS["phase_corr"])).all())
                value = ", ".join(f"seed {int(r.seed)}: {r.arm_phase_corr_right:+.2f} / {r.arm_phase_corr_left:+.2f}"
                                  for r in a.itertuples())
                add("arm phase R / L, walking seeds", mode, value, f"both ≥ {TARGETS['phase_corr']}", ok)
            else:
                add("arm phase R / L, walking seeds", mode, "–", f"both ≥ {TARGETS['phase_corr']}", None)
        runs = [p for (m, _), p in provs.items() if m == mode]
        minutes = [p.get("wall_s_all_attempts") for p in runs if isinstance(p.get("wall_s_all_attempts"), (int, float))]
        if minutes:
            worst = max(minutes) / 60
            add("trainer minutes per run, all attempts (max)", mode, f"{worst:.1f} (median "
                f"{sorted(minutes)[len(minutes) // 2] / 60:.1f})", f"≤ {TARGETS['run_min']:g}", worst <= TARGETS["run_min"])
        if mode == "normal":
            ttw = sorted(p["time_to_walk"]["wall_s"] / 60 for p in runs if p.get("time_to_walk"))
            if runs:
                walked_all = len(ttw) == len(runs)
                med = ttw[len(ttw) // 2] if walked_all and ttw else None
                add("time to walk, median of seeds (min)", mode,
                    f"{med:.1f}" if med is not None else f"{len(ttw)} of {len(runs)} walked",
                    f"≤ {TARGETS['time_to_walk_min']:g}", None if med is None else med <= TARGETS["time_to_walk_min"])
    ratio = arm.get("rom_ratio_anti_normal_to_normal")
    add("shoulder range, anti-normal / normal (medians)", "anti_normal", "–" if ratio is None else f"{ratio:.2f}",
        f"≥ {TARGETS['rom_ratio']}", None if ratio is None else ratio >= TARGETS["rom_ratio"])
    return rows


def markdown(rows: list[dict]) -> str:
    lines = ["| target | mode | value | goal | verdict |", "|---|---|---|---|---|"]
    lines += [f"| {r['target']} | {r['mode']} | {r['value']} | {r['goal']} | {r['verdict']} |" for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=Path("results"), help="the pipeline's results folder")
    parser.add_argument("--out", type=Path, default=None, help="also write the table here")
    args = parser.parse_args(argv)
    if not args.results.is_dir():
        parser.error(f"--results {str(args.results)!r} is not a folder")
    text = markdown(target_rows(args.results))
    print(text)
    if args.out is not None:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
