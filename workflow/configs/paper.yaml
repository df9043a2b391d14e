# armswing: the paper's full setting (§3.3, §3.5, §4, Tables 1-5) for a GPU workstation or a cluster.
#   snakemake --profile workflow/profiles/slurm --configfile workflow/configs/paper.yaml
#   snakemake --cores 16 --resources gpu=1 --configfile workflow/configs/paper.yaml
# A complete config (every key), so edits to the top-level config.yaml do not leak into it
# (Snakemake merges a --configfile over config.yaml: keys given here win, lists are replaced).
# Differences from config.yaml are marked "paper:". The schema: src/armswing/schemas/config.schema.yaml.

modes: [normal, anti_normal, fixed]      # §4, Table 5: the three arm configurations
seeds: [0, 1, 2, 3, 4]                   # §3.5: five independent seeds per condition
terrain_seeds: [0, 1, 2, 3, 4]           # §4, Table 8: five terrain realisations, same for every mode
seeds_by_mode: {}                        # not in paper: per-mode seeds replacing `seeds`, D-pipeline-6
policies: trained                        # not in paper: trained (results/train) | shipped (release_dir/train), D-pipeline-6
release_dir: paper/results               # not in paper: the released result set, D-pipeline-6
release_max_mb: 20                       # not in paper: its size cap; evaluation Parquets ship within it, D-pipeline-6

# Constructor arguments of armswing/Walker-v0 (src/armswing/sim/env.py documents each one).
env:
  control_dt_s: 0.025                    # Table 4: sample time 0.025 s
  physics_dt_s: 0.005                    # not in paper: 5 MuJoCo steps per control step
  action_mode: setpoint                  # torque | setpoint; paper §2 says torque inputs, MATLAB's example uses set-points (D-sim-6)
  torque_limit_nm: 100.0                 # not in paper: MATLAB example saturation ±100 N·m
  setpoint_stiffness_nm_per_rad: 80.0    # not in paper: MATLAB example K
  setpoint_damping_nms_per_rad: 1.0      # not in paper: MATLAB example B
  setpoint_center: range_mid             # not in paper: MATLAB example, a maps onto the joint range (D-walk-3)
  power_penalty: signed                  # signed | absolute; Table 1 range −1000…4000 W implies signed (D-sim-9)
  duration_reward: 0.025                 # Table 1 / Table 3: r_d = 0.025 per step upright
  duration_reward_weight: 1.0            # Table 2: w_d = 1
  forward_reward_weight: 2.0             # Table 2: w_f = 2
  lateral_penalty_weight: -5.0           # Table 2: w_l = −5 (on x²)
  vertical_penalty_weight: -10.0         # Table 2: w_v = −10 (on ż²)
  power_penalty_weight: -0.0005          # Table 2: w_p = −0.0005 (on P)
  arm_antiphase_weight: 1.0              # Table 2: w_a1 = 1 (Eq 3.7)
  arm_symmetry_weight: -1.0              # Table 2: w_a2 = −1 (Eq 3.8; Table 3's "+" sign read as a typo, D-sim-9)
  min_dz_m: -0.5                         # not in paper: MATLAB example, fall when torso drops 0.5 m
  max_abs_x_m: 1.5                       # not in paper: leaving the 3 m wide corridor
  max_tilt_rad: 0.5236                   # not in paper: MATLAB example |roll|,|pitch|,|yaw| ≥ 30°
  no_progress_window_s: 2.0              # not in paper: MATLAB example, terminate if < min travel in the last 2 s
  no_progress_min_m: 0.5                 # not in paper: MATLAB uses 1 m (DEVIATIONS)
  track_length_m: 50.0                   # §4 / Figure 5: 50 m track
  reset_noise_scale: 0.01                # not in paper: uniform noise on initial joint angles (rad) and velocities
  torso_world_damping: 0.0               # not in paper: MATLAB's torso-to-world assist damping; 0 = off
  shoulder_damping_nms_per_rad: 6.0      # not in paper: MATLAB example's shoulder damping (D-walk-27)
  terrain_rms_height_m: 0.02             # not in paper: rough terrain RMS height (Figure 5 shows cm-scale relief)
  terrain_correlation_length_m: 1.0      # not in paper
  terrain_feature_density_per_m2: 0.2    # not in paper: rounded humps/depressions per m²
  terrain_feature_height_m: 0.03         # not in paper
  terrain_feature_radius_m: 0.3          # not in paper
  terrain_resolution_m: 0.05             # not in paper: heightfield grid spacing

