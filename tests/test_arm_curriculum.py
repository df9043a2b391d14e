"""The arm-reward curriculum: w_a1, w_a2 off for a warm-up, then ramped to Table 2 (DEVIATIONS D-walk-12)."""

import copy

import pandas as pd
import pytest

from armswing.agent.schedules import arm_reward_scale_at
from armswing.config import ARM_REWARD_CURRICULUM_KEYS, checkpoint_settings
from tiny_config import tiny_config


def test_arm_reward_scale_by_hand():
    # warm-up 2, ramp 3: 0, 0, then 1/4, 2/4, 3/4, then the paper's weights (×1) for good
    assert [arm_reward_scale_at(g, 2, 3) for g in range(7)] == [0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0]
    assert [arm_reward_scale_at(g, 0, 0) for g in range(3)] == [1.0, 1.0, 1.0]  # off: the paper's reward
    assert [arm_reward_scale_at(g, 2, 0) for g in range(4)] == [0.0, 0.0, 1.0, 1.0]  # a switch, no ramp
    with pytest.raises(ValueError, match="arm_reward_warmup_generations"):
        arm_reward_scale_at(0, -1, 0)


def tiny(mode_train: dict):
    return tiny_config({"walk_restarts": 0, **mode_train})


def test_trainer_scales_the_arm_weights_and_keeps_reshaped_candidates_out_of_the_hall_of_fame():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    config = tiny({"arm_reward_warmup_generations": 1, "arm_reward_ramp_generations": 1})
    trainer = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
    seen = []
    for _ in range(4):
        trainer.run_generation()
        w = trainer.env.core.weights
        seen.append((w["arm_antiphase_weight"], w["arm_symmetry_weight"], len(trainer.hall_of_fame)))
        assert all(c["generation"] >= 2 for c in trainer.hall_of_fame)
    # generation 0: off, 1: half of Table 2's (1, −1), then the paper's weights; HoF fills from generation 2
    assert [(a, s) for a, s, _ in seen] == [(0.0, -0.0), (0.5, -0.5), (1.0, -1.0), (1.0, -1.0)]
    assert [h for *_, h in seen][:2] == [0, 0] and seen[-1][2] > 0


def test_fixed_mode_ignores_the_arm_curriculum():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    config = tiny({"arm_reward_warmup_generations": 3})
    trainer = Trainer(config, "fixed", 0, make_batch_walker(config, "fixed"))
    trainer.run_generation()
    assert trainer.arm_reward_scale(0) == 1.0 and len(trainer.hall_of_fame) == 1
    # ... and is not keyed by it: changing it leaves a fixed run's checkpoint settings alone
    other = copy.deepcopy(config)
    other["train"]["arm_reward_warmup_generations"] = 50
    assert checkpoint_settings(config, "fixed") == checkpoint_settings(other, "fixed")
    assert checkpoint_settings(config, "normal") != checkpoint_settings(other, "normal")
    assert not set(ARM_REWARD_CURRICULUM_KEYS) & set(checkpoint_settings(config, "fixed")["train"])


def test_a_warm_up_that_spans_the_run_is_the_run_without_arm_terms(tmp_path):
    """Arm weights × 0 for every generation (warm-up included) trains exactly as w_a1 = w_a2 = 0."""
    from armswing.agent.run import run_training
    from armswing.agent.trainer import CURVE_COLUMNS

    curves = []
    for name, train, env in (("warm", {"arm_reward_warmup_generations": 5}, {}),
                             ("zero", {"arm_reward_warmup_generations": 0, "arm_reward_ramp_generations": 0},
                              {"arm_antiphase_weight": 0.0, "arm_symmetry_weight": 0.0})):
        config = tiny({"generations": 2, **train})
        config["env"].update(env)
        run_training(config, "normal", 0, tmp_path / name, checkpoint_dir=tmp_path / f"{name}_ck")
        curves.append(pd.read_parquet(tmp_path / name / "learning_curve.parquet"))
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(curves[0][cols], curves[1][cols])


