# Roll out each returned policy on flat ground and on every rough-terrain realisation.
# Like training, evaluation depends on sim/ and agent/ code, which is not declared as an input;
# rerun it after changing that code with `snakemake --forcerun evaluate`.


rule evaluate:
    input:
        policy=f"{POLICY_DIR}/{{mode}}/seed{{seed}}/policy.pt",
    output:
        f"{EVAL_DIR}/{{mode}}/seed{{seed}}/{{terrain}}.parquet",
    params:
        config_file=resolved_config,
        sections=sections("env", "evaluate"),
        terrain_seed=lambda wildcards: terrain_seed(wildcards.terrain),
    log:
        "logs/evaluate/{mode}/seed{seed}/{terrain}.log",
    benchmark:
        "benchmarks/evaluate/{mode}/seed{seed}/{terrain}.tsv"
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    shell:
        "armswing evaluate --config {params.config_file} --policy {input.policy} --mode {wildcards.mode}"
        " --terrain {wildcards.terrain} --out {output} > {log} 2>&1"
