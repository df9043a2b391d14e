# The HTML report: gait clips and a per-terrain banner first, then our tables and figures beside the
# paper's reported numbers. Walk-check (its verdicts for the banner, the filmstrips) and the clips are in
# the default target since issue 40.

REPORT_CODE = ["build", "banner", "tables", "fmt", "comparison", "provenance", "protocol_table", "arm_ablation_table"]


rule report:
    input:
        **STATS_OUTPUTS,
        **FIGURES_OUTPUTS,
        reported=source("paper/reported.yaml"),
        code=[path for name in REPORT_CODE for path in sources(f"src/armswing/report/{name}.py")],
        resultset=sources("src/armswing/resultset.py"),
        walk_check=f"{WALK_CHECK_DIR}/summary.json",
        clips=CLIPS_OUTPUTS["json"],
        protocol=PROTOCOL_OUTPUTS,
        arm_ablation=arm_ablation_outputs().get("summary", []),
        templates=sources("src/armswing/report/templates/*"),
        # rendered into the report when present ([] until the lead merges paper/deviations/)
        deviations=sources("paper/DEVIATIONS.md"),
        # issue 39's frozen gait-sensitivity baseline, the report's "before" column (D-analysis-16)
        sensitivity_before=sources("paper/baselines/sensitivity_before.parquet"),
    output:
        REPORT_OUTPUT,
    params:
        config_file=resolved_config,
        # the report shows the configuration it was built from
        sections=sections(*(key for key in config if key != "tune")),
        stats_dir=lambda wildcards, input: parent_dir(input.table6),
        figures_dir=lambda wildcards, input: parent_dir(input.fig3_png),
        deviations=lambda wildcards, input: "".join(f" --deviations {path}" for path in input.deviations),
        walk_check_dir=lambda wildcards, input: parent_dir(input.walk_check),
        clips_dir=lambda wildcards, input: parent_dir(input.clips),
        protocol=lambda wildcards, input: f" --protocol-dir {parent_dir(input.protocol[0])}" if input.protocol else "",
        sensitivity_before=lambda wildcards, input: "".join(f" --sensitivity-before {p}" for p in input.sensitivity_before),
        arm_ablation=lambda wildcards, input: (f" --arm-ablation-dir {parent_dir(input.arm_ablation)}"
                                               if input.arm_ablation else ""),
        # the benchmark TSVs of this run's jobs, tabulated in the report's provenance section
        benchmarks_dir="benchmarks",
        # which result set this is: the policies' source, and the shipped set its tables are compared with
        # (params, not inputs: `snakemake release` rewrites the shipped set after the report is built)
        policies_dir=POLICY_DIR,
        release_dir=RELEASE_DIR,
    log:
        "logs/report/report.log",
    benchmark:
        "benchmarks/report/report.tsv"
    threads: 1
    resources:
        runtime=15,
        mem_mb=2000,
    shell:
        "armswing report --config {params.config_file} --stats-dir {params.stats_dir}"
        " --figures-dir {params.figures_dir} --reported {input.reported}"
        " --benchmarks-dir {params.benchmarks_dir}{params.deviations} --policies-dir {params.policies_dir}"
        " --release-dir {params.release_dir} --walk-check-dir {params.walk_check_dir} --clips-dir {params.clips_dir}{params.protocol}"
        "{params.sensitivity_before}{params.arm_ablation}"
        " --out {output} > {log} 2>&1"
