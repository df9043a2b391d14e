"""The Snakemake workflow as users run it: what a dry run plans, what reruns after a change, and
that a bad config stops everything before any job with a message naming the key.

Every Snakemake call runs with ``--directory`` in a temporary folder, so nothing is written into
the repository's results/. The rerun tests work on a copy of the workflow whose outputs are empty
files created in dependency order and registered with ``snakemake --touch``; no stage CLI runs.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
STAGE_ORDER = ["train_parent", "train", "evaluate", "stability", "protocol_evaluate", "protocol_relief",
               "stability_gather", "protocol", "arm_ablation", "arm_ablation_gather", "walk_check", "clips", "metrics",
               "stats", "figures", "report"]
#: files of the repository that rules declare as inputs (the code of the cheap stages, paper data)
DECLARED_SOURCES = [
    "src/armswing/analysis/metrics.py",
    "src/armswing/analysis/stats.py",
    "src/armswing/analysis/inference.py",
    "src/armswing/analysis/claims.py",
    "src/armswing/analysis/stability_table.py",
    "src/armswing/figures/paper_figures.py",
    "src/armswing/figures/stability_figures.py",
    "src/armswing/report/build.py",
    "src/armswing/analysis/walk_check.py",
    "src/armswing/analysis/protocol.py",
    "src/armswing/analysis/arm_ablation.py",
    "src/armswing/arm_laws.py",
    "paper/reported.yaml",
]
#: 15 runs; each evaluated on flat + 5 rough terrains and measured on 6 stability measures (issues 24 and 39); the
#: 10 from-scratch swinging policies of paper/baselines/scratch through the flat evaluation and the relief ladder (issue 38);
#: walk-check and the gait clips feed the report (issue 40); the 5 fixed runs' legs drive the arm ablation (issue 38)
SCRATCH_RUN = {"train": 15, "evaluate": 90, "stability": 90, "stability_gather": 1, "walk_check": 1, "clips": 1,
               "metrics": 1, "stats": 1, "figures": 1, "report": 1, "all": 1, "protocol_evaluate": 10,
               "protocol_relief": 10, "protocol": 1, "arm_ablation": 5, "arm_ablation_gather": 1}
#: the default's train.init (D-walk-33): under shared_legs one from-scratch parent per seed comes before the 15 runs
SHARED_LEGS = yaml.safe_load((REPO / "config.yaml").read_text())["train"]["init"] == "shared_legs"
FULL_RUN = {**SCRATCH_RUN, **({"train_parent": 5} if SHARED_LEGS else {})}
#: the legs the arm ablation drives: the parent under shared legs, else the fixed run
ABLATION_LEGS = "results/train/fixed/seed1/parent/policy.pt" if SHARED_LEGS else "results/train/fixed/seed1/policy.pt"
STABILITY_FILES = ["relief_ladder", "flat_60s", "step_tolerance", "push_tolerance"]


def snakemake(*args: str, snakefile_dir: Path = REPO, workdir: Path, check: bool = True) -> subprocess.CompletedProcess:
    """Run Snakemake on the Snakefile in `snakefile_dir` with `workdir` as its working directory."""
    cmd = [SNAKEMAKE, "--snakefile", str(snakefile_dir / "Snakefile"), "--directory", str(workdir), *args]
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.run(cmd, cwd=snakefile_dir, capture_output=True, text=True, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def job_counts(output: str) -> dict[str, int]:
    """Parse the first 'Job stats' table of Snakemake's output into {rule: count} (without 'total')."""
    if "Nothing to be done" in output:
        return {}
    block = output.split("Job stats:", 1)[1]
    counts: dict[str, int] = {}
    for line in block.splitlines()[3:]:
        match = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if not match:
            break
        if match[1] != "total":
            counts[match[1]] = int(match[2])
    return counts


def planned(*args: str, **kwargs) -> dict[str, int]:
    proc = snakemake("--dry-run", "--quiet", "rules", *args, **kwargs)
    return job_counts(proc.stdout + proc.stderr)


