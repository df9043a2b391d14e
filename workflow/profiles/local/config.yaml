# snakemake --profile workflow/profiles/local        (one machine; the default config's 2 cores)
cores: 2
printshellcmds: true
rerun-incomplete: true    # a killed training job restarts and resumes from results/checkpoints/
keep-going: true          # one failed run does not stop the other independent runs
show-failed-logs: true
# GPUs: training declares a `gpu` resource (0 by default). On a GPU machine give each training job
# one and cap the total, e.g.  --set-resources train:gpu=1 --resources gpu=1
