# armswing: what is trained, for `snakemake --cores 2` (how it is measured: workflow/analysis.yaml; schema:
# src/armswing/schemas/config.schema.yaml). Comments: the paper's value and section, or "not in paper" and its
# record in paper/DEVIATIONS.md. The paper's own setting: workflow/configs/paper.yaml.
modes: [normal, anti_normal, fixed]      # §4, Table 5
seeds: [0, 1, 2, 3, 4]                   # §3.5: five seeds per condition
terrain_seeds: [0, 1, 2, 3, 4]           # §4, Table 8: five terrains
seeds_by_mode: {}                        # not in paper: per-mode seeds replacing `seeds`, D-pipeline-6

env:                                     # armswing/Walker-v0's keywords (src/armswing/sim/env.py)
  control_dt_s: 0.025                    # Table 4: 0.025 s
  physics_dt_s: 0.008333333333333333     # not in paper: 3 substeps (D-sim-5)
  action_mode: setpoint                  # §2: torque; not in paper: set-points (D-sim-6)
  torque_limit_nm: 100.0                 # not in paper (D-sim-6)
  setpoint_stiffness_nm_per_rad: 150.0   # not in paper (D-walk-6)
  setpoint_damping_nms_per_rad: 10.0     # not in paper (D-walk-6)
  setpoint_center: initial_pose          # not in paper (D-walk-3)
  power_penalty: signed                  # Table 1: P in −1000…4000 W, signed (D-sim-9)
  duration_reward: 0.025                 # Table 1, Table 3: 0.025
  duration_reward_weight: 1.0            # Table 2: w_d = 1
  forward_reward_weight: 2.0             # Table 2: w_f = 2
  lateral_penalty_weight: -5.0           # Table 2: w_l = −5
  vertical_penalty_weight: -10.0         # Table 2: w_v = −10
  power_penalty_weight: -0.0005          # Table 2: w_p = −0.0005
  arm_antiphase_weight: 1.0              # Table 2: w_a1 = 1
  arm_symmetry_weight: -1.0              # Table 2: w_a2 = −1 (Table 3's "+", D-sim-9)
  min_dz_m: -0.5                         # not in paper (D-sim-10)
  max_abs_x_m: 1.5                       # not in paper (D-sim-10)
  max_tilt_rad: 0.5236                   # not in paper (D-sim-10)
  no_progress_window_s: 2.0              # not in paper (D-sim-10)
  no_progress_min_m: 0.5                 # not in paper (D-sim-10)
  track_length_m: 50.0                   # §4, Figure 5: 50 m
  reset_noise_scale: 0.01                # not in paper (D-sim-7)
  torso_world_damping: 0.0               # not in paper (D-sim-11)
  shoulder_damping_nms_per_rad: 6.0      # not in paper (D-walk-27)

agent:
  algorithm: es_sac                      # §3: ES–SAC
  network: linear                        # §3.3: lstm; not in paper: linear (D-walk-9)
  hidden_size: 256                       # §3.3: FC256
  lstm_hidden_size: 256                  # §3.3: LSTM256
  sequence_length: 8                     # not in paper (D-agent-4)
  burn_in: 4                             # not in paper (D-agent-4)
  gamma: 0.99                            # not in paper (D-agent-7)
  batch_size: 256                        # Table 4: 256
  replay_size: 1000000                   # Table 4: 1e6
  polyak_tau: 0.005                      # Table 4: 5e-3
  warm_start_steps: 1024                 # Table 4: 1024
  epochs_per_update: 2                   # Table 4: 2
  actor_lr: 1.0e-4                       # Table 4: 1e-4
  critic_lr: 5.0e-4                      # Table 4: 5e-4
  alpha_lr: 3.0e-4                       # not in paper (D-agent-6)
  grad_clip_norm: 1.0                    # Table 4: 1
  weight_decay: 1.0e-5                   # Table 4: 1e-5
  initial_alpha: 0.2                     # not in paper (D-agent-6)
  target_entropy_per_action: -1.0        # not in paper (D-agent-6)
  log_std_min: -5.0                      # not in paper (D-agent-1)
  log_std_max: 2.0                       # not in paper (D-agent-1)
  actor_output_init_scale: 0.01          # not in paper (D-walk-7)
  obs_normalization: running             # not in paper (D-agent-15)

