# Issue 24's stability evaluation of each returned policy (armswing stability, D-analysis-12 ... 15):
# the relief ladder, 60 s flat rollouts from unused start states (with the pitch and Hof margins), and
# step and push tolerance by bisection at gait phases; then one Parquet per measure for the stats.
# Like evaluate, it depends on sim/ and agent/ code that is not declared as an input.


rule stability:
    input:
        policy=f"{POLICY_DIR}/{{mode}}/seed{{seed}}/policy.pt",
    output:
        f"{STABILITY_DIR}/{{mode}}/seed{{seed}}/{{measure}}.parquet",
    params:
        config_file=resolved_config,
        sections=sections("env", "evaluate", "metrics", "walk_check", "stability", "terrain_seeds"),
    log:
        "logs/stability/{mode}/seed{seed}/{measure}.log",
    benchmark:
        "benchmarks/stability/{mode}/seed{seed}/{measure}.tsv"
    threads: 1
    resources:
        runtime=120,
        mem_mb=2000,
    shell:
        "armswing stability --config {params.config_file} --policy {input.policy} --mode {wildcards.mode}"
        " --measure {wildcards.measure} --out {output} > {log} 2>&1"


rule stability_gather:
    input:
        per_run(f"{STABILITY_DIR}/{{mode}}/seed{{seed}}/{{measure}}.parquet", measure=STABILITY_MEASURES),
    output:
        **STABILITY_OUTPUTS,
    params:
        out_dir=lambda wildcards, output: parent_dir(output.relief_ladder),
    log:
        "logs/stability_gather/stability_gather.log",
    benchmark:
        "benchmarks/stability_gather/stability_gather.tsv"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    shell:
        "armswing stability-gather --inputs {input} --out-dir {params.out_dir} > {log} 2>&1"
