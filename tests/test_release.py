"""The released result set (armswing.release, D-pipeline-6): what it copies, its MANIFEST, the size cap,
and that a failed release leaves the previous set as it was."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from armswing.config import validate_config
from armswing.release import DirtyTreeError, read_manifest, release, sha256
from armswing.report.comparison import compare_tables

#: a clean source tree, as armswing.release.source_tree reports one (the tests run in any checkout)
CLEAN = {"sha": "c1ea4", "dirty": False, "diff": "", "untracked": []}


def fake_results(root: Path, runs: dict[str, list[int]], eval_bytes: int = 100) -> tuple[Path, Path]:
    """A finished-looking results/ for ``runs`` ({mode: seeds}) and its resolved config."""
    # from scratch whatever the default's train.init (the shared-legs test below sets it and adds the parent)
    config = validate_config({"modes": list(runs), "seeds_by_mode": runs, "terrain_seeds": [0],
                              "train": {"init": "scratch"}})
    cfg = root / "config" / "abc.yaml"
    cfg.parent.mkdir(parents=True)
    cfg.write_text(yaml.safe_dump(config))
    for mode, seeds in runs.items():
        for seed in seeds:
            run = root / "train" / mode / f"seed{seed}"
            run.mkdir(parents=True)
            (run / "policy.pt").write_bytes(b"policy")
            (run / "learning_curve.parquet").write_bytes(b"curve")
            prov = {"git_sha": "f00d", "git_dirty": False, "wall_s_all_attempts": 600.0,
                    "attempts": [{"wall_s": 300.0}, {"wall_s": 300.0}], "returned_policy": {"attempt": 1}}
            (run / "provenance.json").write_text(json.dumps(prov))
            for terrain in ("flat", "rough0"):
                ev = root / "eval" / mode / f"seed{seed}" / f"{terrain}.parquet"
                ev.parent.mkdir(parents=True, exist_ok=True)
                ev.write_bytes(b"e" * eval_bytes)
    for rel in ("stats/numbers.json", "stats/table7.csv", "report/index.html", "walk_check/summary.json",
                "metrics/gait_metrics.parquet", "figures/fig3.png", "figures/fig3.pdf"):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(rel)
    return root, cfg


def test_release_copies_the_set_and_writes_a_manifest_of_every_file(tmp_path):
    results, cfg = fake_results(tmp_path / "results", {"normal": [4], "fixed": [2]})
    bench = tmp_path / "benchmarks" / "train" / "normal"
    bench.mkdir(parents=True)
    (bench / "seed4.tsv").write_text("s\th:m:s\tmax_rss\n600.0\t0:10:00\t1.0\n")
    manifest = release(cfg, results, results / "train", tmp_path / "paper" / "results", max_mb=1,
                       benchmarks=tmp_path / "benchmarks", tree=CLEAN)
    out = manifest.parent
    header, files = read_manifest(manifest)
    assert set(files) == {p.relative_to(out).as_posix() for p in out.rglob("*") if p.name != "MANIFEST" and p.is_file()}
    assert all(sha256(out / rel) == digest for rel, digest in files.items())
    assert {"config.yaml", "train/normal/seed4/policy.pt", "train/fixed/seed2/provenance.json",
            "eval/fixed/seed2/rough0.parquet", "report/index.html", "figures/fig3.png"} <= set(files)
    assert "figures/fig3.pdf" not in files  # PNG only
    assert header["set"] == "partial (2 runs: normal/seed4, fixed/seed2)"
    assert header["training_git_sha"] == "f00d"
    assert header["config_hash"] == sha256(cfg)[:12]
    assert header["runs"][0]["trainer_wall_min"] == 10.0 and header["runs"][0]["attempts"] == 2
    assert header["runs"][0]["elapsed_min"] == 10.0 and "elapsed_min" not in header["runs"][1]
    assert header["evaluation_parquets"].startswith("shipped (4 files")


def test_evaluation_parquets_ship_only_within_the_cap(tmp_path):
    results, cfg = fake_results(tmp_path / "results", {"normal": [0]}, eval_bytes=600_000)
    manifest = release(cfg, results, results / "train", tmp_path / "out", max_mb=1, tree=CLEAN)
    header, files = read_manifest(manifest)
    assert not any(rel.startswith("eval/") for rel in files)
    assert header["evaluation_parquets"].startswith("not shipped (2 files, 1.2 MB")


def test_a_failed_release_names_what_is_missing_and_keeps_the_previous_set(tmp_path):
    results, cfg = fake_results(tmp_path / "results", {"normal": [0]})
    out = tmp_path / "out"
    release(cfg, results, results / "train", out, max_mb=1, tree=CLEAN)
    before = (out / "MANIFEST").read_text()
    (results / "report" / "index.html").unlink()
    with pytest.raises(ValueError, match="report/index.html"):
        release(cfg, results, results / "train", out, max_mb=1, tree=CLEAN)
    assert (out / "MANIFEST").read_text() == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".out")] == []


def test_compare_tables_names_the_rows_that_differ(tmp_path):
    ours, shipped = tmp_path / "ours", tmp_path / "shipped"
    for d, vy in ((ours, "1.5"), (shipped, "1.6")):
        d.mkdir()
        (d / "table7.csv").write_text(f"mode,V_y\nnormal,{vy}\nfixed,1.2\n")
        (d / "table6.csv").write_text("mode,q0\nnormal,3\n")
    result = {c["table"]: c for c in compare_tables(ours, shipped)}
    assert result["table6.csv"]["equal"] is True
    assert result["table7.csv"]["equal"] is False and result["table7.csv"]["differs"] == ["normal"]
    assert result["table8.csv"]["equal"] is None


def test_a_dirty_tree_is_refused_naming_allow_dirty(tmp_path):
    results, cfg = fake_results(tmp_path / "results", {"normal": [0]})
    dirty = {"sha": "d1e7", "dirty": True, "diff": "diff --git a/x b/x\n-1\n+2\n", "untracked": ["new.py"]}
    with pytest.raises(DirtyTreeError, match="--allow-dirty"):
        release(cfg, results, results / "train", tmp_path / "out", max_mb=1, tree=dirty)
    assert not (tmp_path / "out").exists()


def test_allow_dirty_writes_the_diff_into_the_set_and_says_so_in_the_manifest(tmp_path):
    results, cfg = fake_results(tmp_path / "results", {"normal": [0]})
    dirty = {"sha": "d1e7", "dirty": True, "diff": "diff --git a/x b/x\n-1\n+2\n", "untracked": ["new.py", "b.txt"]}
    manifest = release(cfg, results, results / "train", tmp_path / "out", max_mb=1, allow_dirty=True, tree=dirty)
    header, files = read_manifest(manifest)
    assert header["release_git_sha"] == "d1e7 (dirty)"
    assert header["release_tree"] == {"clean": False, "allowed": "--allow-dirty", "diff": "git/diff.patch",
                                      "untracked": "git/untracked.txt", "untracked_files": 2}
    assert (manifest.parent / "git/diff.patch").read_text() == dirty["diff"]
    assert (manifest.parent / "git/untracked.txt").read_text() == "new.py\nb.txt\n"
    assert {"git/diff.patch", "git/untracked.txt"} <= set(files)
    clean = read_manifest(release(cfg, results, results / "train", tmp_path / "clean", max_mb=1, tree=CLEAN))[0]
    assert clean["release_tree"] == {"clean": True} and clean["release_git_sha"] == "c1ea4"


def test_the_release_rule_allows_a_dirty_tree_only_outside_the_repository(tmp_path):
    import subprocess
    import sys

    snakemake = str(Path(sys.executable).with_name("snakemake"))
    repo = Path(__file__).resolve().parents[1]

    def release_command(*config):
        proc = subprocess.run([snakemake, "-s", str(repo / "Snakefile"), "--directory", str(tmp_path), "release",
                               "--dry-run", "--printshellcmds", "--forcerun", "release", "--config", *config],
                              capture_output=True, text=True, check=True)
        (line,) = [x for x in (proc.stdout + proc.stderr).splitlines() if "armswing release --config" in x]
        return line

    assert "--allow-dirty" in release_command(f"release_dir={tmp_path / 'scratch'}")  # CI's smoke release
    assert "--allow-dirty" not in release_command("release_dir=paper/results")  # the repository's shipped set


def test_a_shared_legs_set_ships_each_seeds_parent_as_a_run_of_its_own(tmp_path):
    """train.init shared_legs (D-walk-33): train/fixed/seed{s}/parent/ is released and counted in the MANIFEST's runs;
    a set without it is refused, naming the missing file."""
    results, cfg = fake_results(tmp_path / "results", {"normal": [1], "fixed": [1]})
    config = yaml.safe_load(cfg.read_text())
    config["train"]["init"] = "shared_legs"
    cfg.write_text(yaml.safe_dump(config))
    with pytest.raises(ValueError, match="needs each seed's parent; missing .*fixed/seed1/parent/policy.pt"):
        release(cfg, results, results / "train", tmp_path / "refused", max_mb=1, tree=CLEAN)
    parent = results / "train" / "fixed" / "seed1" / "parent"
    parent.mkdir()
    for name in ("policy.pt", "learning_curve.parquet"):
        (parent / name).write_bytes(b"parent")
    (parent / "provenance.json").write_text(json.dumps({"git_sha": "f00d", "git_dirty": False, "wall_s_all_attempts": 1800.0}))
    manifest = release(cfg, results, results / "train", tmp_path / "out", max_mb=1, tree=CLEAN)
    header, files = read_manifest(manifest)
    assert "train/fixed/seed1/parent/policy.pt" in files
    by_run = {r["run"]: r for r in header["runs"]}
    assert by_run["fixed/seed1/parent"]["trainer_wall_min"] == 30.0 and len(by_run) == 3
