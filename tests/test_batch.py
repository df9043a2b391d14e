"""BatchWalker equals WalkerEnv step for step; per-member seeding, freezing and resets."""

import numpy as np
import pytest

from armswing.sim.batch import BatchWalker
from armswing.sim.env import WalkerEnv
from armswing.sim.reward import TERM_NAMES


def _env_like_member(batch, i, **kwargs):
    env = WalkerEnv(batch.arm_mode, batch.terrain, batch.terrain_seed, **kwargs)
    env.reset(seed=0)
    env.np_random.bit_generator.state = batch.rngs[i].bit_generator.state  # same reset noise stream
    return env


@pytest.mark.parametrize(
    "arm_mode, terrain", [("normal", "rough"), ("fixed", "flat"), ("anti_normal", "flat")]
)
def test_batch_equals_env_step_for_step(arm_mode, terrain):
    kwargs = {"reset_noise_scale": 0.05}
    batch = BatchWalker(3, arm_mode, terrain, terrain_seed=1, max_episode_steps=1000, seed=11, **kwargs)
    envs = [_env_like_member(batch, i, **kwargs) for i in range(3)]
    obs = batch.reset()
    for i, env in enumerate(envs):
        assert np.array_equal(env.reset()[0], obs[i])
    rng = np.random.default_rng(5)
    done = np.zeros(3, dtype=bool)
    for _ in range(60):
        actions = rng.uniform(-1, 1, (3, batch.act_dim))
        obs, reward, terminated, truncated, infos = batch.step(actions)
        for i, env in enumerate(envs):
            if done[i]:
                continue
            e_obs, e_reward, e_term, _, e_info = env.step(actions[i])
            assert np.array_equal(e_obs, obs[i])
            assert e_reward == reward[i] and e_term == terminated[i]
            for name in TERM_NAMES:
                assert e_info[name] == infos[name][i]
            for key in ("joint_torque_nm", "foot_force_n", "torso_euler_rad"):
                assert np.array_equal(e_info[key], infos[key][i])
            assert e_info["free_moment_nm"] == infos["free_moment_nm"][i]
            assert e_info["termination_reason"] == infos["termination_reason"][i]
            done[i] = e_term
    assert done.any()  # random actions make somebody fall within 60 steps


def test_members_are_frozen_until_reset_and_truncate():
    batch = BatchWalker(2, "normal", "flat", max_episode_steps=5, seed=0)
    batch.reset()
    for _ in range(5):
        obs, reward, terminated, truncated, _ = batch.step(np.zeros((2, 8)))
    assert truncated.all() and not terminated.any()
    qpos = batch.datas[0].qpos.copy()
    obs2, reward2, _, truncated2, infos = batch.step(np.ones((2, 8)))
    assert np.array_equal(obs2, obs) and np.all(reward2 == 0.0) and truncated2.all()
    assert np.array_equal(batch.datas[0].qpos, qpos)  # not simulated
    assert all(np.all(infos[name] == 0.0) for name in TERM_NAMES)
    batch.reset(ids=[1])
    _, _, _, truncated3, _ = batch.step(np.zeros((2, 8)))
    assert list(truncated3) == [True, False] and batch.episode_steps[1] == 1


def test_seeding():
    a = BatchWalker(4, "normal", "flat", seed=3).reset()
    b = BatchWalker(4, "normal", "flat", seed=3).reset()
    c = BatchWalker(4, "normal", "flat", seed=4).reset()
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert len({tuple(row) for row in a}) == 4  # members draw different noise


def test_bad_arguments():
    with pytest.raises(ValueError, match="n must"):
        BatchWalker(0, "normal")
    with pytest.raises(ValueError, match="arm_mode"):
        BatchWalker(2, "windmill")
    with pytest.raises(ValueError, match="unknown env argument"):
        BatchWalker(2, "normal", speed=3.0)
    with pytest.raises(ValueError, match="max_episode_steps"):
        BatchWalker(2, "normal", max_episode_steps=0)
    batch = BatchWalker(2, "fixed")
    batch.reset()
    with pytest.raises(ValueError, match="action"):
        batch.step(np.zeros((2, 8)))
    with pytest.raises(ValueError, match="ids"):
        batch.reset(ids=[2])


def _run(batch, actions):
    batch.reset()
    out = []
    for a in actions:
        obs, *_ = batch.step(a)
        out.append(obs)
    return np.array(out)


def test_action_noise_is_seeded_and_off_by_default():
    actions = np.random.default_rng(0).uniform(-0.5, 0.5, (20, 2, 8))
    plain = _run(BatchWalker(2, "normal", seed=3), actions)
    zero = _run(BatchWalker(2, "normal", seed=3, action_noise_std=0.0), actions)
    noisy = [_run(BatchWalker(2, "normal", seed=3, action_noise_std=0.1), actions) for _ in range(2)]
    np.testing.assert_array_equal(plain, zero)
    np.testing.assert_array_equal(noisy[0], noisy[1])  # same seed, same noise
    assert not np.allclose(noisy[0], plain)
    # the reset noise does not depend on the action-noise stream: same start state
    np.testing.assert_array_equal(BatchWalker(2, "normal", seed=3, action_noise_std=0.1).reset(),
                                  BatchWalker(2, "normal", seed=3).reset())


