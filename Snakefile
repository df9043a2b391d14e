# armswing: regenerate every result of the paper's reproduction.
#   snakemake --cores 2                                        # default config.yaml (2-core overnight budget)
#   snakemake --cores 2 --configfile workflow/configs/smoke.yaml   # tiny CI setting (merged over config.yaml)
#   snakemake --cores 2 --config policies=shipped              # the report from the shipped policies (paper/results), no training
#   snakemake --cores 2 release                                # copy a finished results/ into paper/results
#   snakemake --profile workflow/profiles/slurm --configfile workflow/configs/paper.yaml
# Rules live in workflow/rules/; each calls one `armswing <stage>` CLI (see DEVELOPING.md).

import os


# The repository's config.yaml (what is trained) and workflow/analysis.yaml (how it is measured),
# wherever the working directory (--directory) is; a --configfile or --config overrides both.
configfile: os.path.join(workflow.basedir, "config.yaml")
configfile: os.path.join(workflow.basedir, "workflow/analysis.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/evaluate.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/arm_ablation.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/stats.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/clips.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/tune.smk"
include: "workflow/rules/ablation.smk"
include: "workflow/rules/release.smk"
include: "workflow/rules/protocol.smk"


rule all:
    input:
        all_outputs(),
    default_target: True
