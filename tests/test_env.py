"""WalkerEnv: Gymnasium API, spaces, observation layout, info, termination, errors, rendering, stability."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import armswing  # noqa: F401  (registers armswing/Walker-v0)
from armswing.sim.env import WalkerEnv

MODES = ["normal", "anti_normal", "fixed"]


@pytest.mark.parametrize("terrain", ["flat", "rough"])
@pytest.mark.parametrize("arm_mode", MODES)
def test_check_env(arm_mode, terrain):
    env = gym.make("armswing/Walker-v0", arm_mode=arm_mode, terrain=terrain, terrain_seed=1)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize(
    "arm_mode, obs_dim, act_dim", [("normal", 37, 8), ("anti_normal", 37, 8), ("fixed", 31, 6)]
)
def test_spaces_and_names(arm_mode, obs_dim, act_dim):
    env = gym.make("armswing/Walker-v0", arm_mode=arm_mode, terrain="flat", terrain_seed=0)
    assert env.observation_space.shape == (obs_dim,)
    assert env.action_space.shape == (act_dim,)
    assert len(env.unwrapped.observation_names) == obs_dim
    assert len(set(env.unwrapped.observation_names)) == obs_dim
    assert env.unwrapped.joint_names[:6] == [
        "right_hip",
        "right_knee",
        "right_ankle",
        "left_hip",
        "left_knee",
        "left_ankle",
    ]
    assert env.spec.max_episode_steps == 2400
    assert env.unwrapped.dt == 0.025


def test_observation_layout_matches_info():
    env = WalkerEnv("normal", "flat")
    obs, _ = env.reset(seed=0)
    names = env.observation_names
    # The feet start 2 mm above the ground, so no contact yet.
    assert obs[names.index("contact_right")] == 0.0 and obs[names.index("contact_left")] == 0.0
    assert obs[names.index("q_x")] == pytest.approx(-np.radians(10), abs=0.02)  # 10° forward lean
    assert all(obs[names.index(f"torque_prev_{j}")] == 0.0 for j in env.joint_names)
    rng = np.random.default_rng(1)
    for _ in range(10):
        obs, _, terminated, _, info = env.step(rng.uniform(-1, 1, 8))
        col = {n: obs[i] for i, n in enumerate(names)}
        assert col["x"] == info["torso_pos_m"][0]
        assert col["dz"] == pytest.approx(info["torso_pos_m"][2] - env.initial_torso_height_m)
        assert [col["v_x"], col["v_y"], col["v_z"]] == list(info["torso_vel_mps"])
        assert [col["q_x"], col["q_y"], col["q_z"]] == list(info["torso_euler_rad"])
        assert [col[f"angle_{j}"] for j in env.joint_names] == list(info["joint_angle_rad"])
        assert [col[f"velocity_{j}"] for j in env.joint_names] == list(info["joint_velocity_radps"])
        assert [col[f"torque_prev_{j}"] for j in env.joint_names] == list(info["joint_torque_nm"])
        assert [col["contact_right"], col["contact_left"]] == list(info["foot_contact"].astype(float))
        assert np.all(info["joint_power_w"] == info["joint_torque_nm"] * info["joint_velocity_radps"])
        assert np.all(np.abs(info["joint_torque_nm"]) <= 100.0 + 1e-9)
        assert np.all(info["foot_force_n"] >= 0.0)
        assert isinstance(info["free_moment_nm"], float) and isinstance(info["angular_momentum_z"], float)
        if terminated:
            break


def test_reset_is_seeded():
    env = WalkerEnv("normal", "flat")
    a, _ = env.reset(seed=7)
    b, _ = env.reset(seed=7)
    c, _ = env.reset(seed=8)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_torque_mode_applies_a_times_limit():
    env = WalkerEnv("fixed", "flat", action_mode="torque", torque_limit_nm=50.0)
    env.reset(seed=0)
    action = np.array([0.5, -1.0, 0.2, 2.0, 0.0, -0.1])  # 2.0 is clipped to 1
    _, _, _, _, info = env.step(action)
    assert info["joint_torque_nm"] == pytest.approx([25.0, -50.0, 10.0, 50.0, 0.0, -5.0])


def test_setpoint_mode_maps_actions_onto_the_range_and_saturates():
    env = WalkerEnv("normal", "flat", action_mode="setpoint", setpoint_center="range_mid",
                    setpoint_stiffness_nm_per_rad=80.0, setpoint_damping_nms_per_rad=1.0)  # MATLAB's mapping and gains
    env.reset(seed=0)
    ctrl = env.core.action_to_ctrl(np.array([[-1, 1, 0, -1, 1, 0, -1, 1]], dtype=float))[0]
    assert np.degrees(ctrl) == pytest.approx([-90, 90, 0, -90, 90, 0, -30, 90])
    _, _, _, _, info = env.step(np.array([1, -1, 0, 1, -1, 0, 1, -1], dtype=float))
    # Hip set-point 30° from ≈ −30°: K·Δθ ≈ 80·1.05 = 84 N·m; knee 5° from 30°: ≈ −35 N·m (minus Bθ̇).
    hip = info["joint_torque_nm"][0]
    theta, omega = info["joint_angle_rad"][0], info["joint_velocity_radps"][0]
    assert abs(hip) <= 100.0
    assert hip > 0 and hip == pytest.approx(
        np.clip(80.0 * (np.radians(30) - theta) - omega, -100, 100), abs=25
    )


def test_termination_reasons():
    env = WalkerEnv("normal", "flat", max_tilt_rad=3.0, no_progress_window_s=0.0)
    env.reset(seed=0)
    env.core.qpos[0, 0] = 2.0  # outside the 1.5 m half corridor
    _, _, terminated, _, info = env.step(np.zeros(8))
    assert terminated and info["termination_reason"] == "out_of_corridor" and not info["fell"]

    env.reset(seed=0)
    env.core.qpos[0, 1] = 50.5
    _, _, terminated, _, info = env.step(np.zeros(8))
    assert terminated and info["termination_reason"] == "track_end"

    env = WalkerEnv("normal", "flat", no_progress_window_s=0.0)
    env.reset(seed=0)
    for _ in range(400):
        _, reward, terminated, _, info = env.step(np.zeros(8))  # the set-point pose does not balance
        if terminated:
            break
    assert terminated and info["fell"] and info["termination_reason"] in ("fell_height", "fell_tilt")
    assert info["reward_duration"] == 0.0


def test_no_progress_termination():
    env = WalkerEnv(
        "normal",
        "flat",
        no_progress_window_s=0.25,
        no_progress_min_m=0.5,
        torso_world_damping=1000.0,
        max_tilt_rad=3.0,
        min_dz_m=-2.0,
    )
    env.reset(seed=0)
    reasons = []
    for _ in range(10):
        _, _, terminated, _, info = env.step(np.zeros(8))
        reasons.append(info["termination_reason"])
        if terminated:
            break
    assert reasons == [""] * 9 + ["no_progress"]  # window 0.25 s = 10 steps


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"arm_mode": "swing"}, "arm_mode"),
        ({"terrain": "hills"}, "terrain"),
        ({"terrain_seed": -1}, "terrain_seed"),
        ({"action_mode": "velocity"}, "action_mode"),
        ({"power_penalty": "squared"}, "power_penalty"),
        ({"physics_dt_s": 0.004}, "physics_dt_s"),
        ({"render_mode": "human"}, "render_mode"),
        ({"control_dt_s": -1.0}, "control_dt_s"),
    ],
)
def test_bad_arguments_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        WalkerEnv(**kwargs)


def test_unknown_keyword_through_gym_make():
    with pytest.raises(TypeError):
        gym.make("armswing/Walker-v0", arm_mode="normal", terrain="flat", terrain_seed=0, speed=3)


@pytest.mark.parametrize(
    "action", [np.zeros(7), np.zeros((2, 8)), np.array([np.nan] + [0.0] * 7), np.full(8, np.inf)]
)
def test_bad_actions(action):
    env = WalkerEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(action)


def test_render_rgb_array():
    env = WalkerEnv("normal", "rough", render_mode="rgb_array", render_width=160, render_height=120)
    env.reset(seed=0)
    try:
        frame = env.render()
    except Exception as exc:  # no GL backend on this machine
        pytest.skip(
            f"offscreen rendering unavailable (MUJOCO_GL={__import__('os').environ.get('MUJOCO_GL')}): {exc}"
        )
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 5.0  # not a blank image
    env.close()
    assert WalkerEnv().render() is None


@pytest.mark.slow
def test_ten_thousand_random_steps_on_rough_terrain_are_stable():
    env = WalkerEnv("normal", "rough", terrain_seed=2)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    warnings = 0
    for _ in range(10_000):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 8))
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
        assert np.isfinite(info["free_moment_nm"]) and np.isfinite(info["angular_momentum_z"])
        if terminated:
            warnings += int(env.core.warning_counts().sum())
            env.reset()
    warnings += int(env.core.warning_counts().sum())
    assert warnings == 0


def test_free_moment_from_wrench_by_hand():
    from armswing.sim.formulas import free_moment_from_wrench

    # A force F = (10, 0, 100) N applied at (0.1, 0.2, 0) m, seen from P = (0, 0, 1) m:
    # M_P = (r − P) × F = (0.1, 0.2, −1) × (10, 0, 100) = (20, −20, −2) N·m; its CoP is (0.1, 0.2), free moment 0.
    torque, force = np.array([20.0, -20.0, -2.0]), np.array([10.0, 0.0, 100.0])
    assert free_moment_from_wrench(torque, force) == pytest.approx(0.0, abs=1e-12)
    # Adding a pure vertical couple of 3 N·m gives a free moment of 3 N·m.
    torque[2] += 3.0
    assert free_moment_from_wrench(torque, force) == pytest.approx(3.0)
    # Two contacts: 60 N at (0, 0.1, 0) and 40 N at (0, −0.15, 0), both with friction +5 N along x.
    # CoP y = (60·0.1 − 40·0.15)/100 = 0; about the CoP: Σ −Δy·f_x = −0.1·5 + 0.15·5 = 0.25 N·m.
    points = np.array([[0.0, 0.1, 0.0], [0.0, -0.15, 0.0]])
    forces = np.array([[5.0, 0.0, 60.0], [5.0, 0.0, 40.0]])
    moment_p = np.cross(points - np.array([0.0, 0.0, 0.5]), forces).sum(axis=0)  # seen from P = (0, 0, 0.5)
    assert free_moment_from_wrench(moment_p, forces.sum(axis=0)) == pytest.approx(0.25)
    # An unloaded foot (F_z ≤ 1 N) contributes nothing.
    assert free_moment_from_wrench(np.ones(3), np.array([1.0, 1.0, 0.5])) == 0.0


def test_free_moment_agrees_with_per_contact_sum():
    env = WalkerEnv("normal", "flat")
    env.reset(seed=0)
    rng = np.random.default_rng(2)
    for _ in range(30):
        _, _, terminated, _, info = env.step(rng.uniform(-0.3, 0.3, 8))
        assert info["free_moment_nm"] == pytest.approx(env.core.free_moment_from_contacts(0), abs=0.05)
        if terminated:
            break


def test_quat_to_euler_known_rotations():
    from armswing.sim.formulas import quat_to_euler

    half = np.radians(10.0) / 2
    lean = np.array([[np.cos(half), -np.sin(half), 0.0, 0.0]])  # 10° about −x = leaning forward
    assert quat_to_euler(lean) == pytest.approx(np.array([[-np.radians(10.0), 0.0, 0.0]]))
    yaw = np.array([[np.cos(0.3), 0.0, 0.0, np.sin(0.3)]])  # 0.6 rad about +z
    assert quat_to_euler(yaw) == pytest.approx(np.array([[0.0, 0.0, 0.6]]))
    roll = np.array([[np.cos(0.2), 0.0, np.sin(0.2), 0.0]])  # 0.4 rad about +y
    assert quat_to_euler(roll) == pytest.approx(np.array([[0.0, 0.4, 0.0]]))


def test_config_env_section_is_exactly_the_constructor_keywords():
    import inspect
    from pathlib import Path

    from armswing.config import load_config

    root = Path(__file__).resolve().parents[1]
    config = load_config(root / "config.yaml")
    own = {"self", "arm_mode", "terrain", "terrain_seed", "render_mode", "render_width", "render_height"}
    keywords = set(inspect.signature(WalkerEnv.__init__).parameters) - own
    assert set(config["env"]) == keywords
    defaults = {
        k: p.default for k, p in inspect.signature(WalkerEnv.__init__).parameters.items() if k in keywords
    }
    assert {k: config["env"][k] for k in keywords} == defaults  # config.yaml and the env agree on defaults
    env = gym.make("armswing/Walker-v0", arm_mode="normal", terrain="rough", terrain_seed=0, **config["env"])
    assert env.reset(seed=0)[0].shape == (37,)


def test_setpoint_center_initial_pose_holds_the_start_pose_at_zero_action():
    from armswing.sim.model import INITIAL_JOINT_DEG, joint_type

    env = gym.make("armswing/Walker-v0", arm_mode="normal", terrain="flat", setpoint_center="initial_pose")
    core = env.unwrapped.core
    expected = [np.radians(INITIAL_JOINT_DEG[joint_type(n)]) for n in env.unwrapped.joint_names]
    np.testing.assert_allclose(core.action_to_ctrl(np.zeros((1, 8)))[0], expected)
    mid = gym.make("armswing/Walker-v0", arm_mode="normal", terrain="flat", setpoint_center="range_mid").unwrapped.core
    lo, hi = mid.index.joint_range_rad.T
    np.testing.assert_allclose(mid.action_to_ctrl(np.zeros((1, 8)))[0], (lo + hi) / 2)  # MATLAB's mapping
    with pytest.raises(ValueError, match="setpoint_center"):
        gym.make("armswing/Walker-v0", arm_mode="normal", setpoint_center="middle")


def test_flat_ground_ignores_the_rough_ground_keys():
    """The premise of armswing.config.TERRAIN_ENV_KEYS: on flat ground the terrain_* keys change nothing."""
    rough_keys = {"terrain_rms_height_m": 0.05, "terrain_correlation_length_m": 0.3, "terrain_feature_density_per_m2": 1.0,
                  "terrain_feature_height_m": 0.1, "terrain_feature_radius_m": 0.1, "terrain_resolution_m": 0.1}
    runs = []
    for kwargs in ({}, rough_keys):
        env = WalkerEnv(arm_mode="normal", terrain="flat", **kwargs)
        obs, _ = env.reset(seed=5)
        rng = np.random.default_rng(0)
        trace = [obs]
        for _ in range(40):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
            trace.append(np.append(obs, reward))
        runs.append(np.concatenate(trace))
    np.testing.assert_array_equal(runs[0], runs[1])
