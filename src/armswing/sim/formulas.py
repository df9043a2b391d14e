"""The per-step formulas of ``WalkerCore`` that need no simulation: observation names (§3.3), Euler
angles from the torso quaternion, the termination reasons, and the vertical free moment of a foot's
ground reaction. Each takes the batch's (n, ...) arrays or, with ``where=scalar_where``, one member's
Python floats, with the same numbers bit for bit."""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:
    from armswing.sim.params import EnvParams

TERMINATION_REASONS = ("", "fell_height", "fell_tilt", "out_of_corridor", "track_end", "no_progress")
"""Index 0 = not terminated. ``fell_*`` set ``info["fell"]``."""
FALL_CODES = (1, 2)


def observation_names(joint_names: tuple[str, ...]) -> list[str]:
    """Name of every observation index (§3.3)."""
    names = [
        "contact_right",
        "contact_left",
        "q_x",
        "q_y",
        "q_z",
        "w_x",
        "w_y",
        "w_z",
        "x",
        "dz",
        "v_x",
        "v_y",
        "v_z",
    ]
    names += [f"angle_{j}" for j in joint_names]
    names += [f"velocity_{j}" for j in joint_names]
    names += [f"torque_prev_{j}" for j in joint_names]
    return names


def quat_to_euler(quat: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions (w, x, y, z) → (n, 3) angles (rad) about x, y, z; one (4,) → (3,).

    Convention R = Rz(e_z)·Ry(e_y)·Rx(e_x); with the robot facing +y, e_x is the sagittal pitch
    (negative = leaning forward), e_y the frontal roll, e_z the heading (yaw):
    e_x = atan2(R21, R22), e_y = −asin(R20), e_z = atan2(R10, R00) with R from ``mju_quat2Mat``.
    """
    if quat.ndim == 1:  # one member: the same entries and ufuncs, on (2,) and (1,) arrays as the batch's rows
        mat = np.empty(9)
        mujoco.mju_quat2Mat(mat, np.ascontiguousarray(quat))
        (e_x, e_z), (e_y,) = (
            np.arctan2(mat[_EULER_SIN], mat[_EULER_COS]).tolist(),
            np.arcsin(clip_unit(-mat[6])).tolist(),
        )
        return np.array((e_x, e_y, e_z))
    n = quat.shape[0]
    mat, out = np.empty((n, 9)), np.empty((n, 3))
    for k in range(n):
        mujoco.mju_quat2Mat(mat[k], np.ascontiguousarray(quat[k]))
    out[:, 0::2] = np.arctan2(mat[:, _EULER_SIN], mat[:, _EULER_COS])
    out[:, 1] = np.arcsin(clip_unit(-mat[:, 6]))
    return out


def clip_unit(value):
    """``value`` clipped to [−1, 1]: ``np.minimum(np.maximum(·))`` for arrays, ``min(max(·))`` for one
    float, which equal them bit for bit, NaN included (it propagates)."""
    if isinstance(value, np.ndarray):
        return np.minimum(np.maximum(value, -1.0), 1.0)
    return (min(max(float(value), -1.0), 1.0),)  # a (1,) sequence, so that ufuncs run on an array


_EULER_SIN, _EULER_COS = np.array([7, 3]), np.array([8, 0])  # (R21, R10), (R22, R00) of the row-major R


def termination_codes(
    dz_m: np.ndarray,
    euler_rad: np.ndarray,
    x_m: np.ndarray,
    y_m: np.ndarray,
    no_progress: np.ndarray,
    p: EnvParams,
    where=np.where,
) -> np.ndarray:
    """Index into ``TERMINATION_REASONS`` for each member; the first matching reason in order
    track_end, fell_height, fell_tilt, out_of_corridor, no_progress wins. Like ``np.max``, a NaN
    angle never counts as tilted. One member: floats, (3,) angles and ``where=scalar_where`` give an int."""
    ex, ey, ez = euler_rad.T.tolist() if where is scalar_where else euler_rad.T
    limit = p.max_tilt_rad  # max(|e|) > limit, with max's NaN rule: no angle may be NaN
    tilted = ((abs(ex) > limit) | (abs(ey) > limit) | (abs(ez) > limit)) & (ex == ex) & (ey == ey) & (ez == ez)
    code = where(no_progress, 5, 0)
    code = where(abs(x_m) > p.max_abs_x_m, 3, code)
    code = where(tilted, 2, code)
    code = where(dz_m < p.min_dz_m, 1, code)
    return where(y_m >= p.track_length_m, 4, code)


def scalar_where(condition: bool, if_true, if_false):
    """``np.where`` for one member's Python scalars: the formulas here take it as ``where``."""
    return if_true if condition else if_false


assert TERMINATION_REASONS == ("", "fell_height", "fell_tilt", "out_of_corridor", "track_end", "no_progress")


def free_moment_from_wrench(torque_nm: np.ndarray, force_n: np.ndarray) -> np.ndarray:
    """Vertical free moment (N·m) of a foot's ground-reaction wrench about its centre of pressure.

    ``torque_nm`` is the wrench's moment about any reference point P, ``force_n`` its force (last axis
    3). Moving the moment to a point Q, M_Q = M_P + (P − Q) × F; the centre of pressure is the Q where
    the horizontal components vanish, which gives (P − Q)_x = (T_y + d·F_x)/F_z and
    (P − Q)_y = −(T_x − d·F_y)/F_z for Q at depth d below P; then
    T_free = M_Q,z = T_z + (T_x·F_x + T_y·F_y) / F_z — independent of d and of P. On flat ground this is
    Σ_c [(r_c − r_cop) × f_c]_z over the contacts. Feet carrying ≤ 1 N of vertical force give 0.
    """
    return free_moment(*np.moveaxis(torque_nm, -1, 0), *np.moveaxis(force_n, -1, 0))


def free_moment(tx, ty, tz, fx, fy, fz, where=np.where):
    """``free_moment_from_wrench`` from the wrench's components (``cfrc_ext`` row order T, F): arrays,
    or one foot's floats with ``where=scalar_where``."""
    loaded = fz > 1.0
    return where(loaded, tz + (tx * fx + ty * fy) / where(loaded, fz, 1.0), 0.0)
