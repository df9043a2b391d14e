"""Steady-state gait metrics, gait-cycle series and phase-portrait samples from evaluation rollouts.

``armswing metrics --config FILE --eval FILE... --curves FILE... --out-dir DIR`` writes
``gait_metrics.parquet`` (one row per rollout), ``gait_cycle.parquet`` (right-foot strides resampled
to 0–100 %), ``phase_portraits.parquet`` (stride-aligned joint angle/velocity samples, Figure 4) and
``learning_curves.parquet`` (every run's learning curve with mode and seed columns),
``arm_swing.parquet`` (per rollout: each shoulder's range of motion and its arm–leg phase correlation in
the mode's phase, ``modes.arm_leg_phase_correlation``) and ``reward_ranges.parquet`` (per mode and
reward term: the unweighted term's 1st–99th percentile over the flat evaluations' steady-state
windows, pooled over seeds: Table 1's ranges).

The metric definitions are the paper's (§3.4 end, §4, Tables 7–8, Figure 3 caption), computed over
the steady-state window ``t_s >= metrics.steady_state_skip_s``:

* V_y = mean v_y; |V_x| = mean |v_x|; |X| = mean |x|; dz = mean (z − z_0), z_0 the torso height at
  reset (D-analysis-4);
* |P| = mean over steps of Σ_j |τ_j θ̇_j|; |τ| = mean of Σ_j |τ_j|; |P|/V_y and |τ|/V_y;
* E = ∫|P| dt (trapezoid over the window), Δy = y(end) − y(start) of the window;
  W_dist = E / Δy, CoT = E / (m g Δy); W_step = mean ∫|P| dt between consecutive heel strikes of
  either foot (heel strike = rising edge of a foot's contact, found on the whole rollout).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from armswing.analysis.schema import (
    ARM_SWING,
    CURVE_COLUMNS_ADDED,
    CYCLE_QUANTITIES,
    GAIT_CYCLE,
    GAIT_METRIC_COLUMNS,
    GAIT_METRICS,
    LEARNING_CURVE,
    LEARNING_CURVES,
    PHASE_PORTRAITS,
    REWARD_RANGES,
    REWARD_TERMS,
    REWARD_WEIGHT_KEYS,
    Schema,
    read_metadata,
    read_parquet,
    validate_frame,
    write_parquet,
)
from armswing.gait import debounce_contact, debounce_samples, heel_strikes  # noqa: F401  (metrics.* names)
from armswing.modes import arm_leg_phase_correlation, arm_mode

GRAVITY_MPS2 = 9.81


def total_abs_power_w(df: pd.DataFrame, joints: list[str]) -> np.ndarray:
    """Σ_j |τ_j θ̇_j| per row (W), from the signed per-joint power columns."""
    return np.abs(df[[f"power_{j}_w" for j in joints]].to_numpy()).sum(axis=1)


def total_abs_torque_nm(df: pd.DataFrame, joints: list[str]) -> np.ndarray:
    """Σ_j |τ_j| per row (N·m)."""
    return np.abs(df[[f"tau_{j}_nm" for j in joints]].to_numpy()).sum(axis=1)


def cost_of_transport(work_j: float, mass_kg: float, distance_m: float, g: float = GRAVITY_MPS2) -> float:
    """Mechanical cost of transport CoT = ∫|P|dt / (m g Δy) (Figure 3(l)); dimensionless."""
    if not distance_m or not np.isfinite(distance_m):
        return float("nan")
    return float(work_j / (mass_kg * g * distance_m))


def _ratio(a: float, b: float) -> float:
    return float(a / b) if b and np.isfinite(b) and np.isfinite(a) else float("nan")


def window_mask(t_s: np.ndarray, skip_s: float) -> np.ndarray:
    """Rows of the steady-state window: t_s >= skip_s (t_s is the time at the end of the step)."""
    if skip_s < 0:
        raise ValueError(f"metrics.steady_state_skip_s must be >= 0, got {skip_s}")
    return np.asarray(t_s) >= skip_s - 1e-9


def rollout_metrics(df: pd.DataFrame, meta: dict[str, Any], skip_s: float) -> dict[str, Any]:
    """All per-rollout metrics (units in ``schema.GAIT_METRIC_COLUMNS``); NaN when the window is empty."""
    joints = list(meta["joints"])
    win = df.loc[window_mask(df["t_s"].to_numpy(), skip_s)].reset_index(drop=True)
    out: dict[str, Any] = {name: float("nan") for name, _, _ in GAIT_METRIC_COLUMNS}
    out["episode_return"] = float(df["reward"].sum())
    out["duration_s"] = float(df["t_s"].iloc[-1]) if len(df) else 0.0
    out["fell"] = bool(df["fell"].any())
    out["window_s"] = 0.0
    out["step_count"] = 0.0
    if len(win) < 2:
        return out
    t = win["t_s"].to_numpy()
    p_abs = total_abs_power_w(win, joints)
    tau_abs = total_abs_torque_nm(win, joints)
    out["window_s"] = float(t[-1] - t[0])
    out["V_y"] = float(win["vy_mps"].mean())
    out["abs_V_x"] = float(win["vx_mps"].abs().mean())
    out["dz"] = float((win["z_m"] - float(meta["initial_z_m"])).mean())
    out["abs_X"] = float(win["x_m"].abs().mean())
    out["abs_P"] = float(p_abs.mean())
    out["abs_tau"] = float(tau_abs.mean())
    out["abs_P_per_V_y"] = _ratio(out["abs_P"], out["V_y"])
    out["abs_tau_per_V_y"] = _ratio(out["abs_tau"], out["V_y"])
    work_j = float(np.trapezoid(p_abs, t))
    dy = float(win["y_m"].iloc[-1] - win["y_m"].iloc[0])
    k = debounce_steps(meta)
    right, left = window_strikes(df, "contact_right", skip_s, k), window_strikes(df, "contact_left", skip_s, k)
    strikes = np.union1d(right, left)
    t_all, y_all = df["t_s"].to_numpy(), df["y_m"].to_numpy()
    out["step_count"] = float(len(strikes))
    out["W_dist"] = _ratio(work_j, dy)
    out["CoT"] = cost_of_transport(work_j, float(meta["total_mass_kg"]), dy)
    if len(strikes) >= 2:
        p_all = total_abs_power_w(df, joints)
        step_work = [np.trapezoid(p_all[a:b + 1], t_all[a:b + 1]) for a, b in zip(strikes[:-1], strikes[1:],
                                                                                  strict=True)]
        out["W_step"] = float(np.mean(step_work))
        out["cadence"] = float(60.0 * (len(strikes) - 1) / (t_all[strikes[-1]] - t_all[strikes[0]]))
    if len(right) >= 2:
        out["stride_length"] = float(np.diff(y_all[right]).mean())
    fm = win["free_moment_nm"].to_numpy()
    out["free_moment_peak"] = float(np.abs(fm).max())
    out["free_moment_rms"] = float(np.sqrt(np.mean(fm**2)))
    out["angmom_z_range"] = float(np.ptp(win["angmom_z"].to_numpy()))
    return out


def arm_swing_metrics(df: pd.DataFrame, meta: dict[str, Any], skip_s: float) -> dict[str, Any]:
    """Each shoulder's range of motion (max − min angle, rad) and arm–leg phase correlation in the
    mode's phase over the steady-state window; NaN for fixed arms or an empty window."""
    mode = str(meta["mode"])
    joints = list(meta["joints"])
    win = df.loc[window_mask(df["t_s"].to_numpy(), skip_s)]
    out = {"arm_phase": arm_mode(mode).arm_phase, "window_s": float(win["t_s"].iloc[-1] - win["t_s"].iloc[0])
           if len(win) >= 2 else 0.0}
    nan = float("nan")
    out.update(shoulder_rom_right_rad=nan, shoulder_rom_left_rad=nan, arm_phase_corr_right=nan, arm_phase_corr_left=nan)
    if "right_shoulder" not in joints or len(win) < 2:
        return out
    q = win[[f"q_{j}_rad" for j in joints]].to_numpy()
    out["shoulder_rom_right_rad"] = float(np.ptp(win["q_right_shoulder_rad"].to_numpy()))
    out["shoulder_rom_left_rad"] = float(np.ptp(win["q_left_shoulder_rad"].to_numpy()))
    out["arm_phase_corr_right"], out["arm_phase_corr_left"] = arm_leg_phase_correlation(q, joints, out["arm_phase"])
    return out


