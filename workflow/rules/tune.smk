# Not part of the default target (walk_check is, since issue 40: the report reads its verdicts, the clips its guard seeds):
#   snakemake --cores 2 tune         Bayesian optimisation of batch size and learning rates (Eq 3.9)
#   snakemake --cores 2 walk_check   does each returned policy walk? (measured rollouts, filmstrips)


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
        policies=policies(),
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