agent:
  algorithm: es_sac                      # es_sac | sac | es (ablations under the same budget)
  network: lstm                          # paper: §3.3, Figure 1 (LSTM256 actor and critics)
  hidden_size: 256                       # §3.3: FC256
  lstm_hidden_size: 256                  # §3.3: LSTM256
  sequence_length: 8                     # not in paper: recurrent replay window (DEVIATIONS)
  burn_in: 4                             # not in paper: steps that only warm the LSTM state
  gamma: 0.99                            # not in paper (MATLAB example 0.99)
  batch_size: 256                        # Table 4
  replay_size: 1000000                   # Table 4: 1e6
  polyak_tau: 0.005                      # Table 4 / Eq 3.3: 5e-3
  warm_start_steps: 1024                 # Table 4
  epochs_per_update: 2                   # Table 4: 2 epochs per update
  actor_lr: 1.0e-4                       # Table 4
  critic_lr: 5.0e-4                      # Table 4
  alpha_lr: 3.0e-4                       # not in paper
  grad_clip_norm: 1.0                    # Table 4: gradient threshold 1
  weight_decay: 1.0e-5                   # Table 4: L2 1e-5
  initial_alpha: 0.2                     # not in paper
  target_entropy_per_action: -1.0        # not in paper: target entropy = −|A| (Eq 3.5)
  log_std_min: -5.0                      # not in paper
  log_std_max: 2.0                       # not in paper
  obs_normalization: running             # running | none (not in paper)
  actor_output_init_scale: 1.0           # not in paper: PyTorch's default initialisation (D-walk-7)

es:
  population_size: 24                    # §4: 50 % elites = 12 individuals → 24
  elite_fraction: 0.5                    # §4: elite fraction 50 %
  sigma_init: 0.25                       # §4: initial standard deviation 0.25
  sigma_final: 0.02                      # not in paper: "narrowed near the end" (§3.1)
  sigma_schedule: exponential            # linear | exponential (not in paper)
  sigma_scale: relative                  # absolute | relative to each tensor's init scale (DEVIATIONS)
  elite_weighting: log_rank              # log_rank | uniform: "weighted mixing" (§4), CEM-RL weights
  evaluations_per_individual: 1          # §4
  train_epochs: 50                       # §4: 50 SAC updates per generation
  update_scheme: matlab                  # matlab | injection (D-agent-9)
  population_update: weighted_mixing     # paper: §4 "weighted mixing" (config.yaml: antithetic, D-walk-9)
  step_size: 0.5                         # antithetic only (unused here)
  top_directions: 0                      # antithetic only (unused here)

  sac_member_deterministic: false        # paper: the SAC actor explores with sampled actions (§3.2)
train:
  generations: 750                       # paper: §4, 750 generations per condition
  max_episode_steps: 2400                # paper: 60 s episodes / 0.025 s (MATLAB example Tf = 60 s; §4 "episode length = horizon / sample time")
  late_episode_steps: 0                  # paper: one episode length throughout (no late-episode schedule, D-walk-21)
  late_episode_from_generation: 0
  checkpoint_every: 10                   # generations between resumable checkpoints
  torch_threads: 2                       # not in paper: per training job (set threads with --set-threads train=N)
  arm_reward_warmup_generations: 0       # paper: Table 2's arm weights from the first generation (no curriculum)
  arm_reward_ramp_generations: 0         # paper: no curriculum
  arm_phase_guide_gain: {normal: 0.0, anti_normal: 0.0}  # paper: the policy alone moves the shoulders
  arm_phase_guide_fade_generations: 100
  walk_probe_min_arm_phase_corr: {normal: 0.0, anti_normal: 0.0}  # paper: no walk probe
  process_noise_torso_n: 0.0             # paper: one unperturbed flat episode per member (§4)
  process_noise_foot_n: 0.0              # paper: likewise
  touchdown_impulse_ns: 0.0              # paper: likewise
  phase_penalty: {normal: {weight: 0.0, bar: 0.5}, anti_normal: {weight: 0.0, bar: 0.5}}  # paper: the reward alone (Table 3)
  init: scratch                          # paper: every mode from scratch (§4)
  shared_legs:                           # not in paper: unused under init scratch (D-walk-33)
    generations: 100
    arm_gain: 0.25
    obs_prior_samples: 26000
    sigma: 0.5
    arm_reward_warmup_generations: 0
    arm_reward_ramp_generations: 0
    arm_phase_guide_gain: {normal: 0.0, anti_normal: 0.0}
    walk_probe_min_arm_phase_corr: {normal: 0.5, anti_normal: 0.5}
    late_episode_steps: 0
    late_episode_from_generation: 0
    walk_restarts: 0
    walk_abort_generation: 0
    return_abort: {generation: 0, min_return: 0.0}
    phase_penalty: {normal: {weight: 0.0, bar: 0.5}, anti_normal: {weight: 0.0, bar: 0.5}}  # paper: no penalty
  walk_restarts: 0                       # paper: each of the five seeds is trained once
  walk_abort_generation: 0               # paper: each attempt (the only one) trains all generations
  return_abort: {generation: 0, min_return: 0.0}  # paper: likewise
  push_max_impulse_ns: 0.0               # paper: one unperturbed flat episode per member (§4)
  push_interval_s: 2.0                   # not in paper: unused without pushes (D-walk-25)
  randomize_friction: 0.0                # paper: one nominal model (D-walk-29)
  randomize_mass: 0.0                    # paper: one nominal model (D-walk-29)
  randomize_actuator_gain: 0.0           # paper: one nominal model (D-walk-29)
  obs_noise_std: 0.0                     # paper: no observation noise (D-walk-29)
  common_random_numbers: false           # paper: silent; each member its own start state (D-walk-25)
  max_tilt_rad: null                     # paper: training and evaluation terminate alike (D-walk-25)
  reset_noise_scale: null                # paper: one reset noise (D-walk-25)
  max_env_steps: 0                       # not in paper: no env-step budget (D-walk-5)
  walk_probe_every: 10                   # not in paper: the time-to-walk probe (D-walk-4); it changes no generation
  device: auto                           # paper: trained on a GPU (RTX 5090); cuda when visible, else cpu

