"""Fitness under perturbation (issue 24, D-walk-25): the torso pushes and start states each ES member
is scored under, drawn afresh every generation and shared by every member (common random numbers).

With ``es.evaluations_per_individual`` = K, member i plays K episodes; episode slot j (0 … K−1) has
one push plan and one reset-noise draw, the same for every member, so members differ only by their
parameters (mirrored pairs included). A push plan puts one push in each ``train.push_interval_s``
window after the first, at a uniform time inside the window; its impulse (N·s) has a uniform
horizontal direction and a magnitude uniform in [0, ``train.push_max_impulse_ns``]. Pushes land at
every gait phase because their times are uniform. 0 N·s (the default) draws nothing, so the
generator is never advanced and training is the unperturbed one, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PushPlan:
    """Pushes of one rollout: ``steps[p]`` (control step), ``rows[p]`` (the env rows pushed at it) and
    ``impulse_ns[p]`` ((len(rows[p]), 3) world-frame impulses)."""

    steps: tuple[int, ...]
    rows: tuple[np.ndarray, ...]
    impulse_ns: tuple[np.ndarray, ...]

    def at(self, t: int):
        """The (rows, impulses) pairs due at control step ``t``."""
        return [(r, i) for s, r, i in zip(self.steps, self.rows, self.impulse_ns, strict=True) if s == t]


def push_times_s(rng: np.random.Generator, horizon_s: float, interval_s: float) -> np.ndarray:
    """One push time in each window [k·interval, (k+1)·interval) for k = 1, 2, … inside ``horizon_s``
    (no push in the first window: the gait starts from standing)."""
    starts = np.arange(interval_s, horizon_s, interval_s)
    return starts + rng.uniform(0.0, interval_s, starts.size)


def horizontal_impulses(rng: np.random.Generator, count: int, max_impulse_ns: float) -> np.ndarray:
    """(count, 3) impulses: uniform direction in the ground plane, magnitude uniform in [0, max]."""
    angle = rng.uniform(0.0, 2.0 * np.pi, count)
    size = rng.uniform(0.0, max_impulse_ns, count)
    return np.stack([size * np.cos(angle), size * np.sin(angle), np.zeros(count)], axis=1)


def draw_push_plan(rng: np.random.Generator, n_members: int, slots: int, horizon_steps: int, dt_s: float,
                   interval_s: float, max_impulse_ns: float) -> PushPlan | None:
    """The generation's pushes for ``n_members`` × ``slots`` env rows (row = member·slots + slot,
    ``np.repeat``'s layout); None when ``max_impulse_ns`` is 0 (no draw)."""
    if max_impulse_ns <= 0.0:
        return None
    steps, rows, impulses = [], [], []
    for j in range(slots):
        times = push_times_s(rng, horizon_steps * dt_s, interval_s)
        kicks = horizontal_impulses(rng, times.size, max_impulse_ns)
        slot_rows = np.arange(n_members) * slots + j
        for t, kick in zip(times, kicks, strict=True):
            steps.append(int(t / dt_s))
            rows.append(slot_rows)
            impulses.append(np.repeat(kick[None], n_members, axis=0))
    return PushPlan(tuple(steps), tuple(rows), tuple(impulses))
