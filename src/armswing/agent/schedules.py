"""Per-generation schedules of a training run (not in paper): the arm-reward curriculum (D-walk-12) and
the arm-phase guide (D-walk-22). σ's schedule is ``es.sigma_at``; the late-episode cap (D-walk-21) is
:func:`episode_cap_at`."""

from __future__ import annotations


def arm_reward_scale_at(generation: int, warmup: int, ramp: int) -> float:
    """Arm-reward curriculum: the factor on w_a1 and w_a2 (Table 2) in generation ``generation``.

    0 for the first ``warmup`` generations, then ``ramp`` generations rising in equal steps,
    (g − warmup + 1)/(ramp + 1), then 1 (the paper's weights) from generation warmup + ramp on.
    ``warmup = 0`` and ``ramp = 0`` (the default) is the paper's reward throughout. Set in absolute
    generations, so it does not depend on ``train.generations`` (paper/DEVIATIONS.md, D-walk-12).
    """
    if warmup < 0 or ramp < 0:
        raise ValueError(f"train.arm_reward_warmup_generations and train.arm_reward_ramp_generations must be "
                         f">= 0, got {warmup!r} and {ramp!r}")
    if generation < warmup:
        return 0.0
    if generation >= warmup + ramp:
        return 1.0
    return (generation - warmup + 1) / (ramp + 1)


def arm_guide_factor_at(generation: int, warmup: int, fade: int) -> float:
    """Arm-phase guide (D-walk-22): the factor on ``train.arm_phase_guide_gain`` in generation ``generation``.

    1 through the arm-reward warm-up (generations 0 … warmup − 1), then ``fade`` generations falling in
    equal steps, 1 − (g − warmup + 1)/(fade + 1), then 0 from generation warmup + fade on: the complement
    of :func:`arm_reward_scale_at` with ``fade`` as its ramp.
    """
    if fade < 0:
        raise ValueError(f"train.arm_phase_guide_fade_generations must be >= 0, got {fade!r}")
    return 1.0 - arm_reward_scale_at(generation, warmup, fade)


def episode_cap_at(generation: int, max_steps: int, late_steps: int, late_from: int) -> int:
    """Generation ``generation``'s training episode cap: ``late_steps`` (``train.late_episode_steps``) from
    generation ``late_from`` on, when set (> 0), else ``max_steps`` (``train.max_episode_steps``)."""
    return late_steps if late_steps and generation >= late_from else max_steps