select:
  method: training_return                # §4: "the highest-performing policy at the end of training" (best return)
  probe_candidates: 8                    # not in paper: unused by training_return (D-walk-20)
  episodes: 16                           # not in paper: unused by training_return (D-walk-20)
  horizon_s: 20.0                        # not in paper: unused by training_return (D-walk-20)
  push_max_impulse_ns: 0.0               # not in paper: unused by training_return (D-walk-25)
  push_interval_s: 2.0                   # not in paper: unused by training_return (D-walk-25)
  min_arm_phase_corr: 0.0                # not in paper: unused by training_return (D-walk-27)

clips:                                   # not in paper: the report's gait clips (D-pipeline-8)
  start_s: 2.0
  duration_s: 6.0
  fps: 20
  width: 400
  height: 300
  quality: 50

arm_ablation:                            # not in paper: the fixed legs with scripted shoulders (issue 38, D-walk-27)
  posture_rad: 0.25
  gains: [0.25, 0.46]
  calibration_gains: [0.25, 0.35, 0.45, 0.55, 0.7, 0.85, 1.0]
  flat_start_states: 16
  flat_horizon_s: 20.0
  push_phases: [0.0, 0.5]
  bisection_iterations: 5
  relief_ladder_m: [0.01]

protocol:
  scratch_dir: paper/baselines/scratch   # not in paper: the from-scratch swinging policies compared (D-walk-33)

evaluate:
  horizon_s: 60.0                        # not in paper: the training horizon (60 s, 2400 steps)
  deterministic: true                    # mean action (§4 returned policy)
  relief_ladder_m: [0.0025, 0.005, 0.01, 0.02]  # not in paper: stability's relief ladder (D-analysis-12)

metrics:
  steady_state_skip_s: 2.0               # not in paper: drop the first 2 s (gait start-up)
  contact_debounce_s: 0.0                # not in paper: heel strikes on the raw contact flags, the paper's "detected foot-contact events" (D-walk-10)
  gait_cycle_points: 101                 # 0..100 % of the stride
  phase_portrait_max_samples: 4000

stats:
  bootstrap_resamples: 2000
  bootstrap_seed: 0
  confidence_level: 0.95
  pairwise_correction: holm              # holm | bonferroni | none
  alpha: 0.05

ablation:                                # `snakemake ablation`
  mode: normal                           # not in paper (D-walk-5)
  algorithms: [es_sac, sac, es]          # not in paper (D-walk-5)
  seeds: [0, 1, 2]                       # not in paper (D-walk-5)
  env_steps: 4500000                     # not in paper (D-walk-5)
  generations: 3000                      # not in paper (D-walk-5)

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

stability:                               # not in paper: issue 24's stability evaluation (D-analysis-12 … 15)
  flat_horizon_s: 60.0
  flat_start_states: 16
  settle_s: 5.0
  phases: [0.0, 0.25, 0.5, 0.75]
  survive_s: 5.0
  bisection_iterations: 8
  step_y_m: 5.0
  step_directions: [down, up]
  step_max_height_m: 0.2
  step_pass_m: 2.0
  step_max_s: 30.0
  push_directions: [lateral, sagittal]
  push_max_impulse_ns: 60.0
  contact_height_m: 0.005
  ladder_min_walked_terrains: 3
  sensitivity:                           # not in paper (D-analysis-16)
    floor_step_m: 0.003
    lateral_impulse_ns: 1.5
    horizon_strides: 15
    starts: 4
    max_s: 60.0
    margin_s: 2.0
  fall_cause:                            # not in paper (D-analysis-17)
    large_roll_factor: 3.0
    large_roll_min_rad: 0.01

tune:
  n_trials: 12
  n_startup_trials: 4                    # §3.5: "a few random evaluations" before the GP
  sampler_seed: 0
  generations: 100                      # not in paper: generations per tuning trial
  mode: normal
  batch_size: [64, 512]                  # Table 4: 256 inside
  actor_lr: [1.0e-5, 1.0e-3]             # Table 4: 1e-4 inside
  critic_lr: [5.0e-5, 5.0e-3]            # Table 4: 5e-4 inside
