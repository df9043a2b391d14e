# Not part of the default target:
#   snakemake --cores 2 tune         Bayesian optimisation of batch size and learning rates (Eq 3.9)
#   snakemake --cores 2 walk_check   does each returned policy walk? (measured rollouts, filmstrips)
#   snakemake --cores 2 ablation     ES-SAC vs plain SAC and plain ES at one env-step budget (below)


# Tuning is as expensive as training, so like training it does not declare its code as an input.
# Its Optuna study (results/tune/study.db) is not a declared output either: an interrupted or
# extended (`tune.n_trials`) study resumes instead of starting over.
rule tune:
    output:
        trials=f"{TUNE_DIR}/trials.parquet",
        best=f"{TUNE_DIR}/best.yaml",
        convergence=f"{TUNE_DIR}/convergence.png",
    params:
        config_file=resolved_config,
        sections=sections("env", "agent", "es", "train", "tune"),
        out_dir=lambda wildcards, output: parent_dir(output.trials),
    log:
        "logs/tune/tune.log",
    benchmark:
        "benchmarks/tune/tune.tsv"
    threads: 1
    resources:
        runtime=24 * 60,
        mem_mb=4000,
        gpu=0,
    shell:
        "armswing tune --config {params.config_file} --out-dir {params.out_dir} > {log} 2>&1"


rule walk_check:
    input:
        policies=expand(f"{TRAIN_DIR}/{{mode}}/seed{{seed}}/policy.pt", mode=MODES, seed=SEEDS),
        code=source("src/armswing/analysis/walk_check.py"),
    output:
        table=f"{WALK_CHECK_DIR}/walk_check.csv",
        summary=f"{WALK_CHECK_DIR}/summary.json",
    params:
        config_file=resolved_config,
        sections=sections("env", "terrain_seeds", "walk_check"),
        train_dir=lambda wildcards, input: parent_dir(input.policies[0], levels=3),
        out_dir=lambda wildcards, output: parent_dir(output.table),
    log:
        "logs/walk_check/walk_check.log",
    benchmark:
        "benchmarks/walk_check/walk_check.tsv"
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    shell:
        "armswing walk-check --config {params.config_file} --train-dir {params.train_dir}"
        " --out-dir {params.out_dir} > {log} 2>&1"


# ES-SAC against plain SAC and plain ES at one env-step budget (issue 4):
#   snakemake --cores 2 ablation     -> results/ablation/{ablation_curves.png, ablation.csv, summary.json}
# Like `train`, a run's code is not an input; its checkpoints resume under results/checkpoints/ablation/.
ABLATION_DIR = f"{RESULTS}/ablation"


wildcard_constraints:
    algorithm="es_sac|sac|es",


def ablation_checkpoint_dir(wildcards):
    digest = hashlib.sha256(
        yaml.safe_dump(sections("env", "agent", "es", "train", "ablation"), sort_keys=True).encode()
    ).hexdigest()[:12]
    return f"{CHECKPOINT_DIR}/ablation/{wildcards.algorithm}/seed{wildcards.seed}/{digest}"


rule train_ablation:
    output:
        policy=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/policy.pt",
        learning_curve=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/learning_curve.parquet",
        provenance=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/provenance.json",
    params:
        config_file=resolved_config,
        out_dir=lambda wildcards, output: parent_dir(output.policy),
        checkpoint_dir=ablation_checkpoint_dir,
        sections=sections("env", "agent", "es", "train", "ablation"),
        mode=config["ablation"]["mode"],
        budget=config["ablation"]["env_steps"],
    log:
        "logs/ablation/{algorithm}/seed{seed}.log",
    benchmark:
        "benchmarks/ablation/{algorithm}/seed{seed}.tsv"
    threads: config["train"]["torch_threads"]
    resources:
        runtime=24 * 60,
        mem_mb=4000,
        gpu=0,
    shell:
        "armswing train --config {params.config_file} --mode {params.mode} --seed {wildcards.seed}"
        " --algorithm {wildcards.algorithm} --max-env-steps {params.budget}"
        " --out {params.out_dir} --checkpoint-dir {params.checkpoint_dir} > {log} 2>&1"


rule ablation:
    input:
        curves=expand(
            f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/learning_curve.parquet",
            algorithm=config["ablation"]["algorithms"],
            seed=config["ablation"]["seeds"],
        ),
        code=source("src/armswing/analysis/ablation.py"),
    output:
        figure=f"{ABLATION_DIR}/ablation_curves.png",
        table=f"{ABLATION_DIR}/ablation.csv",
        summary=f"{ABLATION_DIR}/summary.json",
    params:
        config_file=resolved_config,
        sections=sections("env", "ablation", "walk_check"),
        runs_dir=ABLATION_DIR,
    log:
        "logs/ablation/ablation.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    shell:
        "armswing ablation --config {params.config_file} --runs-dir {params.runs_dir}"
        " --out-dir {ABLATION_DIR} > {log} 2>&1"
