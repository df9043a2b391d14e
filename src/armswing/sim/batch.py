"""``BatchWalker``: n walkers sharing one MjModel, stepped in lockstep (the ES population's hot path)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from armswing.sim.core import TERMINATION_REASONS, EnvParams, WalkerCore
from armswing.sim.reward import TERM_NAMES

_REASONS = np.array(TERMINATION_REASONS, dtype=object)


def _finite_number(name: str, value, positive: bool = False) -> float:
    """``value`` as a float; ValueError naming ``name`` unless it is a finite number >= 0 (> 0 when
    ``positive``)."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or (value <= 0 if positive else value < 0):
        raise ValueError(f"{name} must be a finite number {'> 0' if positive else '>= 0'}, got {value!r}")
    return float(value)


class BatchWalker:
    """n independent copies of ``WalkerEnv`` (same model, same observation/reward/termination code).

    Args:
        n: number of simulations (≥ 1).
        arm_mode, terrain, terrain_seed: as ``WalkerEnv``.
        max_episode_steps: a member is truncated after this many steps (≥ 1).
        seed: member i's reset noise comes from ``Generator(PCG64(SeedSequence(seed).spawn(n)[i]))``.
        action_noise_std: std of seeded Gaussian noise added to every action (training only; 0 = off).
        lateral_tilt_std_rad, lateral_tilt_time_s: a sideways slope of the flat ground emulated by
            tilting gravity: each member's φ follows an Ornstein–Uhlenbeck process (stationary
            std s, time constant τ; drawn afresh at each reset) and every body gets the lateral
            force m g sin φ (training only, ``train.lateral_tilt_*``; s = 0: off).
        analysis: compute the info keys ``free_moment_nm`` and ``angular_momentum_z`` (False: NaN;
            training never reads them, and they cost ~5 % of a training generation).
        **env_kwargs: every other ``WalkerEnv`` argument (config.yaml ``env:``).

    Members never reset themselves: once terminated or truncated a member is frozen (not simulated;
    ``step`` returns its last observation, reward 0 and the same done flags) until ``reset(ids)``.
    """

    def __init__(
        self,
        n: int,
        arm_mode: str,
        terrain: str = "flat",
        terrain_seed: int = 0,
        max_episode_steps: int = 2400,
        seed: int | None = None,
        action_noise_std: float = 0.0,
        lateral_tilt_std_rad: float = 0.0,
        lateral_tilt_time_s: float = 0.5,
        analysis: bool = True,
        **env_kwargs,
    ):
        if (
            isinstance(max_episode_steps, bool)
            or not isinstance(max_episode_steps, (int, np.integer))
            or max_episode_steps < 1
        ):
            raise ValueError(f"max_episode_steps must be an integer >= 1, got {max_episode_steps!r}")
        self.action_noise_std = _finite_number("action_noise_std", action_noise_std)
        self.lateral_tilt_std_rad = _finite_number("lateral_tilt_std_rad", lateral_tilt_std_rad)
        self.lateral_tilt_time_s = _finite_number("lateral_tilt_time_s", lateral_tilt_time_s, positive=True)
        self.analysis = bool(analysis)
        self.held_actions: np.ndarray | None = None  # action dims forced to 0 (hold_actions)
        self.arm_guide_gain = 0.0  # the arm-phase guide's gain (guide_arms)
        self.params = EnvParams.from_kwargs(env_kwargs)
        self.core = WalkerCore(n, arm_mode, terrain, terrain_seed, self.params)
        self.n = self.core.n
        self.arm_mode, self.terrain, self.terrain_seed = arm_mode, terrain, self.core.terrain_seed
        self.max_episode_steps = int(max_episode_steps)
        self.model = self.core.model
        self.datas = self.core.datas
        self.joint_names = list(self.core.joint_names)
        self.observation_names = list(self.core.observation_names)
        self.obs_dim, self.act_dim = self.core.obs_dim, self.core.act_dim
        self.dt = self.params.control_dt_s
        # the sideways tilt of gravity (a flat ground sloped sideways by φ): every body's weight gets the
        # lateral component m g sin φ, applied as an external force (mj_resetData clears it)
        self._body_weight_n = np.asarray(self.model.body_mass, float) * float(np.linalg.norm(self.model.opt.gravity))
        self.tilt_rad = np.zeros(self.n)
        self.seed(seed)
        self._obs = np.zeros((self.n, self.obs_dim))
        self.terminated = np.zeros(self.n, dtype=bool)
        self.truncated = np.zeros(self.n, dtype=bool)
        self.episode_steps = np.zeros(self.n, dtype=np.int64)

    def seed(self, seed: int | None) -> None:
        """Re-seed every member's reset-noise generator from ``SeedSequence(seed).spawn(n)``, the
        action-noise generator from the next child and the lateral-tilt generator from the one after
        (child k does not depend on how many are spawned, so adding a stream moves none of the others)."""
        children = np.random.SeedSequence(seed).spawn(self.n + 2)
        self.rngs = [np.random.Generator(np.random.PCG64(c)) for c in children[: self.n]]
        self.noise_rng = np.random.Generator(np.random.PCG64(children[self.n]))
        self.tilt_rng = np.random.Generator(np.random.PCG64(children[self.n + 1]))

    def _apply_tilt(self, ids: np.ndarray) -> None:
        """Members ``ids``' lateral gravity component for their current tilt φ (x, the robot's right)."""
        for i in ids:
            self.datas[i].xfrc_applied[:, 0] = self._body_weight_n * math.sin(self.tilt_rad[i])

    def _ids(self, ids: Sequence[int] | np.ndarray | None) -> np.ndarray:
        if ids is None:
            return np.arange(self.n)
        arr = np.asarray(ids, dtype=np.int64).reshape(-1)
        if arr.size and (arr.min() < 0 or arr.max() >= self.n):
            raise ValueError(f"ids must lie in [0, {self.n - 1}], got {list(arr)}")
        return arr

    def reset(self, ids: Sequence[int] | np.ndarray | None = None) -> np.ndarray:
        """Reset members ``ids`` (all when None); returns the full (n, obs_dim) observation array."""
        idx = self._ids(ids)
        for i in idx:
            self.core.reset_member(int(i), self.rngs[i])
        if self.lateral_tilt_std_rad > 0 and idx.size:  # a fresh tilt from the stationary N(0, s²)
            self.tilt_rad[idx] = self.tilt_rng.normal(0.0, self.lateral_tilt_std_rad, idx.size)
            self._apply_tilt(idx)
        if idx.size:
            self._obs[idx] = self.core.reset_obs(idx)
        self.terminated[idx] = False
        self.truncated[idx] = False
        self.episode_steps[idx] = 0
        return self._obs.copy()

    def step(self, actions: np.ndarray):
        """Step all running members with ``actions`` (n, act_dim) in [−1, 1].

        Returns ``obs (n, obs_dim), reward (n,), terminated (n,), truncated (n,), infos`` where
        ``infos`` maps each ``WalkerEnv`` info key to an array with leading dimension n
        (``termination_reason`` is an array of str; frozen members keep their last values except the
        reward terms, which are 0).
        """
        a = self.core.check_actions(actions, (self.n, self.act_dim))
        if self.action_noise_std > 0:  # training-time actuation noise (train.action_noise_std, D-walk-16)
            a = np.clip(a + self.noise_rng.normal(0.0, self.action_noise_std, a.shape), -1.0, 1.0)
        if self.arm_guide_gain:  # the arm-phase guide (train.arm_phase_guide_gain, D-walk-22)
            a = self.guided_actions(a)
        if self.held_actions is not None:  # dims held at a = 0 (train.arm_hold_warmup, D-walk-17): holds win
            a = a.copy()
            a[:, self.held_actions] = 0.0
        self.applied_actions = a
        running = np.nonzero(~(self.terminated | self.truncated))[0]
        reward = np.zeros(self.n)
        infos = self._empty_infos()
        if running.size:
            if self.lateral_tilt_std_rad > 0:  # Ornstein–Uhlenbeck tilt, time constant τ
                rho = math.exp(-self.dt / self.lateral_tilt_time_s)
                self.tilt_rad[running] = rho * self.tilt_rad[running] + self.lateral_tilt_std_rad * math.sqrt(
                    1.0 - rho * rho) * self.tilt_rng.standard_normal(running.size)
                self._apply_tilt(running)
            out = self.core.step(running, a[running], analysis=self.analysis)
            self._obs[running] = out["obs"]
            reward[running] = out["reward"]
            self.terminated[running] = out["terminated"]
            self.episode_steps[running] += 1
            self.truncated[running] = (self.episode_steps[running] >= self.max_episode_steps) & ~out[
                "terminated"
            ]
            for name, v in out["terms"].items():
                infos[name][running] = v
            for key in self._ARRAY_KEYS:
                infos[key][running] = out[key]
            infos["fell"][running] = out["fell"]
            infos["termination_reason"][running] = _REASONS[out["code"]]
        self._last_infos = infos
        return self._obs.copy(), reward, self.terminated.copy(), self.truncated.copy(), infos

    def hold_actions(self, dims: Sequence[int]) -> None:
        """Apply a = 0 on action ``dims`` from the next step on, whatever the policy asks (an empty
        sequence releases them). With ``action_mode: setpoint`` and ``setpoint_center: initial_pose``,
        a = 0 holds those joints at the start pose. ``applied_actions`` shows the held zeros."""
        dims = np.asarray(list(dims), np.int64)
        if dims.size and (dims.min() < 0 or dims.max() >= self.act_dim):
            raise ValueError(f"hold_actions: dims must lie in 0..{self.act_dim - 1}, got {dims.tolist()}")
        self.held_actions = dims if dims.size else None

    def guide_arms(self, gain: float) -> None:
        """From the next step on, add the arm-phase guide with ``gain`` (0 = off) to the shoulder actions.

        The guide moves each shoulder's set-point by g = gain · s · (θLh − θRh)/2 (right shoulder) and
        −g (left shoulder), with the current hip angles and the mode's hip sign s of Eq 3.7
        (``reward.HIP_SIGN_*``: normal −1, anti-normal +1). That is a counter-phase arm swing, mean-free
        and with θRs + θLs = 0 (Eq 3.8's term 0), in the phase that makes Eq 3.7 positive for the mode:
        r_a1 = gain · (θLh − θRh)²/2 ≥ 0 when the shoulders follow it. The guided action is clipped to
        [−1, 1] and is what ``applied_actions`` (and so the replay) shows; shoulders held by
        ``hold_actions`` stay held. Set-point actuation only.
        """
        gain = _finite_number("gain", gain)
        if gain and self.arm_mode not in ("normal", "anti_normal"):
            raise ValueError(f"guide_arms: arm_mode must be one of ['normal', 'anti_normal'] (fixed arms have no "
                             f"shoulders), got {self.arm_mode!r}")
        if gain and self.params.action_mode != "setpoint":
            raise ValueError(f"guide_arms: env.action_mode must be 'setpoint' (the guide moves set-points), "
                             f"got {self.params.action_mode!r}")
        if gain:  # looked up once here, not on every step
            joints, obs = self.joint_names, self.observation_names
            self._guide_index = (joints.index("right_shoulder"), joints.index("left_shoulder"),
                                 obs.index("angle_right_hip"), obs.index("angle_left_hip"))
        self.arm_guide_gain = gain

    def guided_actions(self, actions: np.ndarray) -> np.ndarray:
        """``actions`` (n, act_dim) with the arm-phase guide of ``guide_arms`` added (a copy)."""
        rs, ls, rh, lh = self._guide_index
        g = self.arm_guide_gain * self.core._hip_sign * 0.5 * (self._obs[:, lh] - self._obs[:, rh])  # rad
        scale = self.core._ctrl_scale  # rad of set-point per unit action
        a = np.array(actions, dtype=np.float64, copy=True)
        a[:, rs] = np.clip(a[:, rs] + g / scale[rs], -1.0, 1.0)
        a[:, ls] = np.clip(a[:, ls] - g / scale[ls], -1.0, 1.0)
        return a

    def warning_counts(self) -> np.ndarray:
        """(n,) MuJoCo warning counters of each member since its last reset (0 = healthy)."""
        return self.core.warning_counts()

    _ARRAY_KEYS = (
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

    def _empty_infos(self) -> dict[str, np.ndarray]:
        n, j = self.n, self.act_dim
        prev = getattr(self, "_last_infos", None)
        infos: dict[str, np.ndarray] = {name: np.zeros(n) for name in TERM_NAMES}
        shapes = {
            "torso_pos_m": 3,
            "torso_vel_mps": 3,
            "torso_euler_rad": 3,
            "foot_contact": 2,
            "foot_force_n": 2,
            "free_moment_nm": 0,
            "angular_momentum_z": 0,
        }
        for key in self._ARRAY_KEYS:
            width = shapes.get(key, j)
            dtype = bool if key == "foot_contact" else float
            shape = (n, width) if width else (n,)
            infos[key] = prev[key].copy() if prev is not None else np.zeros(shape, dtype=dtype)
        infos["fell"] = prev["fell"].copy() if prev is not None else np.zeros(n, dtype=bool)
        infos["termination_reason"] = (
            prev["termination_reason"].copy() if prev is not None else np.full(n, "", dtype=object)
        )
        return infos
