"""The report's arm-ablation section (issue 38): ``summary.csv`` of ``armswing arm-ablation-gather``
formatted for ``templates/_arm_ablation.html.j2`` (no computation beyond formatting)."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

#: (summary column, header, digits)
COLUMNS = (
    ("flat", "flat up 20 s", None),
    ("mean_vy_mps", "V<sub>y</sub> (m/s)", 2),
    ("ipsi_corr", "corr with same-side hip R / L", 2),
    ("shoulder_range_rad", "shoulder range (rad)", 2),
    ("push_lateral_ns", "lateral push (N·s)", 1),
    ("push_sagittal_ns", "sagittal push (N·s)", 1),
    ("relief", "relief coverage", 2),
    ("free_moment_rms_nm", "RMS free moment (N·m)", 2),
    ("CoT", "CoT (–)", 3),
    ("reward_per_step", "reward a step", 3),
    ("per_step_reward_arm_antiphase", "w<sub>a1</sub>·r<sub>a1</sub> a step", 3),
    ("per_step_reward_arm_symmetry", "w<sub>a2</sub>·r<sub>a2</sub> a step", 3),
    ("episode_return", "return per episode", 0),
)
#: (label, Collins et al. 2009's human figure, our summary column, which law)
COLLINS = (
    ("held arms vs normal swing: metabolic cost (ours: CoT)", "+12 %", "CoT_vs_contralateral_pct", "held"),
    ("anti-normal vs normal swing: metabolic cost (ours: CoT)", "+26 %", "CoT_vs_contralateral_pct", "ipsilateral"),
    ("no arm swing vs normal swing: vertical free moment (ours: RMS)", "+63 %",
     "free_moment_rms_nm_vs_contralateral_pct", "held"),
)


def _num(v: str) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _fmt(v: float, digits: int) -> str:
    return "–" if not math.isfinite(v) else f"{v:.{digits}f}"


def _pct(v: float) -> str:
    return "–" if not math.isfinite(v) else f"{v:+.1f} %"


def arm_ablation_section(arm_ablation_dir: str | Path | None) -> dict[str, Any] | None:
    """Rows of the law × measure table and the Collins comparison from ``arm_ablation_dir/summary.csv``;
    None without it."""
    summary_csv = Path(arm_ablation_dir) / "summary.csv" if arm_ablation_dir else None
    if summary_csv is None or not summary_csv.is_file():
        return None
    with summary_csv.open() as fh:
        laws = list(csv.DictReader(fh))
    relief = sorted(c for c in (laws[0] if laws else {}) if c.startswith("relief_"))
    rows = []
    for r in laws:
        cells = []
        for col, _, digits in COLUMNS:
            if col == "flat":
                cells.append(f"{r['flat_up']} of {r['flat_n']}")
            elif col == "ipsi_corr":
                cells.append(f"{_fmt(_num(r['ipsi_corr_right']), 2)} / {_fmt(_num(r['ipsi_corr_left']), 2)}")
            elif col == "relief":
                cells.append(", ".join(f"{c.removeprefix('relief_')}: {_fmt(_num(r[c]), 2)}" for c in relief) or "–")
            else:
                cells.append(_fmt(_num(r.get(col)), digits))
        rows.append({"law": r["law"], "cells": cells})
    collins = []
    for label, human, col, which in COLLINS:
        for r in laws:
            if (which == "held" and r["law"] == "held") or (which == "ipsilateral" and r["law_phase"] == which):
                collins.append({"comparison": label, "human": human, "law": r["law"], "ours": _pct(_num(r[col]))})
    return {"headers": [h for _, h, _ in COLUMNS], "rows": rows, "collins": collins,
            "parents": max((int(_num(r["parents"])) for r in laws), default=0)}
