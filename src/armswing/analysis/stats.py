"""Tables 6–8, Kruskal–Wallis with η²_H, pairwise Mann–Whitney U, bootstrap CIs, and the claims.

``armswing stats --config FILE --metrics-dir DIR --out-dir DIR`` reads ``gait_metrics.parquet`` and
``learning_curves.parquet`` (and ``arm_swing.parquet``, ``reward_ranges.parquet`` when present) and writes
``table6.csv``, ``table7.csv``, ``table8.csv``, ``tests.csv``, ``claims.csv``, ``table1.csv`` (Table 1's
term ranges), ``arm_phase.csv`` (per seed: shoulder range of motion and arm–leg phase correlation) and
``numbers.json`` (every number the report quotes); with ``--stability-dir`` also ``stability.csv``
(issue 24: seed median [IQR] per measure and mode, Kruskal–Wallis, η²_H; verdicts S1… in ``claims.csv``)
and ``table8_ladder.csv`` (Table 8's relief-ladder columns).

Aggregation (paper §3.5 and §4):

* Table 6 — per run, "average reward" = mean of ``pop_return_mean`` over the last 10 % of the
  generations and Q0 = mean of ``q0`` over the same window; per mode the seed median [IQR]; KW and
  η²_H between normal and anti-normal only (the paper excludes fixed from reward/Q0 comparisons).
* Table 7 (flat) — per mode over policy seeds: mean and SD (the paper's "group mean and
  dispersion") and median [IQR].
* Table 8 (rough) — for each terrain seed the median over policy seeds, then the median and IQR
  across terrain seeds.
* Tests between modes use one value per policy seed (on rough: the seed's median over terrains).

The parts live beside this module: the pure statistics in ``analysis.inference``, the tests, claims and
the Collins comparison in ``analysis.claims``, the stability tables in ``analysis.stability_table``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from armswing.analysis.claims import ALL_METRICS, between_mode_tests, collins_comparison, evaluate_claims
from armswing.analysis.inference import StatsOptions, median_of_medians, modes_present, summarise
from armswing.analysis.schema import (
    ARM_SWING,
    GAIT_METRICS,
    LEARNING_CURVES,
    REWARD_RANGES,
    read_metadata,
    read_parquet,
)
from armswing.analysis.stability_table import stability_claims, stability_table, table8_ladder
from armswing.gait import min_speed_mps
from armswing.io import atomic_write
from armswing.modes import weaker_side

FINAL_WINDOW_FRACTION = 0.10   # Table 6: last 10 % of generations (D-analysis-6)
REWARD_COLUMN = "pop_return_mean"  # Figure 3(a) / Table 6 "average reward" (D-analysis-6)
PLATEAU_FRACTION = 0.90        # plateau = first generation reaching 90 % of the final rise (D-analysis-7)
#: issue 25's arm-mode targets: each walking seed's weaker shoulder follows its hip in the mode's phase at
#: a correlation of at least this (modes.arm_leg_phase_correlation) ...
ARM_PHASE_TARGET_CORR = 0.5
#: ... and anti-normal's median shoulder range of motion is at least this fraction of normal's
ARM_ROM_RATIO_TARGET = 0.6


# ------------------------------------------------------------------------- learning curves
def final_window(curve: pd.DataFrame, fraction: float = FINAL_WINDOW_FRACTION) -> pd.DataFrame:
    """Rows of the last ``fraction`` of generations (at least one)."""
    curve = curve.sort_values("generation")
    k = max(1, int(math.ceil(fraction * len(curve))))
    return curve.iloc[-k:]


def plateau_generation(curve: pd.DataFrame, column: str = REWARD_COLUMN,
                       fraction: float = PLATEAU_FRACTION) -> float:
    """First generation where the running mean (5 % window) reaches start + fraction·(final − start)."""
    curve = curve.sort_values("generation")
    y = curve[column].to_numpy(float)
    if len(y) < 2:
        return float("nan")
    w = max(1, int(round(0.05 * len(y))))
    smooth = pd.Series(y).rolling(w, min_periods=1).mean().to_numpy()
    start, final = smooth[0], final_window(curve)[column].mean()
    if not final > start:
        return float("nan")
    hit = np.flatnonzero(smooth >= start + fraction * (final - start))
    return float(curve["generation"].to_numpy()[hit[0]]) if len(hit) else float("nan")


def sac_injected_generations(curve: pd.DataFrame) -> float:
    """How many generations the SAC actor replaced the ES centre θ_c (``sac_injected`` = 1); NaN when
    the run's update scheme records no injections (the column all NaN)."""
    col = curve["sac_injected"] if "sac_injected" in curve else pd.Series(dtype=float)
    return float((col == 1.0).sum()) if col.notna().any() else float("nan")


