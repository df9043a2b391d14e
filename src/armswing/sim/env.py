"""``armswing/Walker-v0``: the paper's humanoid walker as a Gymnasium environment (§2, §3.3, §3.4)."""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from armswing.sim.core import INFO_ARRAY_KEYS, WalkerCore
from armswing.sim.formulas import TERMINATION_REASONS
from armswing.sim.params import EnvParams
from armswing.sim.reward import TERM_NAMES

_P = EnvParams()


class WalkerEnv(gym.Env):
    """3-D humanoid (MATLAB's "Train Humanoid Walker" body, 42.5 kg) walking along +y on a 50 m track.

    ## Action Space
    ``Box(-1, 1, (8,))`` for ``arm_mode`` normal/anti_normal, ``(6,)`` for fixed; order
    ``[right_hip, right_knee, right_ankle, left_hip, left_knee, left_ankle, right_shoulder,
    left_shoulder]`` (``joint_names``). ``action_mode="torque"``: τ = a·torque_limit_nm, held for the
    control step. ``action_mode="setpoint"``: a maps onto a set-point θ0 in the joint range (``setpoint_center``:
    ``"range_mid"`` θ0 = lo + (a+1)/2·(hi−lo); the default ``"initial_pose"`` centres a = 0 on the start pose),
    and every physics step applies τ = K(θ0 − θ) − Bθ̇ clipped at ±torque_limit_nm. Actions outside
    [−1, 1] are clipped; NaN/inf or a wrong shape raise ValueError.

    ## Observation Space
    §3.3: ``[contact_right, contact_left, q_x, q_y, q_z, w_x, w_y, w_z, x, dz, v_x, v_y, v_z,
    θ_j…, θ̇_j…, u_{t-1,j}…]`` → 37 (normal/anti_normal) or 31 (fixed). q = torso Euler angles (rad)
    about x (sagittal pitch), y (roll), z (yaw); w = torso angular velocity (rad/s, torso frame);
    x = lateral position (m); dz = torso height − initial height (m); v = torso linear velocity
    (m/s, world); θ, θ̇ = active joint angles (rad) and velocities (rad/s); u_{t-1} = torque (N·m)
    applied at the last physics step of the previous control step. Contacts are 1.0/0.0 from the
    foot touch sensors. ``observation_names`` names every index.

    ## Rewards
    Eq 3.6 with the Table 2 weights (Table 3): ``reward_duration`` = w_d·r_d while upright,
    ``reward_forward`` = w_f·v_y, ``reward_lateral`` = w_l·x², ``reward_vertical`` = w_v·ż²,
    ``reward_power`` = w_p·P with P = Σ τθ̇ (signed) or Σ|τθ̇| (absolute) over the active joints,
    ``reward_arm_antiphase`` = w_a1·r_a1 (Eq 3.7; normal: θRs·(−θLh) + θLs·(−θRh), anti_normal:
    θRs·θLh + θLs·θRh), ``reward_arm_symmetry`` = w_a2·(θRs + θLs)² (Eq 3.8). Fixed: both arm terms 0.
    Every weighted term is in ``info`` and ``reward`` equals their sum.

    ## Starting State
    Torso leaning 10° forward, hips −30°, knees 30°, ankles −10°, arms hanging (0°), both feet flat
    2 mm above flat ground; joint angles and all velocities get U(−reset_noise_scale, +reset_noise_scale).

    ## Episode End
    Terminated when: the torso drops ``dz < min_dz_m`` or tilts ``|q_x|, |q_y| or |q_z| > max_tilt_rad``
    (``info["fell"]``), ``|x| > max_abs_x_m``, ``y ≥ track_length_m`` (goal), or, with
    ``no_progress_window_s > 0``, it advanced less than ``no_progress_min_m`` during the last window.
    ``info["termination_reason"]`` says which. Truncation comes from the registration's
    ``max_episode_steps`` (2400 = 60 s).

    ## Arguments
    arm_mode: "normal" (contralateral counter-phase reward), "anti_normal" (ipsilateral in-phase)
        or "fixed" (shoulders welded, 6 actions, no arm terms) — Table 5.
    terrain: "flat" (a plane), "rough" (seeded height field, ``armswing.sim.terrain``) or "step" (the
        stability measures' edge, placed with ``BatchWalker.place_step``; level until then).
    terrain_seed: integer ≥ 0 selecting the rough surface (ignored for flat).
    control_dt_s: control step (s), Table 4: 0.025.
    physics_dt_s: MuJoCo time step (s); control_dt_s must be a whole multiple of it.
    action_mode: "torque" or "setpoint" (see Action Space).
    torque_limit_nm: saturation of every joint torque (N·m).
    setpoint_stiffness_nm_per_rad: K of the set-point controller (N·m/rad).
    setpoint_damping_nms_per_rad: B of the set-point controller (N·m·s/rad).
    setpoint_center: what a = 0 means in set-point mode: "range_mid" (MATLAB's example: a ∈ [−1, 1]
        maps linearly onto the joint range) or "initial_pose" (θ0 = initial angle + a·half-range,
        clamped to the range, so the zero action holds the start pose).
    power_penalty: "signed" (Σ τθ̇) or "absolute" (Σ|τθ̇|) power in the reward.
    duration_reward: r_d per upright step (Table 1: 0.025).
    duration_reward_weight, forward_reward_weight, lateral_penalty_weight, vertical_penalty_weight,
        power_penalty_weight, arm_antiphase_weight, arm_symmetry_weight: Table 2 weights
        (1, 2, −5, −10, −0.0005, 1, −1); penalties carry the negative sign.
    min_dz_m: fall when the torso is this far below its initial height (m, negative).
    max_abs_x_m: leaving the corridor |x| > this (m) terminates.
    max_tilt_rad: fall when any torso Euler angle exceeds this (rad).
    no_progress_window_s: window (s) of the no-progress check; ≤ 0 disables it.
    no_progress_min_m: minimum forward travel (m) within that window.
    track_length_m: the goal line y (m); reaching it terminates the episode.
    reset_noise_scale: half-width of the uniform reset noise (rad, rad/s, m/s).
    torso_world_damping: damping of the torso's z and rotational DoFs to the world (MATLAB's assist;
        N·s/m, N·m·s/rad); 0 = off.
    shoulder_damping_nms_per_rad: the shoulders' passive joint damping (N·m·s/rad; MATLAB's example:
        6, D-sim-1); no effect with fixed arms.
    terrain_rms_height_m, terrain_correlation_length_m, terrain_feature_density_per_m2,
        terrain_feature_height_m, terrain_feature_radius_m, terrain_resolution_m: rough-terrain
        statistics (``terrain.make_heightmap``).
    render_mode: None or "rgb_array" (offscreen, side camera tracking the torso from the robot's left).
    render_width, render_height: image size in pixels.

    ## Info
    The weighted reward terms, ``torso_pos_m``, ``torso_vel_mps``, ``torso_euler_rad``,
    ``joint_angle_rad``, ``joint_velocity_radps``, ``joint_torque_nm``, ``joint_power_w`` (τ·θ̇),
    ``foot_contact`` [right, left], ``foot_force_n`` (normal force per foot), ``free_moment_nm``
    (vertical ground-reaction free moment, both feet), ``angular_momentum_z`` (whole body about the
    vertical through its CoM, kg·m²/s), ``fell``, ``termination_reason``. Contact quantities and the
    angular momentum are those of the last physics step.

    ## Version History
    v0: first version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(
        self,
        arm_mode: str = "normal",
        terrain: str = "flat",
        terrain_seed: int = 0,
        control_dt_s: float = _P.control_dt_s,
        physics_dt_s: float = _P.physics_dt_s,
        action_mode: str = _P.action_mode,
        torque_limit_nm: float = _P.torque_limit_nm,
        setpoint_stiffness_nm_per_rad: float = _P.setpoint_stiffness_nm_per_rad,
        setpoint_damping_nms_per_rad: float = _P.setpoint_damping_nms_per_rad,
        setpoint_center: str = _P.setpoint_center,
        power_penalty: str = _P.power_penalty,
        duration_reward: float = _P.duration_reward,
        duration_reward_weight: float = _P.duration_reward_weight,
        forward_reward_weight: float = _P.forward_reward_weight,
        lateral_penalty_weight: float = _P.lateral_penalty_weight,
        vertical_penalty_weight: float = _P.vertical_penalty_weight,
        power_penalty_weight: float = _P.power_penalty_weight,
        arm_antiphase_weight: float = _P.arm_antiphase_weight,
        arm_symmetry_weight: float = _P.arm_symmetry_weight,
        min_dz_m: float = _P.min_dz_m,
        max_abs_x_m: float = _P.max_abs_x_m,
        max_tilt_rad: float = _P.max_tilt_rad,
        no_progress_window_s: float = _P.no_progress_window_s,
        no_progress_min_m: float = _P.no_progress_min_m,
        track_length_m: float = _P.track_length_m,
        reset_noise_scale: float = _P.reset_noise_scale,
        torso_world_damping: float = _P.torso_world_damping,
        shoulder_damping_nms_per_rad: float = _P.shoulder_damping_nms_per_rad,
        terrain_rms_height_m: float = _P.terrain_rms_height_m,
        terrain_correlation_length_m: float = _P.terrain_correlation_length_m,
        terrain_feature_density_per_m2: float = _P.terrain_feature_density_per_m2,
        terrain_feature_height_m: float = _P.terrain_feature_height_m,
        terrain_feature_radius_m: float = _P.terrain_feature_radius_m,
        terrain_resolution_m: float = _P.terrain_resolution_m,
        render_mode: str | None = None,
        render_width: int = 640,
        render_height: int = 480,
    ):
        kwargs = dict(locals())
        for key in (
            "self",
            "__class__",
            "arm_mode",
            "terrain",
            "terrain_seed",
            "render_mode",
            "render_width",
            "render_height",
        ):
            kwargs.pop(key, None)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be one of [None, 'rgb_array'], got {render_mode!r}")
        for name, value in (("render_width", render_width), ("render_height", render_height)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
        self.params = EnvParams.from_kwargs(kwargs)
        self.core = WalkerCore(1, arm_mode, terrain, terrain_seed, self.params)
        self.arm_mode, self.terrain, self.terrain_seed = arm_mode, terrain, self.core.terrain_seed
        self.model = self.core.model
        self.joint_names: list[str] = list(self.core.joint_names)
        self.observation_names: list[str] = list(self.core.observation_names)
        self.initial_torso_height_m = self.core.z0
        self.dt = self.params.control_dt_s
        self.action_space = spaces.Box(-1.0, 1.0, (self.core.act_dim,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.core.obs_dim,), dtype=np.float64)
        self.render_mode = render_mode
        self.render_width, self.render_height = int(render_width), int(render_height)
        self._renderer = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Standing pose plus noise from ``self.np_random`` (seeded by ``seed``)."""
        super().reset(seed=seed)
        self.core.reset_member(0, self.np_random)
        return self.core.reset_obs(0), {}

    def step(self, action):
        """One 0.025 s control step; returns (obs, reward, terminated, truncated=False, info).

        The core's batched step for member 0 (``WalkerCore.step`` with one member id), its scalars
        as Python floats, bools and str."""
        core = self.core
        out = core.step(0, core.check_actions(action, (core.act_dim,)))
        info = dict(zip(TERM_NAMES, map(float, map(out["terms"].__getitem__, TERM_NAMES)), strict=True))
        info.update(zip(INFO_ARRAY_KEYS, map(out.__getitem__, INFO_ARRAY_KEYS), strict=True))
        code = int(out["code"])
        info.update(
            free_moment_nm=float(out["free_moment_nm"]),
            angular_momentum_z=float(out["angular_momentum_z"]),
            fell=bool(out["fell"]),
            termination_reason=TERMINATION_REASONS[code],
        )
        return out["obs"], float(out["reward"]), code > 0, False, info

    @property
    def data(self):
        """The robot's MjData, materialised from the core's batch (``WalkerCore.data``): a copy that the
        next access overwrites; write the state through ``core.qpos`` / ``core.qvel``."""
        return self.core.data(0)

    def render(self):
        """RGB array (H, W, 3) from the side camera, or None when ``render_mode`` is None."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            os.environ.setdefault("MUJOCO_GL", "egl")
            import mujoco

            self._renderer = mujoco.Renderer(self.model, self.render_height, self.render_width)
        self._renderer.update_scene(self.data, camera="side")
        return self._renderer.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
