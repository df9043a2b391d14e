"""Fitness under perturbation (issue 24, D-walk-25): the torso pushes and start states each ES member
is scored under, drawn afresh every generation and shared by every member (common random numbers).

With ``es.evaluations_per_individual`` = K, member i plays K episodes; episode slot j (0 … K−1) has
one push plan and one reset-noise draw, the same for every member, so members differ only by their
parameters (mirrored pairs included). A push plan puts one push in each ``train.push_interval_s``
window after the first, at a uniform time inside the window; its impulse (N·s) has a uniform
horizontal direction and a magnitude uniform in [0, ``train.push_max_impulse_ns``]. Pushes land at
every gait phase because their times are uniform. 0 N·s (off; the default is 10) draws nothing, so the
generator is never advanced and training is the unperturbed one, bit for bit. The dynamics
randomisation (:func:`draw_dynamics`, D-walk-29) follows the same rules.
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


@dataclass(frozen=True)
class DynamicsDraw:
    """One generation's dynamics randomisation (issue 24, D-walk-29), shared by every member (they share
    one MjModel): scales on the contacts' sliding friction, on every body's mass and inertia
    (``mass_scale``, one per body, the world's included and kept at 1) and on the set-point actuators'
    stiffness and damping; ``obs_noise`` ((steps, obs_dim) float32 Gaussian draws of standard deviation
    ``train.obs_noise_std``, the same for every member) is added to the policy's normalised observation."""

    friction_scale: float
    mass_scale: np.ndarray
    gain_scale: float
    obs_noise: np.ndarray | None


def draw_dynamics(rng: np.random.Generator, n_bodies: int, horizon_steps: int, obs_dim: int, friction: float,
                  mass: float, gain: float, obs_noise_std: float) -> DynamicsDraw | None:
    """The generation's :class:`DynamicsDraw`: each scale uniform in [1 − r, 1 + r] for its fraction r
    (``train.randomize_friction``, ``…_mass``, ``…_actuator_gain``), Gaussian observation noise for
    ``obs_noise_std`` > 0. None when every fraction and the noise are 0 (no draw: the generator is
    never advanced and training is the unrandomised one, bit for bit)."""
    if not (friction or mass or gain or obs_noise_std):
        return None
    friction_scale = float(rng.uniform(1.0 - friction, 1.0 + friction))
    mass_scale = rng.uniform(1.0 - mass, 1.0 + mass, n_bodies)
    mass_scale[0] = 1.0  # the world body
    gain_scale = float(rng.uniform(1.0 - gain, 1.0 + gain))
    noise = (obs_noise_std * rng.standard_normal((horizon_steps, obs_dim))).astype(np.float32) if obs_noise_std else None
    return DynamicsDraw(friction_scale, mass_scale, gain_scale, noise)


@dataclass(frozen=True)
class NoisePlan:
    """One generation's frequent small disturbances (issue 39, D-walk-34), fresh every generation and
    shared by every member (common random numbers: row r = member·slots + slot reads slot r mod slots):
    ``torso_n`` (steps, slots, 3) and ``feet_n`` (steps, slots, 2, 3) zero-mean Gaussian world forces (N)
    acting for one control step each, at every step (process noise); ``kick_n`` (steps, slots, 2, 3) the
    force that a foot touching down at that step receives for one control step (a horizontal impulse of
    uniform direction and magnitude in [0, max], over the control step)."""

    torso_n: np.ndarray
    feet_n: np.ndarray
    kick_n: np.ndarray

    def forces(self, t: int, rows: np.ndarray, touchdown: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(torso (n, 3), feet (n, 2, 3)) forces of step ``t`` for env ``rows``; ``touchdown`` (n, 2) bool: the
        feet that touched down at the last step get their kick."""
        slot = rows % self.torso_n.shape[1]
        feet = self.feet_n[t, slot] + np.where(touchdown[:, :, None], self.kick_n[t, slot], 0.0)
        return self.torso_n[t, slot], feet


def draw_noise_plan(rng: np.random.Generator, slots: int, horizon_steps: int, dt_s: float, torso_std_n: float,
                    foot_std_n: float, touchdown_max_ns: float) -> NoisePlan | None:
    """The generation's :class:`NoisePlan` (``train.process_noise_torso_n``, ``…_foot_n``,
    ``train.touchdown_impulse_ns``); None when all three are 0 (no draw: the generator is never advanced
    and training is the undisturbed one, bit for bit)."""
    if not (torso_std_n or foot_std_n or touchdown_max_ns):
        return None
    torso = torso_std_n * rng.standard_normal((horizon_steps, slots, 3))
    feet = foot_std_n * rng.standard_normal((horizon_steps, slots, 2, 3))
    kicks = horizontal_impulses(rng, horizon_steps * slots * 2, touchdown_max_ns).reshape(horizon_steps, slots, 2, 3)
    return NoisePlan(torso, feet, kicks / dt_s)
