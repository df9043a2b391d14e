"""The three arm modes (§4, Table 5), defined once: every layer asks :func:`arm_mode` instead of
testing mode names.

A mode says which joints the policy drives, the hip sign s of Eq 3.7's arm–leg term and the arm–leg
phase that the mode asks for, which walk-check's flat criterion checks (``armswing.gait.flat_passes``).
"""

from __future__ import annotations

from dataclasses import dataclass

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
