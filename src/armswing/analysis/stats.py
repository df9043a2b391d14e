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
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats as sps

from armswing.analysis.schema import (
    ARM_MODES,
    ARM_SWING,
    GAIT_METRICS,
    LEARNING_CURVES,
    REWARD_RANGES,
    read_metadata,
    read_parquet,
)
from armswing.analysis.sensitivity import STABILITY_ROWS as SENSITIVITY_ROWS
from armswing.gait import min_speed_mps
from armswing.io import atomic_write
from armswing.modes import weaker_side

#: the eight columns of Tables 7 and 8, in the paper's order
TABLE_METRICS: tuple[str, ...] = (
    "V_y", "abs_V_x", "dz", "abs_X", "abs_P", "abs_P_per_V_y", "abs_tau", "abs_tau_per_V_y",
)
#: further per-rollout metrics reported beside them (Figure 3 (j)–(l) and beyond the paper)
EXTRA_METRICS: tuple[str, ...] = (
    "W_step", "W_dist", "CoT", "step_count", "cadence", "stride_length",
    "free_moment_peak", "free_moment_rms", "angmom_z_range",
)
ALL_METRICS = TABLE_METRICS + EXTRA_METRICS
FINAL_WINDOW_FRACTION = 0.10   # Table 6: last 10 % of generations (D-analysis-6)
REWARD_COLUMN = "pop_return_mean"  # Figure 3(a) / Table 6 "average reward" (D-analysis-6)
PLATEAU_FRACTION = 0.90        # plateau = first generation reaching 90 % of the final rise (D-analysis-7)
PAIRWISE_CORRECTIONS = ("holm", "bonferroni", "none")
#: issue 25's arm-mode targets: each walking seed's weaker shoulder follows its hip in the mode's phase at
#: a correlation of at least this (modes.arm_leg_phase_correlation) ...
ARM_PHASE_TARGET_CORR = 0.5
#: ... and anti-normal's median shoulder range of motion is at least this fraction of normal's
ARM_ROM_RATIO_TARGET = 0.6


# ---------------------------------------------------------------------------- pure statistics
def eta_squared_h(h: float, n: int, k: int) -> float:
    """Kruskal–Wallis effect size η²_H = (H − k + 1) / (n − k) (Tomczak & Tomczak 2014; paper §3.5)."""
    if n - k <= 0 or not np.isfinite(h):
        return float("nan")
    return float((h - k + 1) / (n - k))


def kruskal_eta(groups: dict[str, np.ndarray]) -> dict[str, Any]:
    """KW H, p and η²_H over the non-empty groups (NaN dropped). Degenerate input gives NaN + note."""
    clean = {k: np.asarray(v, float)[np.isfinite(np.asarray(v, float))] for k, v in groups.items()}
    clean = {k: v for k, v in clean.items() if len(v)}
    n, k = sum(len(v) for v in clean.values()), len(clean)
    out = {"test": "kruskal", "groups": "|".join(clean), "n": n, "k": k,
           "statistic": float("nan"), "p": float("nan"), "eta2_H": float("nan"), "note": ""}
    if k < 2:
        out["note"] = f"undefined: fewer than 2 groups with data ({k})"
    elif n - k <= 0:
        out["note"] = f"undefined: n - k = {n - k} <= 0"
    elif len(np.unique(np.concatenate(list(clean.values())))) == 1:
        out["note"] = "undefined: all values are identical"
    else:
        res = sps.kruskal(*clean.values())
        out.update(statistic=float(res.statistic), p=float(res.pvalue),
                   eta2_H=eta_squared_h(float(res.statistic), n, k))
    return out


