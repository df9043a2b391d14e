"""What "it walks" means, and the one policy rollout that measures it.

Below ``agent/`` and ``analysis/`` (it uses ``sim/`` only): the trainer's walk probe and returned-policy
choice, ``armswing evaluate`` and ``armswing walk-check`` all roll a policy out with
:func:`episode_steps` / :func:`rollout_policy` and judge it with :func:`flat_passes` (issue 4's flat
criterion, config ``walk_check``, D-walk-2). Heel strikes are counted on debounced contacts
(``metrics.contact_debounce_s``, D-walk-10).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from armswing.modes import arm_leg_phase_correlation, arm_mode, weaker_side


class PolicyLike(Protocol):
    def reset(self) -> None: ...
    def act(self, obs: np.ndarray) -> np.ndarray: ...


def _runs(c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run-length encoding of a boolean series: (starts, lengths, values)."""
    edges = np.flatnonzero(c[1:] != c[:-1]) + 1
    starts = np.concatenate([[0], edges])
    lengths = np.diff(np.concatenate([starts, [c.size]]))
    return starts, lengths, c[starts]


def debounce_samples(debounce_s: float, dt_s: float) -> int:
    """``metrics.contact_debounce_s`` in samples of a series sampled every ``dt_s`` seconds."""
    return int(round(float(debounce_s) / float(dt_s)))


def debounce_contact(contact: np.ndarray, min_steps: int) -> np.ndarray:
    """A foot-contact series without chatter (D-walk-9): gaps of ≤ ``min_steps`` samples inside a
    stance are filled first, then contacts of ≤ ``min_steps`` samples (a toe scuff in swing) are
    dropped. ``min_steps`` = 0 returns the series unchanged."""
    c = np.asarray(contact, dtype=bool).copy()
    if min_steps <= 0 or c.size == 0:
        return c
    starts, lengths, values = _runs(c)
    for s, n, v in zip(starts, lengths, values, strict=True):
        if not v and n <= min_steps and s > 0 and s + n < c.size:  # a gap with contact on both sides
            c[s : s + n] = True
    starts, lengths, values = _runs(c)
    for s, n, v in zip(starts, lengths, values, strict=True):
        if v and n <= min_steps:
            c[s : s + n] = False
    return c


def heel_strikes(contact: np.ndarray, min_steps: int = 0) -> np.ndarray:
    """Indices of heel strikes: rising edges (False -> True) of a foot's contact flag, after
    ``debounce_contact(contact, min_steps)`` (0 = the raw flag).

    A foot already on the ground at index 0 is not a strike.
    """
    c = debounce_contact(contact, min_steps)
    return np.flatnonzero(c[1:] & ~c[:-1]) + 1


def episode_steps(env, policy: PolicyLike, max_steps: int, reset_seed: int):
    """Reset ``env`` (``reset_seed``) and ``policy``, then yield ``(reward, terminated, truncated, info)``
    for each control step of the deterministic rollout, ending after the first termination or
    truncation, or after ``max_steps``. The one rollout loop of evaluation and walk-check."""
    obs, _ = env.reset(seed=reset_seed)
    policy.reset()
    for _ in range(max_steps):
        obs, reward, terminated, truncated, info = env.step(np.asarray(policy.act(obs), dtype=np.float64))
        yield float(reward), bool(terminated), bool(truncated), info
        if terminated or truncated:
            return


@dataclass
class Rollout:
    mode: str
    seed: int
    terrain: str
    steps: int
    duration_s: float
    fell: bool
    termination_reason: str
    distance_m: float
    mean_vy_mps: float
    mean_abs_x_m: float
    step_frequency_hz: float
    alternation: float
    arm_phase_corr_right: float
    """corr of the right shoulder with its hip in the mode's phase (``modes.arm_leg_phase_correlation``); NaN for fixed arms"""
    arm_phase_corr_left: float
    """the same for the left shoulder"""
    shoulder_range_rad: float
    """the larger of the two shoulders' range of motion (max − min angle, rad); 0 for fixed arms"""

    @property
    def arm_phase_corr(self) -> float:
        """The weaker side's arm–leg phase correlation in the mode's phase (NaN for fixed arms)."""
        return float(weaker_side(self.arm_phase_corr_right, self.arm_phase_corr_left))


