"""Dynamics randomisation in training (train.randomize_*, train.obs_noise_std; DEVIATIONS D-walk-29)."""

import numpy as np
import pytest

from armswing.agent import perturb
from armswing.config import checkpoint_settings
from armswing.sim.batch import BatchWalker
from tiny_config import tiny_config


def test_no_draw_when_off_and_the_draws_by_hand():
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    assert perturb.draw_dynamics(rng, 5, 10, 3, 0.0, 0.0, 0.0, 0.0) is None
    assert rng.bit_generator.state == state  # off never advances the stream
    d = perturb.draw_dynamics(np.random.default_rng(1), 5, 10, 3, 0.2, 0.1, 0.3, 0.05)
    ref = np.random.default_rng(1)
    assert d.friction_scale == ref.uniform(0.8, 1.2)
    masses = ref.uniform(0.9, 1.1, 5)
    masses[0] = 1.0
    assert np.array_equal(d.mass_scale, masses)
    assert d.gain_scale == ref.uniform(0.7, 1.3)
    assert np.array_equal(d.obs_noise, (0.05 * ref.standard_normal((10, 3))).astype(np.float32))


def test_set_dynamics_scales_the_shared_model_and_restores_it_bit_for_bit():
    env = BatchWalker(2, "normal", seed=0)
    m = env.model
    nominal = {k: getattr(m, k).copy() for k in ("geom_friction", "body_mass", "body_inertia",
                                                 "actuator_gainprm", "actuator_biasprm")}
    scales = np.linspace(0.9, 1.1, m.nbody)
    env.set_dynamics(1.2, scales, 0.5)
    assert np.allclose(m.geom_friction[:, 0], 1.2 * nominal["geom_friction"][:, 0])
    assert np.array_equal(m.geom_friction[:, 1:], nominal["geom_friction"][:, 1:])  # torsional, rolling kept
    assert np.allclose(m.body_mass, scales * nominal["body_mass"])
    assert np.allclose(m.actuator_gainprm[:, 0], 0.5 * nominal["actuator_gainprm"][:, 0])  # kp
    assert np.allclose(m.actuator_biasprm, 0.5 * nominal["actuator_biasprm"])  # −kp, −kv
    env.set_dynamics(1.2, scales, 0.5)  # applied to the nominal model, never compounded
    assert np.allclose(m.body_mass, scales * nominal["body_mass"])
    env.set_dynamics()
    for k, v in nominal.items():
        assert np.array_equal(getattr(m, k), v), k
    with pytest.raises(ValueError, match="mass_scale must have one value per body"):
        env.set_dynamics(mass_scale=np.ones(2))
    with pytest.raises(ValueError, match="friction_scale must be a finite number > 0"):
        env.set_dynamics(friction_scale=0.0)


def tiny(train: dict):
    return tiny_config(train, generations=3, max_episode_steps=20)


def test_randomised_training_is_repeatable_differs_from_nominal_and_leaves_the_model_nominal():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    def curve(train):
        config = tiny(train)
        trainer = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
        rows = [trainer.run_generation()["pop_return_mean"] for _ in range(3)]
        return rows, trainer.env.model.body_mass.copy()

    on = {"randomize_friction": 0.3, "randomize_mass": 0.2, "randomize_actuator_gain": 0.2, "obs_noise_std": 0.1}
    nominal, mass0 = curve({})
    first, mass1 = curve(on)
    assert curve(on)[0] == first  # same config and seed: the same numbers
    assert first != nominal
    assert np.array_equal(mass0, mass1)  # the population's model is nominal again after each generation


def test_off_keys_no_run():
    keys = ("randomize_friction", "randomize_mass", "randomize_actuator_gain", "obs_noise_std")
    off = tiny(dict.fromkeys(keys, 0.0))
    on = tiny({**dict.fromkeys(keys, 0.0), "randomize_mass": 0.1})
    older = tiny(dict.fromkeys(keys, 0.0))  # a config of before the keys
    for key in keys:
        del older["train"][key]
    assert checkpoint_settings(older, "normal") == checkpoint_settings(off, "normal")
    assert checkpoint_settings(on, "normal") != checkpoint_settings(off, "normal")


