# Steady-state gait metrics, gait-cycle series, phase portraits and learning curves of all runs.


rule metrics:
    input:
        evals=eval_outputs(),
        curves=learning_curves(),
        code=source("src/armswing/analysis/metrics.py"),
    output:
        **METRICS_OUTPUTS,
    params:
        config_file=resolved_config,
        sections=sections("metrics", "env"),
        out_dir=lambda wildcards, output: parent_dir(output.gait_metrics),
    log:
        "logs/metrics/metrics.log",
    benchmark:
        "benchmarks/metrics/metrics.tsv"
    threads: 1
    resources:
        runtime=60,
        mem_mb=8000,
    shell:
        "armswing metrics --config {params.config_file} --eval {input.evals} --curves {input.curves}"
        " --out-dir {params.out_dir} > {log} 2>&1"
