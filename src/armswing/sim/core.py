"""Shared simulation core of ``WalkerEnv`` and ``BatchWalker``: one MjModel, n simulations, vectorised maths.

Both front ends call the same ``WalkerCore`` methods, so observation, reward and termination are
computed by the same code whether one robot or a population is simulated. The n simulations are one
``mujoco.batch.Batch`` on the caller's thread: a control step of every member is one C call, and the
state is read and written through the batch's (n, ...) arrays, bit for bit the numbers of a loop over
one MjData per member (D-sim-14). The tunables are ``params.EnvParams``; the formulas that need no
simulation (Euler angles, termination reasons, free moment, observation names) are in ``formulas``.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
from mujoco import batch as mj_batch

from armswing.modes import arm_mode as arm_mode_of
from armswing.sim import model as model_mod
from armswing.sim import reward as reward_mod
from armswing.sim import terrain as terrain_mod
from armswing.sim.formulas import (
    FALL_CODES,
    free_moment,
    free_moment_from_wrench,
    observation_names,
    quat_to_euler,
    scalar_where,
    termination_codes,
)
from armswing.sim.params import EnvParams, check_terrain_seed, setpoint_map

INFO_ARRAY_KEYS = (
    "torso_pos_m",
    "torso_vel_mps",
    "torso_euler_rad",
    "joint_angle_rad",
    "joint_velocity_radps",
    "joint_torque_nm",
    "joint_power_w",
    "foot_contact",
    "foot_force_n",
    "free_moment_nm",
    "angular_momentum_z",
)
"""The info keys of ``WalkerEnv`` (after the reward terms) that ``WalkerCore.step`` returns as arrays."""


def _as_slice(cols: np.ndarray) -> slice:
    """Consecutive column indices as a slice (a view, cheaper than fancy indexing)."""
    start = int(cols[0])
    if not np.array_equal(cols, np.arange(start, start + cols.size)):
        raise RuntimeError(f"expected consecutive state columns, got {cols}")  # model.py keeps them so
    return slice(start, start + cols.size)


_NOT_FINITE = "action must be finite (no NaN or inf); allowed values are in [-1, 1]"


class WalkerCore:
    """``n`` simulations of one model stepped in lockstep; numpy in, numpy out.

    ``persistent`` keeps one MjData per member (``mujoco.batch``'s persistent batch), which the analysis
    extras (:meth:`analysis`) and :meth:`data`'s derived fields need; without it the members share one
    MjData in turn, which is faster (the trainer's population, ``BatchWalker(analysis=False)``) and
    gives the same states bit for bit."""

    def __init__(self, n: int, arm_mode: str, terrain: str, terrain_seed: int, params: EnvParams,
                 persistent: bool = True):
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
        self.persistent = bool(persistent)
        # one thread (the caller's): parallel jobs get a core each (D-sim-14)
        self.batch = mj_batch.Batch(self.model, self.n, nthread=1, persistent=self.persistent)
        self.batch.set_models(self.model)  # run on self.model itself, so that set_dynamics reaches it
        self._scratch = mujoco.MjData(self.model)  # data(i) materialises member i here
        self.joint_names = self.index.joint_names
        self.act_dim = len(self.joint_names)
        self.observation_names = observation_names(self.joint_names)
        self.obs_dim = len(self.observation_names)
        if params.action_mode == "setpoint":  # a ∈ [−1, 1] ↦ θ0 ∈ [lo, hi]
            self._ctrl_scale, self._ctrl_offset = setpoint_map(self.joint_names, self.index.joint_range_rad,
                                                               params.setpoint_center)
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
        self._frame_skip = params.frame_skip
        self._y_ring = np.zeros((self.n, max(window, 1)))
        self.step_count = np.zeros(self.n, dtype=np.int64)
        self.prev_torque = np.zeros((self.n, self.act_dim))
        self.push_force = np.zeros((self.n, 3))  # world force on the torso's centre of mass, next step only
        self.foot_force = np.zeros((self.n, 2, 3))  # world forces on the (right, left) foot, next step only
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

    def _advance(self, ids: list[int], nstep: int) -> None:
        """``nstep`` physics steps of members ``ids``; with tangent planes, the planes follow the feet
        before each one."""
        if self.tangent_planes is None:
            self.batch.step(ids, nstep)
            return
        for _ in range(nstep):
            self._place_planes(ids)
            self.batch.step(ids, 1)

    def _place_planes(self, ids) -> None:
        """Members ``ids``' tangent planes under their foot spheres' positions of the last kinematics."""
        planes = self.tangent_planes
        pos, quat = planes.placements(self._geom_xpos[ids][:, planes.geoms])
        rows = np.asarray(ids, dtype=np.intp)[:, None]
        self._mocap_pos[rows, planes.mocap] = pos
        self._mocap_quat[rows, planes.mocap] = quat

    def model_changed(self) -> None:
        """Call after editing :attr:`model` in place (``BatchWalker.set_dynamics``): the batch reads it again."""
        self.batch.set_models(self.model)

    def data(self, i: int) -> mujoco.MjData:
        """Member ``i``'s MjData, materialised in one scratch MjData that the next call overwrites: a
        copy, so writes to it do not reach the simulation (write :attr:`qpos`, :attr:`qvel` instead).
        Its derived fields are those of the member's last step or reset only when :attr:`persistent`."""
        return self.batch.get_data(int(i), self._scratch)

    def _layout(self) -> None:
        """Columns of the per-member state row: qpos | qvel | actuator_force | touch | prev_torque."""
        m, j = self.model, self.act_dim
        self._c_qpos = 0
        self._c_qvel = m.nq
        self._c_force = m.nq + m.nv
        self._c_sensor = self._c_force + m.nu
        self._c_prev = self._c_sensor + m.nsensordata
        touch = self._c_sensor + self.index.touch_adr
        qa = self._c_qpos + self.index.qpos_adr
        va = self._c_qvel + self.index.dof_adr
        self._col_angle, self._col_velocity, self._col_touch = (_as_slice(c) for c in (qa, va, touch))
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
        self._foot_body_ids = tuple(int(b) for b in self.index.foot_body_ids)
        lo, hi = self.index.joint_range_rad.T
        self._reset_pose = (
            self.index.initial_qpos.copy(),
            self.index.qpos_adr.astype(np.intp),
            lo.copy(),
            hi.copy(),
        )
        # the batch's (n, ...) arrays the step reads and writes: state rows (qpos, qvel, ctrl, applied
        # forces, mocap; writes reach the simulation) and outputs of the last call (actuator force, sensors)
        b = self.batch
        self.qpos, self.qvel, self._ctrl = b.bind("qpos"), b.bind("qvel"), b.bind("ctrl")
        self._force, self._sensor = b.bind("actuator_force"), b.bind("sensordata")
        self._xfrc = b.bind("xfrc_applied")
        if m.nmocap:
            self._mocap_pos, self._mocap_quat = b.bind("mocap_pos"), b.bind("mocap_quat")
        if self.tangent_planes is not None:
            self._geom_xpos = b.bind("geom_xpos")
        self._hip_sign = arm_mode_of(self.arm_mode).hip_sign

    # --- reset ----------------------------------------------------------------------------------
    def reset_member(self, i: int, rng: np.random.Generator) -> None:
        """Standing pose plus uniform noise U(−s, s) on active joint angles and on all velocities."""
        self.reset_members([i], [rng])

    def reset_members(self, ids, rngs) -> None:
        """:meth:`reset_member` of each of ``ids`` with its generator ``rngs[k]`` (the model's defaults,
        ``mj_resetData``, then the pose and noise, then ``mj_forward``), in one batch call each."""
        ids = [int(i) for i in ids]
        m, s, b = self.model, self.params.reset_noise_scale, self.batch
        b.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        qpos0, qa, lo, hi = self._reset_pose
        for i, rng in zip(ids, rngs, strict=True):
            noisy = qpos0[qa] + rng.uniform(-s, s, self.act_dim)
            qpos = self.qpos[i]
            qpos[:] = qpos0
            qpos[qa] = np.minimum(np.maximum(noisy, lo), hi)  # = np.clip(noisy, lo, hi) for finite values
            self.qvel[i] = rng.uniform(-s, s, m.nv)
        b.forward(ids)
        if self.tangent_planes is not None:
            self._place_planes(ids)
        self.step_count[ids] = 0
        self.prev_torque[ids] = 0.0
        self.push_force[ids] = 0.0
        self.foot_force[ids] = 0.0
        self._y_ring[ids, 0] = self.qpos[ids, 1]

    # --- actions --------------------------------------------------------------------------------
    def check_actions(self, actions: np.ndarray, expected_shape: tuple[int, ...]) -> np.ndarray:
        """Validate shape and finiteness (ValueError naming ``action``); clip to [−1, 1]."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != expected_shape:
            raise ValueError(
                f"action must have shape {expected_shape} (one value in [-1, 1] per joint "
                f"{list(self.joint_names)}), got {a.shape}"
            )
        finite = all(map(math.isfinite, a.tolist())) if a.ndim == 1 else np.isfinite(a).all()  # one action: floats
        if not finite:
            raise ValueError(_NOT_FINITE)
        return np.minimum(np.maximum(a, -1.0), 1.0)

    def action_to_ctrl(self, actions: np.ndarray) -> np.ndarray:
        """(n, act_dim) or (act_dim,) actions in [−1, 1] → MuJoCo ctrl (set-point rad or torque N·m)."""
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
            for m, pos in zip(mocap, model_mod.step_box_positions(float(ys[k]), float(hs[k])), strict=True):
                self._mocap_pos[int(i), m] = pos
        # the derived fields at the moved boxes (the next step computes its own: the dynamics are those
        # of the boxes' new place either way)
        self.batch.forward([int(i) for i in ids])

    # --- stepping -------------------------------------------------------------------------------
    def push(self, ids: np.ndarray, impulse_ns: np.ndarray) -> None:
        """Push members ``ids`` during their next control step: a constant world-frame force
        ``impulse_ns / control_dt_s`` (N) at the torso's centre of mass, (len(ids), 3) impulses in N·s
        (x lateral, y forward, z up). The force is cleared after that step (or at a reset)."""
        imp = np.asarray(impulse_ns, dtype=np.float64).reshape(len(ids), 3)
        if not np.isfinite(imp).all():
            raise ValueError("impulse_ns must be finite (N·s, one (x, y, z) row per member)")
        self.push_force[ids] = imp / self.params.control_dt_s

    def apply_forces(self, ids: np.ndarray, torso_n: np.ndarray | None = None, feet_n: np.ndarray | None = None) -> None:
        """Add world-frame forces (N) on members ``ids`` for their next control step only: ``torso_n``
        (len(ids), 3) at the torso's centre of mass (added to any push), ``feet_n`` (len(ids), 2, 3) at the
        (right, left) foot's (training's process noise and touchdown kicks, D-walk-34)."""
        if torso_n is not None:
            f = np.asarray(torso_n, dtype=np.float64).reshape(len(ids), 3)
            if not np.isfinite(f).all():
                raise ValueError("torso_n must be finite (N, one (x, y, z) row per member)")
            self.push_force[ids] += f
        if feet_n is not None:
            f = np.asarray(feet_n, dtype=np.float64).reshape(len(ids), 2, 3)
            if not np.isfinite(f).all():
                raise ValueError("feet_n must be finite (N, one (2, 3) block per member)")
            self.foot_force[ids] += f

    def physics_step(self, ids: np.ndarray | int, ctrl: np.ndarray) -> None:
        """Apply ``ctrl[k]`` (and any pending push) to member ``ids[k]`` and advance it one control step;
        one member ``ids`` (an int) takes one (act_dim,) ``ctrl``."""
        members = ids.tolist() if isinstance(ids, np.ndarray) else [ids]
        self._ctrl[members] = ctrl
        pushed = None
        if np.count_nonzero(self.push_force):
            pushed = [i for i in members if self.push_force[i].any()]
            torso = self.index.torso_body_id
            self._xfrc[pushed, torso, :3] = self.push_force[pushed]
        kicked = None
        if np.count_nonzero(self.foot_force):
            kicked = [i for i in members if self.foot_force[i].any()]
            for side, body in enumerate(self._foot_body_ids):
                self._xfrc[kicked, body, :3] = self.foot_force[kicked, side]
        self._advance(members, self._frame_skip)
        if pushed:
            self._xfrc[pushed, torso, :3] = 0.0
            self.push_force[pushed] = 0.0
        if kicked:
            for body in self._foot_body_ids:
                self._xfrc[kicked, body, :3] = 0.0
            self.foot_force[kicked] = 0.0

    def read_state(self, ids: np.ndarray | int) -> np.ndarray:
        """(len(ids), width) rows: qpos | qvel | actuator_force | sensordata | prev_torque; one member
        ``ids`` (an int) gives its (width,) row."""
        parts = (self.qpos[ids], self.qvel[ids], self._force[ids], self._sensor[ids], self.prev_torque[ids])
        return np.concatenate(parts, axis=-1)

    def observe(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Observation (§3.3) from (n, width) state rows or one (width,) row, and the torso Euler angles."""
        obs = rows.take(self._gather, -1)
        euler = quat_to_euler(rows[..., 3:7])
        by_name = obs.T  # by_name[k]: observation k of one member, or its (n,) column of the batch
        by_name[0:2] = by_name[0:2] > 0.0
        by_name[2:5] = euler.T
        by_name[9] -= self.z0
        return obs, euler

    def step(self, ids: np.ndarray | int, actions: np.ndarray, analysis: bool = True) -> dict[str, np.ndarray]:
        """Advance members ``ids`` by one control step with (len(ids), act_dim) checked actions.

        One member ``ids`` (an int: ``WalkerEnv``'s batch of one) takes one (act_dim,) action, and every
        output loses its leading member axis: the same formulas then run on that member's Python
        floats (``where=scalar_where``), which costs far fewer numpy calls, and give the numbers of
        ``step([ids], actions[None])`` bit for bit (the same operations in the same order; the
        transcendental functions stay numpy ufuncs on arrays of the same lengths, ``quat_to_euler``).
        ``analysis=False`` skips the free moment and angular momentum (:meth:`analysis`; NaN in the
        output): they only read the state, so the dynamics are the same, bit for bit."""
        self.physics_step(ids, self.action_to_ctrl(actions))
        rows = self.read_state(ids)
        torque = rows[..., self._c_force : self._c_force + self.act_dim]
        rows[..., self._c_prev :] = torque  # u_{t-1} of the next observation = torque applied now
        self.prev_torque[ids] = torque
        obs, euler = self.observe(rows)
        one = not isinstance(ids, np.ndarray)
        where = scalar_where if one else np.where
        column = rows.tolist() if one else rows.T  # column[c]: one member's float, or (n,) of the batch
        x, y, z = column[0], column[1], column[2]
        qv = self._c_qvel
        angle = rows[..., self._col_angle]
        velocity = rows[..., self._col_velocity]
        # No-progress check over the last window (MATLAB example).
        self.step_count[ids] += 1
        count = self.step_count[ids]
        window = self.no_progress_window_steps
        if window > 0:
            slot = count % window
            no_progress = (count >= window) & (y - self._y_ring[ids, slot] < self.params.no_progress_min_m)
            self._y_ring[ids, slot] = y
        else:
            no_progress = np.zeros(np.shape(y), dtype=bool)
        code = termination_codes(z - self.z0, euler, x, y, no_progress, self.params, where)
        fell = (code == FALL_CODES[0]) | (code == FALL_CODES[1])
        terms = reward_mod.reward_terms(
            arm_mode=self.arm_mode,
            weights=self.weights,
            upright=(code != FALL_CODES[0]) & (code != FALL_CODES[1]),
            v_y_mps=column[qv + 1],
            x_m=x,
            v_z_mps=column[qv + 2],
            torque_nm=torque,
            velocity_radps=velocity,
            joint_angle_rad=column[self._col_angle] if one else angle,
            power_penalty=self.params.power_penalty,
        )
        if analysis:
            free_moment, angmom = self.analysis(ids)
        else:
            free_moment = angmom = np.full(np.shape(y), np.nan)
        return {
            "obs": obs,
            "reward": reward_mod.total(terms),
            "terminated": code > 0,
            "code": code,
            "fell": fell,
            "terms": terms,
            "torso_pos_m": rows[..., 0:3],
            "torso_vel_mps": rows[..., qv : qv + 3],
            "torso_euler_rad": euler,
            "joint_angle_rad": angle,
            "joint_velocity_radps": velocity,
            "joint_torque_nm": torque,
            "joint_power_w": torque * velocity,
            "foot_contact": obs[..., 0:2] > 0.0,
            "foot_force_n": rows[..., self._col_touch],
            "free_moment_nm": free_moment,
            "angular_momentum_z": angmom,
        }

    def reset_obs(self, ids: np.ndarray | int) -> np.ndarray:
        """Observation of freshly reset members (u_{t-1} = 0); one member ``ids`` (an int) gives its (obs_dim,)."""
        return self.observe(self.read_state(ids))[0]

    def warning_counts(self, ids: np.ndarray | None = None) -> np.ndarray:
        """MuJoCo warning counters (summed over kinds) of each member since its last reset."""
        ids = np.arange(self.n) if ids is None else ids
        return self.batch.warning[ids, :, 1].sum(axis=1).astype(int)  # (lastinfo, number) per kind

    # --- analysis extras ------------------------------------------------------------------------
    def analysis(self, ids: np.ndarray | int) -> tuple[np.ndarray, np.ndarray]:
        """Free moment (N·m) and whole-body vertical angular momentum (kg·m²/s) per member (one member
        ``ids``, an int: two scalars).

        Both from the last physics substep: ``mj_rnePostConstraint`` gives each foot's contact
        wrench (``cfrc_ext``), reduced to the vertical free moment about its centre of pressure
        (``free_moment_from_wrench``) and summed over the feet; ``mj_subtreeVel`` gives the angular
        momentum about the whole-body CoM (``subtree_angmom[torso]``, z component).
        """
        if not self.persistent:
            raise RuntimeError("WalkerCore.analysis needs persistent=True (one MjData per member)")
        m = self.model
        torso, feet = self.index.torso_body_id, self._foot_bodies
        if not isinstance(ids, np.ndarray):  # one member: the same formula on its floats
            d = self.data(ids)
            mujoco.mj_rnePostConstraint(m, d)
            mujoco.mj_subtreeVel(m, d)
            cfrc_ext, subtree_angmom = d.cfrc_ext, d.subtree_angmom
            right, left = self._foot_body_ids
            free_right = free_moment(*cfrc_ext[right].tolist(), where=scalar_where)
            free_left = free_moment(*cfrc_ext[left].tolist(), where=scalar_where)
            return free_right + free_left, float(subtree_angmom[torso, 2])
        wrench = np.empty((len(ids), 2, 6))
        angmom = np.empty(len(ids))
        for row, i in enumerate(ids.tolist()):
            d = self.data(i)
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
        m, d = self.model, self.data(i)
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
