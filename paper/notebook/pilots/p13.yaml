# Pilot P13 (issue 38, paper/notebook/arms.md): shared legs. Merged over config.yaml + workflow/analysis.yaml;
# the continuation's settings are the train.shared_legs defaults of the schema, written out here.
train:
  init: shared_legs
  shared_legs:
    generations: 100
    arm_gain: 0.25
    obs_prior_samples: 26000            # one generation's samples: 65 members × 400 steps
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
    phase_penalty: {normal: {weight: 2000.0, bar: 0.5}, anti_normal: {weight: 2000.0, bar: 0.5}}