def test_contact_softness_and_delay_draws_by_hand_and_off_leaves_the_stream_alone():
    args = (5, 10, 3, 0.2, 0.1, 0.3, 0.05)
    old = perturb.draw_dynamics(np.random.default_rng(1), *args)
    off = perturb.draw_dynamics(np.random.default_rng(1), *args, 0.0, 0)
    assert (off.timeconst_scale, off.delay_substeps) == (1.0, 0)
    assert off.friction_scale == old.friction_scale and np.array_equal(off.obs_noise, old.obs_noise)
    rng = np.random.default_rng(2)
    d = perturb.draw_dynamics(rng, 5, 10, 3, 0.0, 0.0, 0.0, 0.0, 0.5, 2)
    ref = np.random.default_rng(2)
    ref.uniform(1.0, 1.0, 1), ref.uniform(1.0, 1.0, 5), ref.uniform(1.0, 1.0)  # the three scales, drawn at 0
    assert d.timeconst_scale == ref.uniform(1.0, 1.5)
    assert d.delay_substeps == ref.integers(0, 3)
    assert 1.0 <= d.timeconst_scale <= 1.5 and d.delay_substeps in (0, 1, 2)


def test_set_dynamics_softens_the_contacts_and_restores_them():
    env = BatchWalker(1, "normal", seed=0)
    m = env.model
    geom, pair = m.geom_solref.copy(), m.pair_solref.copy()
    env.set_dynamics(timeconst_scale=1.5, delay_substeps=2)
    assert np.allclose(m.geom_solref[:, 0], 1.5 * geom[:, 0]) and np.array_equal(m.geom_solref[:, 1], geom[:, 1])
    assert np.allclose(m.pair_solref[:, 0], 1.5 * pair[:, 0]) and env.core.delay_substeps == 2
    env.set_dynamics()
    assert np.array_equal(m.geom_solref, geom) and np.array_equal(m.pair_solref, pair) and env.core.delay_substeps == 0
    with pytest.raises(ValueError, match=r"substeps must be an integer in \[0, 3\]"):
        env.set_dynamics(delay_substeps=4)
    with pytest.raises(ValueError, match="timeconst_scale must be a finite number > 0"):
        env.set_dynamics(timeconst_scale=0.0)


def test_a_full_control_step_of_delay_is_the_undelayed_walker_one_action_late():
    rng = np.random.default_rng(0)
    actions = rng.uniform(-0.5, 0.5, (30, 1, 8))
    delayed, late = BatchWalker(1, "normal", seed=3), BatchWalker(1, "normal", seed=3)
    delayed.set_dynamics(delay_substeps=delayed.params.frame_skip)  # before the reset: its ctrl holds a = 0
    obs_d, obs_l = delayed.reset(), late.reset()
    previous = np.zeros((1, 8))  # a = 0: the start pose's set-points, what the delayed walker holds first
    for a in actions:
        obs_d = delayed.step(a)[0]
        obs_l = late.step(previous)[0]
        previous = a
        assert np.array_equal(delayed.datas[0].qpos, late.datas[0].qpos)
        assert np.array_equal(obs_d, obs_l)
    prompt = BatchWalker(1, "normal", seed=3)
    prompt.reset()
    for a in actions:
        prompt.step(a)
    assert not np.array_equal(delayed.datas[0].qpos, prompt.datas[0].qpos)  # the delay is not nothing


def test_softness_and_delay_in_training_are_repeatable_change_the_curve_and_end_nominal():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    def curve(train):
        config = tiny(train)
        trainer = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
        rows = [trainer.run_generation()["pop_return_mean"] for _ in range(3)]
        return rows, trainer.env.model.geom_solref.copy(), trainer.env.core.delay_substeps

    on = {"randomize_contact_softness": 0.5, "actuator_delay_max_substeps": 2}
    nominal, solref0, _ = curve({})
    first, solref1, delay = curve(on)
    assert curve(on)[0] == first and first != nominal
    assert np.array_equal(solref0, solref1) and delay == 0
    assert checkpoint_settings(tiny(on), "normal") != checkpoint_settings(tiny({}), "normal")


def test_a_one_substep_delay_runs_one_physics_step_on_the_old_set_points_then_the_rest_on_the_new():
    import mujoco

    rng = np.random.default_rng(1)
    delayed, manual = BatchWalker(1, "normal", seed=4), BatchWalker(1, "normal", seed=4)
    delayed.set_dynamics(delay_substeps=1)
    delayed.reset(), manual.reset()
    core, d = manual.core, manual.datas[0]
    d.ctrl[:] = core.action_to_ctrl(np.zeros(8))
    for _ in range(20):
        a = rng.uniform(-0.5, 0.5, (1, 8))
        delayed.step(a)
        mujoco.mj_step(manual.model, d, nstep=1)
        d.ctrl[:] = core.action_to_ctrl(a[0])
        mujoco.mj_step(manual.model, d, nstep=manual.params.frame_skip - 1)
        assert np.array_equal(delayed.datas[0].qpos, d.qpos) and np.array_equal(delayed.datas[0].qvel, d.qvel)
