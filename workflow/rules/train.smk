# One ES-SAC training run per (mode, seed).
# Code is not an input (a code change must not silently retrain 15 runs); the run writes
# provenance.json (git SHA, dirty flag, versions, resolved config) instead. Checkpoints live in
# results/checkpoints/, outside the declared outputs, so Snakemake never deletes them: a killed
# job restarted with --rerun-incomplete resumes. Their directory is keyed by a hash of the
# training sections, so a changed reward weight starts afresh instead of resuming a stale run. The run
# also logs to train.log there; a resumed run replays it first, so {log} holds the whole run.
# train.init shared_legs (D-walk-33): train_parent trains fixed/seed{s}/parent/ from scratch, and every
# mode's train job continues from that policy (an input: a retrained parent reruns its three continuations).


if SHARED_LEGS:

    rule train_parent:
        output:
            policy=f"{TRAIN_DIR}/fixed/seed{{seed}}/parent/policy.pt",
            learning_curve=f"{TRAIN_DIR}/fixed/seed{{seed}}/parent/learning_curve.parquet",
            provenance=f"{TRAIN_DIR}/fixed/seed{{seed}}/parent/provenance.json",
        params:
            config_file=resolved_config,
            out_dir=lambda wildcards, output: parent_dir(output.policy),
            checkpoint_dir=train_checkpoint_dir,
            sections=lambda wildcards: train_sections("fixed"),
            selection=selection_settings(),
        log:
            "logs/train/fixed/seed{seed}.parent.log",
        benchmark:
            "benchmarks/train/fixed/seed{seed}.parent.tsv"
        threads: config["train"]["torch_threads"]
        resources:
            runtime=24 * 60,
            mem_mb=4000,
            gpu=0,
        shell:
            "armswing train --config {params.config_file} --mode fixed --seed {wildcards.seed}"
            " --out {params.out_dir} --checkpoint-dir {params.checkpoint_dir} > {log} 2>&1"


rule train:
    input:
        parent=(f"{TRAIN_DIR}/fixed/seed{{seed}}/parent/policy.pt" if SHARED_LEGS else []),
    output:
        policy=f"{TRAIN_DIR}/{{mode}}/seed{{seed}}/policy.pt",
        learning_curve=f"{TRAIN_DIR}/{{mode}}/seed{{seed}}/learning_curve.parquet",
        provenance=f"{TRAIN_DIR}/{{mode}}/seed{{seed}}/provenance.json",
    params:
        config_file=resolved_config,
        out_dir=lambda wildcards, output: parent_dir(output.policy),
        checkpoint_dir=lambda wildcards: train_checkpoint_dir(wildcards, continuation=SHARED_LEGS),
        sections=lambda wildcards: train_sections(wildcards.mode, continuation=SHARED_LEGS),
        # the returned policy's choice: a change re-runs only that step (the checkpoint is reused)
        selection=selection_settings(),
        parent=lambda wildcards, input: f" --parent {input.parent}" if SHARED_LEGS else "",
    log:
        "logs/train/{mode}/seed{seed}.log",
    benchmark:
        "benchmarks/train/{mode}/seed{seed}.tsv"
    # torch's intra-op threads (train.torch_threads), reserved so parallel jobs do not oversubscribe
    threads: config["train"]["torch_threads"]
    resources:
        runtime=24 * 60,
        mem_mb=4000,
        gpu=0,
    shell:
        "armswing train --config {params.config_file} --mode {wildcards.mode} --seed {wildcards.seed}"
        " --out {params.out_dir} --checkpoint-dir {params.checkpoint_dir}{params.parent} > {log} 2>&1"
