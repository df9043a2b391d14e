"""Config validation, wildcard constraints, paths and the final-target helper.

The config (config.yaml and workflow/analysis.yaml, with any --configfile merged over them and any --config applied) is
validated against workflow/schemas/config.schema.yaml before any job is planned; missing keys are
filled from the schema's defaults. The resolved config is then written to
results/config/<content hash>.yaml (RESOLVED_CONFIG) and every stage CLI reads that file with
--config, so the CLIs see exactly what Snakemake sees, and a dry run with another config never
changes the file that a running workflow's jobs read. Its name changes with any key, so it must not
be a rerun trigger: rules pass it as `params: config_file=resolved_config`, a function of the
output, which Snakemake treats as derived and leaves out of the `params` trigger. Each rule lists
the config sections it uses as `params: sections=...`; those are its rerun trigger, so a changed
reward weight reruns training and everything after it, and a changed stats key only stats onward.
"""

import hashlib
import os
import shlex
import sys
import tempfile
from glob import glob

import yaml
from armswing.config import (
    TRAINING_SECTIONS,
    checkpoint_settings,
    continuation_config,
    scratch_config,
    runs,
    training_settings,
    without_default_levers,
    with_run_overrides,
)
from snakemake.utils import min_version, validate

min_version("9.0")


validate(config, schema="../schemas/config.schema.yaml")

# Shell jobs call `armswing` from the environment Snakemake itself runs in, so that
# `.venv/bin/snakemake` works without activating the venv first (Snakemake's own prefix kept).
shell.prefix(f'set -euo pipefail; export PATH={shlex.quote(os.path.dirname(sys.executable))}:"$PATH"; ')


#: the released result set (`snakemake release` writes it; `--config policies=shipped` evaluates its policies)
RELEASE_DIR = (config["release_dir"] if os.path.isabs(config["release_dir"])
               else os.path.join(workflow.basedir, config["release_dir"]))
SHIPPED_TRAIN_DIR = f"{RELEASE_DIR}/train"


def shipped_runs():
    """The configured (mode, seed) runs whose policy the released set ships (policies=shipped)."""
    shipped = [(mode, seed) for mode, seed in runs(config)
               if os.path.isfile(f"{SHIPPED_TRAIN_DIR}/{mode}/seed{seed}/policy.pt")]
    if not shipped:
        raise ValueError(f"policies=shipped: {SHIPPED_TRAIN_DIR} holds no policy of the configured runs "
                         f"(modes {config['modes']}, seeds {config['seeds']}); allowed: policies=trained")
    return shipped


if config["policies"] == "shipped":
    # evaluate exactly the shipped runs: every stage CLI then sees them as the config's runs
    _shipped = shipped_runs()
    config["modes"] = [m for m in config["modes"] if any(mode == m for mode, _ in _shipped)]
    config["seeds_by_mode"] = {m: [s for mode, s in _shipped if mode == m] for m in config["modes"]}

MODES = list(config["modes"])
SEEDS = list(config["seeds"])
#: every (mode, seed) run the pipeline trains (or, with policies=shipped, takes from the released set)
RUNS = runs(config)
#: evaluation terrains: flat plus one rough surface per terrain seed (roughK uses terrain_seeds[K])
TERRAINS = ["flat"] + [f"rough{k}" for k in range(len(config["terrain_seeds"]))]


#: issue 24's and 39's stability measures (armswing.analysis.stability.MEASURES)
STABILITY_MEASURES = ["relief_ladder", "flat_60s", "step_tolerance", "push_tolerance", "sensitivity", "fall_cause"]


wildcard_constraints:
    mode="|".join(MODES),
    measure="|".join(STABILITY_MEASURES),
    seed=r"\d+",
    terrain=r"flat|rough\d+",


RESULTS = "results"
TRAIN_DIR = f"{RESULTS}/train"
#: where evaluation, metrics and walk-check read the policies and learning curves (policies: trained | shipped)
POLICY_DIR = TRAIN_DIR if config["policies"] == "trained" else SHIPPED_TRAIN_DIR
CHECKPOINT_DIR = f"{RESULTS}/checkpoints"
EVAL_DIR = f"{RESULTS}/eval"
METRICS_DIR = f"{RESULTS}/metrics"
STATS_DIR = f"{RESULTS}/stats"
FIGURES_DIR = f"{RESULTS}/figures"
REPORT_DIR = f"{RESULTS}/report"
WALK_CHECK_DIR = f"{RESULTS}/walk_check"
TUNE_DIR = f"{RESULTS}/tune"
ABLATION_DIR = f"{RESULTS}/ablation"
STABILITY_DIR = f"{RESULTS}/stability"
ARM_ABLATION_DIR = f"{RESULTS}/arm_ablation"


