# The training protocol's effect on the swinging modes (issue 38, D-walk-33): this set's runs beside the
# from-scratch policies kept in protocol.scratch_dir, both through the project's evaluation (armswing evaluate
# on flat ground, armswing stability's relief ladder), compared by armswing protocol. No training.

rule protocol_evaluate:
    input:
        policy=f"{SCRATCH_POLICY_DIR}/{{mode}}/seed{{seed}}/policy.pt",
    output:
        f"{PROTOCOL_DIR}/scratch/{{mode}}/seed{{seed}}/flat.parquet",
    params:
        config_file=resolved_config,
        sections=sections("env", "evaluate"),
    log:
        "logs/protocol/{mode}/seed{seed}/flat.log",
    benchmark:
        "benchmarks/protocol/{mode}/seed{seed}/flat.tsv"
    threads: 1
    shell:
        "armswing evaluate --config {params.config_file} --policy {input.policy} --mode {wildcards.mode}"
        " --terrain flat --out {output} > {log} 2>&1"


rule protocol_relief:
    input:
        policy=f"{SCRATCH_POLICY_DIR}/{{mode}}/seed{{seed}}/policy.pt",
    output:
        f"{PROTOCOL_DIR}/scratch/{{mode}}/seed{{seed}}/relief_ladder.parquet",
    params:
        config_file=resolved_config,
        sections=sections("env", "evaluate", "metrics", "walk_check", "stability", "terrain_seeds"),
    log:
        "logs/protocol/{mode}/seed{seed}/relief_ladder.log",
    benchmark:
        "benchmarks/protocol/{mode}/seed{seed}/relief_ladder.tsv"
    threads: 1
    shell:
        "armswing stability --config {params.config_file} --policy {input.policy} --mode {wildcards.mode}"
        " --measure relief_ladder --out {output} > {log} 2>&1"


rule protocol:
    input:
        this_eval=protocol_files(f"{EVAL_DIR}/{{mode}}/seed{{seed}}/flat.parquet"),
        this_relief=protocol_files(f"{STABILITY_DIR}/{{mode}}/seed{{seed}}/relief_ladder.parquet"),
        scratch_eval=protocol_files(f"{PROTOCOL_DIR}/scratch/{{mode}}/seed{{seed}}/flat.parquet"),
        scratch_relief=protocol_files(f"{PROTOCOL_DIR}/scratch/{{mode}}/seed{{seed}}/relief_ladder.parquet"),
        code=source("src/armswing/analysis/protocol.py"),
    output:
        comparison=f"{PROTOCOL_DIR}/comparison.csv",
        summary=f"{PROTOCOL_DIR}/summary.csv",
    params:
        config_file=resolved_config,
        sections=sections("metrics", "train"),
        out_dir=lambda wildcards, output: parent_dir(output.comparison),
    log:
        "logs/protocol/protocol.log",
    benchmark:
        "benchmarks/protocol/protocol.tsv"
    threads: 1
    shell:
        "armswing protocol --config {params.config_file} --this-eval {input.this_eval} --this-relief {input.this_relief}"
        " --scratch-eval {input.scratch_eval} --scratch-relief {input.scratch_relief} --out-dir {params.out_dir}"
        " > {log} 2>&1"
