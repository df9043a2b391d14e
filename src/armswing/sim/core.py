"""Shared simulation core of ``WalkerEnv`` and ``BatchWalker``: one MjModel, n MjData, vectorised maths.

Both front ends call the same ``WalkerCore`` methods, so observation, reward and termination are
computed by the same code whether one robot or a population is simulated.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from armswing.modes import arm_mode as arm_mode_of
from armswing.sim import model as model_mod
from armswing.sim import reward as reward_mod
from armswing.sim import terrain as terrain_mod

TERMINATION_REASONS = ("", "fell_height", "fell_tilt", "out_of_corridor", "track_end", "no_progress")
"""Index 0 = not terminated. ``fell_*`` set ``info["fell"]``."""
FALL_CODES = (1, 2)


SETPOINT_CENTERS = ("range_mid", "initial_pose")


@dataclass(frozen=True)
class EnvParams:
    """Every tunable of the walker (= config.yaml ``env:``); ``WalkerEnv`` documents each field."""

    control_dt_s: float = 0.025
    physics_dt_s: float = 0.005
    action_mode: str = "setpoint"
    torque_limit_nm: float = 100.0
    setpoint_stiffness_nm_per_rad: float = 150.0
    setpoint_damping_nms_per_rad: float = 10.0
    setpoint_center: str = "initial_pose"
    power_penalty: str = "signed"
    duration_reward: float = 0.025
    duration_reward_weight: float = 1.0
    forward_reward_weight: float = 2.0
    lateral_penalty_weight: float = -5.0
    vertical_penalty_weight: float = -10.0
    power_penalty_weight: float = -0.0005
    arm_antiphase_weight: float = 1.0
    arm_symmetry_weight: float = -1.0
    min_dz_m: float = -0.5
    max_abs_x_m: float = 1.5
    max_tilt_rad: float = 0.5236
    no_progress_window_s: float = 2.0
    no_progress_min_m: float = 0.5
    track_length_m: float = 50.0
    reset_noise_scale: float = 0.01
    torso_world_damping: float = 0.0
    shoulder_damping_nms_per_rad: float = model_mod.SHOULDER_DAMPING_NMS_PER_RAD
    terrain_rms_height_m: float = 0.02
    terrain_correlation_length_m: float = 1.0
    terrain_feature_density_per_m2: float = 0.2
    terrain_feature_height_m: float = 0.03
    terrain_feature_radius_m: float = 0.3
    terrain_resolution_m: float = 0.05

    @classmethod
    def from_kwargs(cls, kwargs: dict) -> EnvParams:
        """Build from keyword arguments; an unknown key raises ValueError naming it and the allowed keys."""
        allowed = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(kwargs) - set(allowed))
        if unknown:
            raise ValueError(f"unknown env argument(s) {unknown}; allowed: {allowed}")
        params = cls(**kwargs)
        params.validate()
        return params

    def validate(self) -> None:
        """Raise ValueError naming the first bad field."""
        model_mod.check_choice("action_mode", self.action_mode, model_mod.ACTION_MODES)
        model_mod.check_choice("power_penalty", self.power_penalty, reward_mod.POWER_PENALTIES)
        model_mod.check_choice("setpoint_center", self.setpoint_center, SETPOINT_CENTERS)
        for name in (
            "control_dt_s",
            "physics_dt_s",
            "torque_limit_nm",
            "track_length_m",
            "max_abs_x_m",
            "max_tilt_rad",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.type == "float" and not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"{f.name} must be a finite number, got {value!r}")
        ratio = self.control_dt_s / self.physics_dt_s
        if abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(
                f"control_dt_s ({self.control_dt_s}) must be a whole multiple of physics_dt_s ({self.physics_dt_s})"
            )
        for name in (
            "reset_noise_scale",
            "torso_world_damping",
            "shoulder_damping_nms_per_rad",
            "setpoint_stiffness_nm_per_rad",
            "setpoint_damping_nms_per_rad",
        ):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")

    @property
    def frame_skip(self) -> int:
        """Physics steps per control step."""
        return int(round(self.control_dt_s / self.physics_dt_s))

    def model_kwargs(self) -> dict:
        """Keyword arguments of ``model.build_mjcf`` taken from these parameters."""
        keys = (
            "physics_dt_s action_mode torque_limit_nm setpoint_stiffness_nm_per_rad setpoint_damping_nms_per_rad "
            "torso_world_damping shoulder_damping_nms_per_rad terrain_rms_height_m terrain_correlation_length_m terrain_feature_density_per_m2 "
            "terrain_feature_height_m terrain_feature_radius_m terrain_resolution_m track_length_m"
        ).split()
        return {k: getattr(self, k) for k in keys}


def check_terrain_seed(terrain_seed: object) -> int:
    """terrain_seed must be a non-negative integer."""
    if isinstance(terrain_seed, bool) or not isinstance(terrain_seed, (int, np.integer)) or terrain_seed < 0:
        raise ValueError(f"terrain_seed must be an integer >= 0, got {terrain_seed!r}")
    return int(terrain_seed)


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
    """(n, 4) unit quaternions (w, x, y, z) → (n, 3) angles (rad) about x, y, z.

    Convention R = Rz(e_z)·Ry(e_y)·Rx(e_x); with the robot facing +y, e_x is the sagittal pitch
    (negative = leaning forward), e_y the frontal roll, e_z the heading (yaw):
    e_x = atan2(R21, R22), e_y = −asin(R20), e_z = atan2(R10, R00) with R from ``mju_quat2Mat``.
    """
    n = quat.shape[0]
    mat = np.empty((n, 9))
    for k in range(n):
        mujoco.mju_quat2Mat(mat[k], np.ascontiguousarray(quat[k]))
    out = np.empty((n, 3))
    out[:, 0::2] = np.arctan2(mat[:, _EULER_SIN], mat[:, _EULER_COS])
    out[:, 1] = np.arcsin(np.minimum(np.maximum(-mat[:, 6], -1.0), 1.0))
    return out


_EULER_SIN, _EULER_COS = np.array([7, 3]), np.array([8, 0])  # (R21, R10), (R22, R00) of the row-major R
_EULER_ENTRIES = np.array([7, 3, 8, 0, 6])  # R21, R10, R22, R00, R20


def quat_to_euler_single(quat: np.ndarray, scratch: np.ndarray) -> list[float]:
    """``quat_to_euler`` of one (4,) quaternion as ``[e_x, e_y, e_z]`` (rad), using ``scratch`` (9,)
    for R: the same ufuncs on arrays of the same lengths, so bit-identical to ``quat_to_euler``."""
    mujoco.mju_quat2Mat(scratch, quat)
    r00, _, _, r10, _, _, r20, r21, r22 = scratch.tolist()
    e_x, e_z = np.arctan2((r21, r10), (r22, r00)).tolist()  # tuples become contiguous (2,) arrays
    # min/max of Python floats equal np.minimum/np.maximum here, NaN included (it propagates).
    (e_y,) = np.arcsin((min(max(-r20, -1.0), 1.0),)).tolist()
    return [e_x, e_y, e_z]


def termination_codes(
    dz_m: np.ndarray,
    euler_rad: np.ndarray,
    x_m: np.ndarray,
    y_m: np.ndarray,
    no_progress: np.ndarray,
    p: EnvParams,
) -> np.ndarray:
    """Index into ``TERMINATION_REASONS`` for each member; the first matching reason in order
    track_end, fell_height, fell_tilt, out_of_corridor, no_progress wins."""
    code = np.zeros(dz_m.shape[0], dtype=np.int64)
    code[no_progress] = 5
    code[np.abs(x_m) > p.max_abs_x_m] = 3
    code[np.abs(euler_rad).max(axis=1) > p.max_tilt_rad] = 2
    code[dz_m < p.min_dz_m] = 1
    code[y_m >= p.track_length_m] = 4
    return code


def termination_code(
    dz_m: float,
    euler_rad: tuple[float, float, float],
    x_m: float,
    y_m: float,
    no_progress: bool,
    p: EnvParams,
) -> int:
    """Scalar twin of ``termination_codes`` for one member (``WalkerEnv``'s path); same precedence,
    and like ``np.max`` a NaN angle never counts as tilted."""
    if y_m >= p.track_length_m:
        return 4
    if dz_m < p.min_dz_m:
        return 1
    ex, ey, ez = euler_rad
    if max(abs(ex), abs(ey), abs(ez)) > p.max_tilt_rad and ex == ex and ey == ey and ez == ez:
        return 2
    if abs(x_m) > p.max_abs_x_m:
        return 3
    return 5 if no_progress else 0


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
    fz = force_n[..., 2]
    loaded = fz > 1.0
    horizontal = torque_nm[..., 0] * force_n[..., 0] + torque_nm[..., 1] * force_n[..., 1]
    return np.where(loaded, torque_nm[..., 2] + horizontal / np.where(loaded, fz, 1.0), 0.0)


def free_moment_scalar(wrench: list[float]) -> float:
    """Scalar twin of ``free_moment_from_wrench`` for one foot: ``wrench`` = [T_x, T_y, T_z, F_x, F_y, F_z]
    (``cfrc_ext`` row order); the same operations in the same order, so the result is bit-identical."""
    tx, ty, tz, fx, fy, fz = wrench
    return tz + (tx * fx + ty * fy) / fz if fz > 1.0 else 0.0


def _as_slice(cols: np.ndarray) -> slice:
    """Consecutive column indices as a slice (a view, cheaper than fancy indexing)."""
    start = int(cols[0])
    if not np.array_equal(cols, np.arange(start, start + cols.size)):
        raise RuntimeError(f"expected consecutive state columns, got {cols}")  # model.py keeps them so
    return slice(start, start + cols.size)


_NOT_FINITE = "action must be finite (no NaN or inf); allowed values are in [-1, 1]"


class WalkerCore:
    """``n`` simulations of one model stepped in lockstep; numpy in, numpy out."""

    def __init__(self, n: int, arm_mode: str, terrain: str, terrain_seed: int, params: EnvParams):
        model_mod.check_choice("arm_mode", arm_mode, model_mod.ARM_MODES)
        model_mod.check_choice("terrain", terrain, model_mod.TERRAINS)
        self.terrain_seed = check_terrain_seed(terrain_seed)
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n must be an integer >= 1, got {n!r}")
        self.n = int(n)
        self.arm_mode = arm_mode
        self.terrain = terrain
        self.params = params
        self.model = model_mod.load_model(arm_mode, terrain, self.terrain_seed, **params.model_kwargs())
        self.index = model_mod.index_model(self.model, arm_mode)
        self.tangent_planes = self._tangent_planes()
        self.datas = [mujoco.MjData(self.model) for _ in range(self.n)]
        self.joint_names = self.index.joint_names
        self.act_dim = len(self.joint_names)
        self.observation_names = observation_names(self.joint_names)
        self.obs_dim = len(self.observation_names)
        lo, hi = self.index.joint_range_rad.T
        if params.action_mode == "setpoint":  # a ∈ [−1, 1] ↦ θ0 ∈ [lo, hi]
            self._ctrl_scale, self._ctrl_offset = (hi - lo) / 2.0, (hi + lo) / 2.0
            if params.setpoint_center == "initial_pose":  # a = 0 holds the start pose; MuJoCo clamps to [lo, hi]
                self._ctrl_offset = np.array(
                    [math.radians(model_mod.INITIAL_JOINT_DEG[model_mod.joint_type(n)]) for n in self.joint_names]
                )
        else:  # a ↦ τ = a · torque_limit
            self._ctrl_scale = np.full(self.act_dim, params.torque_limit_nm)
            self._ctrl_offset = np.zeros(self.act_dim)
        self.weights = {
            f.name: getattr(params, f.name)
            for f in dataclasses.fields(params)
            if "reward" in f.name or "weight" in f.name
        }
        window = (
            int(round(params.no_progress_window_s / params.control_dt_s))
            if params.no_progress_window_s > 0
            else 0
        )
        self.no_progress_window_steps = window
        self._y_ring = np.zeros((self.n, max(window, 1)))
        self.step_count = np.zeros(self.n, dtype=np.int64)
        self.prev_torque = np.zeros((self.n, self.act_dim))
        self.push_force = np.zeros((self.n, 3))  # world force on the torso's centre of mass, next step only
        self.z0 = self.index.initial_torso_height_m
        self._layout()

    def _tangent_planes(self) -> terrain_mod.TangentPlanes | None:
        """The feet's tangent planes when the ground is a height map (rough terrain), else None."""
        p = self.params
        ground = {k: getattr(p, k) for k in model_mod.GROUND_KEYWORDS}
        heights, meta = model_mod.ground_heights(self.terrain, self.terrain_seed, **ground)
        if heights is None:
            return None
        m = self.model
        geoms, mocap = [], []
        for side, ids in zip(("right", "left"), self.index.foot_geom_ids, strict=True):
            for i, g in enumerate(ids):
                body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, model_mod.foot_plane_name(side, i))
                geoms.append(int(g))
                mocap.append(int(m.body_mocapid[body]))
        return terrain_mod.TangentPlanes(heights, meta, geoms, mocap)

    def _advance(self, d: mujoco.MjData, nstep: int) -> None:
        """``nstep`` physics steps; with tangent planes, the planes follow the feet before each one."""
        planes = self.tangent_planes
        if planes is None:
            mujoco.mj_step(self.model, d, nstep=nstep)
            return
        for _ in range(nstep):
            planes.place(d)
            mujoco.mj_step(self.model, d)

    def _layout(self) -> None:
        """Columns of the per-member state row: qpos | qvel | actuator_force | touch | prev_torque."""
        m, j = self.model, self.act_dim
        self._c_qpos = 0
        self._c_qvel = m.nq
        self._c_force = m.nq + m.nv
        self._c_sensor = self._c_force + m.nu
        self._c_prev = self._c_sensor + m.nsensordata
        self._width = self._c_prev + j
        touch = self._c_sensor + self.index.touch_adr
        qa = self._c_qpos + self.index.qpos_adr
        va = self._c_qvel + self.index.dof_adr
        self._col_angle, self._col_velocity, self._col_touch = (c.astype(np.intp) for c in (qa, va, touch))
        qv = self._c_qvel
        # Observation columns gathered from the state row; Euler angles, contacts and dz are filled after.
        self._gather = np.concatenate(
            [
                touch,
                [3, 4, 5],
                [qv + 3, qv + 4, qv + 5],
                [0, 2],
                [qv, qv + 1, qv + 2],
                qa,
                va,
                self._c_prev + np.arange(j),
            ]
        ).astype(np.int64)
        self._foot_bodies = np.asarray(self.index.foot_body_ids)
        self._foot_bodies_list = [int(b) for b in self.index.foot_body_ids]
        lo, hi = self.index.joint_range_rad.T
        self._reset_pose = (
            self.index.initial_qpos.copy(),
            self.index.qpos_adr.astype(np.intp),
            lo.copy(),
            hi.copy(),
        )
        # Single-member path (step_single): Python lists of the action map, views of member 0's arrays
        # (MjData's buffers live as long as the MjData; mj_resetData refills them in place).
        self._single_ids = (0,)
        self._mat_scratch = np.empty(9)
        self._ctrl_offset_list = [float(v) for v in self._ctrl_offset]
        self._ctrl_scale_list = [float(v) for v in self._ctrl_scale]
        d0 = self.datas[0]
        self._single_views = (
            d0.qpos,
            d0.qvel,
            d0.actuator_force,
            d0.sensordata,
            d0.cfrc_ext,
            d0.subtree_angmom,
            d0.ctrl,
        )
        self._frame_skip = self.params.frame_skip
        # every member's MjData and views of the arrays the batched step reads and writes
        self._member_views = [
            (d, d.ctrl, d.qpos, d.qvel, d.actuator_force, d.sensordata) for d in self.datas
        ]
        self._single_cols = tuple(
            _as_slice(c) for c in (self._col_angle, self._col_velocity, self._col_touch)
        )
        self._gather_single = self._gather.copy()
        prev = self._gather_single >= self._c_prev
        self._gather_single[prev] += self._c_force - self._c_prev
        self._hip_sign = arm_mode_of(self.arm_mode).hip_sign

    # --- reset ----------------------------------------------------------------------------------
    def reset_member(self, i: int, rng: np.random.Generator) -> None:
        """Standing pose plus uniform noise U(−s, s) on active joint angles and on all velocities."""
        m, d, s = self.model, self.datas[i], self.params.reset_noise_scale
        mujoco.mj_resetData(m, d)
        qpos0, qa, lo, hi = self._reset_pose
        noisy = qpos0[qa] + rng.uniform(-s, s, self.act_dim)
        d.qpos[:] = qpos0
        d.qpos[qa] = np.minimum(np.maximum(noisy, lo), hi)  # = np.clip(noisy, lo, hi) for finite values
        d.qvel[:] = rng.uniform(-s, s, m.nv)
        mujoco.mj_forward(m, d)
        if self.tangent_planes is not None:
            self.tangent_planes.place(d)
        self.step_count[i] = 0
        self.prev_torque[i] = 0.0
        self.push_force[i] = 0.0
        self._y_ring[i, 0] = d.qpos[1]

    # --- actions --------------------------------------------------------------------------------
    def check_actions(self, actions: np.ndarray, expected_shape: tuple[int, ...]) -> np.ndarray:
        """Validate shape and finiteness (ValueError naming ``action``); clip to [−1, 1]."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != expected_shape:
            raise ValueError(
                f"action must have shape {expected_shape} (one value in [-1, 1] per joint "
                f"{list(self.joint_names)}), got {a.shape}"
            )
        if not np.isfinite(a).all():
            raise ValueError(_NOT_FINITE)
        return np.minimum(np.maximum(a, -1.0), 1.0)

    def check_action_single(self, action) -> list[float]:
        """``check_actions`` for one (act_dim,) action, returned as a list of floats in [−1, 1]."""
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (self.act_dim,):
            self.check_actions(a, (self.act_dim,))  # raises the shape error
        values = a.tolist()
        if not all(map(math.isfinite, values)):
            raise ValueError(_NOT_FINITE)
        return [-1.0 if v < -1.0 else (1.0 if v > 1.0 else v) for v in values]

    def action_to_ctrl(self, actions: np.ndarray) -> np.ndarray:
        """(n, act_dim) actions in [−1, 1] → MuJoCo ctrl (set-point rad or torque N·m)."""
        return self._ctrl_offset + actions * self._ctrl_scale

    def place_step(self, ids: np.ndarray, step_y_m: np.ndarray, step_height_m: np.ndarray) -> None:
        """``step`` terrain only: put member ``ids[k]``'s edge at y = ``step_y_m[k]`` with height
        ``step_height_m[k]`` (m; > 0 up, < 0 down). A reset puts it back at the model's default (5 m, 0)."""
        if self.terrain != "step":
            raise ValueError(f"place_step needs terrain 'step', got terrain {self.terrain!r}")
        ys = np.broadcast_to(np.asarray(step_y_m, dtype=np.float64), (len(ids),))
        hs = np.broadcast_to(np.asarray(step_height_m, dtype=np.float64), (len(ids),))
        if not (np.isfinite(ys).all() and np.isfinite(hs).all()):
            raise ValueError("step_y_m and step_height_m must be finite (m)")
        mocap = [int(self.model.body_mocapid[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)])
                 for name in model_mod.STEP_BODIES]
        for k, i in enumerate(ids):
            d = self.datas[int(i)]
            for m, pos in zip(mocap, model_mod.step_box_positions(float(ys[k]), float(hs[k])), strict=True):
                d.mocap_pos[m] = pos
            mujoco.mj_kinematics(self.model, d)

    # --- stepping -------------------------------------------------------------------------------
    def push(self, ids: np.ndarray, impulse_ns: np.ndarray) -> None:
        """Push members ``ids`` during their next control step: a constant world-frame force
        ``impulse_ns / control_dt_s`` (N) at the torso's centre of mass, (len(ids), 3) impulses in N·s
        (x lateral, y forward, z up). The force is cleared after that step (or at a reset)."""
        imp = np.asarray(impulse_ns, dtype=np.float64).reshape(len(ids), 3)
        if not np.isfinite(imp).all():
            raise ValueError("impulse_ns must be finite (N·s, one (x, y, z) row per member)")
        self.push_force[ids] = imp / self.params.control_dt_s

    def physics_step(self, ids: np.ndarray, ctrl: np.ndarray) -> None:
        """Apply ``ctrl[k]`` (and any pending push) to member ``ids[k]`` and advance it one control step."""
        nstep = self.params.frame_skip
        members = ids.tolist()
        pushed = self.push_force[ids].any(axis=1).tolist() if self.push_force.any() else None
        if self.tangent_planes is None and pushed is None:  # the hot path: flat ground, no push
            model, step, views = self.model, mujoco.mj_step, self._member_views
            for k, i in enumerate(members):
                d, ctrl_view = views[i][0], views[i][1]
                ctrl_view[:] = ctrl[k]
                step(model, d, nstep=nstep)
            return
        torso = self.index.torso_body_id
        for k, i in enumerate(members):
            d = self.datas[i]
            d.ctrl[:] = ctrl[k]
            push = pushed is not None and pushed[k]
            if push:
                d.xfrc_applied[torso, :3] = self.push_force[i]
            self._advance(d, nstep)
            if push:
                d.xfrc_applied[torso, :3] = 0.0
                self.push_force[i] = 0.0

    def read_state(self, ids: np.ndarray) -> np.ndarray:
        """(len(ids), width) rows: qpos | qvel | actuator_force | sensordata | prev_torque."""
        rows = np.empty((len(ids), self._width))
        a, b, c, e = self._c_qvel, self._c_force, self._c_sensor, self._c_prev
        views = self._member_views
        for k, i in enumerate(ids.tolist()):
            _, _, qpos, qvel, force, sensordata = views[i]
            row = rows[k]
            row[:a] = qpos
            row[a:b] = qvel
            row[b:c] = force
            row[c:e] = sensordata
        rows[:, e:] = self.prev_torque[ids]
        return rows

    def observe(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Observation (§3.3) from state rows, and the torso Euler angles."""
        obs = rows[:, self._gather]
        euler = quat_to_euler(rows[:, 3:7])
        obs[:, 0:2] = obs[:, 0:2] > 0.0
        obs[:, 2:5] = euler
        obs[:, 9] -= self.z0
        return obs, euler

    def step(self, ids: np.ndarray, actions: np.ndarray, analysis: bool = True) -> dict[str, np.ndarray]:
        """Advance members ``ids`` by one control step with (len(ids), act_dim) checked actions.

        ``analysis=False`` skips the free moment and angular momentum (:meth:`analysis`; NaN in the
        output): they only read the state, so the dynamics are the same, bit for bit."""
        self.physics_step(ids, self.action_to_ctrl(actions))
        rows = self.read_state(ids)
        torque = rows[:, self._c_force : self._c_force + self.act_dim]
        rows[:, self._c_prev :] = torque  # u_{t-1} of the next observation = torque applied now
        self.prev_torque[ids] = torque
        obs, euler = self.observe(rows)
        x, y, z = rows[:, 0], rows[:, 1], rows[:, 2]
        qv = self._c_qvel
        angle = rows[:, self._col_angle]
        velocity = rows[:, self._col_velocity]
        # No-progress check over the last window (MATLAB example).
        self.step_count[ids] += 1
        count = self.step_count[ids]
        window = self.no_progress_window_steps
        if window > 0:
            slot = count % window
            no_progress = (count >= window) & (y - self._y_ring[ids, slot] < self.params.no_progress_min_m)
            self._y_ring[ids, slot] = y
        else:
            no_progress = np.zeros(len(ids), dtype=bool)
        code = termination_codes(z - self.z0, euler, x, y, no_progress, self.params)
        fell = (code == FALL_CODES[0]) | (code == FALL_CODES[1])
        terms = reward_mod.reward_terms(
            arm_mode=self.arm_mode,
            weights=self.weights,
            upright=~fell,
            v_y_mps=rows[:, qv + 1],
            x_m=x,
            v_z_mps=rows[:, qv + 2],
            torque_nm=torque,
            velocity_radps=velocity,
            joint_angle_rad=angle,
            power_penalty=self.params.power_penalty,
        )
        if analysis:
            free_moment, angmom = self.analysis(ids)
        else:
            free_moment = angmom = np.full(len(ids), np.nan)
        return {
            "obs": obs,
            "reward": reward_mod.total(terms),
            "terminated": code > 0,
            "code": code,
            "fell": fell,
            "terms": terms,
            "torso_pos_m": rows[:, 0:3],
            "torso_vel_mps": rows[:, qv : qv + 3],
            "torso_euler_rad": euler,
            "joint_angle_rad": angle,
            "joint_velocity_radps": velocity,
            "joint_torque_nm": torque,
            "joint_power_w": torque * velocity,
            "foot_contact": obs[:, 0:2] > 0.0,
            "foot_force_n": rows[:, self._col_touch],
            "free_moment_nm": free_moment,
            "angular_momentum_z": angmom,
        }

    def step_single(self, action) -> tuple[np.ndarray, float, int, dict]:
        """``WalkerEnv``'s path: one control step of member 0 (of a one-member core) with a raw action.

        Returns ``(obs, reward, termination code, info)``: the quantities of ``step`` from the same
        floating-point operations in the same order (bit-identical; tests/test_batch.py compares),
        computed on Python floats and one state row rather than (n, ·) arrays, which costs far fewer
        numpy calls per step. Transcendental functions stay numpy ufuncs on arrays of the same
        lengths as in ``quat_to_euler``, so both paths use the same implementation on any CPU.
        """
        p, j, w = self.params, self.act_dim, self.weights
        clipped = self.check_action_single(action)
        # action_to_ctrl: offset + a·scale, elementwise.
        ctrl = [
            o + a * s for o, a, s in zip(self._ctrl_offset_list, clipped, self._ctrl_scale_list, strict=True)
        ]
        m, d = self.model, self.datas[0]
        qpos, qvel, force, sensordata, cfrc_ext, subtree_angmom, ctrl_view = self._single_views
        ctrl_view[:] = ctrl  # physics_step, for one member
        self._advance(d, self._frame_skip)
        # qpos | qvel | actuator_force | sensordata | prev_torque (= torque applied now), as read_state.
        row = np.concatenate((qpos, qvel, force, sensordata))
        qv, c_force = self._c_qvel, self._c_force
        torque = row[c_force : c_force + j]
        self.prev_torque[0] = torque
        values = row.tolist()
        obs, euler, contact, foot_force = self._observe_single(row, values)
        x, y, z = values[0:3]
        v_y, v_z = values[qv + 1 : qv + 3]
        dz = z - self.z0
        angle_cols, velocity_cols, _ = self._single_cols
        angle = row[angle_cols]
        velocity = row[velocity_cols]
        joint_power = torque * velocity
        # No-progress check over the last window (MATLAB example).
        count = int(self.step_count[0]) + 1
        self.step_count[0] = count
        window = self.no_progress_window_steps
        no_progress = False
        if window > 0:
            slot = count % window
            no_progress = count >= window and y - float(self._y_ring[0, slot]) < p.no_progress_min_m
            self._y_ring[0, slot] = y
        code = termination_code(dz, euler, x, y, no_progress, p)
        fell = code in FALL_CODES
        # reward_mod.reward_terms on scalars.
        power_w = float(reward_mod.power_from_joint_power(joint_power, p.power_penalty))
        terms = {
            "reward_duration": w["duration_reward_weight"]
            * reward_mod.duration(not fell, w["duration_reward"]),
            "reward_forward": w["forward_reward_weight"] * reward_mod.forward(v_y),
            "reward_lateral": w["lateral_penalty_weight"] * reward_mod.lateral(x),
            "reward_vertical": w["vertical_penalty_weight"] * reward_mod.vertical(v_z),
            "reward_power": w["power_penalty_weight"] * power_w,
            "reward_arm_antiphase": 0.0,
            "reward_arm_symmetry": 0.0,
        }
        if arm_mode_of(self.arm_mode).shoulders_actuated:
            q = values[angle_cols]
            terms["reward_arm_antiphase"] = w["arm_antiphase_weight"] * reward_mod.arm_antiphase(
                q[6], q[7], q[0], q[3], self._hip_sign
            )
            terms["reward_arm_symmetry"] = w["arm_symmetry_weight"] * reward_mod.arm_symmetry(q[6], q[7])
        # Analysis extras, as ``analysis``.
        mujoco.mj_rnePostConstraint(m, d)
        mujoco.mj_subtreeVel(m, d)
        right, left = self._foot_bodies_list
        wrench_right, wrench_left = cfrc_ext[right].tolist(), cfrc_ext[left].tolist()
        info = {
            **terms,
            "torso_pos_m": row[0:3],
            "torso_vel_mps": row[qv : qv + 3],
            "torso_euler_rad": np.array(euler),
            "joint_angle_rad": angle,
            "joint_velocity_radps": velocity,
            "joint_torque_nm": torque,
            "joint_power_w": joint_power,
            "foot_contact": np.array(contact),
            "foot_force_n": foot_force,
            "free_moment_nm": free_moment_scalar(wrench_right) + free_moment_scalar(wrench_left),
            "angular_momentum_z": float(subtree_angmom[self.index.torso_body_id, 2]),
            "fell": fell,
            "termination_reason": TERMINATION_REASONS[code],
        }
        return obs, reward_mod.total(terms), code, info

    def _observe_single(
        self, row: np.ndarray, values: list[float]
    ) -> tuple[np.ndarray, list[float], tuple[bool, bool], np.ndarray]:
        """``observe`` of one row qpos | qvel | actuator_force | sensordata (no prev_torque columns:
        ``_gather_single`` takes u_{t-1} from the force columns = the torque just applied), with
        ``values = row.tolist()``. Returns the observation, Euler angles, foot contacts and touch forces."""
        obs = row[self._gather_single]
        touch_cols = self._single_cols[2]
        foot_force = row[touch_cols]
        touch_right, touch_left = values[touch_cols]
        contact = (touch_right > 0.0, touch_left > 0.0)
        euler = quat_to_euler_single(row[3:7], self._mat_scratch)
        obs[0:5] = (float(contact[0]), float(contact[1]), *euler)
        obs[9] = values[2] - self.z0
        return obs, euler, contact, foot_force

    def reset_obs_single(self) -> np.ndarray:
        """``reset_obs`` of member 0 (u_{t-1} = 0), by the single-member path."""
        qpos, qvel, force, sensordata = self._single_views[:4]
        row = np.concatenate((qpos, qvel, force, sensordata))
        obs = self._observe_single(row, row.tolist())[0]
        obs[self.obs_dim - self.act_dim :] = self.prev_torque[0]
        return obs

    def reset_obs(self, ids: np.ndarray) -> np.ndarray:
        """Observation of freshly reset members (u_{t-1} = 0)."""
        return self.observe(self.read_state(ids))[0]

    def warning_counts(self, ids: np.ndarray | None = None) -> np.ndarray:
        """MuJoCo warning counters (summed over kinds) of each member since its last reset."""
        ids = np.arange(self.n) if ids is None else ids
        return np.array([int(self.datas[i].warning.number.sum()) for i in ids])

    # --- analysis extras ------------------------------------------------------------------------
    def analysis(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Free moment (N·m) and whole-body vertical angular momentum (kg·m²/s) per member.

        Both from the last physics substep: ``mj_rnePostConstraint`` gives each foot's contact
        wrench (``cfrc_ext``), reduced to the vertical free moment about its centre of pressure
        (``free_moment_from_wrench``) and summed over the feet; ``mj_subtreeVel`` gives the angular
        momentum about the whole-body CoM (``subtree_angmom[torso]``, z component).
        """
        m, k = self.model, len(ids)
        torso, feet = self.index.torso_body_id, self._foot_bodies
        wrench = np.empty((k, 2, 6))
        angmom = np.empty(k)
        for row, i in enumerate(ids):
            d = self.datas[i]
            mujoco.mj_rnePostConstraint(m, d)
            mujoco.mj_subtreeVel(m, d)
            wrench[row] = d.cfrc_ext[feet]
            angmom[row] = d.subtree_angmom[torso, 2]
        free = free_moment_from_wrench(wrench[..., :3], wrench[..., 3:])
        return free[:, 0] + free[:, 1], angmom

    def free_moment_from_contacts(self, i: int) -> float:
        """Reference implementation of the free moment from the individual contacts (slow; for tests).

        Per foot: T_z = Σ_c [(r_c − r_cop) × f_c]_z + τ_c,z with r_cop weighted by the vertical forces.
        """
        m, d = self.model, self.datas[i]
        side = np.full(m.ngeom, -1)
        for foot, geoms in enumerate(self.index.foot_geom_ids):
            side[geoms] = foot
        total = 0.0
        f6 = np.zeros(6)
        for foot in (0, 1):
            forces, torques, points = [], [], []
            for c in range(d.ncon):
                con = d.contact[c]
                if side[con.geom2] == foot:
                    sign = 1.0  # the normal points from geom1 (ground) to geom2 (the foot)
                elif side[con.geom1] == foot:
                    sign = -1.0
                else:
                    continue
                mujoco.mj_contactForce(m, d, c, f6)
                frame = con.frame.reshape(3, 3)
                forces.append(sign * frame.T @ f6[:3])
                torques.append(sign * frame.T @ f6[3:])
                points.append(con.pos.copy())
            if not forces:
                continue
            f, r, t = np.array(forces), np.array(points), np.array(torques)
            if f[:, 2].sum() <= 1.0:
                continue
            rel = r - (f[:, 2] / f[:, 2].sum()) @ r
            total += float(np.sum(rel[:, 0] * f[:, 1] - rel[:, 1] * f[:, 0]) + t[:, 2].sum())
        return total
