# The report's gait clips (issue 40): per mode, the seed CI's guard picks (armswing.resultset.guard_seed on
# walk-check's summary), on flat ground and on the lowest relief-ladder level it covers, as animated WebP
# beside the report (results/report/), released with it.


rule clips:
    input:
        policies=policies(),
        walk_check=f"{WALK_CHECK_DIR}/summary.json",
        relief_ladder=STABILITY_OUTPUTS["relief_ladder"],
        code=sources("src/armswing/report/clips.py") + sources("src/armswing/report/clip_render.py"),
    output:
        **CLIPS_OUTPUTS,
    params:
        config_file=resolved_config,
        sections=sections("env", "walk_check", "metrics", "clips"),
        policies_dir=lambda wildcards, input: parent_dir(input.policies[0], levels=3),
        out_dir=lambda wildcards, output: parent_dir(output.json),
    log:
        "logs/clips/clips.log",
    benchmark:
        "benchmarks/clips/clips.tsv"
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    shell:
        "armswing clips --config {params.config_file} --policies-dir {params.policies_dir}"
        " --walk-check-summary {input.walk_check} --relief-ladder {input.relief_ladder}"
        " --out-dir {params.out_dir} > {log} 2>&1"