# ---------------------------------------------------------------------------- plans of the real workflow


def test_declared_source_files_exist():
    missing = [path for path in DECLARED_SOURCES if not (REPO / path).is_file()]
    assert missing == []


def test_default_config_plans_every_output_of_the_paper(tmp_path):
    assert planned(workdir=tmp_path) == FULL_RUN


@pytest.fixture(scope="module")
def smoke_plan(tmp_path_factory):
    """One dry run of the smoke config with its shell commands: (working directory, Snakemake's output)."""
    workdir = tmp_path_factory.mktemp("smoke_plan")
    proc = snakemake("--dry-run", "--printshellcmds", "--configfile", str(REPO / "workflow/configs/smoke.yaml"),
                     workdir=workdir)
    return workdir, proc.stdout + proc.stderr


@pytest.mark.xdist_group("smoke_plan")
def test_smoke_config_plans_three_modes_two_seeds_two_terrain_seeds(smoke_plan):
    # 3 modes x 2 seeds trainings; each evaluated on flat + rough0 + rough1 and on the 4 stability measures
    assert job_counts(smoke_plan[1]) == {**FULL_RUN, "train": 6, "evaluate": 18, "stability": 36,
                                         "protocol_evaluate": 4, "protocol_relief": 4, "arm_ablation": 2,
                                         **({"train_parent": 2} if SHARED_LEGS else {})}


@pytest.mark.xdist_group("smoke_plan")
def test_smoke_config_plans_the_stability_rules_and_their_outputs(smoke_plan):
    out = smoke_plan[1]
    for measure in STABILITY_FILES:
        assert f"results/stability/{measure}.parquet" in out
        assert ("armswing stability --config results/config/" in out
                and f"--mode fixed --measure {measure} --out results/stability/fixed/seed1/{measure}.parquet" in out)
    assert "armswing stability-gather --inputs" in out
    assert "--stability-dir results/stability" in out  # the stats rule reads the gathered files


@pytest.mark.xdist_group("smoke_plan")
def test_smoke_config_plans_the_arm_ablation_on_the_fixed_runs(smoke_plan):
    out = smoke_plan[1]
    assert ("armswing arm-ablation --config results/config/" in out
            and f"--policy {ABLATION_LEGS} --out-dir results/arm_ablation/seed1" in out)
    assert "armswing arm-ablation-gather --inputs" in out
    assert "--arm-ablation-dir results/arm_ablation" in out  # the report reads summary.csv


def test_slurm_profile_plans_the_paper_run_without_a_cluster(tmp_path):
    counts = planned(
        "--profile", str(REPO / "workflow/profiles/slurm"),
        "--configfile", str(REPO / "workflow/configs/paper.yaml"),
        workdir=tmp_path,
    )
    assert counts == SCRATCH_RUN  # paper.yaml: train.init scratch


def test_shipped_policies_plan_no_training_and_evaluate_exactly_the_shipped_runs(tmp_path):
    release = tmp_path / "release"
    runs = [("normal", 4, ""), ("fixed", 2, "")] + ([("fixed", 2, "parent")] if SHARED_LEGS else [])
    for mode, seed, sub in runs:
        run = release / "train" / mode / f"seed{seed}" / sub
        run.mkdir(parents=True, exist_ok=True)
        for name in ("policy.pt", "learning_curve.parquet", "provenance.json"):
            (run / name).write_bytes(b"")
    work = tmp_path / "work"
    work.mkdir()
    proc = snakemake("--dry-run", "--printshellcmds", "--config", "policies=shipped", f"release_dir={release}",
                     workdir=work)
    # 2 shipped runs x (flat + 5 rough) and x 6 stability measures, normal 4's from-scratch twin; nothing trains
    assert job_counts(proc.stdout + proc.stderr) == {"evaluate": 12, "stability": 12, "stability_gather": 1,
                                                     "walk_check": 1, "clips": 1, "metrics": 1, "stats": 1,
                                                     "figures": 1, "report": 1, "all": 1,
                                                     "protocol_evaluate": 1, "protocol_relief": 1, "protocol": 1,
                                                     "arm_ablation": 1, "arm_ablation_gather": 1}
    assert f"--policy {release}/train/normal/seed4/policy.pt" in proc.stdout + proc.stderr