def write_resolved_config(cfg, directory):
    """Write the validated config to `directory`/<sha256[:12]>.yaml once (atomically); return its path."""
    text = (
        "# Resolved armswing config written by the Snakefile (config.yaml + --configfile + --config,\n"
        "# defaults filled from the schema). Do not edit: edit config.yaml or pass --configfile.\n"
        + yaml.safe_dump(cfg, sort_keys=True)
    )
    path = os.path.join(directory, hashlib.sha256(text.encode()).hexdigest()[:12] + ".yaml")
    if not os.path.exists(path):
        os.makedirs(directory, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp.")
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    return path


RESOLVED_CONFIG = write_resolved_config(config, f"{RESULTS}/config")


def resolved_config(wildcards, output):
    """The resolved config file for `--config` (a derived param: not a rerun trigger, see above)."""
    return RESOLVED_CONFIG


def source(path):
    """A file of this repository (package code, templates, paper data) as a rule input.

    Resolved against the Snakefile's directory so `--directory elsewhere` still finds it.
    """
    return os.path.join(workflow.basedir, path)


def sources(pattern):
    """Every file matching `pattern` under the repository (sorted), e.g. the report templates."""
    return sorted(glob(source(pattern)))


def terrain_seed(terrain):
    """The terrain seed behind an evaluation terrain name: flat -> None, roughK -> terrain_seeds[K]."""
    if terrain == "flat":
        return None
    k = int(terrain.removeprefix("rough"))
    if not 0 <= k < len(config["terrain_seeds"]):
        raise ValueError(f"terrain {terrain!r}: allowed values are {TERRAINS}")
    return config["terrain_seeds"][k]


def canonical(value):
    """`value` with every mapping's keys sorted, recursively.

    Snakemake compares params by repr(), which follows dict order; the order of a merged config
    depends on which file set a key, so params must be canonical to rerun only on real changes.
    """
    if isinstance(value, dict):
        return {key: canonical(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [canonical(item) for item in value]
    return value


def sections(*keys):
    """The named config sections in canonical form: a rule's config rerun trigger (`params:`). A lever
    at its old value (armswing.config.LEVER_DEFAULTS) is left out, so adding it reruns nothing."""
    return canonical(without_default_levers({key: config[key] for key in keys}))


def selection_settings():
    """What the returned policy's choice reads (the train rule's second rerun trigger): the select
    section, and for select.method walk walk-check's criteria on debounced contacts
    (walk_check.robustness_start_states only adds walk-check's report, so it is left out)."""
    return {**sections("select"),
            "walk_check": {k: v for k, v in sections("walk_check")["walk_check"].items()
                           if k != "robustness_start_states"},
            "contact_debounce_s": config["metrics"]["contact_debounce_s"]}


#: where a run starts (train.init, D-walk-33): scratch, or shared_legs (fixed/seed{s}/parent/ from scratch, then
#: every mode of seed s continues from its policy)
SHARED_LEGS = config["train"]["init"] == "shared_legs"
if SHARED_LEGS:
    continuation_config(config)  # ValueError naming agent.network unless it is linear, before any job


def run_config(continuation):
    """The config a train job trains with: a continuation's (armswing.config.continuation_config) or a
    from-scratch run's, whose settings train.init never changes (a fixed parent is the from-scratch fixed run)."""
    return continuation_config(config) if continuation else scratch_config(config)


def train_sections(mode=None, continuation=False):
    """The config sections that determine a training run of `mode` (its rerun trigger):
    armswing.config.training_settings (fixed mode leaves out the arm-reward curriculum keys)."""
    return canonical(training_settings(run_config(continuation), mode))


def settings_digest(settings):
    """12 hex digits of the settings' content: a checkpoint folder per distinct training setting."""
    return hashlib.sha256(yaml.safe_dump(settings, sort_keys=True).encode()).hexdigest()[:12]


def checkpoint_digest(*keys, mode=None, chosen=None):
    """The checkpoint folder's key: the training sections (`chosen`, default the config's `keys`) as
    armswing.config.checkpoint_settings sees them for `mode` (no train.device; no train.generations
    when no schedule depends on it, so raising it extends finished runs instead of restarting them;
    no arm-reward curriculum for fixed mode)."""
    chosen = sections(*keys) if chosen is None else chosen
    settings = {**chosen, **checkpoint_settings(chosen, mode)}
    return settings_digest(canonical(settings))


def train_checkpoint_dir(wildcards, continuation=False):
    """The run's checkpoint folder, keyed by its settings; `armswing train --parent` adds a folder per parent."""
    mode = getattr(wildcards, "mode", "fixed")  # the parent rule has no mode wildcard
    chosen = canonical(without_default_levers({k: run_config(continuation)[k] for k in TRAINING_SECTIONS}))
    digest = checkpoint_digest(mode=mode, chosen=chosen)
    return f"{CHECKPOINT_DIR}/{mode}/seed{wildcards.seed}/{digest}"


def parent_dir(path, levels=1):
    """The directory `levels` above a file path (for params derived from inputs/outputs)."""
    for _ in range(levels):
        path = os.path.dirname(path)
    return path


def per_run(pattern, **wildcards):
    """`pattern` expanded over every run in RUNS (mode and seed zipped) and the product of `wildcards`."""
    return [path for mode, seed in RUNS for path in expand(pattern, mode=mode, seed=seed, **wildcards)]


def train_outputs():
    """The training outputs the default target needs: none with policies=shipped."""
    if config["policies"] == "shipped":
        return []
    return per_run(f"{TRAIN_DIR}/{{mode}}/seed{{seed}}/{{name}}",
                   name=["policy.pt", "learning_curve.parquet", "provenance.json"])


def eval_outputs():
    return per_run(f"{EVAL_DIR}/{{mode}}/seed{{seed}}/{{terrain}}.parquet", terrain=TERRAINS)


def policies():
    return per_run(f"{POLICY_DIR}/{{mode}}/seed{{seed}}/policy.pt")


def learning_curves():
    return per_run(f"{POLICY_DIR}/{{mode}}/seed{{seed}}/learning_curve.parquet")


METRICS_OUTPUTS = {
    name: f"{METRICS_DIR}/{name}.parquet"
    for name in ["gait_metrics", "gait_cycle", "phase_portraits", "learning_curves", "arm_swing", "reward_ranges"]
}
#: the gathered stability results, one Parquet per measure (rule stability_gather)
STABILITY_OUTPUTS = {measure: f"{STABILITY_DIR}/{measure}.parquet" for measure in STABILITY_MEASURES}
STATS_OUTPUTS = {
    "table6": f"{STATS_DIR}/table6.csv",
    "table7": f"{STATS_DIR}/table7.csv",
    "table8": f"{STATS_DIR}/table8.csv",
    "tests": f"{STATS_DIR}/tests.csv",
    "table1": f"{STATS_DIR}/table1.csv",
    "arm_phase": f"{STATS_DIR}/arm_phase.csv",
    "numbers": f"{STATS_DIR}/numbers.json",
    "stability_table": f"{STATS_DIR}/stability.csv",
    "table8_ladder": f"{STATS_DIR}/table8_ladder.csv",
}
#: Figures 3 and 4 of the paper and the beyond-the-paper flat-vs-rough comparison
FIGURES_OUTPUTS = {
    f"{fig}_{ext}": f"{FIGURES_DIR}/{fig}.{ext}"
    for fig in ["fig3", "fig4", "fig_flat_vs_rough", "fig_stability_relief", "fig_fall_cause"]
    for ext in ["png", "pdf"]
}
REPORT_OUTPUT = f"{REPORT_DIR}/index.html"
#: the report's gait clips (rule clips, issue 40), beside the report and released with it
CLIPS_OUTPUTS = {"json": f"{REPORT_DIR}/clips.json",
                 **{f"{mode}_{kind}": f"{REPORT_DIR}/clip_{mode}_{kind}.webp" for mode in MODES for kind in ("flat", "relief")}}


#: the training protocol's effect (issue 38, D-walk-33; workflow/rules/protocol.smk)
PROTOCOL_DIR = f"{RESULTS}/protocol"
SCRATCH_POLICY_DIR = (config["protocol"]["scratch_dir"] if os.path.isabs(config["protocol"]["scratch_dir"])
                      else source(config["protocol"]["scratch_dir"]))


def protocol_runs():
    """The configured swinging runs whose from-scratch policy protocol.scratch_dir holds."""
    return [(m, s) for m, s in RUNS if m != "fixed" and os.path.isfile(f"{SCRATCH_POLICY_DIR}/{m}/seed{s}/policy.pt")]


def protocol_files(pattern):
    return [pattern.format(mode=m, seed=s) for m, s in protocol_runs()]


PROTOCOL_OUTPUTS = [f"{PROTOCOL_DIR}/comparison.csv", f"{PROTOCOL_DIR}/summary.csv"] if protocol_runs() else []


#: the arm ablation's per-parent measures (armswing.analysis.arm_ablation.MEASURES)
ARM_ABLATION_MEASURES = ["flat", "push_tolerance", "relief_ladder"]


def arm_ablation_parent(wildcards):
    """The legs the arm ablation drives for parent seed `wildcards.seed`: under train.init shared_legs the parent every
    mode continued from (fixed/seed{s}/parent/, D-walk-33), from scratch the fixed run's policy."""
    parts = [POLICY_DIR, "fixed", f"seed{wildcards.seed}", *(["parent"] if SHARED_LEGS else [])]
    return os.path.join(*parts, "policy.pt")


def arm_ablation_outputs():
    """The gathered arm ablation (one Parquet per measure and summary.csv); none without fixed runs."""
    if not any(mode == "fixed" for mode, _ in RUNS):
        return {}
    return {**{m: f"{ARM_ABLATION_DIR}/{m}.parquet" for m in ARM_ABLATION_MEASURES},
            "summary": f"{ARM_ABLATION_DIR}/summary.csv"}


def all_outputs():
    """Every output of the paper's reproduction: the default target of `snakemake`."""
    return [
        *train_outputs(),
        *eval_outputs(),
        *STABILITY_OUTPUTS.values(),
        *arm_ablation_outputs().values(),
        *METRICS_OUTPUTS.values(),
        *STATS_OUTPUTS.values(),
        *FIGURES_OUTPUTS.values(),
        *CLIPS_OUTPUTS.values(),
        REPORT_OUTPUT,
        *PROTOCOL_OUTPUTS,
    ]


def ablation_generations():
    """The ablation runs' generation cap (`armswing train --generations`): 0 means train.generations."""
    return config["ablation"]["generations"] or config["train"]["generations"]


def ablation_run_sections(algorithm):
    """The training sections one ablation run trains with: config's, with the `armswing train`
    overrides train_ablation passes (armswing.config.with_run_overrides; what its checkpoint stores)."""
    run = with_run_overrides(sections(*TRAINING_SECTIONS), algorithm=algorithm,
                             max_env_steps=config["ablation"]["env_steps"], generations=ablation_generations(),
                             late_episodes=False)
    return canonical(run)


def ablation_run_settings(wildcards):
    """An ablation run's rerun trigger: its mode and the settings its checkpoint must match
    (armswing.config.checkpoint_settings of the run's sections). So raising ablation.generations,
    like train.generations, extends finished runs, and editing ablation.seeds reruns no other seed."""
    return canonical({"mode": config["ablation"]["mode"],
                      **checkpoint_settings(ablation_run_sections(wildcards.algorithm), config["ablation"]["mode"])})


def ablation_checkpoint_dir(wildcards):
    digest = settings_digest(ablation_run_settings(wildcards))
    return f"{CHECKPOINT_DIR}/ablation/{wildcards.algorithm}/seed{wildcards.seed}/{digest}"


def release_inputs(wildcards):
    """The release rule's inputs: every output of the default target, and walk-check's verdicts."""
    if config["policies"] != "trained":
        raise ValueError("release: policies=shipped would re-release the shipped set; allowed: policies=trained")
    return {
        "outputs": all_outputs(),
        "policies": policies(),
        "walk_check_table": f"{WALK_CHECK_DIR}/walk_check.csv",
        "walk_check_summary": f"{WALK_CHECK_DIR}/summary.json",
    }


def release_allow_dirty():
    """' --allow-dirty' when RELEASE_DIR lies outside the repository, else ''."""
    repo = os.path.realpath(workflow.basedir)
    inside = os.path.commonpath([repo, os.path.realpath(RELEASE_DIR)]) == repo
    return "" if inside else " --allow-dirty"
