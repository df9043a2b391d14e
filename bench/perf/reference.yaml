# The refactoring reference (bench/perf/reference_hash.py): a short default-config run, merged over
# config.yaml, that still exercises the restart (train.walk_restarts: 12 generations hold no passing
# walk probe, so every run trains a second attempt), the arm-reward curriculum (× 0 for generations
# 0-2, × 1/3, 2/3, × 1 from 5), the anti-normal arm-phase guide (fading over generations 3-4), the
# late-episode switch (from generation 8) and checkpoints every 4 generations.
es:
  population_size: 17
  top_directions: 4
agent:
  batch_size: 64
  replay_size: 20000
  warm_start_steps: 256
train:
  generations: 12
  max_episode_steps: 80
  late_episode_steps: 120
  late_episode_from_generation: 8
  checkpoint_every: 4
  walk_probe_every: 4
  walk_restarts: 1
  arm_reward_warmup_generations: 3
  arm_reward_ramp_generations: 2
  arm_phase_guide_fade_generations: 2
select:
  probe_candidates: 2
  episodes: 2
  horizon_s: 4.0
walk_check:
  flat_horizon_s: 4.0