def test_shipped_policies_without_a_released_set_stop_with_the_allowed_values(tmp_path):
    proc = snakemake("--dry-run", "--config", "policies=shipped", f"release_dir={tmp_path / 'none'}",
                     workdir=tmp_path, check=False)
    assert proc.returncode != 0
    assert "holds no policy of the configured runs" in proc.stdout + proc.stderr
    assert "allowed: policies=trained" in proc.stdout + proc.stderr


def test_release_plans_the_whole_pipeline_and_walk_check_first(tmp_path):
    # the target first: --quiet and --config take every argument after them
    proc = snakemake("release", "--dry-run", "--quiet", "rules", "--config", f"release_dir={tmp_path / 'rel'}",
                     workdir=tmp_path)
    counts = job_counts(proc.stdout + proc.stderr)
    assert counts == {**{k: v for k, v in FULL_RUN.items() if k != "all"}, "release": 1}


def test_training_jobs_call_the_train_cli_with_a_checkpoint_dir_outside_the_outputs(tmp_path):
    proc = snakemake("--dry-run", "--printshellcmds", "results/train/normal/seed3/policy.pt", workdir=tmp_path)
    lines = (proc.stdout + proc.stderr).splitlines()
    (command,) = [line.removeprefix("Shell command: ") for line in lines if "armswing train" in line
                  and "--mode normal" in line]
    parent = r" --parent results/train/fixed/seed3/parent/policy\.pt" if SHARED_LEGS else ""
    assert re.fullmatch(
        r"armswing train --config results/config/[0-9a-f]{12}\.yaml --mode normal --seed 3"
        r" --out results/train/normal/seed3 --checkpoint-dir results/checkpoints/normal/seed3/[0-9a-f]{12}"
        + parent + r" > logs/train/normal/seed3\.log 2>&1",
        command,
    ), command


@pytest.mark.xdist_group("smoke_plan")
def test_resolved_config_holds_the_merged_config(smoke_plan):

    (resolved,) = (smoke_plan[0] / "results/config").glob("*.yaml")
    config = yaml.safe_load(resolved.read_text())
    assert config["seeds"] == [0, 1]  # from smoke.yaml
    assert config["es"]["population_size"] == 4  # from smoke.yaml
    top = yaml.safe_load((REPO / "config.yaml").read_text())
    assert "sigma_init" not in yaml.safe_load((REPO / "workflow/configs/smoke.yaml").read_text())["es"]
    assert config["es"]["sigma_init"] == top["es"]["sigma_init"]  # from config.yaml, merged under smoke.yaml


# ---------------------------------------------------------------------------- what reruns after a change


@pytest.fixture(scope="module")
def finished_workflow(tmp_path_factory):
    """A copy of the workflow whose every default output exists and is recorded as up to date."""
    root = tmp_path_factory.mktemp("workflow")
    for name in ["Snakefile", "config.yaml", "workflow"]:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, root / name, symlinks=True)
        else:
            shutil.copy(src, root / name)
    shutil.copytree(REPO / "src/armswing/schemas", root / "src/armswing/schemas")
    shutil.copytree(REPO / "paper/baselines", root / "paper/baselines")  # the protocol rule's from-scratch policies
    for path in DECLARED_SOURCES + ["src/armswing/report/templates/index.html.j2"]:
        target = root / path
        target.parent.mkdir(parents=True, exist_ok=True)
        if (REPO / path).is_file():
            shutil.copy(REPO / path, target)
        else:
            target.write_text(f"placeholder for {path}\n")
    # --touch on missing outputs records every job's metadata (params, code, input checksums) ...
    snakemake("--cores", "1", "--touch", snakefile_dir=root, workdir=root)
    # ... then every output is created in dependency order, and registered once more
    summary = snakemake("--summary", snakefile_dir=root, workdir=root).stdout
    rows = [line.split("\t") for line in summary.splitlines()[1:] if "\t" in line]
    start = time.time() - 3600
    for rank, stage in enumerate(STAGE_ORDER):
        for output, _date, rule, *_ in rows:
            if rule == stage:
                path = root / output
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text("")
                os.utime(path, (start + 60 * rank, start + 60 * rank))
    snakemake("--cores", "1", "--touch", snakefile_dir=root, workdir=root)
    return root


