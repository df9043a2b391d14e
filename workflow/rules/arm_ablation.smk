# The arms alone, on identical legs (issue 38): each fixed parent's legs drive the anti-normal body while
# scripted laws move the shoulders (held, posture, ipsilateral and contralateral per gain); no training.
# Flat survival, push tolerance, relief coverage, CoT, the free moment and the Table 3 reward terms per law,
# then one Parquet per measure and summary.csv (law x measure, per-parent medians) for the report.
# Like stability, it depends on sim/ and agent/ code that is not declared as an input.


rule arm_ablation:
    input:
        policy=arm_ablation_parent,
        code=source("src/armswing/analysis/arm_ablation.py"),
        laws=source("src/armswing/arm_laws.py"),
    output:
        **{m: f"{ARM_ABLATION_DIR}/seed{{seed}}/{m}.parquet" for m in ARM_ABLATION_MEASURES},
    params:
        config_file=resolved_config,
        sections=sections("env", "evaluate", "metrics", "stability", "terrain_seeds", "arm_ablation"),
        out_dir=lambda wildcards, output: parent_dir(output.flat),
    log:
        "logs/arm_ablation/seed{seed}.log",
    benchmark:
        "benchmarks/arm_ablation/seed{seed}.tsv"
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    shell:
        "armswing arm-ablation --config {params.config_file} --policy {input.policy}"
        " --out-dir {params.out_dir} > {log} 2>&1"


if arm_ablation_outputs():  # no fixed runs, no parents

    rule arm_ablation_gather:
        input:
            [f"{ARM_ABLATION_DIR}/seed{seed}/{m}.parquet"
             for mode, seed in RUNS if mode == "fixed" for m in ARM_ABLATION_MEASURES],
        output:
            **arm_ablation_outputs(),
        params:
            out_dir=lambda wildcards, output: parent_dir(output.summary),
        log:
            "logs/arm_ablation_gather/arm_ablation_gather.log",
        benchmark:
            "benchmarks/arm_ablation_gather/arm_ablation_gather.tsv"
        threads: 1
        resources:
            runtime=10,
            mem_mb=2000,
        shell:
            "armswing arm-ablation-gather --inputs {input} --out-dir {params.out_dir} > {log} 2>&1"
