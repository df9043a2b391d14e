"""The pure statistics behind ``armswing stats`` (paper §3.5): Kruskal–Wallis with η²_H, Mann–Whitney U,
Holm/Bonferroni correction, the interquartile mean with its seeded percentile-bootstrap CI, Table 8's
median of medians, and :class:`StatsOptions` (config ``stats``) that sets them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats as sps

from armswing.analysis.schema import ARM_MODES

PAIRWISE_CORRECTIONS = ("holm", "bonferroni", "none")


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


def modes_present(df: pd.DataFrame) -> list[str]:
    """The arm modes in ``df["mode"]``, in the order of ``ARM_MODES``."""
    return [m for m in ARM_MODES if m in set(df["mode"])]
