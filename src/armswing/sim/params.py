"""The walker's tunables: ``EnvParams`` (= config.yaml ``env:``, exactly ``WalkerEnv``'s keywords) with
their validation, and the terrain seed's check; shared by ``WalkerEnv``, ``BatchWalker`` and their core."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from armswing.sim import model as model_mod
from armswing.sim import reward as reward_mod

SETPOINT_CENTERS = ("range_mid", "initial_pose")


@dataclass(frozen=True)
class EnvParams:
    """Every tunable of the walker (= config.yaml ``env:``); ``WalkerEnv`` documents each field."""

    control_dt_s: float = 0.025
    physics_dt_s: float = 0.008333333333333333  # 3 substeps a control step (D-sim-5)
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


def setpoint_map(joint_names, joint_range_rad: np.ndarray, setpoint_center: str) -> tuple[np.ndarray, np.ndarray]:
    """(scale, centre) of ``action_mode="setpoint"``, θ0 = centre + a · scale (rad) per joint: the scale is
    half the joint's range (``joint_range_rad`` (n, 2)); the centre is the range's middle, or with
    ``setpoint_center="initial_pose"`` the start pose (a = 0 holds it; MuJoCo clamps to the range)."""
    model_mod.check_choice("setpoint_center", setpoint_center, SETPOINT_CENTERS)
    lo, hi = np.asarray(joint_range_rad, dtype=np.float64).T
    scale, centre = (hi - lo) / 2.0, (hi + lo) / 2.0
    if setpoint_center == "initial_pose":
        centre = np.array([math.radians(model_mod.INITIAL_JOINT_DEG[model_mod.joint_type(n)]) for n in joint_names])
    return scale, centre


def check_terrain_seed(terrain_seed: object) -> int:
    """terrain_seed must be a non-negative integer."""
    if isinstance(terrain_seed, bool) or not isinstance(terrain_seed, (int, np.integer)) or terrain_seed < 0:
        raise ValueError(f"terrain_seed must be an integer >= 0, got {terrain_seed!r}")
    return int(terrain_seed)
