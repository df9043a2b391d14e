# armswing default configuration — the budget a laptop-class 2-core machine runs overnight
# (`snakemake --cores 2`). Every number carries the paper's value and section beside it;
# values the paper does not give are marked "not in paper" and explained in paper/DEVIATIONS.md.
# The paper's own full setting is workflow/configs/paper.yaml; the CI smoke setting is
# workflow/configs/smoke.yaml. The schema is src/armswing/schemas/config.schema.yaml.

modes: [normal, anti_normal, fixed]      # §4, Table 5: the three arm configurations
seeds: [0, 1, 2, 3, 4]                   # §3.5: five independent seeds per condition
terrain_seeds: [0, 1, 2, 3, 4]           # §4, Table 8: five terrain realisations, same for every mode

# Constructor arguments of armswing/Walker-v0 (src/armswing/sim/env.py documents each one).
env:
  control_dt_s: 0.025                    # Table 4: sample time 0.025 s
  physics_dt_s: 0.005                    # not in paper: 5 MuJoCo steps per control step
  action_mode: setpoint                  # torque | setpoint; paper §2 says torque inputs, MATLAB's example uses set-points (DEVIATIONS D3)
  torque_limit_nm: 100.0                 # not in paper: MATLAB example saturation ±100 N·m
  setpoint_stiffness_nm_per_rad: 150.0   # not in paper: MATLAB example K = 80; 150 measured better (DEVIATIONS D-walk-6)
  setpoint_damping_nms_per_rad: 10.0     # not in paper: MATLAB example B = 1 (hip ζ ≈ 0.1); 10 is the lever that made walking reachable (D-walk-6)
  setpoint_center: initial_pose          # range_mid (MATLAB: a maps onto the joint range) | initial_pose (a = 0 holds the start pose; D-walk-3)
  power_penalty: signed                  # signed | absolute; Table 1 range −1000…4000 W implies signed (DEVIATIONS D4)
  duration_reward: 0.025                 # Table 1 / Table 3: r_d = 0.025 per step upright
  duration_reward_weight: 1.0            # Table 2: w_d = 1
  forward_reward_weight: 2.0             # Table 2: w_f = 2
  lateral_penalty_weight: -5.0           # Table 2: w_l = −5 (on x²)
  vertical_penalty_weight: -10.0         # Table 2: w_v = −10 (on ż²)
  power_penalty_weight: -0.0005          # Table 2: w_p = −0.0005 (on P)
  arm_antiphase_weight: 1.0              # Table 2: w_a1 = 1 (Eq 3.7)
  arm_symmetry_weight: -1.0              # Table 2: w_a2 = −1 (Eq 3.8; Table 3's "+" sign read as a typo, DEVIATIONS D5)
  min_dz_m: -0.5                         # not in paper: MATLAB example, fall when torso drops 0.5 m
  max_abs_x_m: 1.5                       # not in paper: leaving the 3 m wide corridor
  max_tilt_rad: 0.5236                   # not in paper: MATLAB example |roll|,|pitch|,|yaw| ≥ 30°
  no_progress_window_s: 2.0              # not in paper: MATLAB example, terminate if < min travel in the last 2 s
  no_progress_min_m: 0.5                 # not in paper: MATLAB uses 1 m (DEVIATIONS)
  track_length_m: 50.0                   # §4 / Figure 5: 50 m track
  reset_noise_scale: 0.01                # not in paper: uniform noise on initial joint angles (rad) and velocities
  torso_world_damping: 0.0               # not in paper: MATLAB's torso-to-world assist damping; 0 = off
  terrain_rms_height_m: 0.02             # not in paper: rough terrain RMS height (Figure 5 shows cm-scale relief)
  terrain_correlation_length_m: 1.0      # not in paper
  terrain_feature_density_per_m2: 0.2    # not in paper: rounded humps/depressions per m²
  terrain_feature_height_m: 0.03         # not in paper
  terrain_feature_radius_m: 0.3          # not in paper
  terrain_resolution_m: 0.05             # not in paper: heightfield grid spacing

agent:
  algorithm: es_sac                      # es_sac | sac | es (ablations under the same budget)
  network: linear                        # lstm (paper §3.3, Figure 1) | mlp | linear (actor heads on the observation, MLP critics; the CPU budget's, D-walk-9)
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
  actor_output_init_scale: 0.01          # not in paper: factor on the mean head's initial weights: the first policy holds the start pose (D-walk-7)
  obs_normalization: running             # running | none (not in paper)

es:
  population_size: 65                    # §4: 24 (50 % elites = 12); 65 = θ_c/SAC member + 32 mirrored pairs (D-walk-9)
  elite_fraction: 0.5                    # §4: elite fraction 50 %
  sigma_init: 0.5                        # §4: initial standard deviation 0.25; 0.5 escapes the one-step plateau (D-walk-9)
  sigma_final: 0.5                       # not in paper: §3.1 "narrowed near the end"; held constant here (D-walk-9)
  sigma_schedule: exponential            # linear | exponential (not in paper)
  sigma_scale: relative                  # absolute | relative to each tensor's init scale (DEVIATIONS)
  elite_weighting: log_rank              # log_rank | uniform: "weighted mixing" (§4), CEM-RL weights
  evaluations_per_individual: 1          # §4
  train_epochs: 10                       # §4: 50 SAC updates per generation; 10 = MATLAB's default, the budget split (D-walk-9)
  update_scheme: injection               # matlab (SAC actor = θ_c) | injection (SAC actor replaces θ_c only by beating every member, D-walk-9)
  population_update: antithetic          # weighted_mixing (§4, plateaus here) | antithetic (mirrored pairs, OpenAI-ES/ARS step; D-walk-8, D-walk-9)
  step_size: 0.33                        # not in paper: antithetic only, step in noise-scale units (ARS: α/ν = 0.67, × σ 0.5)
  top_directions: 16                     # not in paper: antithetic only; 0 = centred ranks of all pairs, b > 0 = ARS V2-t's b best pairs