def mann_whitney(a: np.ndarray, b: np.ndarray, alternative: str = "two-sided") -> dict[str, Any]:
    """Mann–Whitney U of a vs b (NaN dropped); exact p for small samples without ties."""
    a = np.asarray(a, float)[np.isfinite(np.asarray(a, float))]
    b = np.asarray(b, float)[np.isfinite(np.asarray(b, float))]
    out = {"test": f"mannwhitney_{alternative}", "n": len(a) + len(b),
           "statistic": float("nan"), "p": float("nan"), "note": ""}
    if len(a) < 1 or len(b) < 1:
        out["note"] = f"undefined: group sizes {len(a)} and {len(b)}"
    elif len(np.unique(np.concatenate([a, b]))) == 1:
        out["note"] = "undefined: all values are identical"
    else:
        res = sps.mannwhitneyu(a, b, alternative=alternative)
        out.update(statistic=float(res.statistic), p=float(res.pvalue))
    return out


def adjust_pvalues(p: list[float], method: str) -> list[float]:
    """Holm or Bonferroni family-wise correction; NaN p-values stay NaN and do not count."""
    if method not in PAIRWISE_CORRECTIONS:
        raise ValueError(f"stats.pairwise_correction must be one of {list(PAIRWISE_CORRECTIONS)}, got {method!r}")
    p = np.asarray(p, float)
    out = p.copy()
    ok = np.flatnonzero(np.isfinite(p))
    m = len(ok)
    if method == "none" or m == 0:
        return out.tolist()
    if method == "bonferroni":
        out[ok] = np.minimum(1.0, p[ok] * m)
        return out.tolist()
    order = ok[np.argsort(p[ok], kind="stable")]
    running = 0.0
    for rank, idx in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[idx]))
        out[idx] = running
    return out.tolist()


def interquartile_mean(x: np.ndarray) -> float:
    """IQM = scipy.stats.trim_mean(x, 0.25) (rliable, ref [39])."""
    x = np.asarray(x, float)
    return float(sps.trim_mean(x, 0.25)) if len(x) else float("nan")


def summarise(x: np.ndarray, *, resamples: int = 2000, seed: int = 0, level: float = 0.95) -> dict[str, Any]:
    """n, mean, SD, median, Q1, Q3, IQR, IQM and a seeded percentile-bootstrap CI of the IQM."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    nan = float("nan")
    out = {"n": int(len(x)), "mean": nan, "sd": nan, "median": nan, "q1": nan, "q3": nan, "iqr": nan,
           "iqm": nan, "ci_low": nan, "ci_high": nan}
    if not len(x):
        return out
    q1, med, q3 = np.percentile(x, [25, 50, 75])
    out.update(mean=float(x.mean()), median=float(med), q1=float(q1), q3=float(q3), iqr=float(q3 - q1),
               iqm=interquartile_mean(x))
    if len(x) >= 2:
        out["sd"] = float(x.std(ddof=1))
        if len(np.unique(x)) > 1:
            res = sps.bootstrap((x,), lambda s, axis=-1: sps.trim_mean(s, 0.25, axis=axis),
                                n_resamples=resamples, confidence_level=level, method="percentile",
                                rng=np.random.default_rng(seed))
            out.update(ci_low=float(res.confidence_interval.low), ci_high=float(res.confidence_interval.high))
        else:
            out.update(ci_low=float(x[0]), ci_high=float(x[0]))
    return out


def median_of_medians(df: pd.DataFrame, metric: str, inner: str = "seed", outer: str = "terrain") -> np.ndarray:
    """Table 8's order: for each ``outer`` level the median over ``inner``; returns those medians."""
    del inner  # the inner level is whatever varies within an outer group
    return df.groupby(outer, sort=True)[metric].median().to_numpy()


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
@dataclass(frozen=True)
class StatsOptions:
    resamples: int = 2000
    seed: int = 0
    level: float = 0.95
    correction: str = "holm"
    alpha: float = 0.05

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> StatsOptions:
        s = config["stats"]
        return cls(int(s["bootstrap_resamples"]), int(s["bootstrap_seed"]), float(s["confidence_level"]),
                   str(s["pairwise_correction"]), float(s["alpha"]))


