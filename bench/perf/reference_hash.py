"""The refactoring reference: train each arm mode (seed 0) on bench/perf/reference.yaml merged over
config.yaml and print sha256 digests of what a run returns, so that a behaviour-preserving change can
be checked bit for bit.

    python bench/perf/reference_hash.py --work /tmp/ref/before            # train, then hash
    python bench/perf/reference_hash.py --work /tmp/ref/before --hash-only

Per mode it prints: ``policy.pt`` (its whole content: the file's bytes differ from run to run, since
torch.save names the archive after the temporary file atomic_write writes first), ``actor`` (the returned actor's tensors and observation
statistics only: unchanged by edits to the env keywords or the info dict stored beside them) and
``curve`` (learning_curve.parquet's values with the timing column ``wall_s``
(and the retired ``assist_damping``) dropped).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import torch
import yaml

ROOT = Path(__file__).resolve().parents[2]
MODES = ("normal", "anti_normal", "fixed")
#: left out of the curve's digest: the timing, and the column of the removed assist curriculum (0 throughout
#: the reference; the learning curve no longer has it)
TIMING_COLUMNS = ("wall_s", "assist_damping")


def merged_config(base: Path, override: Path) -> dict:
    """``override`` merged over ``base`` section by section (as Snakemake's --configfile does)."""
    cfg = yaml.safe_load(base.read_text())
    for key, value in (yaml.safe_load(override.read_text()) or {}).items():
        cfg[key] = {**cfg[key], **value} if isinstance(value, dict) and isinstance(cfg.get(key), dict) else value
    return cfg


def _digest_arrays(arrays: list) -> str:
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(a)
        h.update(str((a.dtype, a.shape)).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def hashes(run_dir: Path) -> dict[str, str]:
    policy = torch.load(run_dir / "policy.pt", weights_only=False)
    state = policy["actor_state_dict"]
    actor = _digest_arrays([state[k].numpy() for k in sorted(state)]
                           + [np.asarray(policy[k]) for k in ("obs_mean", "obs_var") if policy[k] is not None])
    curve = pd.read_parquet(run_dir / "learning_curve.parquet")
    curve = curve.drop(columns=[c for c in TIMING_COLUMNS if c in curve])
    curve_digest = hashlib.sha256(curve.to_csv(index=False, float_format="%.17g").encode()).hexdigest()
    meta = {k: v for k, v in policy.items() if k not in ("actor_state_dict", "obs_mean", "obs_var")}
    payload = hashlib.sha256((actor + json.dumps(meta, sort_keys=True, default=repr)).encode()).hexdigest()
    return {"policy.pt": payload, "actor": actor, "curve": curve_digest}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--work", required=True, type=Path, help="folder for the config, runs and checkpoints")
    parser.add_argument("--modes", nargs="+", default=list(MODES), choices=MODES)
    parser.add_argument("--override", type=Path, default=ROOT / "bench/perf/reference.yaml")
    parser.add_argument("--hash-only", action="store_true", help="hash existing runs in --work")
    args = parser.parse_args(argv)
    args.work.mkdir(parents=True, exist_ok=True)
    cfg_path = args.work / "config.yaml"
    if not args.hash_only:
        cfg_path.write_text(yaml.safe_dump(merged_config(ROOT / "config.yaml", args.override), sort_keys=False))
    for mode in args.modes:
        out, ckpt = args.work / "run" / mode, args.work / "ckpt" / mode
        if not args.hash_only:
            if ckpt.exists():
                raise SystemExit(f"{ckpt} exists: pass a fresh --work (a reference run never resumes)")
            subprocess.run([str(Path(sys.executable).parent / "armswing"), "train", "--config", str(cfg_path), "--mode", mode,
                            "--seed", "0", "--out", str(out), "--checkpoint-dir", str(ckpt),
                            "--log", str(args.work / f"{mode}.log")],
                           check=True, stderr=subprocess.DEVNULL)
        for name, digest in hashes(out).items():
            print(f"{mode:12s} {name:10s} {digest}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