train:
  generations: 850                       # §4: 750 (paper); CPU budget here (≤ 60 min a run, two side by side), D-walk-9; 450 until 2026-12-16 (D-walk-19), 700 + 150 with 20 s episodes since (D-walk-21). σ is constant, so raising it extends finished runs (D-walk-11)
  max_episode_steps: 400                 # not in paper: 10 s training episodes (MATLAB example Tf = 60 s)
  late_episode_steps: 800                # not in paper: 20 s training episodes from late_episode_from_generation on (0 = off), D-walk-21
  late_episode_from_generation: 700      # not in paper: the 700-generation run (D-walk-19) continued with 20 s episodes to generation 850
  checkpoint_every: 10                   # generations between resumable checkpoints
  torch_threads: 1
  max_env_steps: 0                       # not in paper: stop once this many env steps are collected (0 = off; the ablation's equal budget)
  walk_probe_every: 10                   # not in paper: walk-check's flat criterion on each 10th generation's best member → time-to-walk
  walk_restarts: 1                       # not in paper: a run whose walk probe never passed is trained once more, afresh with seed + 1000 (D-walk-23); 0 = off
  arm_reward_warmup_generations: 200     # not in paper: Table 2's w_a1, w_a2 × 0 for generations 0–199 (legs first), D-walk-12; no effect in fixed mode
  arm_reward_ramp_generations: 50        # not in paper: then × 1/51 … 50/51, and the paper's weights (× 1) from generation 250 on (D-walk-12)
  arm_phase_guide_gain: {normal: 0.0, anti_normal: 0.75}  # not in paper: shoulder set-points led in the mode's arm-leg phase through the warm-up (0 = off), D-walk-22
  arm_phase_guide_fade_generations: 100  # not in paper: the guide then fades to 0 over generations 200–299; guided generations are never returned
  device: cpu                            # cpu | cuda | auto (cuda if available); not in paper: the paper trained on an RTX 5090

select:                                  # the returned policy (§4: "highest-performing policy at the end of training"); not a training section
  method: walk                           # training_return (hall of fame + final θ_c, best mean 10 s return, D-walk-13) | walk (D-walk-20)
  probe_candidates: 8                    # not in paper: walk-probed members kept as extra candidates (best probe distance)
  episodes: 16                           # not in paper: 20 s flat rollouts per candidate, reset-noise draws shared by the candidates (8 until D-walk-20)
  horizon_s: 20.0                        # not in paper: = evaluate.horizon_s; walk: most episodes meeting walk-check's flat criterion wins

evaluate:
  horizon_s: 20.0                        # not in paper: 800 control steps per evaluation rollout
  deterministic: true                    # mean action (§4 returned policy)

metrics:
  steady_state_skip_s: 2.0               # not in paper: drop the first 2 s (gait start-up)
  contact_debounce_s: 0.05               # not in paper: foot-contact gaps and blips ≤ 50 ms are chatter, not steps (D-walk-9)
  gait_cycle_points: 101                 # 0..100 % of the stride
  phase_portrait_max_samples: 4000

stats:
  bootstrap_resamples: 2000
  bootstrap_seed: 0
  confidence_level: 0.95
  pairwise_correction: holm              # holm | bonferroni | none
  alpha: 0.05

ablation:                                # issue 4: ES-SAC vs its halves at one env-step budget (`snakemake ablation`); not in paper
  mode: normal
  algorithms: [es_sac, sac, es]
  seeds: [0, 1, 2]
  env_steps: 4500000                     # per run; covers the arm-reward warm-up and ramp (ES–SAC normal runs reach generation 250 at 2.9–4.4 M env steps, D-walk-12)
  generations: 3000                      # generation cap for these runs: high, so every algorithm stops on env_steps (plain SAC collects ~1,900 steps a generation)

walk_check:                              # issue 4's criteria for "it walks" (armswing walk-check); not in paper
  flat_horizon_s: 20.0                   # 800 control steps on flat ground without a fall
  rough_distance_m: 20.0                 # distance to cover on each rough terrain seed
  rough_max_s: 60.0                      # time allowed for it
  min_speed_mps: {normal: 1.0, anti_normal: 1.0, fixed: 0.8}   # paper reports 1.54, 1.62, 1.01 m/s (Table 7)
  max_mean_abs_x_m: 0.5                  # mean |X| bound on flat
  min_alternation: 0.8                   # fraction of heel strikes that alternate feet
  min_passing_seeds: 4                   # of 5 seeds per mode
  robustness_start_states: 16            # reported only: from how many other start states (reset seeds 100–115) each policy also walks
  min_rough_success_fraction: 0.6        # policy × terrain pairs covering rough_distance_m without a fall

tune:
  n_trials: 12
  n_startup_trials: 4                    # §3.5: "a few random evaluations" before the GP
  sampler_seed: 0
  generations: 20
  mode: normal
  batch_size: [64, 512]                  # Table 4: 256 inside
  actor_lr: [1.0e-5, 1.0e-3]             # Table 4: 1e-4 inside
  critic_lr: [5.0e-5, 5.0e-3]            # Table 4: 5e-4 inside