def _modes_present(df: pd.DataFrame) -> list[str]:
    return [m for m in ARM_MODES if m in set(df["mode"])]


def table6(runs: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    rows = []
    for mode in _modes_present(runs):
        r = runs[runs["mode"] == mode]
        for q in ("average_reward", "q0", "elite_reward", "plateau_generation"):
            rows.append({"table": "table6", "mode": mode, "metric": q,
                         **summarise(r[q].to_numpy(), resamples=opt.resamples, seed=opt.seed, level=opt.level)})
    return pd.DataFrame(rows)


def table7(gm: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    """Flat terrain: per mode, summaries over policy seeds."""
    flat = gm[gm["terrain"] == "flat"]
    rows = []
    for mode in _modes_present(flat):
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
    for mode in _modes_present(rough):
        g = rough[rough["mode"] == mode]
        for metric in ALL_METRICS:
            per_terrain = median_of_medians(g.dropna(subset=[metric]), metric)
            rows.append({"table": "table8", "terrain": "rough", "mode": mode, "metric": metric,
                         "n_fell": int(g["fell"].sum()), "n_rollouts": int(len(g)),
                         **summarise(per_terrain, resamples=opt.resamples, seed=opt.seed, level=opt.level)})
    return pd.DataFrame(rows)


def seed_values(gm: pd.DataFrame, scope: str, metric: str) -> dict[str, np.ndarray]:
    """One value per policy seed per mode: flat → the flat rollout; rough → median over terrains."""
    part = gm[gm["terrain"] == "flat"] if scope == "flat" else gm[gm["terrain"] != "flat"]
    per_seed = part.groupby(["mode", "seed"])[metric].median().reset_index()
    return {m: per_seed.loc[per_seed["mode"] == m, metric].to_numpy() for m in _modes_present(part)}


def between_mode_tests(gm: pd.DataFrame, runs: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    """KW + η²_H across modes for every metric and scope, then pairwise two-sided MWU with correction."""
    rows = []
    scopes = [s for s in ("flat", "rough") if ((gm["terrain"] == "flat") == (s == "flat")).any()]
    for scope in scopes:
        for metric in ALL_METRICS:
            groups = seed_values(gm, scope, metric)
            rows.append({"scope": scope, "metric": metric, **kruskal_eta(groups)})
            pair_rows = []
            names = list(groups)
            for i in range(len(names)):
                for j in range(i + 1, len(names)):
                    r = mann_whitney(groups[names[i]], groups[names[j]])
                    pair_rows.append({"scope": scope, "metric": metric, "groups": f"{names[i]}|{names[j]}", **r})
            adj = adjust_pvalues([r["p"] for r in pair_rows], opt.correction)
            for r, pa in zip(pair_rows, adj, strict=True):
                r["p_adjusted"], r["correction"] = pa, opt.correction
            rows += pair_rows
    for metric in ("average_reward", "q0", "plateau_generation"):
        groups = {m: runs.loc[runs["mode"] == m, metric].to_numpy() for m in ("normal", "anti_normal")
                  if m in set(runs["mode"])}
        rows.append({"scope": "training", "metric": metric, **kruskal_eta(groups),
                     "correction": "none (normal vs anti-normal only; fixed excluded as in the paper)"})
    cols = ["scope", "metric", "test", "groups", "n", "k", "statistic", "p", "p_adjusted", "correction",
            "eta2_H", "note"]
    return pd.DataFrame(rows).reindex(columns=cols)


# --------------------------------------------------------------------------------- claims
@dataclass(frozen=True)
class Claim:
    """A directional claim: every (greater, metric, smaller) comparison must hold in ``scope``."""

    claim_id: str
    text: str
    source: str
    scope: str                     # flat | rough | training
    comparisons: tuple[tuple[str, str, str], ...]   # (mode_a, ">"|"<", mode_b)
    metric: str
    test: str = "mannwhitney"      # mannwhitney (one-sided per comparison) | kruskal (2-group KW + direction)


CLAIMS: tuple[Claim, ...] = (
    Claim("C1", "anti-normal walks faster than normal (flat)", "§4 Table 7, §5", "flat",
          (("anti_normal", ">", "normal"),), "V_y"),
    Claim("C2", "anti-normal walks faster than normal (rough)", "§4 Table 8, §5", "rough",
          (("anti_normal", ">", "normal"),), "V_y"),
    Claim("C3", "normal has lower |P|/V_y than anti-normal (flat)", "§4 Table 7", "flat",
          (("normal", "<", "anti_normal"),), "abs_P_per_V_y"),
    Claim("C4", "normal has lower |P|/V_y than anti-normal (rough)", "§4 Table 8, §5", "rough",
          (("normal", "<", "anti_normal"),), "abs_P_per_V_y"),
    Claim("C5", "anti-normal has lower |τ|/V_y than normal (flat)", "§4 Table 7, §5", "flat",
          (("anti_normal", "<", "normal"),), "abs_tau_per_V_y"),
    Claim("C6", "anti-normal has lower |τ|/V_y than normal (rough)", "§4 Table 8", "rough",
          (("anti_normal", "<", "normal"),), "abs_tau_per_V_y"),
    Claim("C7", "fixed arms walk markedly slower than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "V_y"),
    Claim("C8", "fixed arms walk markedly slower than both swinging modes (rough)", "§4 Table 8", "rough",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "V_y"),
    Claim("C9", "normal reaches a higher average reward than anti-normal (significant KW)", "§4 Table 6, Fig 3(b)",
          "training", (("normal", ">", "anti_normal"),), "average_reward", "kruskal"),
    Claim("C10", "normal reaches a higher Q0 than anti-normal (significant KW)", "§4 Table 6, Fig 3(c)",
          "training", (("normal", ">", "anti_normal"),), "q0", "kruskal"),
    Claim("C11", "anti-normal keeps a lower |X| than normal on rough terrain", "§4 Table 8, §5", "rough",
          (("anti_normal", "<", "normal"),), "abs_X"),
    Claim("C12", "normal keeps a slightly lower |X| than anti-normal on flat ground", "§4 Table 7", "flat",
          (("normal", "<", "anti_normal"),), "abs_X"),
    Claim("C13", "anti-normal has higher |V_x| than normal (flat)", "§4 Table 7", "flat",
          (("anti_normal", ">", "normal"),), "abs_V_x"),
    Claim("C14", "anti-normal has lower |V_x| than normal (rough)", "§4 Table 8", "rough",
          (("anti_normal", "<", "normal"),), "abs_V_x"),
    Claim("C15", "anti-normal needs more total joint power |P| than normal (flat)", "§4 Fig 3(h)", "flat",
          (("anti_normal", ">", "normal"),), "abs_P"),
    Claim("C16", "anti-normal needs less total joint torque |τ| than normal (flat)", "§4 Fig 3(i)", "flat",
          (("anti_normal", "<", "normal"),), "abs_tau"),
    Claim("C17", "fixed arms use less total power |P| than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "abs_P"),
    Claim("C18", "fixed arms use less total torque |τ| than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "abs_tau"),
    Claim("C19", "anti-normal has higher work per distance W_dist than normal (flat)", "§4 Fig 3(k)", "flat",
          (("anti_normal", ">", "normal"),), "W_dist"),
    Claim("C20", "anti-normal has a higher mechanical CoT than normal (flat)", "§4 Fig 3(l)", "flat",
          (("anti_normal", ">", "normal"),), "CoT"),
    Claim("C21", "anti-normal has higher work per step W_step than normal (flat)", "§4 Fig 3(j)", "flat",
          (("anti_normal", ">", "normal"),), "W_step"),
    Claim("C22", "anti-normal's dz is more negative than normal's (flat)", "§4 Table 7", "flat",
          (("anti_normal", "<", "normal"),), "dz"),
    Claim("C23", "normal reaches the reward plateau at an earlier generation than anti-normal",
          "§4 Fig 3(a), end of §4", "training", (("normal", "<", "anti_normal"),), "plateau_generation"),
)


def _groups_for(claim: Claim, gm: pd.DataFrame, runs: pd.DataFrame) -> dict[str, np.ndarray]:
    if claim.scope == "training":
        return {m: runs.loc[runs["mode"] == m, claim.metric].to_numpy() for m in ARM_MODES
                if m in set(runs["mode"])}
    return seed_values(gm, claim.scope, claim.metric)


def evaluate_claim(claim: Claim, groups: dict[str, np.ndarray], alpha: float) -> dict[str, Any]:
    """Verdict from the data: reproduced (every comparison significant in the claimed direction),
    not reproduced (any comparison significant in the opposite direction), else inconclusive."""
    details, verdicts = [], []
    ps = []
    for a, op, b in claim.comparisons:
        xa, xb = groups.get(a, np.array([])), groups.get(b, np.array([]))
        med_a = float(np.nanmedian(xa)) if np.isfinite(xa).any() else float("nan")
        med_b = float(np.nanmedian(xb)) if np.isfinite(xb).any() else float("nan")
        if claim.test == "kruskal":
            r = kruskal_eta({a: xa, b: xb})
            p_claim = r["p"] if ((med_a > med_b) if op == ">" else (med_a < med_b)) else 1.0
            p_opp = r["p"] if ((med_a < med_b) if op == ">" else (med_a > med_b)) else 1.0
            if not np.isfinite(r["p"]):
                p_claim = p_opp = float("nan")
            test = f"Kruskal–Wallis (η²_H = {r['eta2_H']:.3f})" if np.isfinite(r["eta2_H"]) else "Kruskal–Wallis"
            p_report = r["p"]
        else:
            alt = "greater" if op == ">" else "less"
            p_claim = mann_whitney(xa, xb, alt)["p"]
            p_opp = mann_whitney(xa, xb, "less" if alt == "greater" else "greater")["p"]
            test, p_report = "one-sided Mann–Whitney U", p_claim
        ps.append(p_report)
        if np.isfinite(p_claim) and p_claim < alpha:
            verdicts.append("reproduced")
        elif np.isfinite(p_opp) and p_opp < alpha:
            verdicts.append("not reproduced")
        else:
            verdicts.append("inconclusive")
        details.append(f"median {a} {med_a:.4g} vs {b} {med_b:.4g} (claimed {op})")
    if "not reproduced" in verdicts:
        verdict = "not reproduced"
    elif all(v == "reproduced" for v in verdicts):
        verdict = "reproduced"
    else:
        verdict = "inconclusive"
    finite = [p for p in ps if np.isfinite(p)]
    return {"claim_id": claim.claim_id, "claim": claim.text, "source": claim.source, "scope": claim.scope,
            "metric": claim.metric, "test": test, "p": max(finite) if finite else float("nan"),
            "medians": "; ".join(details), "verdict": verdict,
            "n_per_mode": "/".join(f"{m}={int(np.isfinite(groups.get(m, np.array([]))).sum())}"
                                   for m in dict.fromkeys(x for c in claim.comparisons for x in (c[0], c[2])))}


def evaluate_claims(gm: pd.DataFrame, runs: pd.DataFrame, alpha: float) -> pd.DataFrame:
    return pd.DataFrame([evaluate_claim(c, _groups_for(c, gm, runs), alpha) for c in CLAIMS])


# ------------------------------------------------------------------ Collins 2009 comparison
def collins_comparison(gm: pd.DataFrame) -> pd.DataFrame:
    """Our flat-ground relative differences (median over seeds) beside Collins et al. 2009."""
    flat = gm[gm["terrain"] == "flat"]
    med = flat.groupby("mode")[list(ALL_METRICS)].median()
    specs = [
        ("held arms vs normal: metabolic cost +12 %", "fixed", "normal", ("CoT", "W_dist", "abs_P_per_V_y"), 12.0),
        ("anti-normal vs normal: metabolic cost +26 %", "anti_normal", "normal",
         ("CoT", "W_dist", "abs_P_per_V_y"), 26.0),
        ("no arm swing vs normal: vertical free moment +63 %", "fixed", "normal",
         ("free_moment_peak", "free_moment_rms", "angmom_z_range"), 63.0),
    ]
    rows = []
    for label, a, b, metrics, human in specs:
        for metric in metrics:
            ours = float("nan")
            if a in med.index and b in med.index and med.loc[b, metric]:
                ours = float(100.0 * (med.loc[a, metric] / med.loc[b, metric] - 1.0))
            test = mann_whitney(flat.loc[flat["mode"] == a, metric], flat.loc[flat["mode"] == b, metric])
            rows.append({"comparison": label, "mode": a, "reference_mode": b, "metric": metric,
                         "collins_2009_pct": human, "ours_pct": ours, "p_two_sided": test["p"],
                         "same_direction": bool(np.isfinite(ours) and ours > 0)})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------ stability (issue 24)
#: seed-level stability measures: name -> (gathered file, column, direction filter, unit)
STABILITY_MEASURES: tuple[tuple[str, str, str, str | None, str], ...] = (
    ("flat_60s_survival", "flat_60s", "survives", None, "fraction of start states"),
    ("pitch_margin_min", "flat_60s", "pitch_margin_min_rad", None, "rad"),
    ("mos_ml_min", "flat_60s", "mos_ml_min_m", None, "m"),
    ("mos_ml_mean", "flat_60s", "mos_ml_mean_m", None, "m"),
    ("step_down_tolerance", "step_tolerance", "tolerance_mm", "down", "mm"),
    ("step_up_tolerance", "step_tolerance", "tolerance_mm", "up", "mm"),
    ("step_down_tolerance_pct_leg", "step_tolerance", "tolerance_pct_leg", "down", "% leg"),
    ("push_lateral_tolerance", "push_tolerance", "tolerance_ns", "lateral", "N·s"),
    ("push_sagittal_tolerance", "push_tolerance", "tolerance_ns", "sagittal", "N·s"),
) + SENSITIVITY_ROWS  # issue 39's gait sensitivity (D-analysis-16)


def stability_seed_values(stab: dict[str, pd.DataFrame]) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """{(measure, unit): {mode: one value per policy seed}}: the median over start states or gait phases
    (survival: the fraction of start states), and for every relief level the fraction of terrains covered
    and the median distance before a fall."""
    out: dict[tuple[str, str], dict[str, np.ndarray]] = {}
    for name, measure, column, direction, unit in STABILITY_MEASURES:
        df = stab.get(measure)
        if df is None or df.empty:
            continue
        if direction is not None:
            df = df[df["direction"] == direction]
            if df.empty:
                continue
        agg = "mean" if df[column].dtype == bool else "median"
        per_seed = df.groupby(["mode", "seed"])[column].agg(agg).reset_index()
        out[(name, unit)] = {m: per_seed.loc[per_seed["mode"] == m, column].to_numpy(float)
                             for m in _modes_present(per_seed)}
    relief = stab.get("relief_ladder")
    if relief is not None and not relief.empty:
        for rms, g in relief.groupby("rms_m"):
            for name, column, agg, unit in (("relief_covers", "covers", "mean", "fraction of terrains"),
                                            ("relief_distance", "distance_m", "median", "m")):
                per_seed = g.groupby(["mode", "seed"])[column].agg(agg).reset_index()
                out[(f"{name}@{rms:g}m", unit)] = {m: per_seed.loc[per_seed["mode"] == m, column].to_numpy(float)
                                                   for m in _modes_present(per_seed)}
    return out


def stability_table(stab: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per measure and mode the seed median [IQR], with the Kruskal–Wallis test and η²_H across modes."""
    rows = []
    for (measure, unit), groups in stability_seed_values(stab).items():
        kw = kruskal_eta(groups)
        for mode, x in groups.items():
            x = x[np.isfinite(x)]
            q1, med, q3 = (np.percentile(x, [25, 50, 75]) if x.size else (math.nan,) * 3)
            rows.append({"measure": measure, "unit": unit, "mode": mode, "n_seeds": int(x.size), "median": float(med),
                         "q1": float(q1), "q3": float(q3), "kw_H": kw["statistic"], "kw_p": kw["p"],
                         "eta2_H": kw["eta2_H"], "note": kw["note"]})
    cols = ["measure", "unit", "mode", "n_seeds", "median", "q1", "q3", "kw_H", "kw_p", "eta2_H", "note"]
    return pd.DataFrame(rows, columns=cols)


def stability_claims(table: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """The thesis "the arm mode changes stability", one verdict per measure: reproduced when the
    Kruskal–Wallis test across the modes is significant, else inconclusive."""
    rows = []
    for k, (measure, g) in enumerate(table.groupby("measure", sort=False), start=1):
        p, eta = float(g["kw_p"].iloc[0]), float(g["eta2_H"].iloc[0])
        rows.append({"claim_id": f"S{k}", "claim": f"the arm mode changes {measure}", "source": "§1, issue 24",
                     "scope": "stability", "metric": measure,
                     "test": f"Kruskal–Wallis (η²_H = {eta:.3f})" if np.isfinite(eta) else "Kruskal–Wallis",
                     "p": p, "medians": "; ".join(f"{r.mode} {r.median:.4g}" for r in g.itertuples()),
                     "verdict": "reproduced" if np.isfinite(p) and p < alpha else "inconclusive",
                     "n_per_mode": "/".join(f"{r.mode}={r.n_seeds}" for r in g.itertuples())})
    return pd.DataFrame(rows)


def table8_ladder(relief: pd.DataFrame | None, min_walked_terrains: int,
                  opt: StatsOptions) -> pd.DataFrame:
    """Table 8's ladder columns: for each relief level, whether every mode walks 20 m on at least
    ``min_walked_terrains`` terrain seeds (a terrain is walked when most of the mode's policies cover it),
    and at the levels that qualify V_y and |X| as in Table 8 (median over policy seeds per terrain, then
    median [IQR] across terrains) from the relief rollouts."""
    cols = ["rms_m", "qualifies", "mode", "walked_terrains", "metric", "median", "q1", "q3", "n"]
    if relief is None or relief.empty:
        return pd.DataFrame(columns=cols)
    rows = []
    for rms, g in relief.groupby("rms_m"):
        walked = {m: int((gm.groupby("terrain_seed")["covers"].mean() > 0.5).sum()) for m, gm in g.groupby("mode")}
        qualifies = bool(walked) and all(v >= min_walked_terrains for v in walked.values())
        for mode, gm in g.groupby("mode"):
            for metric, column in (("V_y", "mean_vy_mps"), ("abs_X", "mean_abs_x_m")):
                summary = {"median": math.nan, "q1": math.nan, "q3": math.nan, "n": 0}
                if qualifies:
                    per_terrain = gm.groupby("terrain_seed")[column].median().to_numpy()
                    r = summarise(per_terrain, resamples=opt.resamples, seed=opt.seed, level=opt.level)
                    summary = {k: r[k] for k in ("median", "q1", "q3", "n")}
                rows.append({"rms_m": float(rms), "qualifies": qualifies, "mode": mode,
                             "walked_terrains": walked[mode], "metric": metric, **summary})
    return pd.DataFrame(rows, columns=cols)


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
    claims = pd.concat([evaluate_claims(gm, runs, opt.alpha), stability_claims(stab, opt.alpha)], ignore_index=True)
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
