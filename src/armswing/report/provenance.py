"""The report's provenance section: the code's git state, package versions, and wall time per rule."""

from __future__ import annotations

import platform
from importlib import metadata as importlib_metadata
from typing import Any

from armswing.provenance import git_state

PACKAGES = ("armswing", "numpy", "scipy", "pandas", "pyarrow", "matplotlib", "jinja2", "torch", "mujoco",
            "gymnasium", "snakemake")


def git_info() -> dict[str, str]:
    """The code's git state for the report header (SHA, dirty yes/no/unknown)."""
    git = git_state()
    return {"sha": git["sha"] or "unknown", "dirty": {True: "yes", False: "no", None: "unknown"}[git["dirty"]]}


def package_versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _number(text: str) -> float | None:
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if value == value else None


def hms(seconds: float) -> str:
    """``h:mm:ss`` of a wall time in seconds (rounded to the second)."""
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


def timing_by_rule(jobs: list[dict[str, str]]) -> list[dict[str, Any]]:
    """One row per rule from the per-job benchmark rows (``armswing.resultset.read_benchmarks``): its jobs,
    total and longest wall time and the largest peak RSS (MB), in the order the rules first appear; a value
    a benchmark did not record ("NA") is left out, and a rule with none shows "–"."""
    rules: dict[str, dict[str, Any]] = {}
    for job in jobs:
        rec = rules.setdefault(job["rule"] or "(top level)", {"jobs": 0, "s": [], "rss": []})
        rec["jobs"] += 1
        for key, value in (("s", job.get("s")), ("rss", job.get("max_rss"))):
            if (x := _number(value)) is not None:
                rec[key].append(x)
    return [{"rule": rule, "jobs": r["jobs"],
             "total": hms(sum(r["s"])) if r["s"] else "–", "max": hms(max(r["s"])) if r["s"] else "–",
             "max_rss": f"{max(r['rss']):.0f}" if r["rss"] else "–"} for rule, r in rules.items()]