def unweighted_terms(df: pd.DataFrame, env: dict[str, Any]) -> pd.DataFrame:
    """The evaluation's weighted reward terms divided by their Table 2 weights (config ``env``): Table 1's
    terms "before multiplication by their gains" (r_p in W, r_a2 ≥ 0, …); a term with weight 0 is NaN."""
    out = {}
    for term in REWARD_TERMS:
        w = float(env[REWARD_WEIGHT_KEYS[term]])
        out[term] = df[term].to_numpy(dtype=float) / w if w else np.full(len(df), np.nan)
    return pd.DataFrame(out, index=df.index)


def reward_ranges(windows: dict[str, list[pd.DataFrame]], env: dict[str, Any],
                  quantiles: tuple[float, float] = (0.01, 0.99)) -> pd.DataFrame:
    """Per mode and term: the ``quantiles`` (1st, 99th percentile), min and max of the unweighted term
    pooled over the given steady-state windows (``windows[mode]``: one frame of unweighted terms per
    rollout). Fixed mode's arm terms are exactly 0 by construction and are left out."""
    rows = []
    for mode, frames in windows.items():
        frames = [f for f in frames if len(f)]
        if not frames:
            continue
        pooled = pd.concat(frames, ignore_index=True)
        for term in REWARD_TERMS:
            if not arm_mode(mode).shoulders_actuated and term in ("reward_arm_antiphase", "reward_arm_symmetry"):
                continue
            x = pooled[term].to_numpy(dtype=float)
            x = x[np.isfinite(x)]
            if not x.size:
                continue
            lo, hi = np.quantile(x, quantiles)
            rows.append({"mode": mode, "term": term, "weight": float(env[REWARD_WEIGHT_KEYS[term]]),
                         "p01": float(lo), "p99": float(hi), "min": float(x.min()), "max": float(x.max()),
                         "n_steps": int(x.size), "n_rollouts": len(frames)})
    return pd.DataFrame(rows, columns=REWARD_RANGES.names)


