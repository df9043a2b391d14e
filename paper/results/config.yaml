# Resolved armswing config written by the Snakefile (config.yaml + --configfile + --config,
# defaults filled from the schema). Do not edit: edit config.yaml or pass --configfile.
ablation:
  algorithms:
  - es_sac
  - sac
  - es
  env_steps: 4500000
  generations: 3000
  mode: normal
  seeds:
  - 0
  - 1
  - 2
agent:
  actor_lr: 0.0001
  actor_output_init_scale: 0.01
  algorithm: es_sac
  alpha_lr: 0.0003
  batch_size: 256
  burn_in: 4
  critic_lr: 0.0005
  epochs_per_update: 2
  gamma: 0.99
  grad_clip_norm: 1.0
  hidden_size: 256
  initial_alpha: 0.2
  log_std_max: 2.0
  log_std_min: -5.0
  lstm_hidden_size: 256
  network: linear
  obs_normalization: running
  polyak_tau: 0.005
  replay_size: 1000000
  sequence_length: 8
  target_entropy_per_action: -1.0
  warm_start_steps: 1024
  weight_decay: 1.0e-05
arm_ablation:
  bisection_iterations: 5
  calibration_gains:
  - 0.25
  - 0.35
  - 0.45
  - 0.55
  - 0.7
  - 0.85
  - 1.0
  flat_horizon_s: 20.0
  flat_start_states: 16
  gains:
  - 0.25
  - 0.46
  posture_rad: 0.25
  push_phases:
  - 0.0
  - 0.5
  relief_ladder_m:
  - 0.01
clips:
  duration_s: 6.0
  fps: 20
  height: 300
  quality: 50
  start_s: 2.0
  width: 400
env:
  action_mode: setpoint
  arm_antiphase_weight: 1.0
  arm_symmetry_weight: -1.0
  control_dt_s: 0.025
  duration_reward: 0.025
  duration_reward_weight: 1.0
  forward_reward_weight: 2.0
  lateral_penalty_weight: -5.0
  max_abs_x_m: 1.5
  max_tilt_rad: 0.5236
  min_dz_m: -0.5
  no_progress_min_m: 0.5
  no_progress_window_s: 2.0
  physics_dt_s: 0.008333333333333333
  power_penalty: signed
  power_penalty_weight: -0.0005
  reset_noise_scale: 0.01
  setpoint_center: initial_pose
  setpoint_damping_nms_per_rad: 10.0
  setpoint_stiffness_nm_per_rad: 150.0
  shoulder_damping_nms_per_rad: 6.0
  terrain_correlation_length_m: 1.0
  terrain_feature_density_per_m2: 0.2
  terrain_feature_height_m: 0.03
  terrain_feature_radius_m: 0.3
  terrain_resolution_m: 0.05
  terrain_rms_height_m: 0.02
  torque_limit_nm: 100.0
  torso_world_damping: 0.0
  track_length_m: 50.0
  vertical_penalty_weight: -10.0
es:
  elite_fraction: 0.5
  elite_weighting: log_rank
  evaluations_per_individual: 1
  population_size: 65
  population_update: antithetic
  sac_member_deterministic: true
  sigma_final: 0.5
  sigma_init: 0.5
  sigma_scale: relative
  sigma_schedule: exponential
  step_size: 0.33
  top_directions: 16
  train_epochs: 10
  update_scheme: injection
evaluate:
  deterministic: true
  horizon_s: 20.0
  relief_ladder_m:
  - 0.0025
  - 0.005
  - 0.01
  - 0.02
metrics:
  contact_debounce_s: 0.05
  gait_cycle_points: 101
  phase_portrait_max_samples: 4000
  steady_state_skip_s: 2.0
modes:
- normal
- anti_normal
- fixed
policies: trained
protocol:
  scratch_dir: paper/baselines/scratch
release_dir: paper/results
release_max_mb: 28
seeds:
- 0
- 1
- 2
- 3
- 4
seeds_by_mode: {}
select:
  episodes: 16
  horizon_s: 20.0
  method: walk
  min_arm_phase_corr: 0.5
  probe_candidates: 8
  push_interval_s: 2.0
  push_max_impulse_ns: 10.0
