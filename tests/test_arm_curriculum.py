"""The arm-reward curriculum: w_a1, w_a2 off for a warm-up, then ramped to Table 2 (DEVIATIONS D-walk-12)."""

import copy

import pandas as pd
import pytest

from armswing.agent.trainer import arm_reward_scale_at
from armswing.config import ARM_REWARD_CURRICULUM_KEYS, checkpoint_settings, validate_config


def test_arm_reward_scale_by_hand():
    # warm-up 2, ramp 3: 0, 0, then 1/4, 2/4, 3/4, then the paper's weights (×1) for good
    assert [arm_reward_scale_at(g, 2, 3) for g in range(7)] == [0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0]
    assert [arm_reward_scale_at(g, 0, 0) for g in range(3)] == [1.0, 1.0, 1.0]  # off: the paper's reward
    assert [arm_reward_scale_at(g, 2, 0) for g in range(4)] == [0.0, 0.0, 1.0, 1.0]  # a switch, no ramp
    with pytest.raises(ValueError, match="arm_reward_warmup_generations"):
        arm_reward_scale_at(0, -1, 0)


def tiny(mode_train: dict):
    return validate_config({
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32,
                  "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": 4, "max_episode_steps": 10, "walk_restarts": 0, **mode_train},
    })


def test_trainer_scales_the_arm_weights_and_keeps_reshaped_candidates_out_of_the_hall_of_fame():
    from armswing.agent.trainer import Trainer, make_batch_walker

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
    from armswing.agent.trainer import Trainer, make_batch_walker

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
    """Arm weights × 0 for every generation (warm-up included) trains exactly as w_a1 = w_a2 = 0
    (with the shoulders free in both: the hold of D-walk-17 is tested on its own below)."""
    from armswing.agent.trainer import CURVE_COLUMNS, run_training

    curves = []
    for name, train, env in (("warm", {"arm_reward_warmup_generations": 5, "arm_hold_warmup": False}, {}),
                             ("zero", {"arm_reward_warmup_generations": 0, "arm_reward_ramp_generations": 0,
                                       "arm_hold_warmup": False},
                              {"arm_antiphase_weight": 0.0, "arm_symmetry_weight": 0.0})):
        config = tiny({"generations": 2, **train})
        config["env"].update(env)
        run_training(config, "normal", 0, tmp_path / name, checkpoint_dir=tmp_path / f"{name}_ck")
        curves.append(pd.read_parquet(tmp_path / name / "learning_curve.parquet"))
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(curves[0][cols], curves[1][cols])


# ------------------------------------------------------------- the arm hold (train.arm_hold_warmup, D-walk-17)


def test_batch_walker_holds_the_named_action_dims_at_zero():
    import numpy as np

    from armswing.sim.batch import BatchWalker

    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (5, 2, 8))
    zeroed = actions.copy()
    zeroed[..., 6:] = 0.0
    held, manual = BatchWalker(2, "normal", seed=3), BatchWalker(2, "normal", seed=3)
    held.hold_actions([6, 7])
    held.reset(), manual.reset()
    for a, z in zip(actions, zeroed, strict=True):
        o1, r1, *_ = held.step(a)
        o2, r2, *_ = manual.step(z)
        np.testing.assert_array_equal(held.applied_actions, z)  # what acted, as the replay stores it
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
    held.hold_actions([])  # released: the policy's actions act again
    held.step(actions[0])
    np.testing.assert_array_equal(held.applied_actions, actions[0])
    with pytest.raises(ValueError, match="hold_actions: dims must lie in 0..7"):
        held.hold_actions([8])


def test_held_arms_stay_at_rest_through_the_warm_up_then_act():
    import numpy as np

    from armswing.agent.networks import param_slices
    from armswing.agent.trainer import Trainer, make_batch_walker

    config = tiny({"arm_reward_warmup_generations": 2, "arm_reward_ramp_generations": 0, "arm_hold_warmup": True})
    trainer = Trainer(config, "anti_normal", 0, make_batch_walker(config, "anti_normal"))
    assert trainer.arm_dims == [6, 7]
    sl_w, shape_w = param_slices(trainer.actor)["mean_head.weight"]
    sl_b, _ = param_slices(trainer.actor)["mean_head.bias"]

    def shoulder_rows(params):
        return np.concatenate([params[sl_w].reshape(tuple(shape_w))[6:].ravel(), params[sl_b][6:]])

    start = shoulder_rows(trainer.es_centre())
    legs_start = trainer.es_centre()[sl_b][:6].copy()
    trainer.warm_start()
    assert trainer.arms_held(0) and trainer.arms_held(1) and not trainer.arms_held(2)
    for _ in range(2):
        trainer.run_generation()
        np.testing.assert_array_equal(shoulder_rows(trainer.es_centre()), start)  # no ES noise, no ES step
    assert not np.array_equal(trainer.es_centre()[sl_b][:6], legs_start)  # the legs did learn
    held_rows = trainer.replay.size
    np.testing.assert_array_equal(trainer.replay.actions[:held_rows, 6:], 0.0)  # warm start + held generations
    assert np.any(trainer.replay.actions[:held_rows, :6] != 0.0)
    trainer.run_generation()  # generation 2: released, arm reward at Table 2's weights
    assert trainer.env.held_actions is None
    assert np.any(trainer.replay.actions[held_rows:trainer.replay.size, 6:] != 0.0)
    assert not np.array_equal(shoulder_rows(trainer.es_centre()), start)  # the ES now moves them


def test_the_arm_hold_is_off_in_fixed_mode_and_leaves_older_runs_keyed_as_before():
    from armswing.agent.trainer import Trainer, make_batch_walker

    config = tiny({"arm_reward_warmup_generations": 3, "arm_hold_warmup": True})
    trainer = Trainer(config, "fixed", 0, make_batch_walker(config, "fixed"))
    assert trainer.arm_dims == [] and not trainer.arms_held(0)
    trainer.run_generation()
    assert trainer.env.held_actions is None
    off = copy.deepcopy(config)
    off["train"]["arm_hold_warmup"] = False
    assert checkpoint_settings(config, "fixed") == checkpoint_settings(off, "fixed")
    # false is the behaviour of the runs before the key existed: their checkpoints keep their key
    older = copy.deepcopy(off)
    del older["train"]["arm_hold_warmup"]
    assert checkpoint_settings(off, "normal") == checkpoint_settings(older, "normal")
    assert checkpoint_settings(config, "normal") != checkpoint_settings(off, "normal")


def test_the_walk_probe_of_a_held_generation_holds_the_arms():
    import numpy as np

    from armswing.agent.trainer import HeldArmsPolicy

    class Constant:
        arm_mode, obs_dim, act_dim = "normal", 37, 8

        def reset(self):
            self.was_reset = True

        def act(self, obs):
            return np.full(8, 0.5) if np.ndim(obs) == 1 else np.full((len(obs), 8), 0.5)

    inner = Constant()
    p = HeldArmsPolicy(inner, [6, 7])
    p.reset()
    assert inner.was_reset
    np.testing.assert_array_equal(p.act(np.zeros(37)), [0.5] * 6 + [0.0, 0.0])
    np.testing.assert_array_equal(p.act(np.zeros((2, 37)))[:, 6:], 0.0)