def window_strikes(df: pd.DataFrame, contact_column: str, skip_s: float, debounce_steps: int = 0) -> np.ndarray:
    """Row indices of a foot's heel strikes (found on the whole rollout, debounced over
    ``debounce_steps`` rows) inside the window."""
    hs = heel_strikes(df[contact_column].to_numpy(), debounce_steps)
    return hs[window_mask(df["t_s"].to_numpy()[hs], skip_s)] if len(hs) else hs


def _per_row_quantities(df: pd.DataFrame, meta: dict[str, Any]) -> dict[str, np.ndarray]:
    joints = list(meta["joints"])
    return {
        "V_y": df["vy_mps"].to_numpy(),
        "abs_V_x": df["vx_mps"].abs().to_numpy(),
        "dz": df["z_m"].to_numpy() - float(meta["initial_z_m"]),
        "abs_X": df["x_m"].abs().to_numpy(),
        "abs_P": total_abs_power_w(df, joints),
        "abs_tau": total_abs_torque_nm(df, joints),
    }


def debounce_steps(meta: dict[str, Any]) -> int:
    """Rows of contact debouncing: ``meta["contact_debounce_steps"]`` (set by ``compute_all`` from
    ``metrics.contact_debounce_s``), 0 when absent."""
    return int(meta.get("contact_debounce_steps", 0))


def right_strides(df: pd.DataFrame, skip_s: float, debounce: int = 0) -> list[tuple[int, int]]:
    """(start, end) row indices of complete right-foot strides (heel strike to next heel strike)
    that start inside the steady-state window."""
    hs = window_strikes(df, "contact_right", skip_s, debounce)
    return list(zip(hs[:-1].tolist(), hs[1:].tolist(), strict=True))


def gait_cycle_series(df: pd.DataFrame, meta: dict[str, Any], skip_s: float, n_points: int) -> pd.DataFrame:
    """Mean over the rollout's right strides of each quantity resampled to ``n_points`` cycle % values."""
    if n_points < 2:
        raise ValueError(f"metrics.gait_cycle_points must be >= 2, got {n_points}")
    strides = right_strides(df, skip_s, debounce_steps(meta))
    pct = np.linspace(0.0, 100.0, n_points)
    cols: dict[str, Any] = {"cycle_pct": pct, "n_strides": np.full(n_points, len(strides), dtype=np.int64)}
    if not strides:
        return pd.DataFrame(columns=list(cols) + list(CYCLE_QUANTITIES))
    t = df["t_s"].to_numpy()
    quantities = _per_row_quantities(df, meta)
    for name in CYCLE_QUANTITIES:
        curves = []
        for a, b in strides:
            phase = 100.0 * (t[a:b + 1] - t[a]) / (t[b] - t[a])
            curves.append(np.interp(pct, phase, quantities[name][a:b + 1]))
        cols[name] = np.mean(curves, axis=0)
    return pd.DataFrame(cols)


