# The released result set (D-pipeline-6): `snakemake --cores 2 release` copies a finished results/
# (policies, learning curves, metrics, stats, figures, report, walk-check, and the evaluation
# Parquets when they fit release_max_mb) into release_dir (paper/results/) with a MANIFEST of
# sha256 sums, the training code's git SHA, the config hash and the runs' machine and wall time.
# `snakemake --cores 2 --config policies=shipped` then rebuilds the report from those policies.


def release_inputs(wildcards):
    if config["policies"] != "trained":
        raise ValueError("release: policies=shipped would re-release the shipped set; allowed: policies=trained")
    return {
        "outputs": all_outputs(),
        "walk_check": [f"{WALK_CHECK_DIR}/walk_check.csv", f"{WALK_CHECK_DIR}/summary.json"],
    }


rule release:
    input:
        unpack(release_inputs),
    output:
        manifest=f"{RELEASE_DIR}/MANIFEST",
    params:
        config_file=resolved_config,
        out_dir=RELEASE_DIR,
    log:
        "logs/release/release.log",
    threads: 1
    resources:
        runtime=15,
        mem_mb=2000,
    shell:
        "armswing release --config {params.config_file} --results-dir {RESULTS} --train-dir {TRAIN_DIR}"
        " --out-dir {params.out_dir} --benchmarks-dir benchmarks > {log} 2>&1"
