# armswing: how the trained policies are measured and analysed (evaluation, "it walks", gait metrics,
# statistics, the stability measures), the side studies (`snakemake tune`, `snakemake ablation`), the rough
# evaluation ground (env.terrain_*: training is on flat ground) and the result set. Loaded after config.yaml
# by the Snakefile; a --configfile overrides both. No key here invalidates a training checkpoint:
# walk_check's criteria and metrics.contact_debounce_s re-run only each run's returned-policy choice (from
# its checkpoint). Each comment gives the paper's value and section, or "not in paper" and its record in
# paper/DEVIATIONS.md; schema: src/armswing/schemas/config.schema.yaml.

policies: trained                        # not in paper: trained (results/train) | shipped (release_dir/train), D-pipeline-6
release_dir: paper/results               # not in paper: the released result set, D-pipeline-6
release_max_mb: 28                       # not in paper: its size cap; evaluation Parquets ship within it, D-pipeline-6 (25 -> 28 for the report's clips, issue 40)

env:                                     # the rough evaluation ground (§4, Table 8); no training run depends on it
  terrain_rms_height_m: 0.02             # not in paper (D-sim-12)
  terrain_correlation_length_m: 1.0      # not in paper (D-sim-12)
  terrain_feature_density_per_m2: 0.2    # not in paper (D-sim-12)
  terrain_feature_height_m: 0.03         # not in paper (D-sim-12)
  terrain_feature_radius_m: 0.3          # not in paper (D-sim-12)
  terrain_resolution_m: 0.05             # not in paper (D-sim-12)

evaluate:
  horizon_s: 20.0                        # not in paper (D-analysis-1)
  deterministic: true                    # §4: the returned policy's mean action
  relief_ladder_m: [0.0025, 0.005, 0.01, 0.02]  # not in paper: stability's relief ladder, 0.02 = Table 8's terrain (D-analysis-12)

walk_check:                              # "it walks" (armswing walk-check)
  flat_horizon_s: 20.0                   # not in paper (D-walk-2)
  rough_distance_m: 20.0                 # not in paper (D-walk-2)
  rough_max_s: 60.0                      # not in paper (D-walk-2)
  min_speed_mps: {normal: 1.0, anti_normal: 1.0, fixed: 0.8}  # not in paper (D-walk-2)
  max_mean_abs_x_m: 0.5                  # not in paper (D-walk-2)
  min_alternation: 0.8                   # not in paper (D-walk-2)
  min_passing_seeds: 4                   # not in paper (D-walk-2)
  robustness_start_states: 16            # not in paper (D-walk-20)
  min_rough_success_fraction: 0.6        # not in paper (D-walk-2)

metrics:
  steady_state_skip_s: 2.0               # not in paper (D-analysis-3)
  contact_debounce_s: 0.05               # not in paper (D-walk-10)
  gait_cycle_points: 101                 # not in paper (D-analysis-10)
  phase_portrait_max_samples: 4000       # not in paper (D-analysis-10)

stats:
  bootstrap_resamples: 2000              # not in paper (D-analysis-8)
  bootstrap_seed: 0                      # not in paper (D-analysis-8)
  confidence_level: 0.95                 # not in paper (D-analysis-8)
  pairwise_correction: holm              # not in paper (D-analysis-8)
  alpha: 0.05                            # not in paper (D-analysis-8)

clips:                                   # `armswing clips`: the report's gait clips (issue 40)
  start_s: 2.0                           # not in paper: = metrics.steady_state_skip_s (D-pipeline-8)
  duration_s: 6.0                        # not in paper (D-pipeline-8)
  fps: 20                                # not in paper: every 2nd control step (D-pipeline-8)
  width: 400                             # not in paper (D-pipeline-8)
  height: 300                            # not in paper (D-pipeline-8)
  quality: 50                            # not in paper: lossy WebP, a few hundred KB per clip (D-pipeline-8)

