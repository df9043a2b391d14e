# Figures 3 and 4 of the paper, the beyond-the-paper figures (issue 39's fall causes too), PNG (report) and PDF.


rule figures:
    input:
        **METRICS_OUTPUTS,
        **STATS_OUTPUTS,
        fall_cause=STABILITY_OUTPUTS["fall_cause"],
        code=source("src/armswing/figures/paper_figures.py"),
        stability_code=source("src/armswing/figures/stability_figures.py"),
    output:
        **FIGURES_OUTPUTS,
    params:
        config_file=resolved_config,
        modes=MODES,
        metrics_dir=lambda wildcards, input: parent_dir(input.gait_metrics),
        stats_dir=lambda wildcards, input: parent_dir(input.table6),
        stability_dir=lambda wildcards, input: parent_dir(input.fall_cause),
        out_dir=lambda wildcards, output: parent_dir(output.fig3_png),
    log:
        "logs/figures/figures.log",
    benchmark:
        "benchmarks/figures/figures.tsv"
    threads: 1
    resources:
        runtime=30,
        mem_mb=4000,
    shell:
        "armswing figures --config {params.config_file} --metrics-dir {params.metrics_dir}"
        " --stats-dir {params.stats_dir} --stability-dir {params.stability_dir} --out-dir {params.out_dir} > {log} 2>&1"
