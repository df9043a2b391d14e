$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "https://armswing.invalid/schemas/config.schema.yaml"
title: armswing pipeline configuration
description: >
  The contract of config.yaml. Every key has a `default` equal to its value in the top-level
  config.yaml (the 2-core overnight budget); armswing.config.load_config and the Snakefile
  (snakemake.utils.validate) fill missing keys from these defaults and reject unknown keys,
  values outside the closed sets and out-of-range numbers. Also reachable as
  workflow/schemas/config.schema.yaml (a symlink).
type: object
additionalProperties: false

$defs:
  arm_mode:
    type: string
    enum: [normal, anti_normal, fixed]
  nonneg_int:
    type: integer
    minimum: 0
  pos_int:
    type: integer
    minimum: 1
  pos_number:
    type: number
    exclusiveMinimum: 0
  nonneg_number:
    type: number
    minimum: 0
  weight:
    type: number
    description: a reward weight (any sign; Table 2 gives costs as negative weights)
  probability:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1

properties:
  modes:
    description: arm configurations to train and evaluate (§4, Table 5)
    type: array
    items: {$ref: "#/$defs/arm_mode"}
    minItems: 1
    uniqueItems: true
    default: [normal, anti_normal, fixed]
  seeds:
    description: training seeds per mode (§3.5)
    type: array
    items: {$ref: "#/$defs/nonneg_int"}
    minItems: 1
    uniqueItems: true
    default: [0, 1, 2, 3, 4]
  seeds_by_mode:
    description: >
      per-mode seed lists that replace `seeds` for the modes they name (not in paper, D-pipeline-6), e.g.
      a partial result set of one seed per mode; {} = every mode runs `seeds`
    type: object
    propertyNames: {$ref: "#/$defs/arm_mode"}
    additionalProperties:
      type: array
      items: {$ref: "#/$defs/nonneg_int"}
      minItems: 1
      uniqueItems: true
    default: {}
  policies:
    description: >
      where evaluation takes the policies from (not in paper, D-pipeline-6): trained = results/train,
      training whatever is missing; shipped = the released set's train/ under release_dir, training nothing
    type: string
    enum: [trained, shipped]
    default: trained
  release_dir:
    description: >
      the released result set (not in paper, D-pipeline-6): written by `snakemake release`, read by
      policies=shipped; a relative path is taken from the repository's root
    type: string
    minLength: 1
    default: paper/results
  release_max_mb:
    description: the released set's size cap in MB (not in paper, D-pipeline-6); per-rollout evaluation files ship only within it
    $ref: "#/$defs/pos_number"
    default: 28
  terrain_seeds:
    description: rough-terrain realisations, evaluated as rough0..rough{n-1} (§4, Table 8)
    type: array
    items: {$ref: "#/$defs/nonneg_int"}
    minItems: 1
    uniqueItems: true
    default: [0, 1, 2, 3, 4]

  env:
    description: constructor keywords of armswing/Walker-v0 (arm_mode, terrain, terrain_seed come from wildcards)
    type: object
    additionalProperties: false
    default: {}
    properties:
      control_dt_s: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.025}
      physics_dt_s: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.008333333333333333}
      action_mode: {type: string, enum: [torque, setpoint], default: setpoint}
      torque_limit_nm: {$ref: "#/$defs/pos_number", default: 100.0}
      setpoint_stiffness_nm_per_rad: {$ref: "#/$defs/nonneg_number", default: 150.0}
      setpoint_damping_nms_per_rad: {$ref: "#/$defs/nonneg_number", default: 10.0}
      setpoint_center: {type: string, enum: [range_mid, initial_pose], default: initial_pose}
      power_penalty: {type: string, enum: [signed, absolute], default: signed}
      duration_reward: {type: number, default: 0.025}
      duration_reward_weight: {$ref: "#/$defs/weight", default: 1.0}
      forward_reward_weight: {$ref: "#/$defs/weight", default: 2.0}
      lateral_penalty_weight: {$ref: "#/$defs/weight", default: -5.0}
      vertical_penalty_weight: {$ref: "#/$defs/weight", default: -10.0}
      power_penalty_weight: {$ref: "#/$defs/weight", default: -0.0005}
      arm_antiphase_weight: {$ref: "#/$defs/weight", default: 1.0}
      arm_symmetry_weight: {$ref: "#/$defs/weight", default: -1.0}
      min_dz_m: {type: number, maximum: 0, default: -0.5}
      max_abs_x_m: {$ref: "#/$defs/pos_number", default: 1.5}
      max_tilt_rad: {type: number, exclusiveMinimum: 0, maximum: 3.1416, default: 0.5236}
      no_progress_window_s: {$ref: "#/$defs/nonneg_number", default: 2.0}
      no_progress_min_m: {$ref: "#/$defs/nonneg_number", default: 0.5}
      track_length_m: {$ref: "#/$defs/pos_number", default: 50.0}
      reset_noise_scale: {$ref: "#/$defs/nonneg_number", default: 0.01}
      torso_world_damping: {$ref: "#/$defs/nonneg_number", default: 0.0}
      shoulder_damping_nms_per_rad:
        description: "the shoulders' passive joint damping in N·m·s/rad (not in paper: MATLAB's example 6, D-sim-1, D-walk-27); 6 is the model's constant and leaves the model byte-identical; no effect with fixed arms"
        $ref: "#/$defs/nonneg_number"
        default: 6.0
      terrain_rms_height_m: {$ref: "#/$defs/nonneg_number", default: 0.02}
      terrain_correlation_length_m: {$ref: "#/$defs/pos_number", default: 1.0}
      terrain_feature_density_per_m2: {$ref: "#/$defs/nonneg_number", default: 0.2}
      terrain_feature_height_m: {$ref: "#/$defs/nonneg_number", default: 0.03}
      terrain_feature_radius_m: {$ref: "#/$defs/pos_number", default: 0.3}
      terrain_resolution_m: {$ref: "#/$defs/pos_number", default: 0.05}

  agent:
    description: SAC agent and networks (§3.2–3.3, Table 4)
    type: object
    additionalProperties: false
    default: {}
    properties:
      algorithm: {type: string, enum: [es_sac, sac, es], default: es_sac}
      network: {type: string, enum: [lstm, mlp, linear], default: linear}
      hidden_size: {$ref: "#/$defs/pos_int", default: 256}
      lstm_hidden_size: {$ref: "#/$defs/pos_int", default: 256}
      sequence_length: {$ref: "#/$defs/pos_int", default: 8}
      burn_in: {$ref: "#/$defs/nonneg_int", default: 4}
      gamma: {type: number, minimum: 0, maximum: 1, default: 0.99}
      batch_size: {$ref: "#/$defs/pos_int", default: 256}
      replay_size: {$ref: "#/$defs/pos_int", default: 1000000}
      polyak_tau: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.005}
      warm_start_steps: {$ref: "#/$defs/nonneg_int", default: 1024}
      epochs_per_update: {$ref: "#/$defs/pos_int", default: 2}
      actor_lr: {$ref: "#/$defs/pos_number", default: 1.0e-4}
      critic_lr: {$ref: "#/$defs/pos_number", default: 5.0e-4}
      alpha_lr: {$ref: "#/$defs/pos_number", default: 3.0e-4}
      grad_clip_norm: {$ref: "#/$defs/pos_number", default: 1.0}
      weight_decay: {$ref: "#/$defs/nonneg_number", default: 1.0e-5}
      initial_alpha: {$ref: "#/$defs/pos_number", default: 0.2}
      target_entropy_per_action: {type: number, default: -1.0}
      log_std_min: {type: number, default: -5.0}
      log_std_max: {type: number, default: 2.0}
      actor_output_init_scale:
        description: "factor on the actor's mean-head weights and bias at initialisation (1 = PyTorch's default; 0.01 makes the first policy's mean action ~0, the set-point centre); the ES noise scale keeps the default init's"
        type: number
        minimum: 0
        default: 0.01
      obs_normalization: {type: string, enum: [running, none], default: running}

  es:
    description: evolution strategy (§3.1, §4)
    type: object
    additionalProperties: false
    default: {}
    properties:
      population_size: {type: integer, minimum: 2, default: 65}
      elite_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5}
      sigma_init: {$ref: "#/$defs/nonneg_number", default: 0.5}
      sigma_final: {$ref: "#/$defs/nonneg_number", default: 0.5}
      sigma_schedule: {type: string, enum: [linear, exponential], default: exponential}
      sigma_scale: {type: string, enum: [absolute, relative], default: relative}
      elite_weighting: {type: string, enum: [log_rank, uniform], default: log_rank}
      evaluations_per_individual: {$ref: "#/$defs/pos_int", default: 1}
      train_epochs: {$ref: "#/$defs/nonneg_int", default: 10}
      update_scheme: {type: string, enum: [matlab, injection], default: injection}
      population_update:
        description: "how θ_c moves: weighted_mixing of the elites (§4, the paper's) or antithetic (mirrored pairs, rank-normalised gradient step as in OpenAI-ES/ARS; not the paper's)"
        enum: [weighted_mixing, antithetic]
        default: antithetic
      step_size:
        description: "antithetic only: step in units of each parameter's noise scale per generation"
        type: number
        exclusiveMinimum: 0
        default: 0.33
      top_directions:
        description: "antithetic only: 0 = every pair by centred ranks (OpenAI-ES); b > 0 = the b best pairs by raw return differences over their std (ARS V2-t)"
        type: integer
        minimum: 0
        default: 16
      sac_member_deterministic:
        description: "es_sac: the SAC actor's member acts with its mean action, as every ES member does, so that injection compares like with like (not in paper, D-walk-26); false = it samples its actions (the paper's exploration)"
        type: boolean
        default: true

  train:
    description: training budget and bookkeeping
    type: object
    additionalProperties: false
    default: {}
    properties:
      generations: {$ref: "#/$defs/pos_int", default: 850}
      max_episode_steps: {$ref: "#/$defs/pos_int", default: 400}
      late_episode_steps:
        description: "training episode cap from train.late_episode_from_generation on (0 = max_episode_steps throughout; D-walk-21)"
        $ref: "#/$defs/nonneg_int"
        default: 800
      late_episode_from_generation:
        description: "first generation whose episodes are capped at train.late_episode_steps"
        $ref: "#/$defs/nonneg_int"
        default: 700
      checkpoint_every: {$ref: "#/$defs/pos_int", default: 10}
      torch_threads: {$ref: "#/$defs/pos_int", default: 1}
      max_env_steps:
        description: "stop training once this many environment steps are collected (0 = only train.generations limits it); the ablation's equal budget"
        type: integer
        minimum: 0
        default: 0
      walk_probe_every:
        description: "every this many generations, roll the generation's best member out with walk-check's flat criterion; the first pass is the time-to-walk. 0 = off"
        type: integer
        minimum: 0
        default: 10
      walk_restarts:
        description: "not in paper (DEVIATIONS D-walk-23): a run none of whose walk probes met the flat criterion is followed by a fresh attempt with seed + 1000·k (k = 1 … walk_restarts), until one's probe passes; that attempt is returned, else the attempt whose returned policy walks and survives most. Needs walk_probe_every > 0; off (0) under train.max_env_steps (the ablation). 0 = off"
        type: integer
        minimum: 0
        default: 7
      walk_abort_generation:
        description: "not in paper (DEVIATIONS D-walk-30): an attempt that a restart follows (train.walk_restarts) ends at this generation if none of its walk probes has met the flat criterion by then, and the next attempt starts; the last attempt trains the whole schedule. 0 = off (every attempt trains train.generations)"
        type: integer
        minimum: 0
        default: 600
      return_abort:
        description: "not in paper (DEVIATIONS D-walk-31): an attempt that a restart follows (train.walk_restarts) ends at `generation` if none of its walk probes has met the flat criterion and its best population return (pop_return_max), averaged over the 10 generations before `generation`, is below `min_return`; the next attempt starts. Return units depend on the reward weights and episode cap: re-set it when they change. generation 0 = off"
        type: object
        additionalProperties: false
        properties:
          generation: {type: integer, minimum: 0, default: 200}
          min_return: {type: number, default: 300.0}
        default: {generation: 200, min_return: 300.0}
      push_max_impulse_ns:
        description: "fitness under perturbation (not in paper, DEVIATIONS D-walk-25): the largest torso push (N·s, uniform horizontal direction and magnitude in [0, this]) in each train.push_interval_s window of every training episode after the first, drawn afresh every generation and shared by every member (armswing.agent.perturb). 0 = off"
        type: number
        minimum: 0
        default: 10.0
      push_interval_s:
        description: "one training push per window of this length, at a uniform time inside it (not in paper, D-walk-25)"
        type: number
        exclusiveMinimum: 0
        default: 2.0
      randomize_friction:
        description: "dynamics randomisation (not in paper, DEVIATIONS D-walk-29): every generation the contacts' sliding friction is scaled by one draw uniform in [1 − this, 1 + this], shared by every member (they share one model); 0 = off"
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.3
      randomize_mass:
        description: "dynamics randomisation (D-walk-29): every generation each body's mass and inertia are scaled by a draw of its own, uniform in [1 − this, 1 + this], shared by every member; 0 = off"
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.1
      randomize_actuator_gain:
        description: "dynamics randomisation (D-walk-29): every generation the actuators' gain and bias (set-point stiffness and damping) are scaled by one draw uniform in [1 − this, 1 + this], shared by every member; 0 = off"
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.1
      obs_noise_std:
        description: "dynamics randomisation (D-walk-29): Gaussian noise of this standard deviation (in units of the running observation std) added to every observation the population's policies see, the same draws for every member, fresh every generation; 0 = off"
        type: number
        minimum: 0
        default: 0.05
      common_random_numbers:
        description: "every member's k-th training episode starts from the same reset-noise draw (not in paper, D-walk-25); false = a draw of its own per member"
        type: boolean
        default: true
      max_tilt_rad:
        description: "the training env's tilt limit in place of env.max_tilt_rad, a pitch margin (not in paper, D-walk-25); null = the env's (evaluation keeps env.max_tilt_rad)"
        type: [number, "null"]
        exclusiveMinimum: 0
        default: 0.35
      reset_noise_scale:
        description: "the training env's reset noise in place of env.reset_noise_scale (not in paper, D-walk-25); null = the env's"
        type: [number, "null"]
        minimum: 0
        default: 0.03
      arm_reward_warmup_generations:
        description: "arm-reward curriculum (not in paper, DEVIATIONS D-walk-12): generations at the start of training with the arm terms w_a1, w_a2 switched off (0 = the paper's reward from the start); no effect in fixed mode"
        type: integer
        minimum: 0
        default: 200
      arm_reward_ramp_generations:
        description: "arm-reward curriculum: generations after the warm-up over which the arm weights rise in equal steps to Table 2's values"
        type: integer
        minimum: 0
        default: 50
      arm_phase_guide_gain:
        description: "arm-phase guide (not in paper, DEVIATIONS D-walk-22), per swinging mode: through the arm-reward warm-up each shoulder's set-point is moved by gain × s × (θLh − θRh)/2 (right; minus that for the left, s = the mode's hip sign of Eq 3.7), a counter-phase arm swing in the mode's phase, fading to 0 over arm_phase_guide_fade_generations; 0 = off; no effect in fixed mode"
        type: object
        additionalProperties: false
        properties:
          normal: {type: number, minimum: 0, default: 0.0}
          anti_normal: {type: number, minimum: 0, default: 0.75}
        default: {normal: 0.0, anti_normal: 0.75}
      walk_probe_min_arm_phase_corr:
        description: "not in paper (DEVIATIONS D-walk-32; pilot P10), per swinging mode: the walk probe (walk_probe_every) counts a walk only when both shoulders' phase correlation with the mode's hip (armswing.modes) is at least this too, so an attempt that walks out of phase is followed by a fresh one (walk_restarts) or ended at walk_abort_generation; the probe archive ranks by the same reading; 0 = walk-check's flat criterion alone (corr > 0); no effect in fixed mode"
        type: object
        additionalProperties: false
        properties:
          normal: {type: number, minimum: 0, maximum: 1, default: 0.5}
          anti_normal: {type: number, minimum: 0, maximum: 1, default: 0.0}
        default: {normal: 0.5, anti_normal: 0.0}
      arm_phase_guide_fade_generations:
        description: "arm-phase guide: generations after the arm-reward warm-up over which the guide falls in equal steps to 0 (its generations never enter the returned-policy candidates)"
        type: integer
        minimum: 0
        default: 100
      process_noise_torso_n:
        description: "frequent small disturbances in training (not in paper, DEVIATIONS D-walk-34): the standard deviation (N, per axis) of a zero-mean Gaussian world force on the torso, drawn afresh at every control step and every generation, shared by every member (common random numbers); 0 = off"
        type: number
        minimum: 0
        default: 0.0
      process_noise_foot_n:
        description: "the same (D-walk-34) on each foot; 0 = off"
        type: number
        minimum: 0
        default: 0.0
      touchdown_impulse_ns:
        description: "D-walk-34: a foot that touches down is kicked for one control step by a horizontal impulse of uniform direction and magnitude uniform in [0, this] N·s, drawn per step and shared by every member; 0 = off"
        type: number
        minimum: 0
        default: 0.0
      phase_penalty:
        description: "not in paper (DEVIATIONS D-walk-33), per swinging mode: each ES member's fitness loses weight × max(0, bar − c) per training episode, c = the weaker shoulder's correlation with its partner hip in the mode's phase (armswing.modes.mode_phase_correlation) in that member's own rollout, an undefined c counting as −1; the antithetic step, SAC's injection test and the hall of fame read the penalised fitness, the learning curve's returns, the walk probe and return_abort the Table 3 return; weight 0 = off; no effect in fixed mode"
        type: object
        additionalProperties: false
        properties:
          normal: {type: object, additionalProperties: false, default: {weight: 0.0, bar: 0.5}, properties: {weight: {type: number, minimum: 0, default: 0.0}, bar: {type: number, minimum: -1, maximum: 1, default: 0.5}}}
          anti_normal: {type: object, additionalProperties: false, default: {weight: 0.0, bar: 0.5}, properties: {weight: {type: number, minimum: 0, default: 0.0}, bar: {type: number, minimum: -1, maximum: 1, default: 0.5}}}
        default: {normal: {weight: 0.0, bar: 0.5}, anti_normal: {weight: 0.0, bar: 0.5}}
      init:
        description: "not in paper (DEVIATIONS D-walk-33): where a run starts. scratch = a fresh actor (the paper's protocol, §4); shared_legs = fixed/seed{s} is trained from scratch as the parent (fixed/seed{s}/parent/) and all three modes continue from its policy for train.shared_legs.generations, the swinging modes with the mode's phase law written into the shoulder rows. Needs agent.network linear"
        type: string
        enum: [scratch, shared_legs]
        default: shared_legs
      shared_legs:
        description: "not in paper (DEVIATIONS D-walk-33): the continuation's settings under train.init shared_legs; each key named like a train key replaces it in the continuation (its generation counter restarts at 0)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          generations: {description: "generations of each continuation (the three modes alike)", $ref: "#/$defs/pos_int", default: 100}
          arm_gain:
            description: "g of the phase law written into the shoulder rows at the start: a = g × (forward swing of the partner hip about its start angle) / (the shoulder's set-point half-range)"
            type: number
            minimum: 0
            default: 0.25
          obs_prior_samples:
            description: "the weight, in observations, of the parent's observation statistics in the continuation's running statistics (the parent's policy.pt stores no count); the shoulder entries start from the continuation's own data"
            type: integer
            minimum: 1
            default: 26000
          sigma: {description: "es.sigma_init and es.sigma_final of the continuation (constant σ)", type: number, exclusiveMinimum: 0, default: 0.5}
          arm_reward_warmup_generations: {type: integer, minimum: 0, default: 0}
          arm_reward_ramp_generations: {type: integer, minimum: 0, default: 0}
          arm_phase_guide_gain:
            type: object
            additionalProperties: false
            properties: {normal: {type: number, minimum: 0, default: 0.0}, anti_normal: {type: number, minimum: 0, default: 0.0}}
            default: {normal: 0.0, anti_normal: 0.0}
          walk_probe_min_arm_phase_corr:
            type: object
            additionalProperties: false
            properties: {normal: {type: number, minimum: 0, maximum: 1, default: 0.5}, anti_normal: {type: number, minimum: 0, maximum: 1, default: 0.5}}
            default: {normal: 0.5, anti_normal: 0.5}
          late_episode_steps: {$ref: "#/$defs/nonneg_int", default: 800}  # D-walk-35
          late_episode_from_generation: {$ref: "#/$defs/nonneg_int", default: 0}
          walk_restarts: {type: integer, minimum: 0, default: 0}
          walk_abort_generation: {type: integer, minimum: 0, default: 0}
          return_abort:
            type: object
            additionalProperties: false
            properties:
              generation: {type: integer, minimum: 0, default: 0}
              min_return: {type: number, default: 0.0}
            default: {generation: 0, min_return: 0.0}
          phase_penalty:
            type: object
            additionalProperties: false
            properties:
              normal: {type: object, additionalProperties: false, default: {weight: 2000.0, bar: 0.5}, properties: {weight: {type: number, minimum: 0, default: 2000.0}, bar: {type: number, minimum: -1, maximum: 1, default: 0.5}}}
              anti_normal: {type: object, additionalProperties: false, default: {weight: 2000.0, bar: 0.5}, properties: {weight: {type: number, minimum: 0, default: 2000.0}, bar: {type: number, minimum: -1, maximum: 1, default: 0.5}}}
            default: {normal: {weight: 2000.0, bar: 0.5}, anti_normal: {weight: 2000.0, bar: 0.5}}
      device:
        description: "where the SAC learner and the population actor run; auto = cuda if torch.cuda.is_available() else cpu"
        type: string
        enum: [cpu, cuda, auto]
        default: cpu

  select:
    description: >
      how the returned policy (§4: "the highest-performing policy at the end of training") is chosen
      among the training run's candidates (not in paper, DEVIATIONS D-walk-20). Not a training section:
      it never changes what a generation does, so editing it re-runs only the choice at the end of the
      train rule (the run resumes from its finished checkpoint).
    type: object
    additionalProperties: false
    default: {}
    properties:
      method:
        description: "training_return: hall of fame + final θ_c, re-evaluated on ⌊N/4⌋ episodes of the training horizon, best mean return; walk: hall of fame + probe archive + final θ_c, each rolled out as walk-check does from the same select.episodes reset draws, most episodes meeting walk-check's flat criterion wins, then most survived, then the longest mean distance (D-walk-20)"
        enum: [training_return, walk]
        default: walk
      probe_candidates:
        description: "walk-probed members (every train.walk_probe_every generations, paper reward) kept as extra candidates, the best by probe distance; walk only"
        $ref: "#/$defs/nonneg_int"
        default: 8
      episodes:
        description: "walk only: deterministic flat-ground rollouts per candidate, each from its own reset-noise draw (not the evaluation's seeds)"
        $ref: "#/$defs/pos_int"
        default: 16
      horizon_s:
        description: "walk only: rollout length in seconds (control steps = horizon_s / env.control_dt_s)"
        $ref: "#/$defs/pos_number"
        default: 20.0
      push_max_impulse_ns:
        description: "walk only: torso pushes during the choice's rollouts, one per select.push_interval_s window after the first, the same for every candidate (armswing.agent.perturb, D-walk-25); 0 = none"
        type: number
        minimum: 0
        default: 10.0
      push_interval_s:
        description: "walk only: one push per window of this length (D-walk-25)"
        type: number
        exclusiveMinimum: 0
        default: 2.0
      min_arm_phase_corr:
        description: "walk only (not in paper, D-walk-27): a selection rollout counts as walking only when both shoulders' arm–leg phase correlation in the mode's phase (armswing.modes.arm_leg_phase_correlation) is at least this, besides walk-check's > 0; 0 = off (walk-check's criterion alone); no effect in fixed mode"
        type: number
        minimum: 0
        maximum: 1
        default: 0.5

  evaluate:
    description: evaluation rollouts of the returned policies
    type: object
    additionalProperties: false
    default: {}
    properties:
      horizon_s: {$ref: "#/$defs/pos_number", default: 20.0}
      deterministic: {type: boolean, default: true}
      relief_ladder_m:
        description: "rough-terrain RMS heights (m, each > 0) of the stability evaluation's relief ladder: every terrain seed at each of them; 0.02 is Table 8's terrain (D-analysis-12)"
        type: array
        items: {$ref: "#/$defs/pos_number"}
        minItems: 1
        default: [0.0025, 0.005, 0.01, 0.02]

  metrics:
    description: gait metrics from the evaluation rollouts
    type: object
    additionalProperties: false
    default: {}
    properties:
      steady_state_skip_s: {$ref: "#/$defs/nonneg_number", default: 2.0}
      contact_debounce_s: {$ref: "#/$defs/nonneg_number", default: 0.05}
      gait_cycle_points: {type: integer, minimum: 2, default: 101}
      phase_portrait_max_samples: {$ref: "#/$defs/pos_int", default: 4000}

  stats:
    description: statistics for Tables 6–8
    type: object
    additionalProperties: false
    default: {}
    properties:
      bootstrap_resamples: {$ref: "#/$defs/pos_int", default: 2000}
      bootstrap_seed: {$ref: "#/$defs/nonneg_int", default: 0}
      confidence_level: {$ref: "#/$defs/probability", default: 0.95}
      pairwise_correction: {type: string, enum: [holm, bonferroni, none], default: holm}
      alpha: {$ref: "#/$defs/probability", default: 0.05}

  protocol:
    description: "the training protocol's effect on the swinging modes (issue 38, D-walk-33; rule protocol); not in paper"
    type: object
    additionalProperties: false
    default: {}
    properties:
      scratch_dir:
        description: "the from-scratch swinging policies ({mode}/seed{s}/policy.pt) compared with this set's runs; relative paths are the repository's"
        type: string
        default: paper/baselines/scratch
  ablation:
    description: "ES-SAC against plain SAC and plain ES at one env-step budget (issue 4; snakemake ablation); not in paper"
    type: object
    additionalProperties: false
    default: {}
    properties:
      mode: {enum: [normal, anti_normal, fixed], default: normal}
      algorithms:
        type: array
        items: {enum: [es_sac, sac, es]}
        minItems: 1
        uniqueItems: true
        default: [es_sac, sac, es]
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: [0, 1, 2]
      env_steps:
        description: "environment steps each run may collect (train.max_env_steps for these runs)"
        type: integer
        minimum: 1
        default: 4500000
      generations:
        description: "generation cap for these runs (train.generations for them); 0 = train.generations. Set it high so that env_steps, not the cap, ends every run"
        type: integer
        minimum: 0
        default: 3000
  walk_check:
    description: "issue 4's walking criteria, measured by armswing walk-check from deterministic rollouts"
    type: object
    additionalProperties: false
    default: {}
    properties:
      flat_horizon_s: {$ref: "#/$defs/pos_number", default: 20.0}
      rough_distance_m: {$ref: "#/$defs/pos_number", default: 20.0}
      rough_max_s: {$ref: "#/$defs/pos_number", default: 60.0}
      min_speed_mps:
        type: object
        additionalProperties: false
        default: {}
        properties:
          normal: {$ref: "#/$defs/nonneg_number", default: 1.0}
          anti_normal: {$ref: "#/$defs/nonneg_number", default: 1.0}
          fixed: {$ref: "#/$defs/nonneg_number", default: 0.8}
      max_mean_abs_x_m: {$ref: "#/$defs/pos_number", default: 0.5}
      min_alternation: {type: number, minimum: 0, maximum: 1, default: 0.8}
      min_passing_seeds: {$ref: "#/$defs/pos_int", default: 4}
      robustness_start_states:
        description: "other start states (reset seeds 100, 101, …) each policy is also rolled out from on flat ground; walk-check reports from how many it meets the flat criterion (not part of the verdict); 0 = none, at most 900"
        type: integer
        minimum: 0
        maximum: 900
        default: 16
      min_rough_success_fraction: {type: number, minimum: 0, maximum: 1, default: 0.6}

  clips:
    description: "the report's gait clips (armswing clips, issue 40): per mode, the guard seed's steady walk on flat ground and on the lowest relief-ladder level it covers, as animated WebP"
    type: object
    additionalProperties: false
    default: {}
    properties:
      start_s: {description: "the clip starts here (s into the rollout), in the steady state", $ref: "#/$defs/nonneg_number", default: 2.0}
      duration_s: {description: "clip length (s of simulated time)", $ref: "#/$defs/pos_number", default: 6.0}
      fps: {description: "frames per second of simulated time (played in real time)", $ref: "#/$defs/pos_int", default: 20}
      width: {description: "frame width (px)", type: integer, minimum: 64, maximum: 1920, default: 400}
      height: {description: "frame height (px)", type: integer, minimum: 64, maximum: 1080, default: 300}
      quality: {description: "WebP quality, 0-100 (lossy)", type: integer, minimum: 0, maximum: 100, default: 50}

  stability:
    description: "the stability evaluation (armswing stability): flat staying power, step-down/up and push tolerance, margins (D-analysis-12 … D-analysis-15)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      flat_horizon_s: {$ref: "#/$defs/pos_number", default: 60.0}
      flat_start_states:
        description: "start states of the flat staying-power rollouts: reset seeds 2000, 2001, … (no other stage uses them); at most 1000"
        type: integer
        minimum: 1
        maximum: 1000
        default: 16
      settle_s: {$ref: "#/$defs/nonneg_number", default: 5.0}
      phases:
        description: "gait phases of the disturbances, as fractions [0, 1) of the stride after a right heel strike"
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        minItems: 1
        default: [0.0, 0.25, 0.5, 0.75]
      survive_s: {$ref: "#/$defs/pos_number", default: 5.0}
      bisection_iterations: {$ref: "#/$defs/nonneg_int", default: 8}
      step_y_m: {$ref: "#/$defs/pos_number", default: 5.0}
      step_directions:
        type: array
        items: {type: string, enum: [down, up]}
        minItems: 1
        uniqueItems: true
        default: [down, up]
      step_max_height_m: {$ref: "#/$defs/pos_number", default: 0.2}
      step_pass_m: {$ref: "#/$defs/pos_number", default: 2.0}
      step_max_s: {$ref: "#/$defs/pos_number", default: 30.0}
      push_directions:
        description: "lateral: +x (towards the robot's right); sagittal: +y (forward)"
        type: array
        items: {type: string, enum: [lateral, sagittal]}
        minItems: 1
        uniqueItems: true
        default: [lateral, sagittal]
      push_max_impulse_ns: {$ref: "#/$defs/pos_number", default: 60.0}
      contact_height_m: {$ref: "#/$defs/pos_number", default: 0.005}
      ladder_min_walked_terrains: {$ref: "#/$defs/pos_int", default: 3}
      sensitivity:
        description: "gait sensitivity (D-analysis-16): the response of step time, step length and torso roll at each heel strike to a floor-height step and a lateral torso impulse"
        type: object
        additionalProperties: false
        default: {}
        properties:
          floor_step_m: {$ref: "#/$defs/pos_number", default: 0.003}
          lateral_impulse_ns: {$ref: "#/$defs/pos_number", default: 1.5}
          horizon_strides: {$ref: "#/$defs/pos_int", default: 15}
          starts: {$ref: "#/$defs/pos_int", default: 4}
          max_s: {$ref: "#/$defs/pos_number", default: 60.0}
          margin_s: {$ref: "#/$defs/nonneg_number", default: 2.0}
      fall_cause:
        description: "the relief ladder's falls (D-analysis-17): the axis they end on, the strides from the first large roll deviation, the slope under the last stance feet"
        type: object
        additionalProperties: false
        default: {}
        properties:
          large_roll_factor: {$ref: "#/$defs/pos_number", default: 3.0}
          large_roll_min_rad: {$ref: "#/$defs/nonneg_number", default: 0.01}

  arm_ablation:
    description: "the arms alone on identical legs (armswing arm-ablation, issue 38): each fixed policy's legs drive the anti-normal body, the shoulders follow scripted laws (held, posture, ipsilateral and contralateral per gain); not in paper"
    type: object
    additionalProperties: false
    default: {}
    properties:
      posture_rad:
        description: "D-walk-27's held asymmetric posture: right shoulder set-point +posture_rad, left −posture_rad (rad)"
        type: number
        minimum: 0
        maximum: 1.5
        default: 0.25
      gains:
        description: "g of the phase laws (shoulder set-point rad per rad of hip forward swing about −30°); each gives one ipsilateral and one contralateral law"
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 3}
        minItems: 1
        uniqueItems: true
        default: [0.25, 0.46]
      calibration_gains:
        description: "armswing arm-ablation --calibrate: the gains at which the ipsilateral law's shoulder range is measured to find the gain that matches the shipped anti-normal's median range"
        type: array
        items: {type: number, minimum: 0, maximum: 3}
        minItems: 2
        uniqueItems: true
        default: [0.25, 0.35, 0.45, 0.55, 0.7, 0.85, 1.0]
      flat_start_states:
        description: "flat rollouts per parent and law, from reset seeds 2000, 2001, … (stability's start states); at most 1000"
        type: integer
        minimum: 1
        maximum: 1000
        default: 16
      flat_horizon_s: {$ref: "#/$defs/pos_number", default: 20.0}
      push_phases:
        description: "gait phases of the pushes (stability.phases for the arm ablation)"
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        minItems: 1
        default: [0.0, 0.5]
      bisection_iterations: {$ref: "#/$defs/nonneg_int", default: 5}
      relief_ladder_m:
        description: "RMS heights (m) of the relief coverage, on every terrain seed (evaluate.relief_ladder_m for the arm ablation)"
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [0.01]

  tune:
    description: Bayesian optimisation of batch size and learning rates (§3.5, Eq 3.9)
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_trials: {$ref: "#/$defs/pos_int", default: 12}
      n_startup_trials: {$ref: "#/$defs/nonneg_int", default: 4}
      sampler_seed: {$ref: "#/$defs/nonneg_int", default: 0}
      generations: {$ref: "#/$defs/pos_int", default: 20}
      mode: {$ref: "#/$defs/arm_mode", default: normal}
      batch_size:
        description: "[low, high] search range"
        type: array
        prefixItems: [{$ref: "#/$defs/pos_int"}, {$ref: "#/$defs/pos_int"}]
        items: false
        minItems: 2
        default: [64, 512]
      actor_lr:
        description: "[low, high] search range (log scale)"
        type: array
        prefixItems: [{$ref: "#/$defs/pos_number"}, {$ref: "#/$defs/pos_number"}]
        items: false
        minItems: 2
        default: [1.0e-5, 1.0e-3]
      critic_lr:
        description: "[low, high] search range (log scale)"
        type: array
        prefixItems: [{$ref: "#/$defs/pos_number"}, {$ref: "#/$defs/pos_number"}]
        items: false
        minItems: 2
        default: [5.0e-5, 5.0e-3]
