# The partial result set shipped in paper/results/ (D-pipeline-6): one run per mode of the default
# config, each trained once on this machine (single attempt: train.walk_restarts 0, because a second
# attempt does not fit a 3-hour session). The seeds are those that walked from the most start states
# in the 15-run set of 2026-12-17 on another machine (paper/notebook/status-2026-12-17.md); which seeds
# walk depends on the CPU (D-agent-18). Merged over config.yaml:
#   snakemake --cores 2 release --configfile workflow/configs/release_partial.yaml
# The next full retraining replaces it (`snakemake --cores 2 release`).
seeds_by_mode:
  normal: [4]
  anti_normal: [1]
  fixed: [4]
train:
  walk_restarts: 0
