"""Issue 39's report pieces: the fall-cause figure per mode and relief level, and the gait-sensitivity rows
beside the frozen baseline (the "before" column; D-analysis-16, D-analysis-17).

``fig_fall_cause`` reads the gathered ``results/stability/fall_cause.parquet``; ``sensitivity_context`` gives the
report's partial (``report/templates/sensitivity.html.j2``) the Stability table's sensitivity rows (``numbers.json``)
beside the baseline file's per-mode seed median [IQR], and the figure.
"""

from __future__ import annotations

import base64
import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from armswing.analysis.fall_cause import SCHEMA as FALL_CAUSE  # noqa: E402
from armswing.analysis.schema import read_parquet  # noqa: E402
from armswing.analysis.sensitivity import SCHEMA as SENSITIVITY  # noqa: E402
from armswing.analysis.sensitivity import STABILITY_ROWS  # noqa: E402
from armswing.modes import MODE_NAMES  # noqa: E402

MODE_LABEL = {"normal": "normal", "anti_normal": "anti-normal", "fixed": "fixed arms"}
ENDINGS = ("covered", "roll", "pitch", "yaw", "other")
ENDING_COLOR = {"covered": "#2ca02c", "roll": "#d62728", "pitch": "#1f77b4", "yaw": "#ff7f0e", "other": "#7f7f7f"}
STEM = "fig_fall_cause"


def _ending_group(e: str) -> str:
    return e if e in ENDINGS else "other"


def fig_fall_cause(df: pd.DataFrame) -> plt.Figure:
    """Per mode (columns): top, the relief ladder's rollouts by ending at each level (stacked counts); bottom, for
    the falls, the strides from the first large roll deviation to the fall (points; black bar = median)."""
    modes = [m for m in MODE_NAMES if m in set(df["mode"])] or list(MODE_NAMES)
    fig, axes = plt.subplots(2, len(modes), figsize=(3.6 * len(modes), 5.6), squeeze=False, sharey="row")
    levels = sorted(set(df["rms_m"])) if not df.empty else []
    for c, mode in enumerate(modes):
        g = df[df["mode"] == mode]
        top, bottom = axes[0, c], axes[1, c]
        x = np.arange(len(levels))
        base = np.zeros(len(levels))
        for e in ENDINGS:
            n = np.array([(g.loc[g["rms_m"] == lv, "ending"].map(_ending_group) == e).sum() for lv in levels], float)
            top.bar(x, n, bottom=base, color=ENDING_COLOR[e], label=e, width=0.7)
            base += n
        top.set(xticks=x, xticklabels=[f"{1000 * lv:g}" for lv in levels], title=MODE_LABEL.get(mode, mode))
        for k, lv in enumerate(levels):
            y = g.loc[(g["rms_m"] == lv) & g["fell"], "strides_large_roll_to_fall"].dropna().to_numpy(float)
            if y.size:
                bottom.scatter(np.full(y.size, k) + np.linspace(-0.15, 0.15, y.size), y, s=12, color="#d62728")
                bottom.plot([k - 0.25, k + 0.25], [np.median(y)] * 2, color="k")
        bottom.set(xticks=x, xticklabels=[f"{1000 * lv:g}" for lv in levels], xlabel="terrain RMS height (mm)")
    axes[0, 0].set_ylabel("rollouts (policy × terrain)")
    axes[1, 0].set_ylabel("strides, first large roll → fall")
    axes[0, -1].legend(fontsize=7, loc="upper left")
    fig.suptitle("relief ladder: how each rollout ends, and how long a large roll takes to become a fall", fontsize=9)
    fig.tight_layout()
    return fig


def make_figures(stability_dir: str | Path, out_dir: str | Path, save) -> list[Path]:
    """The fall-cause figure from ``stability_dir/fall_cause.parquet`` (``save(fig, out_dir, stem)`` writes PNG + PDF)."""
    df, _ = read_parquet(Path(stability_dir) / "fall_cause.parquet", FALL_CAUSE)
    return save(fig_fall_cause(df), Path(out_dir), STEM)


def _num(v: Any, digits: int) -> str:
    return f"{v:.{digits}g}" if isinstance(v, (int, float)) and math.isfinite(v) else "–"


def _cell(x: np.ndarray) -> str:
    x = x[np.isfinite(x)]
    if not x.size:
        return "–"
    q1, med, q3 = np.percentile(x, [25, 50, 75])
    return f"{med:.4g} [{q1:.3g}–{q3:.3g}] (n = {x.size})"


def sensitivity_context(numbers: dict[str, Any], before: str | Path | None, figures_dir: Path) -> dict[str, Any]:
    """The report partial's context: per sensitivity measure and mode, now (``numbers.json``'s stability rows) and
    before (the baseline file's per-policy values, seed median [IQR]), the change of the medians, and the figure."""
    before = Path(before) if before else None
    now = {(r["measure"], r["mode"]): r for r in numbers.get("stability", [])}
    base = read_parquet(before, SENSITIVITY)[0] if before is not None and before.is_file() else None
    rows = []
    for name, _, column, _, unit in STABILITY_ROWS:
        cells = []
        for mode in MODE_NAMES:
            r = now.get((name, mode))
            b = base.loc[base["mode"] == mode, column].to_numpy(float) if base is not None else np.array([])
            b_med = float(np.median(b[np.isfinite(b)])) if np.isfinite(b).any() else math.nan
            n_med = float(r["median"]) if r and r.get("median") is not None else math.nan
            change = (n_med - b_med) / abs(b_med) if math.isfinite(n_med) and math.isfinite(b_med) and b_med else math.nan
            cells.append({"before": _cell(b),
                          "now": f"{_num(n_med, 4)} [{_num(r['q1'], 3)}–{_num(r['q3'], 3)}] (n = {r['n_seeds']})"
                          if r else "–",
                          "change": f"{100 * change:+.0f} %" if math.isfinite(change) else "–"})
        rows.append({"measure": name, "unit": unit, "cells": cells})
    png = figures_dir / f"{STEM}.png"
    src = "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode() if png.is_file() else None
    return {"sensitivity": {"rows": rows, "before_file": str(before) if before is not None else "",
                            "has_before": base is not None, "fall_cause_src": src}}
