"""Fitness under perturbation (armswing.agent.perturb, D-walk-25): push plans, shared start states
and the trainer under pushes on the MuJoCo BatchWalker."""

import numpy as np
import pandas as pd
import pytest

from armswing.agent.perturb import draw_push_plan, push_times_s
from armswing.agent.population import make_batch_walker
from armswing.agent.run import run_training
from armswing.config import training_env_kwargs, validate_config
from armswing.sim.batch import BatchWalker
from test_train import tiny_config


def test_one_push_per_window_after_the_first():
    times = push_times_s(np.random.default_rng(0), horizon_s=10.0, interval_s=2.0)
    assert times.shape == (4,)  # windows [2, 4), [4, 6), [6, 8), [8, 10)
    assert all(2.0 * (k + 1) <= t < 2.0 * (k + 2) for k, t in enumerate(times))


def test_push_plan_is_common_to_every_member_of_a_slot():
    rng = np.random.default_rng(1)
    plan = draw_push_plan(rng, n_members=3, slots=2, horizon_steps=400, dt_s=0.025, interval_s=2.0,
                          max_impulse_ns=10.0)
    assert len(plan.steps) == 2 * 4
    for step, rows, imp in zip(plan.steps, plan.rows, plan.impulse_ns, strict=True):
        assert 80 <= step < 400
        assert sorted(rows % 2) == [rows[0] % 2] * 3  # one slot: rows j, 2 + j, 4 + j
        assert list(rows // 2) == [0, 1, 2]
        assert (imp == imp[0]).all() and imp[0, 2] == 0.0  # the same horizontal kick for every member
        assert np.hypot(*imp[0, :2]) <= 10.0
    assert plan.at(plan.steps[0])[0][0] is plan.rows[0]


def test_no_pushes_draw_nothing():
    rng = np.random.default_rng(2)
    before = rng.bit_generator.state
    assert draw_push_plan(rng, 4, 1, 400, 0.025, 2.0, 0.0) is None
    assert rng.bit_generator.state == before


def test_shared_seeding_gives_each_slot_one_start_state():
    env = BatchWalker(4, "normal", seed=0, analysis=False)
    env.seed(7, shared=2)
    obs = env.reset()
    np.testing.assert_array_equal(obs[0], obs[2])
    np.testing.assert_array_equal(obs[1], obs[3])
    assert not np.array_equal(obs[0], obs[1])


def test_training_env_overrides_only_the_training_env():
    config = validate_config({"train": {"max_tilt_rad": 0.35, "reset_noise_scale": 0.05}})
    env = training_env_kwargs(config)
    assert (env["max_tilt_rad"], env["reset_noise_scale"]) == (0.35, 0.05)
    assert config["env"]["max_tilt_rad"] == pytest.approx(0.5236)
    walker = make_batch_walker(config, "normal")(2, 0)
    assert walker.params.max_tilt_rad == 0.35
    with pytest.raises(Exception, match="max_tilt_rad"):
        validate_config({"train": {"max_tilt_rad": -1.0}})


def _pushed(tmp_path, name, push):
    config = tiny_config(network="linear", generations=2)
    config["train"].update(max_episode_steps=120, push_max_impulse_ns=push, push_interval_s=0.1,
                           common_random_numbers=True)  # pushes before the untrained robots fall
    config["agent"].update(warm_start_steps=16)
    run_training(config, "normal", 0, tmp_path / name, tmp_path / f"ck_{name}", progress=False,
                 env_factory=make_batch_walker(config, "normal"))
    return pd.read_parquet(tmp_path / name / "learning_curve.parquet")


def test_pushed_training_is_repeatable_and_differs_from_unpushed(tmp_path):
    a, b, calm = (_pushed(tmp_path, "a", 30.0), _pushed(tmp_path, "b", 30.0), _pushed(tmp_path, "c", 0.0))
    cols = ["pop_return_mean", "pop_return_max", "mean_episode_steps"]
    pd.testing.assert_frame_equal(a[cols], b[cols])
    assert not np.allclose(a["pop_return_mean"], calm["pop_return_mean"])
