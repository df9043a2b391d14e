"""The report's protocol section (issue 38, D-walk-33): ``armswing protocol``'s ``summary.csv``, this set's
swinging runs beside the from-scratch ones, as table rows; None when the set has no comparison."""

from __future__ import annotations

import csv
from pathlib import Path

from armswing.report.fmt import fmt

#: (column of summary.csv, header) in the table's order
COLUMNS = (("V_y", "V_y (m/s)"), ("abs_X", "|X| (m)"), ("abs_P_per_V_y", "|P|/V_y"), ("abs_tau_per_V_y", "|τ|/V_y"),
           ("CoT", "CoT"), ("arm_phase_corr_right", "phase R"), ("arm_phase_corr_left", "phase L"),
           ("shoulder_rom_rad", "range (rad)"), ("covers_10mm", "1 cm covers"))


def protocol_rows(protocol_dir: Path | None) -> dict | None:
    """{"headers": [...], "rows": [{"protocol", "mode", "seeds", "cells"}]} from ``protocol_dir/summary.csv``."""
    path = None if protocol_dir is None else Path(protocol_dir) / "summary.csv"
    if path is None or not path.is_file():
        return None
    with path.open() as fh:
        records = list(csv.DictReader(fh))
    rows = []
    for r in records:
        cells = []
        for key, _ in COLUMNS:
            value = r.get(key, "")
            number = float(value) if value not in ("", None) else float("nan")
            cells.append(f"{number:.0%}" if key.startswith("covers_") and number == number else fmt(number, 3))
        rows.append({"protocol": r["protocol"], "mode": r["mode"], "seeds": r["seeds"], "cells": cells})
    return {"headers": [h for _, h in COLUMNS], "rows": rows}
