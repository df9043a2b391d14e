"""Where a result came from: the git state of the armswing source tree that produced it.

Git runs in the package's own folder, not the working directory, so a pipeline run with
``snakemake --directory /elsewhere`` still records the SHA of the code that ran.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

SOURCE_DIR = Path(__file__).resolve().parent


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=SOURCE_DIR, capture_output=True, text=True, timeout=10, check=True)
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None


def git_state() -> dict[str, str | bool | None]:
    """``{"sha": HEAD's SHA, "dirty": uncommitted changes (untracked files included)}``; None outside git."""
    status = _git("status", "--porcelain")
    return {"sha": _git("rev-parse", "HEAD"), "dirty": None if status is None else bool(status)}
