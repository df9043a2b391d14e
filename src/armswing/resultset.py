"""Reading a result set: its MANIFEST, its Snakemake benchmarks and the seed that guards each mode.

Below both ``armswing.release`` (which writes a set) and ``armswing.report`` (which shows one), so that
neither imports the other. A result set is a finished ``results/`` or its released copy
(``paper/results/``, D-pipeline-6).
"""

from __future__ import annotations

import csv
import hashlib
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def read_manifest(path: Path) -> tuple[dict[str, Any], dict[str, str]]:
    """A MANIFEST's header (``{key: value}``) and its files (``{path: sha256}``)."""
    header: dict[str, Any] = {}
    files: dict[str, str] = {}
    for line in Path(path).read_text().splitlines():
        if not line or line.startswith("#"):
            continue
        digest, sep, rel = line.partition("  ")
        if sep and len(digest) == 64 and all(c in "0123456789abcdef" for c in digest):
            files[rel] = digest
        else:
            key, _, value = line.partition(": ")
            header[key] = json.loads(value)
    return header, files


def read_benchmarks(bench_dir: Path | None) -> list[dict[str, str]]:
    """One row per job from Snakemake benchmark TSVs (``benchmarks/<rule>/<wildcards>.tsv``): its rule,
    job name, wall time (``s``, ``hms``) and peak resident memory (``max_rss``, MB), as written."""
    if bench_dir is None or not Path(bench_dir).is_dir():
        return []
    rows = []
    for tsv in sorted(Path(bench_dir).rglob("*.tsv")):
        with tsv.open() as fh:
            recs = list(csv.DictReader(fh, delimiter="\t"))
        if recs:
            rel = tsv.relative_to(bench_dir)
            rows.append({"rule": rel.parts[0] if len(rel.parts) > 1 else "", "job": str(rel.with_suffix("")),
                         "s": recs[-1].get("s", ""), "hms": recs[-1].get("h:m:s", ""),
                         "max_rss": recs[-1].get("max_rss", "")})
    return rows


def trained_seeds(train_dir: Path, mode: str) -> list[int]:
    """The seeds of ``mode`` with a ``policy.pt`` under ``train_dir/{mode}/seed*/``, ascending."""
    return sorted(int(p.parent.name.removeprefix("seed")) for p in (Path(train_dir) / mode).glob("seed*/policy.pt"))


def guard_seed(summary: dict, mode: str, available: Iterable[int]) -> tuple[int | None, bool]:
    """The seed that stands for ``mode`` (CI's guard, the report's clips) and whether it passed walk-check:
    among the ``available`` seeds that passed walk-check (``summary``: walk-check's ``summary.json``), the one
    that walks from the most other start states (ties: the lower seed), so a CPU whose last bits differ is
    least likely to tip it over; when none passed, the available seed that came closest (most start states,
    then the lower seed). ``(None, False)`` when no seed of ``mode`` is available."""
    available = sorted(int(s) for s in available)
    passing = [s for s in summary.get("modes", {}).get(mode, {}).get("flat_passing_seeds", []) if s in available]
    walks_from = summary.get("robustness", {}).get("flat_walks_from", {}).get(mode, {})
    pool = passing or available
    if not pool:
        return None, False
    return max(pool, key=lambda s: (walks_from.get(str(s), 0), -s)), bool(passing)
