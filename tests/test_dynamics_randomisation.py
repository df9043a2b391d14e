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
