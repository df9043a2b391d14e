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


# --- frequent small disturbances (D-walk-34) ------------------------------------------------------------

def test_noise_plan_off_draws_nothing():
    from armswing.agent.perturb import draw_noise_plan

    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    assert draw_noise_plan(rng, 2, 10, 0.025, 0.0, 0.0, 0.0) is None
    assert rng.bit_generator.state == before


def test_noise_plan_is_shared_per_slot_and_kicks_only_touchdowns():
    from armswing.agent.perturb import draw_noise_plan

    plan = draw_noise_plan(np.random.default_rng(1), 2, 5, 0.025, 3.0, 1.0, 0.4)
    assert plan.torso_n.shape == (5, 2, 3) and plan.feet_n.shape == (5, 2, 2, 3)
    rows = np.arange(6)  # 3 members × 2 slots: rows 0, 2, 4 are slot 0
    none = np.zeros((6, 2), bool)
    torso, feet = plan.forces(3, rows, none)
    np.testing.assert_array_equal(torso[0], torso[2]) and np.testing.assert_array_equal(torso[1], torso[5])
    assert not np.array_equal(torso[0], torso[1])
    np.testing.assert_array_equal(feet, plan.feet_n[3, rows % 2])
    down = none.copy()
    down[2, 1] = True  # member 1, slot 0: the left foot touched down
    _, kicked = plan.forces(3, rows, down)
    np.testing.assert_allclose(kicked[2, 1] - feet[2, 1], plan.kick_n[3, 0, 1])
    np.testing.assert_array_equal(np.delete(kicked.reshape(12, 3), 5, axis=0), np.delete(feet.reshape(12, 3), 5, axis=0))
    # a kick is horizontal, at most 0.4 N·s over one 0.025 s step
    assert np.all(plan.kick_n[..., 2] == 0) and np.linalg.norm(plan.kick_n, axis=-1).max() <= 0.4 / 0.025 + 1e-9


def test_applied_forces_move_the_body_and_zero_forces_change_nothing():
    cfg = validate_config({})
    env_kwargs = training_env_kwargs(cfg)
    runs = []
    for forces in (None, 0.0, 40.0):
        env = BatchWalker(2, arm_mode="fixed", terrain="flat", terrain_seed=0, max_episode_steps=40, seed=3,
                          analysis=False, **env_kwargs)
        env.reset()
        for _ in range(20):
            if forces is not None:
                env.apply_forces([0, 1], np.full((2, 3), forces), np.full((2, 2, 3), forces))
            obs, *_ = env.step(np.zeros((2, 6)), infos=False)
        runs.append(obs)
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0], runs[2])


def test_noisy_training_is_repeatable_and_differs_from_calm(tmp_path):
    def curve(name, std):
        cfg = tiny_config(generations=2)
        cfg["train"].update({"process_noise_torso_n": std, "process_noise_foot_n": std, "touchdown_impulse_ns": std / 10})
        run_training(validate_config(cfg), "fixed", 0, tmp_path / name, tmp_path / f"ck_{name}", progress=False,
                     env_factory=make_batch_walker(cfg, "fixed"))
        return pd.read_parquet(tmp_path / name / "learning_curve.parquet")

    a, b, calm = curve("a", 30.0), curve("b", 30.0), curve("c", 0.0)
    cols = ["pop_return_mean", "pop_return_max", "mean_episode_steps"]
    pd.testing.assert_frame_equal(a[cols], b[cols])
    assert not np.allclose(a["pop_return_mean"], calm["pop_return_mean"])
