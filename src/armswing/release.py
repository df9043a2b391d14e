"""The released result set: a finished ``results/`` copied, small enough to commit (D-pipeline-6).

``armswing release --config FILE --results-dir results --train-dir results/train --out-dir paper/results``
(the ``release`` rule: ``snakemake --cores 2 release``) writes:

- ``config.yaml``: the resolved config the runs used;
- ``train/{mode}/seed{s}/``: each run's ``policy.pt``, ``provenance.json`` and ``learning_curve.parquet``, and under
  ``train.init: shared_legs`` ``train/fixed/seed{s}/parent/``, the parent every mode of seed s continued from (D-walk-33);
- ``protocol/*.csv``: the training protocol's comparison (rule ``protocol``, issue 38); ``arm_ablation/``: the scripted-arm ablation (issue 38);
- ``metrics/*.parquet``, ``stats/*``, ``figures/*.png``, ``report/index.html`` with its gait clips
  (``report/clip_*.webp``, ``report/clips.json``), ``walk_check/*``;
- ``eval/{mode}/seed{s}/{terrain}.parquet``, the per-rollout evaluations, only if the whole set then
  stays within ``release_max_mb``;
- ``MANIFEST``: ``key: value`` lines (the training code's git SHA, the config hash, the runs with
  their machine and wall time, the release's date), then one ``<sha256>  <path>`` line per file.

The set is built in a temporary folder beside ``--out-dir`` and swapped in at the end, so a failure
leaves the previous set as it was. ``armswing.resultset.read_manifest`` reads a MANIFEST back.

A release refuses a dirty source tree (uncommitted changes or untracked files, ``git status``), since
its MANIFEST names the commit the set came from. ``--allow-dirty`` releases anyway and writes what differs
into the set: ``git/diff.patch`` (``git diff HEAD``) and ``git/untracked.txt`` (the untracked files' names),
named in the MANIFEST's ``release_tree`` and shown by the report. The ``release`` rule passes
``--allow-dirty`` only when ``release_dir`` lies outside the repository (CI's smoke release into a scratch
folder); the release into ``paper/results`` is from a clean tree only.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from armswing.config import load_config, runs
from armswing.provenance import SOURCE_DIR, git_state, machine
from armswing.resultset import read_benchmarks, read_manifest, sha256

__all__ = ["DirtyTreeError", "build_set", "read_manifest", "release", "sha256", "source_tree", "write_manifest"]

RUN_FILES = ("policy.pt", "provenance.json", "learning_curve.parquet")
#: (folder under results/, glob) copied whenever present; the evaluation Parquets are added within the cap
ALWAYS = (("metrics", "*.parquet"), ("stats", "*"), ("figures", "*.png"), ("report", "index.html"),
          ("report", "clips.json"), ("report", "clip_*.webp"),
          ("walk_check", "*.csv"), ("walk_check", "*.json"), ("walk_check", "*.png"), ("stability", "*.parquet"),
          ("protocol", "*.csv"), ("arm_ablation", "*.parquet"), ("arm_ablation", "summary.csv"))
#: under ``train.init: shared_legs`` (D-walk-33) each seed's fixed parent, which every mode continued from
PARENT_DIR = "parent"
#: results/ outputs the set needs (the release rule's inputs): a set without them is not released
REQUIRED = ("stats/numbers.json", "report/index.html", "walk_check/summary.json")


#: where an --allow-dirty release keeps what differs from its commit
DIFF_FILE, UNTRACKED_FILE = "git/diff.patch", "git/untracked.txt"


class DirtyTreeError(ValueError):
    """The source tree has uncommitted changes and the release was not given ``--allow-dirty``."""


def _git_out(*args: str, cwd: Path = SOURCE_DIR) -> str:
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=60,
                          check=True).stdout


def source_tree(exclude: Path | None = None) -> dict[str, Any]:
    """The source tree's state: ``{"sha", "dirty", "diff", "untracked", "excluded"}`` (``git diff HEAD`` and the
    untracked files' names; empty when clean; ``dirty`` None outside git). ``exclude``: a folder inside the
    repository left out of it, the set the release replaces (Snakemake removes the release's MANIFEST before the
    job runs, so that folder is never the code's state)."""
    state = git_state()
    tree: dict[str, Any] = {"sha": state["sha"], "dirty": state["dirty"], "diff": "", "untracked": [], "excluded": None}
    if state["dirty"] is None:
        return tree
    top = Path(_git_out("rev-parse", "--show-toplevel").strip())
    spec: list[str] = []
    if exclude is not None and Path(exclude).resolve().is_relative_to(top.resolve()):
        tree["excluded"] = Path(exclude).resolve().relative_to(top.resolve()).as_posix()
        spec = ["--", ".", f":(exclude){tree['excluded']}"]
    tree["dirty"] = bool(_git_out("status", "--porcelain", *spec, cwd=top).strip())
    if tree["dirty"]:
        tree["diff"] = _git_out("diff", "HEAD", *spec, cwd=top)
        tree["untracked"] = _git_out("ls-files", "--others", "--exclude-standard", *spec, cwd=top).splitlines()
    return tree


def check_tree(tree: dict[str, Any], allow_dirty: bool) -> None:
    """DirtyTreeError unless the tree is clean or ``allow_dirty``."""
    if tree["dirty"] and not allow_dirty:
        n = len(tree["diff"].split("\ndiff --git")) if tree["diff"] else 0
        raise DirtyTreeError(
            f"armswing release: the source tree at {tree['sha']} is dirty ({n} changed files in `git diff HEAD`, "
            f"{len(tree['untracked'])} untracked): commit first, or pass --allow-dirty to release anyway with the "
            f"diff written into the set ({DIFF_FILE}, {UNTRACKED_FILE})")


def _run_record(mode: str, seed: int, run_dir: Path, elapsed_s: str | None) -> dict[str, Any]:
    prov = json.loads((run_dir / "provenance.json").read_text())
    attempts = prov.get("attempts") or []
    wall_s = prov.get("wall_s_all_attempts")
    if wall_s is None and attempts:
        wall_s = sum(a["wall_s"] for a in attempts)
    if wall_s is None and (run_dir / "learning_curve.parquet").is_file():  # one attempt: the curve's clock
        import pyarrow.parquet as pq

        try:
            wall = pq.read_table(run_dir / "learning_curve.parquet", columns=["wall_s"]).column("wall_s").to_pylist()
            wall_s = max(wall) if wall else None
        except (OSError, KeyError, ValueError):
            wall_s = None
    record = {"run": f"{mode}/seed{seed}", "git_sha": prov.get("git_sha"), "git_dirty": prov.get("git_dirty"),
              "attempts": max(len(attempts), 1),
              "returned_attempt": (prov.get("returned_policy") or {}).get("attempt", 0),
              "trainer_wall_min": None if wall_s is None else round(wall_s / 60, 1),
              "init": (prov.get("init") or {}).get("from", "scratch"), "machine": prov.get("machine")}
    if len(prov.get("segments") or []) > 1:  # resumed on another machine or with other code
        record["segments"] = prov["segments"]
    if elapsed_s:  # Snakemake's benchmark of the train job
        record["elapsed_min"] = round(float(elapsed_s) / 60, 1)
    return record


def _copy(src: Path, dst: Path) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(src, dst)


def build_set(config_path: Path, results: Path, train_dir: Path, out: Path, max_mb: float,
              benchmarks: Path | None = None, tree: dict[str, Any] | None = None) -> dict[str, Any]:
    """Write the set into ``out`` (an empty folder); return its MANIFEST header. ``tree``: the source tree
    (:func:`source_tree`; a dirty one's diff goes into the set)."""
    tree = source_tree() if tree is None else tree
    config = load_config(config_path)
    missing = [str(results / rel) for rel in REQUIRED if not (results / rel).is_file()]
    pairs = runs(config)
    for mode, seed in pairs:
        missing += [str(train_dir / mode / f"seed{seed}" / name) for name in RUN_FILES
                    if not (train_dir / mode / f"seed{seed}" / name).is_file()]
    if missing:
        raise ValueError("--results-dir/--train-dir: a release needs a finished pipeline; missing " + ", ".join(missing))
    _copy(config_path, out / "config.yaml")
    elapsed = {row["job"]: row["s"] for row in read_benchmarks(benchmarks)}
    records = []
    for mode, seed in pairs:
        run_dir = train_dir / mode / f"seed{seed}"
        for name in RUN_FILES:
            _copy(run_dir / name, out / "train" / mode / f"seed{seed}" / name)
        records.append(_run_record(mode, seed, run_dir, elapsed.get(f"train/{mode}/seed{seed}")))
    if config["train"]["init"] == "shared_legs":  # the parents, runs of their own (their minutes count too)
        for seed in sorted({s for _, s in pairs}):
            parent = train_dir / "fixed" / f"seed{seed}" / PARENT_DIR
            absent = [str(parent / name) for name in RUN_FILES if not (parent / name).is_file()]
            if absent:
                raise ValueError("--train-dir: train.init shared_legs needs each seed's parent; missing " + ", ".join(absent))
            for name in RUN_FILES:
                _copy(parent / name, out / "train" / "fixed" / f"seed{seed}" / PARENT_DIR / name)
            record = _run_record("fixed", seed, parent, elapsed.get(f"train/fixed/seed{seed}.parent"))
            records.append({**record, "run": f"fixed/seed{seed}/{PARENT_DIR}"})
    for folder, pattern in ALWAYS:
        for src in sorted((results / folder).glob(pattern)):
            if src.is_file():
                _copy(src, out / folder / src.name)
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    evals = sorted((results / "eval").glob("*/seed*/*.parquet"))
    eval_size = sum(p.stat().st_size for p in evals)
    cap = max_mb * 1e6
    if size > cap:
        raise ValueError(f"release_max_mb: the set without its evaluation Parquets is {size / 1e6:.1f} MB, "
                         f"over the cap of {max_mb} MB")
    ship_evals = bool(evals) and size + eval_size <= cap
    if ship_evals:
        for src in evals:
            _copy(src, out / src.relative_to(results))
        size += eval_size
    if tree["dirty"]:
        (out / DIFF_FILE).parent.mkdir(parents=True, exist_ok=True)
        (out / DIFF_FILE).write_text(tree["diff"])
        (out / UNTRACKED_FILE).write_text("".join(f"{name}\n" for name in tree["untracked"]))
    shas = sorted({str(r["git_sha"]) + (" (dirty)" if r["git_dirty"] else "") for r in records})
    configured = len(runs({**config, "seeds_by_mode": {}}))
    return {
        "set": "full" if len(pairs) == configured and not config["seeds_by_mode"] else
               f"partial ({len(pairs)} runs: {', '.join(r['run'] for r in records)})",
        "training_git_sha": ", ".join(shas),
        "release_git_sha": f"{tree['sha']}{' (dirty)' if tree['dirty'] else ''}",
        "release_tree": ({"clean": False, "allowed": "--allow-dirty", "diff": DIFF_FILE, "untracked": UNTRACKED_FILE,
                          "untracked_files": len(tree["untracked"])} if tree["dirty"] else {"clean": tree["dirty"] is False})
                         | ({"excluded": tree["excluded"]} if tree.get("excluded") else {}),
        "config_hash": sha256(out / "config.yaml")[:12],
        "released_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
        "release_machine": machine(),
        "runs": records,
        "evaluation_parquets": (f"shipped ({len(evals)} files, {eval_size / 1e6:.1f} MB)" if ship_evals
                                else f"not shipped ({len(evals)} files, {eval_size / 1e6:.1f} MB over the cap)"),
        "size_mb": round(size / 1e6, 2),
    }


def write_manifest(out: Path, header: dict[str, Any]) -> Path:
    lines = ["# armswing released result set (src/armswing/release.py). Header: key: JSON value;",
             "# then <sha256>  <path> for every file of the set."]
    lines += [f"{key}: {json.dumps(value)}" for key, value in header.items()]
    lines.append("")
    files = sorted(p for p in out.rglob("*") if p.is_file() and p.name != "MANIFEST")
    lines += [f"{sha256(p)}  {p.relative_to(out).as_posix()}" for p in files]
    path = out / "MANIFEST"
    path.write_text("\n".join(lines) + "\n")
    return path


def release(config_path: Path, results: Path, train_dir: Path, out: Path, max_mb: float,
            benchmarks: Path | None = None, allow_dirty: bool = False, tree: dict[str, Any] | None = None) -> Path:
    """Build the set beside ``out`` and swap it in; return the MANIFEST's path. A dirty source tree
    (``tree``, default :func:`source_tree`) raises DirtyTreeError unless ``allow_dirty``."""
    tree = source_tree(exclude=Path(out)) if tree is None else tree
    check_tree(tree, allow_dirty)
    out = Path(out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.new."))
    old = out.parent / f".{out.name}.old"
    try:
        header = build_set(Path(config_path), Path(results), Path(train_dir), tmp, max_mb, benchmarks, tree)
        write_manifest(tmp, header)
        if old.exists():
            shutil.rmtree(old)
        if out.exists():
            out.rename(old)
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    shutil.rmtree(old, ignore_errors=True)
    return out / "MANIFEST"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="armswing release", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True, type=Path, help="the resolved config the runs used")
    parser.add_argument("--results-dir", required=True, type=Path)
    parser.add_argument("--train-dir", required=True, type=Path)
    parser.add_argument("--out-dir", required=True, type=Path)
    parser.add_argument("--max-mb", type=float, default=None, help="size cap (default: config release_max_mb)")
    parser.add_argument("--benchmarks-dir", type=Path, default=None, help="Snakemake benchmark TSVs (train jobs' times)")
    parser.add_argument("--allow-dirty", action="store_true",
                        help=f"release from a dirty source tree, writing its diff into the set ({DIFF_FILE})")
    args = parser.parse_args(argv)
    max_mb = args.max_mb if args.max_mb is not None else load_config(args.config)["release_max_mb"]
    try:
        manifest = release(args.config, args.results_dir, args.train_dir, args.out_dir, max_mb, args.benchmarks_dir,
                           allow_dirty=args.allow_dirty)
    except DirtyTreeError as exc:
        print(exc, file=sys.stderr)
        return 2
    header, files = read_manifest(manifest)
    print(f"armswing release: wrote {manifest.parent} ({len(files)} files, {header['size_mb']} MB, "
          f"{header['set']}; evaluation Parquets {header['evaluation_parquets']})", file=sys.stderr)
    if header["release_tree"].get("allowed"):
        print(f"armswing release: released from a dirty tree (--allow-dirty): its diff is in {manifest.parent / DIFF_FILE}, "
              f"its untracked files in {manifest.parent / UNTRACKED_FILE}", file=sys.stderr)
    return 0
