# Pilot P17 (issue 39, paper/notebook/stability.md): D-walk-34's `high` levers in the shared-legs continuations only,
# at the continuation's 20 s episodes (D-walk-35). Merged over config.yaml + workflow/analysis.yaml; the parents are
# the released ones (not retrained: the runs are `armswing train --parent` by hand).
train: {process_noise_torso_n: 20.0, process_noise_foot_n: 10.0, touchdown_impulse_ns: 0.5}
