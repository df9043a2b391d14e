# The released result set (D-pipeline-6): `snakemake --cores 2 release` copies a finished results/
# (policies, learning curves, metrics, stats, figures, report, walk-check, and the evaluation
# Parquets when they fit release_max_mb) into release_dir (paper/results/) with a MANIFEST of
# sha256 sums, the training code's git SHA, the config hash and the runs' machine and wall time.
# `snakemake --cores 2 --config policies=shipped` then rebuilds the report from those policies.
# A release refuses a dirty source tree. Only a release_dir outside the repository (CI's smoke release
# into a scratch folder) passes --allow-dirty, which writes the tree's diff into the set and its MANIFEST;
# the release into paper/results is from a clean tree only (issue 40).


rule release:
    input:
        unpack(release_inputs),
    output:
        manifest=f"{RELEASE_DIR}/MANIFEST",
    params:
        config_file=resolved_config,
        out_dir=lambda wildcards, output: parent_dir(output.manifest),
        results_dir=lambda wildcards, input: parent_dir(input.walk_check_summary, levels=2),
        train_dir=lambda wildcards, input: parent_dir(input.policies[0], levels=3),
        allow_dirty=release_allow_dirty(),
    log:
        "logs/release/release.log",
    threads: 1
    resources:
        runtime=15,
        mem_mb=2000,
    shell:
        "armswing release --config {params.config_file} --results-dir {params.results_dir} --train-dir {params.train_dir}"
        " --out-dir {params.out_dir} --benchmarks-dir benchmarks{params.allow_dirty} > {log} 2>&1"