def test_applied_actions_are_the_noisy_clipped_ones():
    batch = BatchWalker(2, "normal", seed=3, action_noise_std=0.2)
    batch.reset()
    a = np.full((2, 8), 0.95)
    batch.step(a)
    assert batch.applied_actions.shape == (2, 8)
    assert np.all(np.abs(batch.applied_actions) <= 1.0) and not np.allclose(batch.applied_actions, a)


def test_action_noise_must_be_non_negative():
    with pytest.raises(ValueError, match="action_noise_std"):
        BatchWalker(1, "normal", action_noise_std=-0.1)


# ----------------------------------------------------- lateral gravity tilt (train.lateral_tilt_*, D-walk-18)


def test_adding_the_tilt_stream_moves_no_other_stream():
    # child k of a SeedSequence does not depend on how many children are spawned: the action-noise
    # stream (child n) is the one it was when only n + 1 children were spawned
    a = np.random.SeedSequence(3).spawn(3)[2].generate_state(4)
    b = np.random.SeedSequence(3).spawn(4)[2].generate_state(4)
    np.testing.assert_array_equal(a, b)
    actions = np.random.default_rng(1).uniform(-0.5, 0.5, (10, 2, 8))
    np.testing.assert_array_equal(_run(BatchWalker(2, "normal", seed=3, lateral_tilt_std_rad=0.0), actions),
                                  _run(BatchWalker(2, "normal", seed=3), actions))


def test_the_tilt_is_an_ornstein_uhlenbeck_process_applied_as_lateral_weight():
    s, tau = 0.05, 0.5
    batch = BatchWalker(2, "normal", seed=3, lateral_tilt_std_rad=s, lateral_tilt_time_s=tau)
    batch.reset()
    replica = np.random.Generator(np.random.PCG64(np.random.SeedSequence(3).spawn(4)[3]))
    phi0 = replica.normal(0.0, s, 2)  # drawn at reset from the stationary law
    np.testing.assert_array_equal(batch.tilt_rad, phi0)
    weight = batch.model.body_mass * 9.81
    for i in range(2):
        np.testing.assert_allclose(batch.datas[i].xfrc_applied[:, 0], weight * np.sin(phi0[i]))
        np.testing.assert_array_equal(batch.datas[i].xfrc_applied[:, 1:], 0.0)
    batch.step(np.zeros((2, 8)))
    rho = np.exp(-0.025 / tau)  # one control step
    np.testing.assert_allclose(batch.tilt_rad, rho * phi0 + s * np.sqrt(1 - rho**2) * replica.standard_normal(2))
    np.testing.assert_allclose(batch.datas[1].xfrc_applied[:, 0], weight * np.sin(batch.tilt_rad[1]))


def test_a_tilt_to_the_right_pushes_a_standing_walker_to_the_right():
    batch = BatchWalker(1, "fixed", seed=0, lateral_tilt_std_rad=1e-9, lateral_tilt_time_s=1e9)
    batch.reset()
    batch.tilt_rad[:] = np.radians(10.0)
    batch._apply_tilt(np.array([0]))
    x0 = batch.datas[0].qpos[0]
    for _ in range(10):
        batch.step(np.zeros((1, 6)))
    assert batch.datas[0].qpos[0] - x0 > 0.01  # +x is the robot's right


@pytest.mark.parametrize("kwargs, match", [({"lateral_tilt_std_rad": -0.1}, "lateral_tilt_std_rad"),
                                           ({"lateral_tilt_time_s": 0.0}, "lateral_tilt_time_s must be a finite number > 0")])
def test_tilt_settings_are_checked(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BatchWalker(1, "normal", **kwargs)


def test_skipping_the_analysis_leaves_the_dynamics_bit_identical():
    """analysis=False (training) only drops the free moment and angular momentum (NaN): the
    observations, rewards and done flags of the same random actions are equal bit for bit."""
    full = BatchWalker(3, "normal", max_episode_steps=200, seed=4, reset_noise_scale=0.05)
    lean = BatchWalker(3, "normal", max_episode_steps=200, seed=4, reset_noise_scale=0.05, analysis=False)
    assert np.array_equal(full.reset(), lean.reset())
    rng = np.random.default_rng(2)
    for _ in range(120):
        a = rng.uniform(-1.0, 1.0, (3, full.act_dim))
        out_full, out_lean = full.step(a), lean.step(a)
        for x, y in zip(out_full[:4], out_lean[:4], strict=True):
            assert np.array_equal(x, y)
        assert np.isfinite(out_full[4]["free_moment_nm"]).all()
        assert np.isnan(out_lean[4]["free_moment_nm"]).all() and np.isnan(out_lean[4]["angular_momentum_z"]).all()
    assert all(np.array_equal(d.qpos, e.qpos) and np.array_equal(d.qvel, e.qvel)
               for d, e in zip(full.datas, lean.datas, strict=True))