def plan_after(root: Path, *args: str) -> dict[str, int]:
    return planned(*args, snakefile_dir=root, workdir=root)


def edited(path: Path):
    """Context manager: append a comment to `path`, restore the original content afterwards."""

    class _Edit:
        def __enter__(self):
            self.text = path.read_text()
            path.write_text(self.text + "\n# edited by a test\n")

        def __exit__(self, *exc):
            path.write_text(self.text)

    return _Edit()


@pytest.mark.xdist_group("finished_workflow")
def test_finished_workflow_plans_nothing(finished_workflow):
    assert plan_after(finished_workflow) == {}


@pytest.mark.xdist_group("finished_workflow")
def test_editing_the_report_template_reruns_only_the_report(finished_workflow):
    with edited(finished_workflow / "src/armswing/report/templates/index.html.j2"):
        assert plan_after(finished_workflow) == {"report": 1, "all": 1}
    assert plan_after(finished_workflow) == {}


@pytest.mark.xdist_group("finished_workflow")
def test_editing_the_figure_code_reruns_only_figures_and_report(finished_workflow):
    with edited(finished_workflow / "src/armswing/figures/paper_figures.py"):
        assert plan_after(finished_workflow) == {"figures": 1, "report": 1, "all": 1}


@pytest.mark.xdist_group("finished_workflow")
def test_changing_a_stats_key_reruns_only_stats_figures_report(finished_workflow, tmp_path):
    override = tmp_path / "override.yaml"
    override.write_text("stats:\n  alpha: 0.01\n")
    assert plan_after(finished_workflow, "--configfile", str(override)) == {
        "stats": 1, "figures": 1, "report": 1, "all": 1,
    }


@pytest.mark.xdist_group("finished_workflow")
def test_changing_a_reward_weight_reruns_training_and_everything_downstream(finished_workflow, tmp_path):
    override = tmp_path / "override.yaml"
    override.write_text("env:\n  forward_reward_weight: 3.0\n")
    assert plan_after(finished_workflow, "--configfile", str(override)) == FULL_RUN


@pytest.mark.xdist_group("finished_workflow")
def test_restating_default_values_in_another_order_reruns_nothing(finished_workflow, tmp_path):
    override = tmp_path / "override.yaml"
    override.write_text("env:\n  terrain_resolution_m: 0.05\n  forward_reward_weight: 2.0\nstats:\n  alpha: 0.05\n")
    assert plan_after(finished_workflow, "--configfile", str(override)) == {}


@pytest.mark.xdist_group("finished_workflow")
def test_forcerun_one_rule_reruns_it_and_its_dependents(finished_workflow):
    assert plan_after(finished_workflow, "--forcerun", "metrics") == {
        "metrics": 1, "stats": 1, "figures": 1, "report": 1, "all": 1,
    }


@pytest.mark.xdist_group("finished_workflow")
def test_changing_a_stability_key_reruns_only_stability_and_after(finished_workflow, tmp_path):
    override = tmp_path / "override.yaml"
    override.write_text("stability:\n  survive_s: 4.0\n")
    assert plan_after(finished_workflow, "--configfile", str(override)) == {
        "stability": 90, "stability_gather": 1, "stats": 1, "figures": 1, "report": 1, "all": 1,
        "protocol_relief": 10, "protocol": 1, "arm_ablation": 5, "arm_ablation_gather": 1,
        "clips": 1,  # the relief clip's level comes from the ladder
    }