stability:                               # `armswing stability`: issue 24's measures
  flat_horizon_s: 60.0                   # not in paper: flat staying power (D-analysis-12)
  flat_start_states: 16                  # not in paper: reset seeds 2000.. (D-analysis-12)
  settle_s: 5.0                          # not in paper: steady state before a disturbance (D-analysis-13)
  phases: [0.0, 0.25, 0.5, 0.75]         # not in paper: stride fractions after a right heel strike (D-analysis-13)
  survive_s: 5.0                         # not in paper: no termination this long after a push (D-analysis-14)
  bisection_iterations: 8                # not in paper: halvings of the bracket (D-analysis-13)
  step_y_m: 5.0                          # not in paper: the step's edge (D-analysis-13)
  step_directions: [down, up]            # not in paper (D-analysis-13)
  step_max_height_m: 0.2                 # not in paper: upper end of the bracket (D-analysis-13)
  step_pass_m: 2.0                       # not in paper: survived = 2 m past the edge (D-analysis-13)
  step_max_s: 30.0                       # not in paper: time allowed to get there (D-analysis-13)
  push_directions: [lateral, sagittal]   # not in paper: +x and +y (D-analysis-14)
  push_max_impulse_ns: 60.0              # not in paper: upper end of the bracket (D-analysis-14)
  contact_height_m: 0.005                # not in paper: stance for Hof's margin (D-analysis-15)
  ladder_min_walked_terrains: 3          # not in paper: Table 8's ladder columns (D-analysis-12)
  sensitivity:                           # not in paper: gait sensitivity, Hobbelen & Wisse 2007 + roll and lateral push (D-analysis-16)
    floor_step_m: 0.003                  # not in paper: floor-height step, down and up (D-analysis-16)
    lateral_impulse_ns: 1.5              # not in paper: torso impulse over one control step, +x and -x; this project's extension (D-analysis-16)
    horizon_strides: 15                  # not in paper: response over 15 strides = 30 heel strikes (D-analysis-16)
    starts: 4                            # not in paper: disturbances at 4 consecutive heel strikes after settle_s (D-analysis-16)
    max_s: 60.0                          # not in paper: the twin's time to show its heel strikes, else no steady gait (D-analysis-16)
    margin_s: 2.0                        # not in paper: run past the twin's last needed heel strike (D-analysis-16)
  fall_cause:                            # not in paper: why the relief ladder's rollouts fall (D-analysis-17)
    large_roll_factor: 3.0               # not in paper: "large" = 3 x the flat gait's stride-to-stride roll spread (D-analysis-17)
    large_roll_min_rad: 0.01             # not in paper: and at least 0.01 rad (D-analysis-17)

protocol:                                # `armswing protocol`: the training protocol's effect (issue 38)
  scratch_dir: paper/baselines/scratch   # not in paper: the from-scratch swinging policies compared (D-walk-33)

arm_ablation:                            # `armswing arm-ablation`: the fixed legs, scripted shoulders (issue 38), no training
  posture_rad: 0.25                      # not in paper: D-walk-27's held asymmetric posture, right +, left − (D-walk-27)
  gains: [0.25, 0.46]                    # not in paper: 0.25 issue 38's; 0.46 = the shipped anti-normal's median range, --calibrate (D-walk-27)
  calibration_gains: [0.25, 0.35, 0.45, 0.55, 0.7, 0.85, 1.0]  # not in paper: the matched gain's grid (D-walk-27)
  flat_start_states: 16                  # not in paper: flat rollouts per law, reset seeds 2000.. (D-walk-27)
  flat_horizon_s: 20.0                   # not in paper: walk-check's flat horizon (D-walk-27)
  push_phases: [0.0, 0.5]                # not in paper: sizes chosen for ~10 % of evaluation + stability time (D-walk-27)
  bisection_iterations: 5                # not in paper: 1.9 N·s resolution on stability's 60 N·s bracket (D-walk-27)
  relief_ladder_m: [0.01]                # not in paper: relief coverage at 1 cm on terrain_seeds (D-walk-27)

ablation:                                # `snakemake ablation`
  mode: normal                           # not in paper (D-walk-5)
  algorithms: [es_sac, sac, es]          # not in paper (D-walk-5)
  seeds: [0, 1, 2]                       # not in paper (D-walk-5)
  env_steps: 4500000                     # not in paper (D-walk-5)
  generations: 3000                      # not in paper (D-walk-5)

tune:
  n_trials: 12                           # not in paper (D-tune-6)
  n_startup_trials: 4                    # not in paper (D-tune-2)
  sampler_seed: 0                        # not in paper (D-tune-7)
  generations: 20                        # not in paper (D-tune-4)
  mode: normal                           # not in paper (D-tune-4)
  batch_size: [64, 512]                  # not in paper (D-tune-3)
  actor_lr: [1.0e-5, 1.0e-3]             # not in paper (D-tune-3)
  critic_lr: [5.0e-5, 5.0e-3]            # not in paper (D-tune-3)

