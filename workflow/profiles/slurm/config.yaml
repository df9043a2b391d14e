# snakemake --profile workflow/profiles/slurm --configfile workflow/configs/paper.yaml
# (snakemake-executor-plugin-slurm). Edit the partition names for your site; add
# `slurm_account: <account>` under default-resources if your site requires one.
# Plan without a cluster:  snakemake --profile workflow/profiles/slurm -n
executor: slurm
jobs: 100                 # at most this many SLURM jobs queued or running at once
latency-wait: 60          # shared file systems can show outputs late
retries: 2                # a preempted or timed-out training job resumes from its checkpoint
rerun-incomplete: true
printshellcmds: true
keep-going: true
show-failed-logs: true
resources:
  - gpu=15                # cap on GPUs in use at once; lower it with --resources gpu=N
default-resources:
  slurm_partition: cpu
  runtime: 60             # minutes
  mem_mb: 4000
set-resources:
  train:
    slurm_partition: gpu
    gpu: 1                # -> sbatch --gpus=1
    runtime: 2880         # 48 h for 750 LSTM generations of 2400-step episodes
    mem_mb: 32000
  tune:
    slurm_partition: gpu
    gpu: 1
    runtime: 2880
    mem_mb: 16000
  evaluate:
    runtime: 60
    mem_mb: 4000
  metrics:
    runtime: 120
    mem_mb: 16000
