# Tables 6-8, Kruskal-Wallis / eta^2_H / Mann-Whitney tests, bootstrap intervals, numbers.json.


rule stats:
    input:
        **METRICS_OUTPUTS,
        **STABILITY_OUTPUTS,
        code=[source(f"src/armswing/analysis/{name}.py") for name in ("stats", "inference", "claims", "stability_table")],
    output:
        **STATS_OUTPUTS,
    params:
        config_file=resolved_config,
        sections=sections("stats", "stability"),
        metrics_dir=lambda wildcards, input: parent_dir(input.gait_metrics),
        stability_dir=lambda wildcards, input: parent_dir(input.relief_ladder),
        out_dir=lambda wildcards, output: parent_dir(output.table6),
    log:
        "logs/stats/stats.log",
    benchmark:
        "benchmarks/stats/stats.tsv"
    threads: 1
    resources:
        runtime=30,
        mem_mb=4000,
    shell:
        "armswing stats --config {params.config_file} --metrics-dir {params.metrics_dir}"
        " --stability-dir {params.stability_dir} --out-dir {params.out_dir} > {log} 2>&1"
