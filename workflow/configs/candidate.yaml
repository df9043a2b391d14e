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
  push_max_impulse_ns: 10.0              # ~0.24 m/s of the 42.5 kg robot, one push per train.push_interval_s (2 s, D-walk-25)
  common_random_numbers: true            # every member's episode from the same start state (D-walk-25)
  max_tilt_rad: 0.35                     # 20° in training against the evaluation's 30° (D-walk-25)
  reset_noise_scale: 0.03                # training starts 3x the evaluation's reset noise (D-walk-25)
  randomize_friction: 0.3                # contacts' friction × U(0.7, 1.3), one draw a generation (D-walk-29)
  randomize_mass: 0.1                    # body masses and inertias × U(0.9, 1.1) (D-walk-29)
  randomize_actuator_gain: 0.1           # actuator gain and bias × U(0.9, 1.1) (D-walk-29)
  obs_noise_std: 0.05                    # observation noise, running-std units (D-walk-29)
  walk_abort_generation: 600             # an attempt without a walk probe pass by 600 makes way for its restart (D-walk-30)
  walk_restarts: 7                       # up to 8 attempts: under these levers 4 of 21 attempts walked here (D-walk-23)
  return_abort: {generation: 200, min_return: 300.0}  # a failing attempt ends at 200, not 600 (D-walk-31)
select:
  batched: true                          # every candidate × start state in one batch (D-walk-26)
  push_max_impulse_ns: 10.0              # the returned policy is chosen under pushes too (D-walk-25)
  min_arm_phase_corr: 0.5                # and must swing its arms in the mode's phase (D-walk-27)