stability:
  bisection_iterations: 8
  contact_height_m: 0.005
  fall_cause:
    large_roll_factor: 3.0
    large_roll_min_rad: 0.01
  flat_horizon_s: 60.0
  flat_start_states: 16
  ladder_min_walked_terrains: 3
  phases:
  - 0.0
  - 0.25
  - 0.5
  - 0.75
  push_directions:
  - lateral
  - sagittal
  push_max_impulse_ns: 60.0
  sensitivity:
    floor_step_m: 0.003
    horizon_strides: 15
    lateral_impulse_ns: 1.5
    margin_s: 2.0
    max_s: 60.0
    starts: 4
  settle_s: 5.0
  step_directions:
  - down
  - up
  step_max_height_m: 0.2
  step_max_s: 30.0
  step_pass_m: 2.0
  step_y_m: 5.0
  survive_s: 5.0
stats:
  alpha: 0.05
  bootstrap_resamples: 2000
  bootstrap_seed: 0
  confidence_level: 0.95
  pairwise_correction: holm
terrain_seeds:
- 0
- 1
- 2
- 3
- 4
train:
  arm_phase_guide_fade_generations: 100
  arm_phase_guide_gain:
    anti_normal: 0.75
    normal: 0.0
  arm_reward_ramp_generations: 50
  arm_reward_warmup_generations: 200
  checkpoint_every: 10
  common_random_numbers: true
  device: cpu
  generations: 850
  init: shared_legs
  late_episode_from_generation: 700
  late_episode_steps: 800
  max_env_steps: 0
  max_episode_steps: 400
  max_tilt_rad: 0.35
  obs_noise_std: 0.05
  phase_penalty:
    anti_normal:
      bar: 0.5
      weight: 0.0
    normal:
      bar: 0.5
      weight: 0.0
  process_noise_foot_n: 0.0
  process_noise_torso_n: 0.0
  push_interval_s: 2.0
  push_max_impulse_ns: 10.0
  randomize_actuator_gain: 0.1
  randomize_friction: 0.3
  randomize_mass: 0.1
  reset_noise_scale: 0.03
  return_abort:
    generation: 200
    min_return: 300.0
  shared_legs:
    arm_gain: 0.25
    arm_phase_guide_gain:
      anti_normal: 0.0
      normal: 0.0
    arm_reward_ramp_generations: 0
    arm_reward_warmup_generations: 0
    generations: 100
    late_episode_from_generation: 0
    late_episode_steps: 800
    obs_prior_samples: 26000
    phase_penalty:
      anti_normal:
        bar: 0.5
        weight: 2000.0
      normal:
        bar: 0.5
        weight: 2000.0
    return_abort:
      generation: 0
      min_return: 0.0
    sigma: 0.5
    walk_abort_generation: 0
    walk_probe_min_arm_phase_corr:
      anti_normal: 0.5
      normal: 0.5
    walk_restarts: 0
  torch_threads: 1
  touchdown_impulse_ns: 0.0
  walk_abort_generation: 600
  walk_probe_every: 10
  walk_probe_min_arm_phase_corr:
    anti_normal: 0.0
    normal: 0.5
  walk_restarts: 7
tune:
  actor_lr:
  - 1.0e-05
  - 0.001
  batch_size:
  - 64
  - 512
  critic_lr:
  - 5.0e-05
  - 0.005
  generations: 20
  mode: normal
  n_startup_trials: 4
  n_trials: 12
  sampler_seed: 0
walk_check:
  flat_horizon_s: 20.0
  max_mean_abs_x_m: 0.5
  min_alternation: 0.8
  min_passing_seeds: 4
  min_rough_success_fraction: 0.6
  min_speed_mps:
    anti_normal: 1.0
    fixed: 0.8
    normal: 1.0
  robustness_start_states: 16
  rough_distance_m: 20.0
  rough_max_s: 60.0
