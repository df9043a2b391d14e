"""Where a result came from: the git state of the armswing source tree that produced it, and the machine.

Git runs in the package's own folder, not the working directory, so a pipeline run with
``snakemake --directory /elsewhere`` still records the SHA of the code that ran.
"""

from __future__ import annotations

import hashlib
import os
import platform
import subprocess
from pathlib import Path
from typing import Any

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


def machine() -> dict[str, Any]:
    """This machine, as the MANIFEST names it: the CPU model, its feature flags' digest (the last bits
    of MuJoCo and torch follow them, D-agent-18), the core count and the platform."""
    model, flags = platform.processor() or "unknown", ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags":
                flags = " ".join(sorted(value.split()))
    except OSError:
        pass
    return {"cpu": model, "cpu_flags_sha256": hashlib.sha256(flags.encode()).hexdigest()[:12] if flags else "unknown",
            "cores": os.cpu_count(), "platform": f"{platform.system()} {platform.machine()}"}
