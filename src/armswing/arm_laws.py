"""Scripted shoulder laws and a legs-only policy driving a swinging body with them (issue 38).

Below ``agent/`` and ``analysis/`` (it uses ``sim/`` and ``modes.py`` only): the arm ablation
(``armswing arm-ablation``) drives a fixed-mode policy's legs on a swinging-mode body with
:class:`ScriptedArms`, and shared-legs training writes :func:`shoulder_law`'s rows into a linear actor.

A phase law sets each shoulder's set-point to g times the forward swing of the hip that the phase pairs
it with (``modes.partner_hips``: the same-side hip for "ipsilateral", the opposite hip for
"contralateral"), measured about the start pose:

    θ0_s = g · (−(θ_h − θ_h,start)),   a_s = (θ0_s − c_s) / k_s

Hip flexion is negative, so −(θ_h − θ_h,start) > 0 while the leg swings forward (D-sim-2);
θ_h,start = −30° (``sim.model.INITIAL_JOINT_DEG``); k_s = 60° = 1.047 rad, the shoulder's set-point
scale (half its −30…+90° range), and c_s the set-point centre (0 with ``env.setpoint_center:
initial_pose``), both from ``sim.params.setpoint_map``. A posture law holds constant set-points
(D-walk-27's right +0.25 rad, left −0.25 rad); "held" is the posture (0, 0), the start pose.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from armswing.modes import LEG_JOINTS, SHOULDER_JOINTS, arm_mode, partner_hips

ARM_LAW_KINDS = ("held", "posture", "phase")
SWING_PHASES = ("ipsilateral", "contralateral")


def hip_start_rad() -> float:
    """θ_h,start: the hips' angle in the start pose (−30°, rad)."""
    from armswing.sim import model

    return math.radians(model.INITIAL_JOINT_DEG["hip"])


def shoulder_setpoint_map(env_kwargs: dict) -> tuple[float, float]:
    """(k_s, c_s): the shoulders' set-point scale and centre (rad) under ``env_kwargs`` (config ``env``);
    ValueError unless ``action_mode`` is "setpoint" (a law moves set-points)."""
    from armswing.sim import model
    from armswing.sim.params import setpoint_map

    action_mode = env_kwargs.get("action_mode", "setpoint")
    if action_mode != "setpoint":
        raise ValueError(f"env.action_mode must be 'setpoint' for a scripted shoulder law, got {action_mode!r}")
    lo, hi = (math.radians(v) for v in model.JOINT_RANGE_DEG["shoulder"])
    scale, centre = setpoint_map(SHOULDER_JOINTS, np.array([[lo, hi]] * 2),
                                 env_kwargs.get("setpoint_center", "initial_pose"))
    return float(scale[0]), float(centre[0])


@dataclass(frozen=True)
class ShoulderRow:
    """One shoulder's phase law, affine in one hip angle: θ0 = weight · θ_hip + bias (rad of set-point)."""

    shoulder: str
    """right_shoulder | left_shoulder"""
    hip: str
    """the hip that drives it (``modes.partner_hips``)"""
    weight: float
    """−g: rad of set-point per rad of hip angle (the forward swing is −θ_hip)"""
    bias: float
    """g · θ_h,start (rad): the set-point is 0 in the start pose"""


def shoulder_law(phase: str, gain: float) -> tuple[ShoulderRow, ShoulderRow]:
    """The (right, left) shoulder rows of the ``phase`` law (ipsilateral | contralateral) at gain g."""
    if phase not in SWING_PHASES:
        raise ValueError(f"phase must be one of {list(SWING_PHASES)}, got {phase!r}")
    g = float(gain)
    if not math.isfinite(g):
        raise ValueError(f"gain must be a finite number, got {gain!r}")
    hips = partner_hips(phase)
    return tuple(ShoulderRow(s, hips[s], -g, g * hip_start_rad()) for s in SHOULDER_JOINTS)  # type: ignore[return-value]


def linear_rows(phase: str, gain: float, observation_names: Sequence[str],
                env_kwargs: dict) -> tuple[np.ndarray, np.ndarray]:
    """The law as (W (2, obs_dim), b (2,)) on raw observations, a_s = W[s] · obs + b[s] for the (right,
    left) shoulder: W is nonzero only at ``angle_{hip}``. For a policy that normalises its input,
    x = (obs − μ) / σ, the same map is W·σ on x and b + W·μ."""
    names = list(observation_names)
    scale, centre = shoulder_setpoint_map(env_kwargs)
    w, b = np.zeros((2, len(names))), np.zeros(2)
    for k, row in enumerate(shoulder_law(phase, gain)):
        w[k, names.index(f"angle_{row.hip}")] = row.weight / scale
        b[k] = (row.bias - centre) / scale
    return w, b


