"""Which result set a report shows, and how its tables compare with the shipped set's (D-pipeline-6)."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

from armswing.resultset import read_manifest

COMPARED_TABLES = {"table6.csv": ("mode",), "table7.csv": ("mode",), "table8.csv": ("mode",),
                   "tests.csv": ("scope", "metric", "test", "groups")}


def _csv_rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _keyed(rows: list[dict[str, str]], key_cols: tuple[str, ...]) -> dict[str, list[dict[str, str]]]:
    """Rows grouped by their key columns' values, joined with ' · '."""
    out: dict[str, list[dict[str, str]]] = {}
    for row in rows:
        out.setdefault(" · ".join(row.get(c, "") for c in key_cols if c in row) or "(row)", []).append(row)
    return out


def compare_tables(stats_dir: Path, shipped_stats: Path) -> list[dict[str, Any]]:
    """Per compared table: equal to the shipped set's, or the rows (by their key columns) that differ,
    are missing here or are new here. Values are compared as written (the CSVs' full precision)."""
    out = []
    for name, key_cols in COMPARED_TABLES.items():
        ours_path, theirs_path = stats_dir / name, shipped_stats / name
        if not theirs_path.is_file() or not ours_path.is_file():
            out.append({"table": name, "equal": None, "differs": [], "note": "not in both sets"})
            continue
        ours, theirs = _csv_rows(ours_path), _csv_rows(theirs_path)
        a, b = _keyed(ours, key_cols), _keyed(theirs, key_cols)
        differs = [k for k in a if k in b and a[k] != b[k]]
        differs += [f"{k} (only here)" for k in a if k not in b] + [f"{k} (only shipped)" for k in b if k not in a]
        same_columns = bool(ours) and bool(theirs) and list(ours[0]) == list(theirs[0])
        out.append({"table": name, "equal": not differs and (same_columns or ours == theirs), "differs": differs,
                    "note": ""})
    return out


def result_set(config: dict, policies_dir: Path | None, release_dir: Path | None, stats_dir: Path) -> dict[str, Any]:
    """Which result set the report shows: the policies' source and training commit, and how its tables
    compare with the shipped set's (release_dir, D-pipeline-6)."""
    from armswing.config import runs

    shas: set[str] = set()
    if policies_dir is not None:
        for mode, seed in runs(config):
            prov = policies_dir / mode / f"seed{seed}" / "provenance.json"
            if prov.is_file():
                doc = json.loads(prov.read_text())
                shas.add(f"{doc.get('git_sha')}{' (dirty)' if doc.get('git_dirty') else ''}")
    manifest = {}
    if release_dir is not None and (release_dir / "MANIFEST").is_file():
        manifest, _ = read_manifest(release_dir / "MANIFEST")
    shipped_stats = release_dir / "stats" if release_dir is not None else None
    comparison = compare_tables(stats_dir, shipped_stats) if shipped_stats and shipped_stats.is_dir() else []
    return {"policies": config.get("policies", "trained"), "policies_dir": str(policies_dir or "–"),
            "runs": [f"{m}/seed{s}" for m, s in runs(config)], "training_git_sha": ", ".join(sorted(shas)) or "unknown",
            "manifest": {k: manifest.get(k) for k in ("set", "training_git_sha", "config_hash", "released_utc",
                                                      "release_git_sha", "release_tree")}
            if manifest else None, "release_dir": str(release_dir or "–"), "comparison": comparison,
            "all_equal": bool(comparison) and all(c["equal"] for c in comparison)}