def phase_portrait_samples(df: pd.DataFrame, meta: dict[str, Any], skip_s: float) -> pd.DataFrame:
    """Joint angle and velocity of every row inside complete right strides, aligned by cycle %."""
    t = df["t_s"].to_numpy()
    frames = []
    for k, (a, b) in enumerate(right_strides(df, skip_s, debounce_steps(meta))):
        phase = 100.0 * (t[a:b] - t[a]) / (t[b] - t[a])
        for j in meta["joints"]:
            frames.append(pd.DataFrame({
                "joint": j, "stride": k, "cycle_pct": phase,
                "angle_rad": df[f"q_{j}_rad"].to_numpy()[a:b],
                "velocity_radps": df[f"qd_{j}_radps"].to_numpy()[a:b],
            }))
    if not frames:
        return pd.DataFrame(columns=["joint", "stride", "cycle_pct", "angle_rad", "velocity_radps"])
    return pd.concat(frames, ignore_index=True)


def thin_samples(df: pd.DataFrame, max_samples: int, by: list[str]) -> pd.DataFrame:
    """Keep at most ``max_samples`` evenly spaced rows per group (deterministic)."""
    if max_samples < 1:
        raise ValueError(f"metrics.phase_portrait_max_samples must be >= 1, got {max_samples}")
    parts = []
    for _, g in df.groupby(by, sort=False):
        if len(g) > max_samples:
            g = g.iloc[np.unique(np.linspace(0, len(g) - 1, max_samples).round().astype(int))]
        parts.append(g)
    return pd.concat(parts, ignore_index=True) if parts else df


_RUN_RE = re.compile(r"(?P<mode>normal|anti_normal|fixed)[/\\]seed(?P<seed>\d+)")


