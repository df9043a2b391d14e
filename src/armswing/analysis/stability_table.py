"""The stability tables of ``armswing stats`` (issue 24, D-analysis-12 … 15): per measure and mode the seed
median [IQR] with Kruskal–Wallis and η²_H (``stability.csv``), one verdict per measure (S1… in
``claims.csv``) and Table 8's relief-ladder columns (``table8_ladder.csv``), from the gathered
``results/stability`` files (``analysis.stability``)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from armswing.analysis.inference import StatsOptions, kruskal_eta, modes_present, summarise
from armswing.analysis.sensitivity import STABILITY_ROWS as SENSITIVITY_ROWS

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
                             for m in modes_present(per_seed)}
    relief = stab.get("relief_ladder")
    if relief is not None and not relief.empty:
        for rms, g in relief.groupby("rms_m"):
            for name, column, agg, unit in (("relief_covers", "covers", "mean", "fraction of terrains"),
                                            ("relief_distance", "distance_m", "median", "m")):
                per_seed = g.groupby(["mode", "seed"])[column].agg(agg).reset_index()
                out[(f"{name}@{rms:g}m", unit)] = {m: per_seed.loc[per_seed["mode"] == m, column].to_numpy(float)
                                                   for m in modes_present(per_seed)}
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
