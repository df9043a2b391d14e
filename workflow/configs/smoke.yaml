# armswing smoke setting: the whole chain (train -> evaluate -> metrics -> stats -> figures -> report)
# in a few minutes on 2 cores; this is what .ci/run runs. It proves the plumbing, not the science:
# the policies it returns do not walk.
#   snakemake --cores 2 --configfile workflow/configs/smoke.yaml
# Snakemake merges this file over config.yaml and workflow/analysis.yaml: the keys below win (lists such as modes and seeds
# are replaced, not appended), every other key keeps its default.

modes: [normal, anti_normal, fixed]      # all three, so the statistics compare three groups
seeds: [0, 1]                            # 2 seeds per mode (the tests need >= 2 per group)
terrain_seeds: [0, 1]                    # flat + rough0, rough1

agent:
  network: linear                        # the default config's actor (its MLP critics get the tiny sizes)
  hidden_size: 16
  lstm_hidden_size: 16
  sequence_length: 4
  burn_in: 2
  batch_size: 32
  replay_size: 10000
  warm_start_steps: 64

es:
  population_size: 4
  train_epochs: 2

train:
  generations: 3
  max_episode_steps: 40                  # 1 s episodes
  late_episode_steps: 60                 # exercises the late-episode schedule: 1.5 s episodes in generation 2
  late_episode_from_generation: 2
  checkpoint_every: 1
  arm_reward_warmup_generations: 1       # exercises the arm-reward curriculum: × 0, × 0.5, × 1
  arm_reward_ramp_generations: 1
  arm_phase_guide_fade_generations: 1    # exercises the anti-normal arm-phase guide: × 1, × 0.5, × 0
  walk_restarts: 1                       # exercises the restart: 3 generations hold no walk probe, so every run trains a second attempt
  shared_legs: {generations: 2, late_episode_steps: 60, late_episode_from_generation: 1}  # the default init shared_legs: a 3-generation parent per seed, then 2 continued generations a mode, the second at 1.5 s episodes

select:
  episodes: 2                            # walk choice over 2 rollouts of 1 s per candidate
  horizon_s: 1.0

evaluate:
  horizon_s: 2.0                         # 80 control steps
  relief_ladder_m: [0.01, 0.02]          # two relief levels

stability:                               # tiny: proves the plumbing of the stability rules
  flat_horizon_s: 1.0
  flat_start_states: 2
  settle_s: 0.5
  phases: [0.0, 0.5]
  survive_s: 0.5
  bisection_iterations: 1
  step_y_m: 0.3
  step_pass_m: 0.2
  step_max_s: 1.0
  sensitivity: {horizon_strides: 2, starts: 1, max_s: 2.0, margin_s: 0.5}

arm_ablation:                            # tiny: proves the plumbing of the arm-ablation rules
  flat_start_states: 2
  flat_horizon_s: 1.0
  push_phases: [0.0]
  bisection_iterations: 1
  relief_ladder_m: [0.01]

metrics:
  steady_state_skip_s: 0.5               # leaves 1.5 s of the 2 s rollout
  phase_portrait_max_samples: 500

stats:
  bootstrap_resamples: 200

tune:
  n_trials: 3
  n_startup_trials: 2
  generations: 2