def read_learning_curve(path: str | Path) -> pd.DataFrame:
    """One run's learning curve with ``mode`` and ``seed`` columns (from metadata or the path
    ``…/{mode}/seed{seed}/learning_curve.parquet``)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path {str(path)!r} does not exist")
    df, meta = pd.read_parquet(path), read_metadata(path)
    for column, equal_to in CURVE_COLUMNS_ADDED.items():  # a run trained before the column: the value it had
        if column not in df.columns and equal_to in df.columns:
            df[column] = df[equal_to]
    df = validate_frame(df, LEARNING_CURVE)
    mode, seed = meta.get("mode", meta.get("arm_mode")), meta.get("seed")
    if mode is None or seed is None:
        m = _RUN_RE.search(str(path))
        if m is None:
            raise ValueError(f"curves file {str(path)!r}: no mode/seed in its metadata or path")
        mode, seed = m["mode"], int(m["seed"])
    df.insert(0, "seed", int(seed))
    df.insert(0, "mode", str(mode))
    return df


def compute_all(eval_paths: list[str | Path], curve_paths: list[str | Path],
                config: dict[str, Any]) -> dict[str, pd.DataFrame]:
    """Every metrics table from evaluation and learning-curve files (no writing)."""
    mcfg = config["metrics"]
    skip_s, n_points = float(mcfg["steady_state_skip_s"]), int(mcfg["gait_cycle_points"])
    rows, cycles, portraits, arms = [], [], [], []
    windows: dict[str, list[pd.DataFrame]] = {}
    for path in eval_paths:
        df, meta = read_parquet(path)
        meta = {**meta, "contact_debounce_steps": debounce_samples(mcfg["contact_debounce_s"], meta["control_dt_s"])}
        keys = {"mode": str(meta["mode"]), "seed": int(meta["seed"]), "terrain": str(meta["terrain"])}
        rows.append({**keys, "terrain_seed": int(meta.get("terrain_seed", -1)),
                     **rollout_metrics(df, meta, skip_s)})
        cyc = gait_cycle_series(df, meta, skip_s, n_points)
        if len(cyc):
            cycles.append(cyc.assign(**keys))
        pp = phase_portrait_samples(df, meta, skip_s)
        if len(pp):
            portraits.append(pp.assign(**keys))
        arms.append({**keys, **arm_swing_metrics(df, meta, skip_s)})
        if keys["terrain"] == "flat":  # Table 1: the flat gaits the paper trained and observed
            win = df.loc[window_mask(df["t_s"].to_numpy(), skip_s)]
            windows.setdefault(keys["mode"], []).append(unweighted_terms(win, config["env"]))
    key_cols = ["mode", "seed", "terrain"]
    gm = pd.DataFrame(rows, columns=GAIT_METRICS.names)
    gc = pd.concat(cycles, ignore_index=True) if cycles else pd.DataFrame(columns=GAIT_CYCLE.names)
    pp = pd.concat(portraits, ignore_index=True) if portraits else pd.DataFrame(columns=PHASE_PORTRAITS.names)
    if len(pp):
        pp = thin_samples(pp, int(mcfg["phase_portrait_max_samples"]), ["mode", "terrain", "joint"])
    curves = [read_learning_curve(p) for p in curve_paths]
    lc = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(columns=LEARNING_CURVES.names)
    return {
        "gait_metrics": _typed(gm, GAIT_METRICS, key_cols),
        "gait_cycle": _typed(gc[GAIT_CYCLE.names], GAIT_CYCLE, key_cols),
        "phase_portraits": _typed(pp[PHASE_PORTRAITS.names], PHASE_PORTRAITS, key_cols),
        "learning_curves": _typed(lc[LEARNING_CURVES.names], LEARNING_CURVES, ["mode", "seed"]),
        "arm_swing": _typed(pd.DataFrame(arms, columns=ARM_SWING.names), ARM_SWING, key_cols),
        "reward_ranges": _typed(reward_ranges(windows, config["env"]), REWARD_RANGES, ["mode", "term"]),
    }


_SCHEMAS = {"gait_metrics": GAIT_METRICS, "gait_cycle": GAIT_CYCLE, "phase_portraits": PHASE_PORTRAITS,
            "learning_curves": LEARNING_CURVES, "arm_swing": ARM_SWING, "reward_ranges": REWARD_RANGES}


def _typed(df: pd.DataFrame, schema: Schema, sort_by: list[str]) -> pd.DataFrame:
    """Give empty frames the declared dtypes; sort rows by their keys for stable output."""
    if df.empty:
        return pd.DataFrame({c.name: pd.Series(dtype={"string": object}.get(c.dtype, c.dtype))
                             for c in schema.columns})
    df = df.sort_values(sort_by, kind="stable").reset_index(drop=True)
    for c in schema.columns:
        if c.dtype in ("int64", "bool"):
            df[c.name] = df[c.name].astype(c.dtype)
    return validate_frame(df, schema)


def eval_provenance(eval_paths: list[str | Path]) -> dict[str, Any]:
    """Facts the figures and report quote: body mass, control step, whether inputs are synthetic."""
    metas = [read_metadata(p) for p in eval_paths]
    masses = sorted({float(m["total_mass_kg"]) for m in metas if "total_mass_kg" in m})
    dts = sorted({float(m["control_dt_s"]) for m in metas if "control_dt_s" in m})
    return {"total_mass_kg": masses[0] if len(masses) == 1 else masses,
            "control_dt_s": dts[0] if len(dts) == 1 else dts,
            "synthetic": any(m.get("policy") == "synthetic" for m in metas),
            "policies": sorted({str(m.get("policy", "")) for m in metas})[:50]}


def write_all(tables: dict[str, pd.DataFrame], out_dir: str | Path,
              metadata: dict[str, Any] | None = None) -> list[Path]:
    out_dir = Path(out_dir)
    return [write_parquet(df, out_dir / f"{name}.parquet", _SCHEMAS[name], metadata)
            for name, df in tables.items()]


def main(argv: list[str] | None = None) -> int:
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing metrics", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--eval", nargs="+", required=True, metavar="FILE", help="evaluation rollouts")
    parser.add_argument("--curves", nargs="*", default=[], metavar="FILE", help="learning_curve.parquet files")
    parser.add_argument("--out-dir", required=True)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    tables = compute_all(args.eval, args.curves, config)
    meta = {"steady_state_skip_s": config["metrics"]["steady_state_skip_s"],
            "n_eval_files": len(args.eval), "n_curve_files": len(args.curves), **eval_provenance(args.eval)}
    for p in write_all(tables, args.out_dir, meta):
        print(f"armswing metrics: wrote {p}", file=sys.stderr)
    return 0


__all__ = ["heel_strikes", "rollout_metrics", "gait_cycle_series", "phase_portrait_samples",
           "cost_of_transport", "compute_all", "read_metadata", "main"]
