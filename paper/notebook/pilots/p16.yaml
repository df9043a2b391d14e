# Pilot P16 (issue 38, paper/notebook/arms.md): the continuation trains at the 20 s episodes its parent ended on
# (D-walk-21's late-episode cap, from the continuation's generation 0). Merged over config.yaml; every other value
# is the shipped default.
train:
  shared_legs:
    late_episode_steps: 800
    late_episode_from_generation: 0
