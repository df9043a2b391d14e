# The partial result set shipped in paper/results/ (D-pipeline-6): one run per mode of the default
# config, the seed that walked from the most start states in the 15-run set of 2026-12-17
# (paper/notebook/walk.md), retrained on this machine. Merged over config.yaml:
#   snakemake --cores 2 release --configfile workflow/configs/release_partial.yaml
# The full set replaces it with the next full retraining (`snakemake --cores 2 release`).
seeds_by_mode:
  normal: [4]
  anti_normal: [1]
  fixed: [4]