# ---------------------------------------------------------------------------- bad configs


BAD_CONFIGS = [
    ("modes: [normal, sideways]\n", "modes", "sideways"),
    ("seeds: [0, -1]\n", "seeds", "-1"),
    ("agent:\n  netwrok: lstm\n", "agent", "netwrok"),
    ("train:\n  generations: ten\n", "generations", "ten"),
    ("stats:\n  pairwise_correction: sidak\n", "pairwise_correction", "sidak"),
    ("evaluate:\n  relief_ladder_m: [0.01, -0.02]\n", "relief_ladder_m", "-0.02"),
    ("stability:\n  push_directions: [lateral, upward]\n", "push_directions", "upward"),
    ("arm_ablation:\n  gains: [0.25, -0.5]\n", "gains", "-0.5"),
]


def merged_over_the_defaults(text: str) -> dict:
    """config.yaml, then workflow/analysis.yaml, then `text`, merged as Snakemake merges --configfile."""
    from snakemake.utils import update_config

    config: dict = {}
    for layer in [(REPO / "config.yaml").read_text(), (REPO / "workflow/analysis.yaml").read_text(), text]:
        update_config(config, yaml.safe_load(layer))
    return config


@pytest.mark.parametrize(("text", "key", "value"), BAD_CONFIGS, ids=[b[1] for b in BAD_CONFIGS])
def test_the_workflow_schema_rejects_a_bad_config_naming_the_key(text, key, value):
    """The schema the Snakefile validates with (workflow/rules/common.smk), on the merged config."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    with pytest.raises(WorkflowError) as excinfo:
        validate(merged_over_the_defaults(text), schema=str(REPO / "workflow/schemas/config.schema.yaml"))
    message = str(excinfo.value)
    assert "Error validating config file" in message
    assert key in message and value in message


def test_snakemake_rejects_a_bad_config_naming_the_key_and_leaves_nothing_behind(tmp_path):
    text, key, value = BAD_CONFIGS[0]
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    workdir = tmp_path / "work"
    workdir.mkdir()
    proc = snakemake("--dry-run", "--configfile", str(bad), workdir=workdir, check=False)
    message = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "Error validating config file" in message
    assert key in message and value in message
    assert not (workdir / "results").exists()


def test_shared_legs_trains_the_fixed_parent_and_continues_every_mode_from_it(tmp_path):
    """train.init shared_legs (D-walk-33): one parent job per seed, keyed as the from-scratch fixed run, and
    three continuations that take its policy as an input; init scratch plans no parent."""
    legs = tmp_path / "legs.yaml"
    legs.write_text("train:\n  init: shared_legs\n")
    targets = [f"results/train/{m}/seed2/policy.pt" for m in ("normal", "anti_normal", "fixed")]
    proc = snakemake("--dry-run", "--printshellcmds", *targets, "--configfile", str(legs), workdir=tmp_path)
    out = proc.stdout
    assert job_counts(out).get("train_parent") == 1 and job_counts(out).get("train") == 3
    assert out.count("--parent results/train/fixed/seed2/parent/policy.pt") == 3
    from_scratch = tmp_path / "scratch.yaml"
    from_scratch.write_text("train:\n  init: scratch\n")
    scratch = snakemake("--dry-run", "--printshellcmds", "results/train/fixed/seed2/policy.pt",
                        "--configfile", str(from_scratch), workdir=tmp_path).stdout
    parent_ckpt = [line for line in out.splitlines() if "--out results/train/fixed/seed2/parent" in line][0]
    scratch_ckpt = [line for line in scratch.splitlines() if "--out results/train/fixed/seed2 " in line][0]
    key = lambda line: line.split("--checkpoint-dir ")[1].split()[0]  # noqa: E731
    assert key(parent_ckpt) == key(scratch_ckpt)  # the parent is the from-scratch fixed run
    assert "train_parent" not in job_counts(scratch)