def alternation_fraction(right: np.ndarray, left: np.ndarray, same_step: int = 1, debounce_steps: int = 0) -> float:
    """Fraction of consecutive heel-strike events that switch feet (1.0 = perfect R-L-R-L).

    Strikes of both feet within ``same_step`` control steps merge into one two-footed event (a hop),
    which never counts as alternating. Contacts are debounced first (:func:`debounce_contact`).
    """
    events = sorted([(int(i), "R") for i in heel_strikes(right, debounce_steps)]
                    + [(int(i), "L") for i in heel_strikes(left, debounce_steps)])
    merged: list[tuple[int, str]] = []
    for i, foot in events:
        if merged and i - merged[-1][0] <= same_step and merged[-1][1] not in (foot, "both"):
            merged[-1] = (merged[-1][0], "both")
        else:
            merged.append((i, foot))
    if len(merged) < 2:
        return 0.0
    feet = [f for _, f in merged]
    return float(np.mean([a != b and "both" not in (a, b) for a, b in zip(feet[:-1], feet[1:], strict=False)]))


def rollout_policy(policy, mode: str, seed: int, terrain: str, terrain_seed: int, env_kwargs: dict,
                   horizon_s: float, stop_at_y_m: float | None = None, record_states: bool = False,
                   contact_debounce_s: float = 0.0):
    """Roll out ``policy`` deterministically; return a Rollout and (optionally) the qpos history.

    Heel strikes (step frequency, alternation) are counted on contacts debounced over
    ``contact_debounce_s`` (config ``metrics.contact_debounce_s``; 0 = the raw contact flags)."""
    import gymnasium as gym

    import armswing  # noqa: F401  (registers the env)

    kwargs = dict(env_kwargs)
    dt = float(kwargs.get("control_dt_s", 0.025))
    max_steps = int(round(horizon_s / dt))
    env = gym.make("armswing/Walker-v0", arm_mode=mode, terrain=terrain, terrain_seed=terrain_seed,
                   max_episode_steps=max_steps, **kwargs)
    joints = list(env.unwrapped.joint_names)
    ys, xs, q, cr, cl, states = [], [], [], [], [], []
    fell, reason, steps = False, "", 0
    y0 = float(env.unwrapped.core.index.initial_qpos[1])  # reset puts the root here (noise is on the joints)
    for _, terminated, truncated, info in episode_steps(env, policy, max_steps, seed):
        steps += 1
        pos = info["torso_pos_m"]
        xs.append(pos[0])
        ys.append(pos[1])
        q.append(np.asarray(info["joint_angle_rad"], dtype=float))
        cr.append(bool(info["foot_contact"][0]))
        cl.append(bool(info["foot_contact"][1]))
        if record_states:
            states.append(np.array(env.unwrapped.core.qpos[0], dtype=float))
        if terminated or truncated:
            fell = bool(info.get("fell", False)) or (terminated and info.get("termination_reason") != "track_end")
            reason = str(info.get("termination_reason", "")) if terminated else ""
            break
        if stop_at_y_m is not None and pos[1] - y0 >= stop_at_y_m:
            break
    env.close()
    label = terrain if terrain == "flat" else f"rough{terrain_seed}"
    result = summarize(mode, seed, label, joints, dt, np.array(xs), np.array(ys), np.array(q), np.array(cr),
                       np.array(cl), fell, reason, y0, contact_debounce_s)
    return result, (np.array(states) if record_states else None)


def summarize(mode: str, seed: int, terrain: str, joints: list[str], dt: float, xs: np.ndarray, ys: np.ndarray,
              q: np.ndarray, cr: np.ndarray, cl: np.ndarray, fell: bool, reason: str, y0: float,
              contact_debounce_s: float = 0.0) -> Rollout:
    """The :class:`Rollout` of one episode's per-step torso x, y (m), joint angles q (T, joints) and
    right/left contact flags (the one summary of :func:`rollout_policy` and :func:`rollout_batch`)."""
    steps = len(ys)
    duration = steps * dt
    distance = (ys[-1] - y0) if steps else 0.0
    k = debounce_samples(contact_debounce_s, dt)
    strikes = len(heel_strikes(cr, k)) + len(heel_strikes(cl, k))
    col = {name: i for i, name in enumerate(joints)}
    phase_right, phase_left = arm_leg_phase_correlation(q.reshape(len(q), len(joints)), joints,
                                                        arm_mode(mode).arm_phase)
    shoulder_range = 0.0
    if "right_shoulder" in col and steps:
        shoulder_range = float(np.ptp(q[:, [col["right_shoulder"], col["left_shoulder"]]], axis=0).max())
    return Rollout(
        mode=mode, seed=seed, terrain=terrain,
        steps=steps, duration_s=duration, fell=fell, termination_reason=reason, distance_m=float(distance),
        mean_vy_mps=float(distance / duration) if duration > 0 else 0.0,
        mean_abs_x_m=float(np.mean(np.abs(xs))) if steps else float("nan"),
        step_frequency_hz=float(strikes / duration) if duration > 0 else 0.0,
        alternation=alternation_fraction(cr, cl, debounce_steps=k),
        arm_phase_corr_right=phase_right, arm_phase_corr_left=phase_left, shoulder_range_rad=shoulder_range,
    )


