# The next default, on trial (issues 24, 25, 26): the levers landed off by default, switched on
# together for the one retraining that serves all three issues. Merged over config.yaml:
#   snakemake --cores 2 --configfile workflow/configs/candidate.yaml
# When its 15 runs are trained and measured, these values move into config.yaml in the same
# submission that ships the retrained set (`snakemake --cores 2 release`), and this file goes.
# Pilots of the first block: paper/notebook/stability.md.
env:
  physics_dt_s: 0.008333333333333333     # 3 physics substeps per control step: 1.5x less physics (issue 26)
es:
  sac_member_deterministic: true         # the SAC member enters θ_c (D-walk-26)
train:
  push_max_impulse_ns: 10.0              # ~0.24 m/s of the 42.5 kg robot, one push per 2 s (D-walk-25)
  push_interval_s: 2.0
  common_random_numbers: true            # every member's episode from the same start state (D-walk-25)
  max_tilt_rad: 0.35                     # 20° in training against the evaluation's 30° (D-walk-25)
  reset_noise_scale: 0.03                # training starts 3x the evaluation's reset noise (D-walk-25)
select:
  batched: true                          # every candidate × start state in one batch (D-walk-26)
  push_max_impulse_ns: 10.0              # the returned policy is chosen under pushes too (D-walk-25)
  min_arm_phase_corr: 0.5                # and must swing its arms in the mode's phase (D-walk-27)
