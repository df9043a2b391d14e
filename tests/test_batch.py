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
    qpos = batch.core.qpos[0].copy()
    obs2, reward2, _, truncated2, infos = batch.step(np.ones((2, 8)))
    assert np.array_equal(obs2, obs) and np.all(reward2 == 0.0) and truncated2.all()
    assert np.array_equal(batch.core.qpos[0], qpos)  # not simulated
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
    assert np.array_equal(full.core.qpos, lean.core.qpos) and np.array_equal(full.core.qvel, lean.core.qvel)


def test_push_adds_its_impulse_to_the_momentum_once():
    """A lateral push of J N·s over one control step changes the robot's total x momentum by ≈ J within
    two control steps, and is cleared after the first. The soft foot contacts hold part of it back during
    the push step and give it back in the next (of 20 N·s: 16.5 then 19.3 at 5 physics substeps, 13.7 then
    19.5 at 3), so the first step's gain is most of J and the second's within 10 % of J."""
    import mujoco

    def x_momentum(env):
        m, d = env.model, env.data(0)
        mujoco.mj_subtreeVel(m, d)
        return float(m.body_subtreemass[1] * d.subtree_linvel[1, 0])

    a = BatchWalker(1, "normal", seed=0)  # persistent (analysis on): data(0)'s derived fields are current
    b = BatchWalker(1, "normal", seed=0)
    a.reset(), b.reset()
    zero = np.zeros((1, a.act_dim))
    b.push([0], np.array([[20.0, 0.0, 0.0]]))
    a.step(zero), b.step(zero)
    gain = x_momentum(b) - x_momentum(a)
    assert 12.0 < gain < 20.5
    assert not b.core.push_force.any()
    a.step(zero), b.step(zero)
    assert 18.0 < x_momentum(b) - x_momentum(a) < 20.5
    with pytest.raises(ValueError, match="impulse_ns"):
        b.push([0], np.array([[np.nan, 0.0, 0.0]]))


@pytest.mark.parametrize("terrain, persistent", [("flat", False), ("flat", True), ("rough", True)])
def test_the_batched_physics_is_a_loop_of_mj_step_over_one_mjdata_per_member(terrain, persistent):
    """D-sim-14: the core's one ``mujoco.batch`` call per control step gives each member the states that
    ``mj_step(nstep=frame_skip)`` on its own MjData gives (on rough ground with the tangent planes placed
    before every substep), bit for bit, with pushes and a frozen member in between."""
    import mujoco

    from armswing.sim.core import WalkerCore
    from armswing.sim.params import EnvParams

    core = WalkerCore(3, "normal", terrain, 1, EnvParams(), persistent=persistent)
    core.reset_members([0, 1, 2], [np.random.default_rng(k) for k in range(3)])
    m, spec = core.model, mujoco.mjtState.mjSTATE_INTEGRATION
    own = [mujoco.MjData(m) for _ in range(3)]
    for i, d in enumerate(own):
        mujoco.mj_setState(m, d, core.batch.state[i], spec)
        mujoco.mj_forward(m, d)
    rng = np.random.default_rng(0)
    torso = core.index.torso_body_id
    for t in range(40):
        ids = np.array([0, 2]) if t % 5 == 3 else np.arange(3)  # member 1 sits out now and then
        ctrl = core.action_to_ctrl(rng.uniform(-0.5, 0.5, (len(ids), core.act_dim)))
        pushed = t == 10
        if pushed:
            core.push(np.array([0]), np.array([[4.0, 0.0, 0.0]]))
        core.physics_step(ids, ctrl)
        for k, i in enumerate(ids):
            d = own[i]
            d.ctrl[:] = ctrl[k]
            if pushed and i == 0:
                d.xfrc_applied[torso, :3] = 4.0 / core.params.control_dt_s, 0.0, 0.0
            for _ in range(core.params.frame_skip):
                if core.tangent_planes is not None:
                    core.tangent_planes.place(d)
                mujoco.mj_step(m, d)
            d.xfrc_applied[:] = 0.0
        for i in range(3):
            assert np.array_equal(core.qpos[i], own[i].qpos) and np.array_equal(core.qvel[i], own[i].qvel)
    assert not core.push_force.any() and not core._xfrc.any()


def test_a_step_without_infos_steps_the_same():
    """``BatchWalker.step(infos=False)`` (the trainer's rollout) gives the observations, rewards and flags of
    a step with them, and None for the infos."""
    full = BatchWalker(3, "normal", max_episode_steps=30, seed=4, analysis=False)
    lean = BatchWalker(3, "normal", max_episode_steps=30, seed=4, analysis=False)
    full.reset(), lean.reset()
    rng = np.random.default_rng(5)
    for _ in range(40):
        a = rng.uniform(-1.0, 1.0, (3, full.act_dim))
        out_full, out_lean = full.step(a), lean.step(a, infos=False)
        for x, y in zip(out_full[:4], out_lean[:4], strict=True):
            assert np.array_equal(x, y)
        assert out_lean[4] is None
    assert full.truncated.all() or full.terminated.any()