es:
  population_size: 65                    # §4: 24; not in paper: 65 (D-walk-9)
  elite_fraction: 0.5                    # §4: 50 %
  sigma_init: 0.5                        # §4: 0.25; not in paper: 0.5 (D-walk-9)
  sigma_final: 0.5                       # not in paper (D-walk-9)
  sigma_schedule: exponential            # not in paper (D-agent-11)
  sigma_scale: relative                  # not in paper (D-agent-11)
  elite_weighting: log_rank              # not in paper (D-agent-12)
  evaluations_per_individual: 1          # §4: 1
  train_epochs: 10                       # §4: 50; not in paper: 10 (D-walk-9)
  update_scheme: injection               # not in paper (D-agent-9, D-walk-9)
  population_update: antithetic          # §4: weighted_mixing; not in paper: antithetic (D-walk-8)
  step_size: 0.33                        # not in paper (D-walk-8)
  top_directions: 16                     # not in paper (D-walk-9)
  sac_member_deterministic: true         # §3.2: sampled; not in paper: its mean action (D-walk-26)

train:
  generations: 850                       # §4: 750; not in paper: 850 (D-walk-21)
  max_episode_steps: 400                 # not in paper (D-pipeline-1)
  late_episode_steps: 800                # not in paper (D-walk-21)
  late_episode_from_generation: 700      # not in paper (D-walk-21)
  checkpoint_every: 10                   # not in paper (D-agent-18)
  torch_threads: 1                       # not in paper (D-pipeline-5)
  max_env_steps: 0                       # not in paper (D-walk-5)
  walk_probe_every: 10                   # not in paper (D-walk-4)
  walk_restarts: 7                       # not in paper (D-walk-23)
  walk_abort_generation: 600             # not in paper (D-walk-30)
  return_abort: {generation: 200, min_return: 300.0}  # not in paper (D-walk-31)
  push_max_impulse_ns: 10.0              # not in paper (D-walk-25)
  push_interval_s: 2.0                   # not in paper (D-walk-25)
  randomize_friction: 0.3                # not in paper (D-walk-29)
  randomize_mass: 0.1                    # not in paper (D-walk-29)
  randomize_actuator_gain: 0.1           # not in paper (D-walk-29)
  obs_noise_std: 0.05                    # not in paper (D-walk-29)
  common_random_numbers: true            # not in paper (D-walk-25)
  max_tilt_rad: 0.35                     # not in paper (D-walk-25)
  reset_noise_scale: 0.03                # not in paper (D-walk-25)
  arm_reward_warmup_generations: 200     # not in paper (D-walk-12)
  arm_reward_ramp_generations: 50        # not in paper (D-walk-12)
  arm_phase_guide_gain: {normal: 0.0, anti_normal: 0.75}  # not in paper (D-walk-22)
  arm_phase_guide_fade_generations: 100  # not in paper (D-walk-22)
  walk_probe_min_arm_phase_corr: {normal: 0.5, anti_normal: 0.0}  # not in paper (D-walk-32)
  process_noise_torso_n: 0.0            # not in paper (D-walk-34)
  process_noise_foot_n: 0.0             # not in paper (D-walk-34)
  touchdown_impulse_ns: 0.0             # not in paper (D-walk-34)
  phase_penalty: {normal: {weight: 0.0, bar: 0.5}, anti_normal: {weight: 0.0, bar: 0.5}}  # not in paper (D-walk-33)
  init: shared_legs                      # §4: from scratch (init scratch); not in paper: shared_legs (D-walk-33)
  shared_legs:                           # not in paper: the continuation under init shared_legs (D-walk-33)
    generations: 100
    arm_gain: 0.25
    obs_prior_samples: 26000             # one generation's samples (65 members × 400 steps)
    sigma: 0.5
    arm_reward_warmup_generations: 0
    arm_reward_ramp_generations: 0
    arm_phase_guide_gain: {normal: 0.0, anti_normal: 0.0}
    walk_probe_min_arm_phase_corr: {normal: 0.5, anti_normal: 0.5}
    late_episode_steps: 800              # the parent's last episode cap, 20 s, from the continuation's generation 0 (D-walk-35)
    late_episode_from_generation: 0
    walk_restarts: 0
    walk_abort_generation: 0
    return_abort: {generation: 0, min_return: 0.0}
    phase_penalty: {normal: {weight: 2000.0, bar: 0.5}, anti_normal: {weight: 2000.0, bar: 0.5}}
  device: cpu                            # not in paper (D-agent-19)

select:                                  # the returned policy, §4: "highest-performing policy"
  method: walk                           # not in paper (D-walk-20)
  probe_candidates: 8                    # not in paper (D-walk-20)
  episodes: 16                           # not in paper (D-walk-20)
  horizon_s: 20.0                        # not in paper (D-walk-20)
  push_max_impulse_ns: 10.0              # not in paper (D-walk-25)
  push_interval_s: 2.0                   # not in paper (D-walk-25)
  min_arm_phase_corr: 0.5                # not in paper (D-walk-27)