def run_summaries(curves: pd.DataFrame) -> pd.DataFrame:
    """One row per (mode, seed): average_reward, q0, elite_reward, plateau_generation, generations and
    sac_injected (:func:`sac_injected_generations`)."""
    rows = []
    for (mode, seed), c in curves.groupby(["mode", "seed"], sort=True):
        fw = final_window(c)
        rows.append({"mode": mode, "seed": int(seed), "average_reward": float(fw[REWARD_COLUMN].mean()),
                     "q0": float(fw["q0"].mean()), "elite_reward": float(fw["elite_return_mean"].mean()),
                     "plateau_generation": plateau_generation(c), "generations": int(len(c)),
                     "sac_injected": sac_injected_generations(c)})
    return pd.DataFrame(rows, columns=["mode", "seed", "average_reward", "q0", "elite_reward",
                                       "plateau_generation", "generations", "sac_injected"])


# --------------------------------------------------------------------------------- tables

def table6(runs: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    rows = []
    for mode in modes_present(runs):
        r = runs[runs["mode"] == mode]
        for q in ("average_reward", "q0", "elite_reward", "plateau_generation"):
            rows.append({"table": "table6", "mode": mode, "metric": q,
                         **summarise(r[q].to_numpy(), resamples=opt.resamples, seed=opt.seed, level=opt.level)})
    return pd.DataFrame(rows)


def table7(gm: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    """Flat terrain: per mode, summaries over policy seeds."""
    flat = gm[gm["terrain"] == "flat"]
    rows = []
    for mode in modes_present(flat):
        g = flat[flat["mode"] == mode]
        for metric in ALL_METRICS:
            rows.append({"table": "table7", "terrain": "flat", "mode": mode, "metric": metric,
                         "n_fell": int(g["fell"].sum()),
                         **summarise(g[metric].to_numpy(), resamples=opt.resamples, seed=opt.seed,
                                     level=opt.level)})
    return pd.DataFrame(rows)


def table8(gm: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    """Rough terrain: per terrain seed the median over policy seeds, then summaries across terrains."""
    rough = gm[gm["terrain"] != "flat"]
    rows = []
    for mode in modes_present(rough):
        g = rough[rough["mode"] == mode]
        for metric in ALL_METRICS:
            per_terrain = median_of_medians(g.dropna(subset=[metric]), metric)
            rows.append({"table": "table8", "terrain": "rough", "mode": mode, "metric": metric,
                         "n_fell": int(g["fell"].sum()), "n_rollouts": int(len(g)),
                         **summarise(per_terrain, resamples=opt.resamples, seed=opt.seed, level=opt.level)})
    return pd.DataFrame(rows)


# ----------------------------------------------------------------------------- walk status
def walk_status(gm: pd.DataFrame, crit: dict[str, Any]) -> dict[str, Any]:
    """Did the policies walk? Banner when most rollouts fell or a mode's median forward speed is below
    the flat criterion's speed bound for that mode (``walk_check.min_speed_mps``, ``armswing.gait``)."""
    if gm.empty:
        return {"walked": False, "fell_fraction": float("nan"), "median_V_y": float("nan"), "n_rollouts": 0,
                "reason": "no rollouts"}
    fell = float(gm["fell"].mean())
    vy = float(np.nanmedian(gm["V_y"])) if gm["V_y"].notna().any() else float("nan")
    reasons = []
    if fell > 0.5:
        reasons.append(f"{100 * fell:.0f} % of the rollouts fell")
    bounds = {}
    for mode, g in gm.groupby("mode"):
        bounds[mode] = bound = min_speed_mps(crit, mode)
        mode_vy = float(np.nanmedian(g["V_y"])) if g["V_y"].notna().any() else float("nan")
        if not (np.isfinite(mode_vy) and mode_vy >= bound):
            reasons.append(f"{mode}: median steady-state forward speed {mode_vy:.3g} m/s < {bound} m/s")
    return {"walked": not reasons, "fell_fraction": fell, "median_V_y": vy, "n_rollouts": int(len(gm)),
            "min_speed_mps": bounds, "reason": "; ".join(reasons),
            "fell_by_mode": {m: float(g["fell"].mean()) for m, g in gm.groupby("mode")}}


# ----------------------------------------------------------------------------------- output
def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _records(df: pd.DataFrame) -> list[dict[str, Any]]:
    return _jsonable(df.to_dict(orient="records"))


def _nest(table: pd.DataFrame) -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    for rec in _records(table):
        out.setdefault(rec["mode"], {})[rec["metric"]] = rec
    return out


def table1(ranges: pd.DataFrame) -> pd.DataFrame:
    """Table 1 reproduced: per mode and reward term, the unweighted term's 1st–99th percentile over the
    flat evaluations' steady-state windows, pooled over seeds (``metrics.reward_ranges``)."""
    return ranges[REWARD_RANGES.names].reset_index(drop=True)


def arm_phase_table(arm: pd.DataFrame, gm: pd.DataFrame) -> pd.DataFrame:
    """Per flat rollout (one per seed): each shoulder's range of motion, their mean
    (``shoulder_rom_rad``), the phase correlations in the mode's phase, the weaker side's
    (``arm_phase_corr``), whether the rollout walked (no fall) and whether it meets
    :data:`ARM_PHASE_TARGET_CORR` on both sides (NaN-free; fixed arms: not applicable, empty)."""
    cols = ["mode", "seed", "arm_phase", "walked", "shoulder_rom_right_rad", "shoulder_rom_left_rad",
            "shoulder_rom_rad", "arm_phase_corr_right", "arm_phase_corr_left", "arm_phase_corr", "meets_phase_target"]
    flat = arm[arm["terrain"] == "flat"]
    if flat.empty:
        return pd.DataFrame(columns=cols)
    fell = gm[gm["terrain"] == "flat"].set_index(["mode", "seed"])["fell"]
    out = flat[["mode", "seed", "arm_phase", "shoulder_rom_right_rad", "shoulder_rom_left_rad",
                "arm_phase_corr_right", "arm_phase_corr_left"]].copy()
    out["walked"] = [not bool(fell.get((m, s), True)) for m, s in zip(out["mode"], out["seed"], strict=True)]
    out["shoulder_rom_rad"] = out[["shoulder_rom_right_rad", "shoulder_rom_left_rad"]].mean(axis=1, skipna=False)
    out["arm_phase_corr"] = weaker_side(out["arm_phase_corr_right"], out["arm_phase_corr_left"])
    out["meets_phase_target"] = out["arm_phase_corr"] >= ARM_PHASE_TARGET_CORR  # NaN compares False
    return out[cols].sort_values(["mode", "seed"], kind="stable").reset_index(drop=True)


def arm_phase_numbers(table: pd.DataFrame) -> dict[str, Any]:
    """numbers.json's ``arm_phase``: the per-seed rows, each mode's median shoulder range of motion,
    anti-normal's over normal's, and whether every walking seed of a swinging mode meets the phase target."""
    swinging = table[table["arm_phase"] != "none"]
    median_rom = {m: float(g["shoulder_rom_rad"].median()) for m, g in swinging.groupby("mode")}
    ratio = (median_rom["anti_normal"] / median_rom["normal"]
             if median_rom.get("normal") and "anti_normal" in median_rom else None)
    met = {m: bool(g["walked"].any() and g.loc[g["walked"], "meets_phase_target"].all())
           for m, g in swinging.groupby("mode")}
    return {"target_corr": ARM_PHASE_TARGET_CORR, "target_rom_ratio": ARM_ROM_RATIO_TARGET,
            "rows": _records(table), "median_rom_rad": median_rom, "rom_ratio_anti_normal_to_normal": ratio,
            "rom_ratio_met": None if ratio is None else bool(ratio >= ARM_ROM_RATIO_TARGET),
            "phase_target_met": met}


def compute_stats(gm: pd.DataFrame, curves: pd.DataFrame, config: dict[str, Any],
                  arm: pd.DataFrame | None = None, ranges: pd.DataFrame | None = None,
                  stability: dict[str, pd.DataFrame] | None = None) -> dict[str, Any]:
    """Every table and the numbers.json content; ``arm`` and ``ranges`` are the metrics' ``arm_swing``
    and ``reward_ranges`` tables (empty when absent), ``stability`` the gathered stability files by measure."""
    arm = pd.DataFrame(columns=ARM_SWING.names) if arm is None else arm
    ranges = pd.DataFrame(columns=REWARD_RANGES.names) if ranges is None else ranges
    opt = StatsOptions.from_config(config)
    runs = run_summaries(curves)
    t6, t7, t8 = table6(runs, opt), table7(gm, opt), table8(gm, opt)
    tests = between_mode_tests(gm, runs, opt)
    stab = stability_table(stability or {})
    ladder = table8_ladder((stability or {}).get("relief_ladder"),
                           int(config["stability"]["ladder_min_walked_terrains"]), opt)
    claims = pd.concat([evaluate_claims(gm, runs, opt.alpha, config.get("train", {}).get("init", "scratch")),
                        stability_claims(stab, opt.alpha)], ignore_index=True)
    collins = collins_comparison(gm)
    t1, phase = table1(ranges), arm_phase_table(arm, gm)
    numbers = {
        "options": opt.__dict__, "final_window_fraction": FINAL_WINDOW_FRACTION, "reward_column": REWARD_COLUMN,
        "walk": walk_status(gm, config["walk_check"]), "runs": _records(runs),
        "table6": _nest(t6), "table7": _nest(t7), "table8": _nest(t8),
        "tests": _records(tests), "claims": _records(claims), "collins": _records(collins),
        "claim_counts": {v: int((claims["verdict"] == v).sum())
                         for v in ("reproduced", "not reproduced", "inconclusive")},
        "curve_medians": _curve_medians(curves),
        "table1": {m: {r["term"]: {k: r[k] for k in ("weight", "p01", "p99", "min", "max", "n_steps", "n_rollouts")}
                       for r in _records(g)} for m, g in t1.groupby("mode")},
        "arm_phase": arm_phase_numbers(phase),
        "stability": _records(stab), "table8_ladder": _records(ladder),
    }
    return {"table6": t6, "table7": t7, "table8": t8, "tests": tests, "claims": claims, "collins": collins,
            "runs": runs, "table1": t1, "arm_phase": phase, "stability": stab, "table8_ladder": ladder,
            "numbers": _jsonable(numbers)}


def _curve_medians(curves: pd.DataFrame) -> dict[str, Any]:
    """Seed median and IQR of the average reward per generation (Figure 3(a))."""
    out = {}
    for mode, c in curves.groupby("mode"):
        q = c.groupby("generation")[REWARD_COLUMN].quantile([0.25, 0.5, 0.75]).unstack()
        out[mode] = {"generation": q.index.tolist(), "q1": q[0.25].tolist(), "median": q[0.5].tolist(),
                     "q3": q[0.75].tolist()}
    return out


def write_stats(result: dict[str, Any], out_dir: str | Path, provenance: dict[str, Any]) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name in ("table6", "table7", "table8", "tests", "claims", "collins", "runs", "table1", "arm_phase",
                 "stability", "table8_ladder"):
        written.append(atomic_write(out_dir / f"{name}.csv",
                                    lambda tmp, name=name: result[name].to_csv(tmp, index=False)))
    text = json.dumps({**result["numbers"], "provenance": _jsonable(provenance)}, indent=1,
                      allow_nan=False, ensure_ascii=False)
    return written + [atomic_write(out_dir / "numbers.json", lambda tmp: tmp.write_text(text))]


def load_metrics(metrics_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, Any]]:
    metrics_dir = Path(metrics_dir)
    gm, meta = read_parquet(metrics_dir / "gait_metrics.parquet", GAIT_METRICS)
    curves_path = metrics_dir / "learning_curves.parquet"
    curves, _ = read_parquet(curves_path, LEARNING_CURVES)
    return gm, curves, {**meta, "curves": read_metadata(curves_path)}


def load_arm_tables(metrics_dir: str | Path) -> tuple[pd.DataFrame | None, pd.DataFrame | None]:
    """The metrics' ``arm_swing`` and ``reward_ranges`` tables, each None when the file is absent
    (a metrics folder written before they existed)."""
    metrics_dir = Path(metrics_dir)
    out = []
    for name, schema in (("arm_swing", ARM_SWING), ("reward_ranges", REWARD_RANGES)):
        path = metrics_dir / f"{name}.parquet"
        out.append(read_parquet(path, schema)[0] if path.is_file() else None)
    return out[0], out[1]


def main(argv: list[str] | None = None) -> int:
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing stats", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--metrics-dir", required=True)
    parser.add_argument("--stability-dir", default=None,
                        help="the gathered stability results (results/stability): stability.csv, table8_ladder.csv")
    parser.add_argument("--out-dir", required=True)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    gm, curves, meta = load_metrics(args.metrics_dir)
    stability = None
    if args.stability_dir is not None:
        from armswing.analysis.stability import load_stability

        stability = load_stability(args.stability_dir)
    result = compute_stats(gm, curves, config, *load_arm_tables(args.metrics_dir), stability=stability)
    for p in write_stats(result, args.out_dir, {"metrics_metadata": meta}):
        print(f"armswing stats: wrote {p}", file=sys.stderr)
    return 0