@dataclass(frozen=True)
class ArmLaw:
    """One scripted arm law of the arm ablation."""

    name: str
    """its label in outputs (e.g. ipsilateral_g0.25)"""
    kind: str
    """held | posture | phase"""
    phase: str = "none"
    """for kind phase: ipsilateral | contralateral"""
    gain: float = 0.0
    """g of a phase law"""
    posture_rad: tuple[float, float] = (0.0, 0.0)
    """(right, left) constant set-points of a posture law (rad)"""

    def __post_init__(self) -> None:
        if self.kind not in ARM_LAW_KINDS:
            raise ValueError(f"arm law {self.name!r}: kind must be one of {list(ARM_LAW_KINDS)}, got {self.kind!r}")
        if self.kind == "phase":
            shoulder_law(self.phase, self.gain)  # checks phase and gain

    def setpoints_rad(self, hip_angle_rad: dict[str, np.ndarray]) -> np.ndarray:
        """(n, 2) (right, left) shoulder set-points from each hip's angle (``hip_angle_rad[hip]``, (n,))."""
        n = len(next(iter(hip_angle_rad.values())))
        if self.kind != "phase":
            posture = (0.0, 0.0) if self.kind == "held" else self.posture_rad
            return np.tile(np.asarray(posture, dtype=np.float64), (n, 1))
        return np.stack([r.weight * np.asarray(hip_angle_rad[r.hip], dtype=np.float64) + r.bias
                         for r in shoulder_law(self.phase, self.gain)], axis=1)


def observation_index(names: Sequence[str], wanted: Sequence[str]) -> np.ndarray:
    """Indices into ``names`` of each of ``wanted`` (an observation mapped by name);
    ValueError naming the missing ones."""
    col = {n: i for i, n in enumerate(names)}
    missing = [w for w in wanted if w not in col]
    if missing:
        raise ValueError(f"observations {missing} are not among {list(names)}")
    return np.array([col[w] for w in wanted], dtype=np.int64)


class ScriptedArms:
    """A legs-only (fixed-mode) policy driving the legs of a ``mode`` body whose shoulders follow ``law``.

    Looks like a policy (``reset()``, ``act(obs)`` for one observation or a batch), so
    ``gait.rollout_policy`` and the stability measures use it unchanged. The legs policy sees the leg
    entries of the ``mode`` observation, mapped by name (``sim.formulas.observation_names``); each shoulder's
    action is the law's set-point in action units, clipped to [−1, 1] as the env clips."""

    def __init__(self, legs, law: ArmLaw, mode: str = "anti_normal", env_kwargs: dict | None = None) -> None:
        from armswing.sim.formulas import observation_names

        body = arm_mode(mode)
        if not body.shoulders_actuated:
            raise ValueError(f"mode must have actuated shoulders for a scripted arm law, got {mode!r}")
        if body.joints[: len(LEG_JOINTS)] != LEG_JOINTS or body.joints[len(LEG_JOINTS):] != SHOULDER_JOINTS:
            raise ValueError(f"mode {mode!r}: actions must be the legs then the shoulders, got {body.joints}")
        legs_mode = getattr(legs, "arm_mode", None) or "fixed"
        if legs_mode != "fixed":
            raise ValueError(f"legs must be a fixed-mode policy, got arm_mode {legs_mode!r}")
        self.legs, self.law, self.arm_mode = legs, law, mode
        self.meta = dict(getattr(legs, "meta", {}) or {})
        self.observation_names = observation_names(body.joints)
        self.leg_obs = observation_index(self.observation_names, observation_names(LEG_JOINTS))
        self.obs_dim, self.act_dim = len(self.observation_names), len(body.joints)
        if getattr(legs, "obs_dim", len(self.leg_obs)) != len(self.leg_obs):
            raise ValueError(f"legs policy takes {legs.obs_dim} observations, the fixed mode has {len(self.leg_obs)}")
        self.hip_obs = {h: int(observation_index(self.observation_names, [f"angle_{h}"])[0])
                        for h in ("right_hip", "left_hip")}
        self.scale, self.centre = shoulder_setpoint_map(env_kwargs or {})

    def reset(self) -> None:
        self.legs.reset()

    def act(self, obs: np.ndarray) -> np.ndarray:
        """(act_dim,) or (B, act_dim) actions: the legs policy's six, then the two shoulders'."""
        obs = np.asarray(obs, dtype=np.float64)
        single = obs.ndim == 1
        x = obs.reshape(-1, self.obs_dim)
        legs = np.asarray(self.legs.act(x[:, self.leg_obs]), dtype=np.float64).reshape(len(x), -1)
        theta = self.law.setpoints_rad({h: x[:, i] for h, i in self.hip_obs.items()})
        shoulders = np.clip((theta - self.centre) / self.scale, -1.0, 1.0)
        action = np.concatenate([legs, shoulders], axis=1)
        return action[0] if single else action
