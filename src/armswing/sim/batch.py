"""``BatchWalker``: n walkers sharing one MjModel, stepped in lockstep (the ES population's hot path)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from armswing.modes import ARM_MODES, arm_mode
from armswing.sim.core import INFO_ARRAY_KEYS, WalkerCore
from armswing.sim.formulas import TERMINATION_REASONS
from armswing.sim.params import EnvParams
from armswing.sim.reward import TERM_NAMES

_REASONS = np.array(TERMINATION_REASONS, dtype=object)


def _finite_number(name: str, value) -> float:
    """``value`` as a float; ValueError naming ``name`` unless it is a finite number >= 0."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0:
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    return float(value)


class BatchWalker:
    """n independent copies of ``WalkerEnv`` (same model, same observation/reward/termination code).

    Args:
        n: number of simulations (≥ 1).
        arm_mode, terrain, terrain_seed: as ``WalkerEnv``.
        max_episode_steps: a member is truncated after this many steps (≥ 1).
        seed: member i's reset noise comes from ``Generator(PCG64(SeedSequence(seed).spawn(n)[i]))``.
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
        analysis: bool = True,
        **env_kwargs,
    ):
        if (
            isinstance(max_episode_steps, bool)
            or not isinstance(max_episode_steps, (int, np.integer))
            or max_episode_steps < 1
        ):
            raise ValueError(f"max_episode_steps must be an integer >= 1, got {max_episode_steps!r}")
        self.analysis = bool(analysis)
        self.arm_guide_gain = 0.0  # the arm-phase guide's gain (guide_arms)
        self.params = EnvParams.from_kwargs(env_kwargs)
        self.core = WalkerCore(n, arm_mode, terrain, terrain_seed, self.params, persistent=self.analysis)
        self.n = self.core.n
        self.arm_mode, self.terrain, self.terrain_seed = arm_mode, terrain, self.core.terrain_seed
        self.max_episode_steps = int(max_episode_steps)
        self.model = self.core.model
        self.data = self.core.data  # member i's MjData, materialised (WalkerCore.data)
        self.joint_names = list(self.core.joint_names)
        self.observation_names = list(self.core.observation_names)
        self.obs_dim, self.act_dim = self.core.obs_dim, self.core.act_dim
        self.dt = self.params.control_dt_s
        self.seed(seed)
        self._obs = np.zeros((self.n, self.obs_dim))
        self.terminated = np.zeros(self.n, dtype=bool)
        self.truncated = np.zeros(self.n, dtype=bool)
        self.episode_steps = np.zeros(self.n, dtype=np.int64)

    def seed(self, seed: int | None, shared: int = 0) -> None:
        """Re-seed every member's reset-noise generator from ``SeedSequence(seed).spawn(n)``; with
        ``shared`` = K > 0, from ``spawn(K)``, member i taking child i mod K (K groups of equal draws)."""
        if shared:
            children = np.random.SeedSequence(seed).spawn(int(shared))
            self.rngs = [np.random.Generator(np.random.PCG64(children[i % int(shared)])) for i in range(self.n)]
            return
        self.rngs = [np.random.Generator(np.random.PCG64(c)) for c in np.random.SeedSequence(seed).spawn(self.n)]

    def seed_each(self, seeds: Sequence[int]) -> None:
        """Member i's reset noise from ``seeds[i]`` alone, as ``WalkerEnv.reset(seed=seeds[i])`` draws it
        (Gymnasium's ``np_random``: ``Generator(PCG64(SeedSequence(seed)))``)."""
        if len(seeds) != self.n:
            raise ValueError(f"seeds must hold one seed per member ({self.n}), got {len(seeds)}")
        self.rngs = [np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(s)))) for s in seeds]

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
        if idx.size:
            self.core.reset_members(idx, [self.rngs[i] for i in idx])
            self._obs[idx] = self.core.reset_obs(idx)
        self.terminated[idx] = False
        self.truncated[idx] = False
        self.episode_steps[idx] = 0
        return self._obs.copy()

    def step(self, actions: np.ndarray, infos: bool = True):
        """Step all running members with ``actions`` (n, act_dim) in [−1, 1].

        Returns ``obs (n, obs_dim), reward (n,), terminated (n,), truncated (n,), infos`` where
        ``infos`` maps each ``WalkerEnv`` info key to an array with leading dimension n
        (``termination_reason`` is an array of str; frozen members keep their last values except the
        reward terms, which are 0). ``infos=False`` (the trainer's population rollout, which reads
        none) returns None for them and skips building them; the dynamics are the same, and a later
        step's infos hold zeros for the members that froze meanwhile.
        """
        a = self.core.check_actions(actions, (self.n, self.act_dim))
        if self.arm_guide_gain:  # the arm-phase guide (train.arm_phase_guide_gain, D-walk-22)
            a = self.guided_actions(a)
        self.applied_actions = a
        running = np.nonzero(~(self.terminated | self.truncated))[0]
        reward = np.zeros(self.n)
        infos = self._empty_infos() if infos else None
        if running.size:
            out = self.core.step(running, a[running], analysis=self.analysis)
            terminated = out["terminated"]
            self._obs[running] = out["obs"]
            reward[running] = out["reward"]
            self.terminated[running] = terminated
            self.episode_steps[running] += 1
            self.truncated[running] = (self.episode_steps[running] >= self.max_episode_steps) & ~terminated
            if infos is not None:
                for name, v in out["terms"].items():
                    infos[name][running] = v
                for key in self._ARRAY_KEYS:
                    infos[key][running] = out[key]
                infos["fell"][running] = out["fell"]
                infos["termination_reason"][running] = _REASONS[out["code"]]
        self._last_infos = infos
        return self._obs.copy(), reward, self.terminated.copy(), self.truncated.copy(), infos

    def push(self, ids: Sequence[int] | np.ndarray, impulse_ns: np.ndarray) -> None:
        """A torso push on members ``ids`` during their next step: (len(ids), 3) impulses in N·s, world
        frame (x lateral, y forward, z up), applied as a constant force over one control step at the
        torso's centre of mass (``WalkerCore.push``)."""
        self.core.push(self._ids(ids), impulse_ns)

    def apply_forces(self, ids: Sequence[int] | np.ndarray, torso_n=None, feet_n=None) -> None:
        """World-frame forces (N) on members ``ids`` for their next step only: (len(ids), 3) on the torso,
        (len(ids), 2, 3) on the (right, left) foot (``WalkerCore.apply_forces``)."""
        self.core.apply_forces(self._ids(ids), torso_n, feet_n)

    def place_step(self, ids: Sequence[int] | np.ndarray, step_y_m, step_height_m) -> None:
        """``terrain="step"``: the edge of members ``ids`` at ``step_y_m`` with height ``step_height_m``
        (m; > 0 up, < 0 down; scalars or one per member), until their next reset (``WalkerCore.place_step``)."""
        self.core.place_step(self._ids(ids), step_y_m, step_height_m)

    def set_dynamics(self, friction_scale: float = 1.0, mass_scale: np.ndarray | None = None,
                     gain_scale: float = 1.0) -> None:
        """Every member's dynamics from the next step on (they share one MjModel): the nominal model's
        sliding friction (geoms and contact pairs) × ``friction_scale``, each body's mass and inertia ×
        its ``mass_scale`` (one per body; None = 1), the actuators' gain and bias (set-point stiffness and
        damping) × ``gain_scale`` (training-time dynamics randomisation, D-walk-29). All at 1 restores
        the nominal model, bit for bit."""
        m = self.model
        if not hasattr(self, "_nominal"):
            self._nominal = {k: getattr(m, k).copy() for k in
                             ("geom_friction", "pair_friction", "body_mass", "body_inertia",
                              "actuator_gainprm", "actuator_biasprm")}
        nom = self._nominal
        scales = np.ones(m.nbody) if mass_scale is None else np.asarray(mass_scale, np.float64)
        if scales.shape != (m.nbody,):
            raise ValueError(f"set_dynamics: mass_scale must have one value per body ({m.nbody}), got {scales.shape}")
        for name, value in (("friction_scale", friction_scale), ("gain_scale", gain_scale)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"set_dynamics: {name} must be a finite number > 0, got {value!r}")
        if not (np.isfinite(scales).all() and (scales > 0).all()):
            raise ValueError("set_dynamics: mass_scale must hold finite numbers > 0")
        m.geom_friction[:] = nom["geom_friction"]
        m.geom_friction[:, 0] = nom["geom_friction"][:, 0] * friction_scale
        m.pair_friction[:] = nom["pair_friction"]
        m.pair_friction[:, 0:2] = nom["pair_friction"][:, 0:2] * friction_scale
        m.body_mass[:] = nom["body_mass"] * scales
        m.body_inertia[:] = nom["body_inertia"] * scales[:, None]
        m.actuator_gainprm[:] = nom["actuator_gainprm"]
        m.actuator_gainprm[:, 0] = nom["actuator_gainprm"][:, 0] * gain_scale
        m.actuator_biasprm[:] = nom["actuator_biasprm"] * gain_scale
        self.core.model_changed()

    def scale_arm_reward(self, scale: float) -> None:
        """From the next step on, weight the arm terms by ``scale`` × Table 2's w_a1, w_a2 (the env's
        ``arm_antiphase_weight``, ``arm_symmetry_weight``): the arm-reward curriculum (D-walk-12)."""
        for key in ("arm_antiphase_weight", "arm_symmetry_weight"):
            self.core.weights[key] = scale * getattr(self.params, key)

    def guide_arms(self, gain: float) -> None:
        """From the next step on, add the arm-phase guide with ``gain`` (0 = off) to the shoulder actions.

        The guide moves each shoulder's set-point by g = gain · s · (θLh − θRh)/2 (right shoulder) and
        −g (left shoulder), with the current hip angles and the mode's hip sign s of Eq 3.7
        (``armswing.modes``: normal −1, anti-normal +1). That is a counter-phase arm swing, mean-free
        and with θRs + θLs = 0 (Eq 3.8's term 0), in the phase that makes Eq 3.7 positive for the mode:
        r_a1 = gain · (θLh − θRh)²/2 ≥ 0 when the shoulders follow it. The guided action is clipped to
        [−1, 1] and is what ``applied_actions`` (and so the replay) shows. Set-point actuation only.
        """
        gain = _finite_number("gain", gain)
        if gain and not arm_mode(self.arm_mode).shoulders_actuated:
            swinging = [m.name for m in ARM_MODES.values() if m.shoulders_actuated]
            raise ValueError(f"guide_arms: arm_mode must be one of {swinging} (fixed arms have no "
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

    _ARRAY_KEYS = INFO_ARRAY_KEYS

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
