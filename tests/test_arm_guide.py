"""The arm-phase guide (train.arm_phase_guide_gain, DEVIATIONS D-walk-22)."""

import copy
import math

import numpy as np
import pytest

from armswing.agent.schedules import arm_guide_factor_at
from armswing.config import checkpoint_settings, training_settings
from armswing.sim.batch import BatchWalker
from tiny_config import tiny_config


def test_guide_factor_by_hand():
    # warm-up 2, fade 3: 1, 1, then 3/4, 2/4, 1/4, then off for good
    assert [arm_guide_factor_at(g, 2, 3) for g in range(7)] == [1.0, 1.0, 0.75, 0.5, 0.25, 0.0, 0.0]
    assert [arm_guide_factor_at(g, 2, 0) for g in range(4)] == [1.0, 1.0, 0.0, 0.0]  # a switch, no fade
    with pytest.raises(ValueError, match="arm_phase_guide_fade_generations"):
        arm_guide_factor_at(0, 2, -1)


@pytest.mark.parametrize("mode, sign", [("normal", -1.0), ("anti_normal", 1.0)])
def test_guided_shoulder_actions_by_hand(mode, sign):
    env = BatchWalker(2, mode, seed=0)
    env.reset()
    names = env.observation_names
    env._obs[:, names.index("angle_right_hip")] = [-0.4, 0.0]  # member 0: right thigh forward (flexion < 0)
    env._obs[:, names.index("angle_left_hip")] = [0.2, 0.0]    # ... left thigh back
    env.guide_arms(0.75)
    a = np.zeros((2, env.act_dim))
    a[1, :] = 0.3
    out = env.guided_actions(a)
    rs, ls = env.joint_names.index("right_shoulder"), env.joint_names.index("left_shoulder")
    # g = 0.75 · s · (0.2 − (−0.4))/2 = 0.225 s rad; one unit of shoulder action is 60° of set-point
    unit = math.radians(60.0)
    assert out[0, rs] == pytest.approx(sign * 0.225 / unit)
    assert out[0, ls] == pytest.approx(-sign * 0.225 / unit)
    # anti-normal: the right arm forward (+) with the right leg forward; normal: back, as Eq 3.7 asks
    assert np.sign(out[0, rs]) == (1.0 if mode == "anti_normal" else -1.0)
    assert np.array_equal(np.delete(out[0], [rs, ls]), np.zeros(env.act_dim - 2))  # legs untouched
    assert np.allclose(out[1], 0.3)  # hips level: no guide, the policy's own action
    # a guided step acts with (and shows) the guided actions, clipped to [−1, 1]
    env.guide_arms(100.0)
    env.step(a)
    assert env.applied_actions[0, rs] == sign * 1.0 and env.applied_actions[0, ls] == -sign * 1.0
    env.guide_arms(0.0)
    env.step(a)
    assert np.array_equal(env.applied_actions, a)


def test_guide_refuses_fixed_arms_torque_mode_and_negative_gains():
    with pytest.raises(ValueError, match="arm_mode must be one of"):
        BatchWalker(1, "fixed", seed=0).guide_arms(0.5)
    with pytest.raises(ValueError, match="action_mode must be 'setpoint'"):
        BatchWalker(1, "normal", seed=0, action_mode="torque").guide_arms(0.5)
    with pytest.raises(ValueError, match="gain must be a finite number >= 0"):
        BatchWalker(1, "normal", seed=0).guide_arms(-1.0)
    BatchWalker(1, "fixed", seed=0).guide_arms(0.0)  # off is fine everywhere


def tiny(train: dict):
    return tiny_config({"arm_reward_warmup_generations": 1, "arm_reward_ramp_generations": 1, **train})


def test_trainer_guides_the_mode_and_keeps_guided_generations_out_of_the_candidates():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    config = tiny({"arm_phase_guide_gain": {"normal": 0.0, "anti_normal": 0.8},
                   "arm_phase_guide_fade_generations": 2})
    trainer = Trainer(config, "anti_normal", 0, make_batch_walker(config, "anti_normal"))
    seen = []
    for _ in range(4):
        trainer.run_generation()
        seen.append((trainer.env.arm_guide_gain, len(trainer.hall_of_fame)))
        assert all(c["generation"] >= 3 for c in trainer.hall_of_fame + trainer.probe_archive)
    # generation 0: full gain, 1: 2/3, 2: 1/3, 3: off; the hall of fame fills from generation 3 only
    assert [g for g, _ in seen] == pytest.approx([0.8, 0.8 * 2 / 3, 0.8 / 3, 0.0])
    assert [h for _, h in seen] == [0, 0, 0, 1]
    normal = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
    fixed = Trainer(config, "fixed", 0, make_batch_walker(config, "fixed"))
    assert normal.arm_guide_gain(0) == 0.0 and fixed.arm_guide_gain(0) == 0.0


def test_guide_keys_only_the_guided_mode():
    on = tiny({"arm_phase_guide_gain": {"normal": 0.0, "anti_normal": 0.75}})
    off = tiny({"arm_phase_guide_gain": {"normal": 0.0, "anti_normal": 0.0}})
    for mode in ("normal", "fixed"):  # a gain of 0 (or no shoulders) leaves the run's key as it was
        assert checkpoint_settings(on, mode) == checkpoint_settings(off, mode)
        assert not {k for k in training_settings(on, mode)["train"] if "guide" in k}
    older = copy.deepcopy(off)  # a config from before the guide existed: the same key as gain 0
    for key in ("arm_phase_guide_gain", "arm_phase_guide_fade_generations"):
        del older["train"][key]
    assert checkpoint_settings(older, "anti_normal") == checkpoint_settings(off, "anti_normal")
    guided = training_settings(on, "anti_normal")["train"]
    assert guided["arm_phase_guide_gain"] == 0.75 and guided["arm_phase_guide_fade_generations"] == 100
    assert checkpoint_settings(on, "anti_normal") != checkpoint_settings(off, "anti_normal")


def test_bad_guide_gain_names_the_field():
    from armswing.config import ConfigError

    with pytest.raises(ConfigError, match="arm_phase_guide_gain"):
        tiny({"arm_phase_guide_gain": {"normal": 0.0, "anti_normal": -1.0}})
    with pytest.raises(ConfigError, match="arm_phase_guide_gain"):
        tiny({"arm_phase_guide_gain": {"fixed": 1.0}})