def rollout_batch(act, mode: str, reset_seeds: list[int], env_kwargs: dict, horizon_s: float,
                  pushes=None, contact_debounce_s: float = 0.0, on_step=None) -> list[Rollout]:
    """Deterministic flat-ground rollouts of ``len(reset_seeds)`` robots in lockstep (one
    ``BatchWalker``): robot k starts from ``reset_seeds[k]``'s draw, the state ``WalkerEnv.reset(seed=…)``
    gives, and acts ``act(obs)[k]`` (``act``: (n, obs_dim) → (n, act_dim) in [−1, 1]). ``pushes`` (an
    ``armswing.agent.perturb.PushPlan``-like object with ``at(t)``) pushes its rows before step t.
    ``on_step(t, reward, alive, infos)``, when given, sees every step's (n,) rewards, which robots were
    running before it (``alive``) and the env's infos, with the analysis keys (free moment, angular
    momentum) filled. Returns one :class:`Rollout` per robot, summarised as :func:`rollout_policy`'s."""
    from armswing.sim.batch import BatchWalker

    dt = float(env_kwargs.get("control_dt_s", 0.025))
    max_steps = int(round(horizon_s / dt))
    n = len(reset_seeds)
    env = BatchWalker(n, mode, "flat", 0, max_episode_steps=max_steps, analysis=on_step is not None, **env_kwargs)
    env.seed_each(reset_seeds)
    obs = env.reset()
    y0 = float(env.core.index.initial_qpos[1])
    pos = np.zeros((max_steps, n, 3))
    q = np.zeros((max_steps, n, env.act_dim))
    contact = np.zeros((max_steps, n, 2), bool)
    length = np.full(n, max_steps)
    fell = np.zeros(n, bool)
    reason = np.full(n, "", dtype=object)
    alive = np.ones(n, bool)
    for t in range(max_steps):
        if pushes is not None:
            for rows, impulse in pushes.at(t):
                env.push(rows, impulse)
        obs, reward, terminated, truncated, info = env.step(np.asarray(act(obs), dtype=np.float64))
        if on_step is not None:
            on_step(t, reward, alive.copy(), info)
        pos[t], q[t], contact[t] = info["torso_pos_m"], info["joint_angle_rad"], info["foot_contact"]
        done = alive & (terminated | truncated)
        length[done] = t + 1
        ended = done & terminated
        fell[ended] = info["fell"][ended] | (info["termination_reason"][ended] != "track_end")
        reason[ended] = info["termination_reason"][ended]
        alive &= ~done
        if not alive.any():
            break
    joints = list(env.joint_names)
    return [summarize(mode, int(reset_seeds[k]), "flat", joints, dt, pos[: length[k], k, 0], pos[: length[k], k, 1],
                      q[: length[k], k], contact[: length[k], k, 0], contact[: length[k], k, 1], bool(fell[k]),
                      str(reason[k]), y0, contact_debounce_s) for k in range(n)]


def flat_passes(r: Rollout, crit: dict, min_arm_phase_corr: float = 0.0) -> bool:
    """Issue 4's flat criterion for one policy: no fall, speed, lateral bound, an alternating gait and
    arms that move as the mode asks: both shoulders' phase correlation (:attr:`Rollout.arm_phase_corr`,
    the weaker side) > 0 and ≥ ``min_arm_phase_corr`` (``select.min_arm_phase_corr``; 0 = walk-check's
    criterion alone); fixed arms have no arm clause (``crit`` = config ``walk_check``)."""
    arms_ok = True
    if arm_mode(r.mode).arm_phase != "none":
        corr = r.arm_phase_corr
        arms_ok = bool(np.isfinite(corr) and corr > 0 and corr >= min_arm_phase_corr)
    return (not r.fell and r.duration_s >= crit["flat_horizon_s"] - 1e-6
            and r.mean_vy_mps >= min_speed_mps(crit, r.mode) and r.mean_abs_x_m <= crit["max_mean_abs_x_m"]
            and r.alternation >= crit["min_alternation"] and arms_ok)


def rough_covers(r: Rollout, crit: dict) -> bool:
    """Issue 4's rough criterion for one policy × terrain rollout: ``rough_distance_m`` without a fall."""
    return bool(not r.fell and r.distance_m >= crit["rough_distance_m"] - 1e-6)


def min_speed_mps(crit: dict, mode: str) -> float:
    """The flat criterion's speed bound for ``mode`` (``walk_check.min_speed_mps``)."""
    arm_mode(mode)
    return float(crit["min_speed_mps"][mode])
