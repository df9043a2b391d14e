"""The assist curriculum (torso-to-world damping annealed to zero; DEVIATIONS D-walk-1)."""

import numpy as np
import pytest

from armswing.agent.trainer import assist_damping_at
from armswing.sim.model import load_model, set_torso_world_damping


def test_assist_schedule_by_hand():
    # init 1000, 10 generations, anneal over 70 % → zero from generation 7 on
    values = [assist_damping_at(g, 10, 1000.0, 0.7) for g in range(10)]
    expected = [1000.0, 1000 * (1 - 1 / 7), 1000 * (1 - 2 / 7), 1000 * (1 - 3 / 7), 1000 * (1 - 4 / 7),
                1000 * (1 - 5 / 7), 1000 * (1 - 6 / 7), 0.0, 0.0, 0.0]
    np.testing.assert_allclose(values, expected, rtol=0, atol=1e-9)
    assert assist_damping_at(0, 10, 0.0, 0.7) == 0.0  # off by default


def test_set_torso_world_damping_touches_only_z_and_rotations():
    model = load_model("normal", "flat")
    before = model.dof_damping.copy()
    set_torso_world_damping(model, 250.0)
    np.testing.assert_array_equal(model.dof_damping[2:6], [250.0] * 4)
    np.testing.assert_array_equal(model.dof_damping[:2], before[:2])  # x, y free: forward travel is not damped
    np.testing.assert_array_equal(model.dof_damping[6:], before[6:])  # joints untouched
    with pytest.raises(ValueError, match="torso_world_damping"):
        set_torso_world_damping(model, -1.0)


def test_trainer_applies_assist_and_keeps_assisted_candidates_out_of_the_hall_of_fame(tmp_path):
    from armswing.agent.trainer import Trainer, make_batch_walker
    from armswing.config import validate_config

    config = validate_config({
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32,
                  "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": 4, "max_episode_steps": 10, "walk_restarts": 0, "assist_damping_init": 800.0,
                  "assist_anneal_fraction": 0.5, "arm_reward_warmup_generations": 0,
                  "arm_reward_ramp_generations": 0},
    })
    trainer = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
    seen = []
    for _ in range(4):
        g = trainer.next_generation
        trainer.run_generation()
        seen.append((float(trainer.env.model.dof_damping[3]), len(trainer.hall_of_fame)))
        assert all(c["generation"] >= 2 for c in trainer.hall_of_fame), g
    # generation 0: 800, 1: 400, then unassisted; the hall of fame fills only from generation 2
    assert [d for d, _ in seen] == [800.0, 400.0, 0.0, 0.0]
    assert [h for _, h in seen][:2] == [0, 0] and seen[-1][1] > 0


def test_exponential_assist_schedule_by_hand():
    # 1000 → 1 over 70 % of 10 generations: 1000·(1/1000)^(g/7), then off
    values = [assist_damping_at(g, 10, 1000.0, 0.7, "exponential", 1.0) for g in range(10)]
    expected = [1000.0 * 10 ** (-3 * g / 7) for g in range(7)] + [0.0, 0.0, 0.0]
    np.testing.assert_allclose(values, expected, rtol=1e-12, atol=0)
    assert values[3] == pytest.approx(1000 * 10 ** (-9 / 7))  # ≈ 51.8: each decade gets 7/3 generations
    with pytest.raises(ValueError, match="train.assist_schedule"):
        assist_damping_at(0, 10, 1000.0, 0.7, "cosine")


def test_walk_probe_and_env_step_budget(tmp_path):
    """The walk probe runs walk-check's flat rollout on the best member; max_env_steps stops training."""
    import json

    from armswing.agent.trainer import run_training
    from armswing.config import validate_config

    config = validate_config({
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32,
                  "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": 50, "max_episode_steps": 10, "walk_probe_every": 2, "max_env_steps": 150},
        "walk_check": {"flat_horizon_s": 0.5},
    })
    curve = run_training(config, "normal", 0, tmp_path / "out", tmp_path / "ck", progress=False)
    # 32 warm-start steps + at most 4 × 10 per generation: the budget of 150 ends it after 3–30 generations
    assert 3 <= len(curve) < 50 and curve["env_steps"].iloc[-1] >= 150 > curve["env_steps"].iloc[-2]
    probed = curve[curve["generation"] % 2 == 1]
    assert probed["probe_vy_mps"].notna().all() and curve[curve["generation"] % 2 == 0]["probe_walks"].isna().all()
    # an untrained 0.5 s rollout cannot meet the 1 m/s criterion, so no time-to-walk is recorded
    assert (probed["probe_walks"] == 0.0).all() and (probed["probe_distance_m"].abs() < 1.0).all()
    assert json.loads((tmp_path / "out" / "provenance.json").read_text())["time_to_walk"] is None
    assert (curve["assist_damping"] == 0.0).all()


def test_assist_on_rotations_only_leaves_z_at_the_base_value():
    model = load_model("normal", "flat")
    set_torso_world_damping(model, 300.0, z_damping=0.0)
    np.testing.assert_array_equal(model.dof_damping[2:6], [0.0, 300.0, 300.0, 300.0])
    with pytest.raises(ValueError, match="z_damping"):
        set_torso_world_damping(model, 1.0, z_damping=-2.0)


def test_assist_hold_then_decay_by_hand():
    # hold 1000 for 20 % of 10 generations, then linear to 0 at 70 %: generations 0–2 held, 7+ off
    values = [assist_damping_at(g, 10, 1000.0, 0.7, "linear", 1.0, 0.2) for g in range(10)]
    expected = [1000.0, 1000.0, 1000.0, 800.0, 600.0, 400.0, 200.0, 0.0, 0.0, 0.0]
    np.testing.assert_allclose(values, expected, rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="assist_hold_fraction"):
        assist_damping_at(0, 10, 1000.0, 0.7, "linear", 1.0, 0.7)
