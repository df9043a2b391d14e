# ES-SAC against plain SAC and plain ES at one env-step budget (issue 4):
#   snakemake --cores 2 ablation     -> results/ablation/{ablation_curves.png, ablation.csv, summary.json}
# Not part of the default target. Like `train`, a run's code is not an input; its checkpoints resume
# under results/checkpoints/ablation/ (ablation_checkpoint_dir in common.smk).

wildcard_constraints:
    algorithm="es_sac|sac|es",


rule train_ablation:
    output:
        policy=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/policy.pt",
        learning_curve=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/learning_curve.parquet",
        provenance=f"{ABLATION_DIR}/{{algorithm}}/seed{{seed}}/provenance.json",
    params:
        config_file=resolved_config,
        out_dir=lambda wildcards, output: parent_dir(output.policy),
        checkpoint_dir=ablation_checkpoint_dir,
        settings=ablation_run_settings,
        selection=selection_settings(),
        mode=config["ablation"]["mode"],
        budget=config["ablation"]["env_steps"],
        generations=ablation_generations(),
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
        " --generations {params.generations} --no-late-episodes"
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
        runs_dir=lambda wildcards, input: parent_dir(input.curves[0], levels=3),
        out_dir=lambda wildcards, output: parent_dir(output.table),
    log:
        "logs/ablation/ablation.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    shell:
        "armswing ablation --config {params.config_file} --runs-dir {params.runs_dir}"
        " --out-dir {params.out_dir} > {log} 2>&1"
