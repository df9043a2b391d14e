"""The training budget against walking, read off finished runs (issue 26: "show the trade-off as a table").

Every run's learning curve records, per generation, the trainer clock (``wall_s``), the env steps and
the walk probe (every ``train.walk_probe_every`` generations: the best member's flat 20 s rollout,
walk-check's criterion). For each budget of G generations this prints the trainer minutes a run had
spent by then (median and maximum over the runs) and how many runs' probe had met the flat criterion
by then: what a run stopped at G would have cost, and whether it had found a gait. Stopping at G is
not the same run as training for G with the late-episode schedule moved, so the table bounds the
choice, it does not make it. One row per run gives its total minutes and its time-to-walk (of the
returned attempt's curve), and the attempts trained with their minutes in all (provenance.json).
``--schedule G:L`` adds, per run, an estimate of a G-generation schedule whose late episodes start at L:
the curve's minutes to generation L plus (G − L) × its median seconds a generation at the late cap
(generation ≥ ``--late-from``, the curve's own switch), i.e. the walking attempt's clock under that schedule.

    .venv/bin/python bench/perf/budget_tradeoff.py --train-dir results/train [--budgets 300,400,500,600,700,850] \
        [--schedule 500:400]
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

import numpy as np
import pandas as pd


def runs(train_dir: Path) -> dict[str, pd.DataFrame]:
    """``{"mode/seedN": learning curve}`` of every finished run under ``train_dir``."""
    return {f"{p.parent.parent.name}/{p.parent.name}": pd.read_parquet(p)
            for p in sorted(train_dir.glob("*/seed*/learning_curve.parquet"))}


def attempts(train_dir: Path, name: str) -> tuple[int, float | None]:
    """(attempts trained, trainer minutes of them all) from the run's provenance.json (train.walk_restarts)."""
    path = train_dir / name / "provenance.json"
    prov = json.loads(path.read_text()) if path.is_file() else {}
    tried = prov.get("attempts") or []
    total = prov.get("wall_s_all_attempts")
    return max(len(tried), 1), (total / 60.0 if total is not None else None)


def first_walk(curve: pd.DataFrame) -> pd.Series | None:
    """The curve's row of the first generation whose walk probe met the flat criterion, else None."""
    walked = curve[curve["probe_walks"] == 1.0]
    return None if walked.empty else walked.iloc[0]


def table(curves: dict[str, pd.DataFrame], budgets: list[int]) -> list[dict]:
    """One row per budget G: runs reaching G, trainer minutes by G (median, max), runs walked by G."""
    rows = []
    for g in budgets:
        minutes, walked, reached = [], 0, 0
        for curve in curves.values():
            upto = curve[curve["generation"] < g]
            if upto.empty or int(curve["generation"].max()) + 1 < g:
                continue
            reached += 1
            minutes.append(float(upto["wall_s"].iloc[-1]) / 60.0)
            walked += int((upto["probe_walks"] == 1.0).any())
        rows.append({"generations": g, "runs": reached,
                     "median_min": statistics.median(minutes) if minutes else float("nan"),
                     "max_min": max(minutes) if minutes else float("nan"), "probe_walked": walked})
    return rows


def schedule_minutes(curve: pd.DataFrame, generations: int, late_from: int, curve_late_from: int) -> float:
    """Trainer minutes of a ``generations``-long schedule with late episodes from ``late_from``, estimated
    from ``curve`` (whose own late episodes start at ``curve_late_from``); NaN if the curve has none."""
    dt = curve["wall_s"].diff().fillna(curve["wall_s"].iloc[0])
    late = dt[curve["generation"] >= curve_late_from]
    if late.empty:
        return float("nan")
    return (float(dt[curve["generation"] < late_from].sum()) + (generations - late_from) * float(late.median())) / 60.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train-dir", type=Path, default=Path("results/train"))
    ap.add_argument("--budgets", default="300,400,500,600,700,850")
    ap.add_argument("--schedule", default=None, help="G:L, a G-generation schedule with late episodes from L")
    ap.add_argument("--late-from", type=int, default=700, help="the curves' own late-episode switch (train.late_episode_from_generation)")
    args = ap.parse_args()
    sched = None
    if args.schedule:
        try:
            sched = tuple(int(v) for v in args.schedule.split(":"))
            assert len(sched) == 2 and 0 < sched[1] <= sched[0]
        except (ValueError, AssertionError):
            raise SystemExit(f"--schedule must be G:L with 0 < L <= G, got {args.schedule!r}") from None
    curves = runs(args.train_dir)
    if not curves:
        raise SystemExit(f"--train-dir: no */seed*/learning_curve.parquet under {args.train_dir}")
    extra = f" est. min, {sched[0]} gen, late from {sched[1]} |" if sched else ""
    print("| run | generations | trainer min | env steps (M) | probe first walks: generation | at min | attempts | min, all attempts |" + extra)
    print("|---|---|---|---|---|---|---|---|" + ("---|" if sched else ""))
    for name, curve in curves.items():
        w = first_walk(curve)
        at = ("never", "–") if w is None else (str(int(w["generation"]) + 1), f"{w['wall_s'] / 60:.1f}")
        k, total = attempts(args.train_dir, name)
        print(f"| {name} | {int(curve['generation'].max()) + 1} | {curve['wall_s'].iloc[-1] / 60:.1f} | "
              f"{curve['env_steps'].iloc[-1] / 1e6:.2f} | {at[0]} | {at[1]} | {k} | "
              f"{'–' if total is None else f'{total:.1f}'} |"
              + (f" {schedule_minutes(curve, sched[0], sched[1], args.late_from):.1f} |" if sched else ""))
    print()
    print("| budget (generations) | runs | trainer min by then: median | max | runs whose probe had walked |")
    print("|---|---|---|---|---|")
    for r in table(curves, [int(b) for b in args.budgets.split(",")]):
        print(f"| {r['generations']} | {r['runs']} | {r['median_min']:.1f} | {r['max_min']:.1f} | "
              f"{r['probe_walked']} of {r['runs']} |")
    ttw = [first_walk(c) for c in curves.values()]
    minutes = [w["wall_s"] / 60 for w in ttw if w is not None]
    print(f"\ntime-to-walk: {len(minutes)} of {len(curves)} runs; median {np.median(minutes):.1f} min"
          if minutes else "\ntime-to-walk: no run's probe walked")


if __name__ == "__main__":
    main()
