"""Pure reward terms (Eq 3.6, Tables 1–3), vectorised over a leading batch dimension.

Every function returns the *unweighted* term; ``reward_terms`` multiplies by the Table 2 weights
(costs carry negative weights, so their weighted values are negative) and ``WalkerEnv`` /
``BatchWalker`` put the weighted terms in ``info`` so that ``reward == sum(terms)`` exactly.

Joint-sign convention (see ``armswing.sim.model``): hip flexion (leg forward) is negative, shoulder
flexion (arm forward) is positive.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from armswing.modes import arm_mode as get_arm_mode

POWER_PENALTIES = ("signed", "absolute")

TERM_NAMES = (
    "reward_duration",
    "reward_forward",
    "reward_lateral",
    "reward_vertical",
    "reward_power",
    "reward_arm_antiphase",
    "reward_arm_symmetry",
)

HIP_SIGN_NORMAL = get_arm_mode("normal").hip_sign
"""Normal mode's s in Eq 3.7 (−1, ``armswing.modes``): positive when each arm swings forward with the
contralateral leg."""
HIP_SIGN_ANTI_NORMAL = get_arm_mode("anti_normal").hip_sign
"""Anti-normal mode's s (+1): positive when each arm swings with the same-side leg."""


def duration(upright: np.ndarray, duration_reward: float) -> np.ndarray:
    """r_d (Table 3): ``duration_reward`` (0.025) for every step the robot is upright, else 0."""
    return upright * duration_reward


def forward(v_y_mps: np.ndarray) -> np.ndarray:
    """r_f = ẏ (Table 3), torso forward velocity in m/s."""
    return v_y_mps


def lateral(x_m: np.ndarray) -> np.ndarray:
    """r_l = x² (Table 3), torso lateral position squared (m²)."""
    return x_m * x_m


def vertical(v_z_mps: np.ndarray) -> np.ndarray:
    """r_v = ż² (Table 3), torso vertical velocity squared (m²/s²)."""
    return v_z_mps * v_z_mps


def power(torque_nm: np.ndarray, velocity_radps: np.ndarray, mode: str) -> np.ndarray:
    """r_p = P (Table 3) in W over the active joints (last axis): Σ τθ̇ (signed) or Σ |τθ̇| (absolute)."""
    return power_from_joint_power(torque_nm * velocity_radps, mode)


def power_from_joint_power(joint_power_w: np.ndarray, mode: str) -> np.ndarray:
    """r_p = P (Table 3) in W from the per-joint powers τ_i·θ̇_i (last axis): Σ (signed) or Σ |·| (absolute)."""
    if mode == "signed":
        return np.add.reduce(joint_power_w, axis=-1)  # = .sum(axis=-1), without the method's wrapper
    if mode == "absolute":
        return np.add.reduce(np.abs(joint_power_w), axis=-1)
    raise ValueError(f"power_penalty must be one of {list(POWER_PENALTIES)}, got {mode!r}")


def arm_antiphase(
    right_shoulder_rad: np.ndarray,
    left_shoulder_rad: np.ndarray,
    right_hip_rad: np.ndarray,
    left_hip_rad: np.ndarray,
    hip_sign: float,
) -> np.ndarray:
    """r_a1 = θRs·(s·θLh) + θLs·(s·θRh), Eq (3.7) with the hip signals multiplied by ``hip_sign`` = s.

    s = ``HIP_SIGN_NORMAL`` (−1) for normal, ``HIP_SIGN_ANTI_NORMAL`` (+1) for anti-normal.
    """
    # hip_sign is ±1, so factoring it out is exact: s·(a·b + c·d) = a·(s·b) + c·(s·d) bit for bit.
    return hip_sign * (right_shoulder_rad * left_hip_rad + left_shoulder_rad * right_hip_rad)


def arm_symmetry(right_shoulder_rad: np.ndarray, left_shoulder_rad: np.ndarray) -> np.ndarray:
    """r_a2 = (θRs + θLs)², Eq (3.8): zero when the arms swing in exact counter-phase."""
    both = right_shoulder_rad + left_shoulder_rad
    return both * both


def reward_terms(
    *,
    arm_mode: str,
    weights: Mapping[str, float],
    upright: np.ndarray,
    v_y_mps: np.ndarray,
    x_m: np.ndarray,
    v_z_mps: np.ndarray,
    torque_nm: np.ndarray,
    velocity_radps: np.ndarray,
    joint_angle_rad: np.ndarray,
    power_penalty: str,
) -> dict[str, np.ndarray]:
    """Weighted reward terms (Eq 3.6), each of shape (n,); fixed mode's arm terms are 0.

    One member: floats for ``upright`` … ``v_z_mps``, (J,) arrays for torque and velocity, and
    ``joint_angle_rad`` as J floats (or a (J,) array); the terms are then scalars, bit for bit the
    batch's numbers (the same operations in the same order).

    ``weights`` keys: ``duration_reward`` (r_d value), ``duration_reward_weight``,
    ``forward_reward_weight``, ``lateral_penalty_weight``, ``vertical_penalty_weight``,
    ``power_penalty_weight``, ``arm_antiphase_weight``, ``arm_symmetry_weight``.
    ``joint_angle_rad`` columns follow ``model.JOINTS`` (hips at 0 and 3, shoulders at 6 and 7).
    """
    q = np.moveaxis(joint_angle_rad, -1, 0) if isinstance(joint_angle_rad, np.ndarray) else joint_angle_rad  # q[k]: joint k
    terms = {
        "reward_duration": weights["duration_reward_weight"] * duration(upright, weights["duration_reward"]),
        "reward_forward": weights["forward_reward_weight"] * forward(v_y_mps),
        "reward_lateral": weights["lateral_penalty_weight"] * lateral(x_m),
        "reward_vertical": weights["vertical_penalty_weight"] * vertical(v_z_mps),
        "reward_power": weights["power_penalty_weight"] * power(torque_nm, velocity_radps, power_penalty),
    }
    mode = get_arm_mode(arm_mode)
    if not mode.shoulders_actuated:
        forward_term = terms["reward_forward"]
        zeros = np.zeros_like(forward_term) if isinstance(forward_term, np.ndarray) else 0.0
        terms["reward_arm_antiphase"] = zeros
        terms["reward_arm_symmetry"] = zeros.copy() if isinstance(zeros, np.ndarray) else 0.0
    else:
        terms["reward_arm_antiphase"] = weights["arm_antiphase_weight"] * arm_antiphase(
            q[6], q[7], q[0], q[3], mode.hip_sign
        )
        terms["reward_arm_symmetry"] = weights["arm_symmetry_weight"] * arm_symmetry(q[6], q[7])
    return terms


def total(terms: Mapping[str, np.ndarray]) -> np.ndarray:
    """Σ of the weighted terms in ``TERM_NAMES`` order (the order fixes the floating-point sum);
    arrays or Python floats."""
    out = terms[TERM_NAMES[0]]
    for name in TERM_NAMES[1:]:  # ``out + …`` makes a new array: the terms are never modified
        out = out + terms[name]
    return out
