"""The three arm modes (§4, Table 5), defined once: every layer asks :func:`arm_mode` instead of
testing mode names.

A mode says which joints the policy drives, the hip sign s of Eq 3.7's arm–leg term and the arm–leg
phase that the mode asks for, which walk-check's flat criterion checks (``armswing.gait.flat_passes``).
:func:`arm_leg_phase_correlation` is the one measure of that phase: walk-check, the returned-policy
selection (``select.min_arm_phase_corr``) and the report's per-seed table all call it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: every actuated joint in action order (DEVELOPING.md); fixed arms drive the first six
JOINTS: tuple[str, ...] = (
    "right_hip", "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle",
    "right_shoulder", "left_shoulder",
)
LEG_JOINTS: tuple[str, ...] = JOINTS[:6]
SHOULDER_JOINTS: tuple[str, ...] = JOINTS[6:]

#: the arm–leg phases a mode can ask for: each arm swings forward with the opposite leg (contralateral),
#: with the same-side leg (ipsilateral), or the arms do not move (none)
ARM_PHASES = ("contralateral", "ipsilateral", "none")


@dataclass(frozen=True)
class ArmMode:
    """One arm configuration of §4."""

    name: str
    """the config's and the wildcards' name: normal | anti_normal | fixed"""
    shoulders_actuated: bool
    """whether the policy drives the shoulders (fixed: the shoulders are locked)"""
    hip_sign: float
    """s in Eq 3.7, r_a1 = θRs·(s·θLh) + θLs·(s·θRh): −1 (normal) is the paper's sign correction, hip
    flexion positive like the shoulder's, so r_a1 > 0 when each arm swings forward with the
    contralateral leg; +1 (anti-normal, Table 3) negates the hips once more, r_a1 > 0 when each arm swings
    with the same-side leg; 0 for fixed arms (no arm terms)"""
    arm_phase: str
    """the arm–leg phase that defines the mode (one of :data:`ARM_PHASES`)"""

    @property
    def joints(self) -> tuple[str, ...]:
        """The actuated joints in action order."""
        return JOINTS if self.shoulders_actuated else LEG_JOINTS


ARM_MODES: dict[str, ArmMode] = {
    m.name: m
    for m in (
        ArmMode("normal", shoulders_actuated=True, hip_sign=-1.0, arm_phase="contralateral"),
        ArmMode("anti_normal", shoulders_actuated=True, hip_sign=1.0, arm_phase="ipsilateral"),
        ArmMode("fixed", shoulders_actuated=False, hip_sign=0.0, arm_phase="none"),
    )
}
#: the mode names in the paper's order
MODE_NAMES: tuple[str, ...] = tuple(ARM_MODES)


def arm_mode(name: str) -> ArmMode:
    """The :class:`ArmMode` called ``name``; ValueError naming the allowed values otherwise."""
    if not isinstance(name, str) or name not in ARM_MODES:
        raise ValueError(f"arm_mode must be one of {list(MODE_NAMES)}, got {name!r}")
    return ARM_MODES[name]


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation; NaN for fewer than 3 samples or a constant series."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.size < 3 or np.std(a) < 1e-9 or np.std(b) < 1e-9:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def arm_leg_phase_correlation(joint_angle_rad: np.ndarray, joint_names: Sequence[str],
                              phase: str) -> tuple[float, float]:
    """(right, left) Pearson correlation of each shoulder's angle with the forward swing of the hip
    that ``phase`` pairs it with, over the rows of ``joint_angle_rad`` (samples × joints, columns named
    by ``joint_names``).

    Forward-positive signals (D-sim-2): the shoulder's flexion θs as it is, the hip's −θh (hip flexion
    is negative). "contralateral" pairs each arm with the opposite leg, corr(θRs, −θLh) and
    corr(θLs, −θRh); "ipsilateral" with the same-side leg, corr(θRs, −θRh) and corr(θLs, −θLh).
    Without shoulder columns, or for phase "none", both are NaN.
    """
    if phase not in ARM_PHASES:
        raise ValueError(f"phase must be one of {list(ARM_PHASES)}, got {phase!r}")
    col = {name: i for i, name in enumerate(joint_names)}
    if phase == "none" or "right_shoulder" not in col:
        return float("nan"), float("nan")
    q = np.asarray(joint_angle_rad, float)
    partner = partner_hips(phase)
    return tuple(_corr(q[:, col[shoulder]], -q[:, col[partner[shoulder]]])  # type: ignore[return-value]
                 for shoulder in SHOULDER_JOINTS)


def partner_hips(phase: str) -> dict[str, str]:
    """Each shoulder's partner hip in ``phase``: the hip whose forward swing the arm swings with
    (contralateral: the opposite leg's; ipsilateral: the same side's); {} for "none"."""
    if phase not in ARM_PHASES:
        raise ValueError(f"phase must be one of {list(ARM_PHASES)}, got {phase!r}")
    if phase == "none":
        return {}
    if phase == "contralateral":
        return {"right_shoulder": "left_hip", "left_shoulder": "right_hip"}
    return {"right_shoulder": "right_hip", "left_shoulder": "left_hip"}


def weaker_side(right, left):
    """The weaker of the two shoulders' phase correlations, NaN when either is NaN: floats, or
    elementwise for arrays and columns (``np.minimum`` propagates NaN)."""
    return np.minimum(right, left)


def mode_phase_correlation(joint_angle_rad: np.ndarray, joint_names: Sequence[str], mode: str) -> float:
    """The weaker side's :func:`arm_leg_phase_correlation` in ``mode``'s own phase (the mode's
    ``arm_phase``): the number that says whether the arms do the mode; NaN for fixed arms."""
    return float(weaker_side(*arm_leg_phase_correlation(joint_angle_rad, joint_names, arm_mode(mode).arm_phase)))
