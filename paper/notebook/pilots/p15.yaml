# Pilot P15 (paper/notebook/stability.md): the pipeline's parents under shared legs with the `high` lever.
# snakemake --cores 2 --configfile paper/notebook/pilots/p15.yaml results/train/fixed/seed{0..4}/parent/policy.pt
train: {init: shared_legs, process_noise_torso_n: 20.0, process_noise_foot_n: 10.0, touchdown_impulse_ns: 0.5}
