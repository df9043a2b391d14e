"""The swing-paying r_a1 (train.arm_swing_reward_generations, DEVIATIONS D-walk-28)."""

import copy

import numpy as np
import pytest

from armswing.agent.schedules import arm_swing_reward_on
from armswing.config import ConfigError, checkpoint_settings, training_settings
from armswing.sim.batch import BatchWalker
from armswing.sim.reward import total
from tiny_config import tiny_config

SWING = ("right_shoulder", "left_shoulder", "right_hip", "left_hip")


def test_schedule_by_hand():
    # warm-up 2, 3 swing-paid generations after it: generations 0 … 4 paid, 5 on the paper's r_a1
    assert [arm_swing_reward_on(g, 2, 3) for g in range(7)] == [True] * 5 + [False] * 2
    assert not any(arm_swing_reward_on(g, 2, 0) for g in range(4))  # 0 = off, warm-up or not
    with pytest.raises(ValueError, match="arm_swing_reward_generations"):
        arm_swing_reward_on(0, 2, -1)


def test_centred_term_by_hand():
    """One step from a reset: the centred angles are the step's change of each angle; the next step's mean
    has moved Δt/τ of the way."""
    env = BatchWalker(2, "anti_normal", seed=0)
    env.pay_arm_swing(0.5)
    obs0 = env.reset()
    a = np.zeros((2, env.act_dim))
    a[:, env.joint_names.index("right_shoulder")] = 0.8  # swing the right arm forward
    a[:, env.joint_names.index("left_hip")] = 0.6
    _, reward, _, _, infos = env.step(a)
    joints = [env.joint_names.index(n) for n in SWING]
    start = obs0[:, [env.observation_names.index(f"angle_{n}") for n in SWING]]
    c = infos["joint_angle_rad"][:, joints] - start
    # anti-normal s = +1, w_a1 = 1: r_a1 = cRs·cLh + cLs·cRh
    assert infos["reward_arm_antiphase"] == pytest.approx(c[:, 0] * c[:, 3] + c[:, 1] * c[:, 2], rel=1e-12)
    assert np.array_equal(reward, total({k: infos[k] for k in infos if k.startswith("reward_")}))
    # the mean moved Δt/τ = 0.025/0.5 = 5 % of the way to the new angles
    assert env._arm_mean == pytest.approx(start + 0.05 * c, rel=1e-12)


def test_a_held_posture_earns_nothing_and_off_is_the_paper_term():
    """The same held split posture pays Eq 3.7 uncentred and nothing centred; off (τ = 0) is the env
    untouched, bit for bit."""
    def run(tau):
        env = BatchWalker(1, "normal", seed=3)
        env.pay_arm_swing(tau)
        env.reset()
        a = np.zeros((1, env.act_dim))
        a[0, env.joint_names.index("right_shoulder")], a[0, env.joint_names.index("left_hip")] = 0.9, -0.5
        terms = []
        for _ in range(24):  # 0.6 s, still standing
            _, r, terminated, _, infos = env.step(a)
            terms.append(infos["reward_arm_antiphase"][0])
        assert not terminated[0]
        return np.array(terms), r

    plain, r_plain = run(0.0)
    untouched = BatchWalker(1, "normal", seed=3)
    untouched.reset()
    a = np.zeros((1, untouched.act_dim))
    a[0, untouched.joint_names.index("right_shoulder")], a[0, untouched.joint_names.index("left_hip")] = 0.9, -0.5
    for _ in range(24):
        _, r_untouched, _, _, infos = untouched.step(a)
    assert np.array_equal(r_plain, r_untouched) and infos["reward_arm_antiphase"][0] == plain[-1]
    centred, _ = run(0.05)  # τ = 0.05 s: the mean catches up with the posture within the 0.6 s
    assert plain[-1] > 0.5  # the held posture pays the paper's r_a1 (0.87 here) …
    assert abs(centred[-1]) < 1e-3 * plain[-1]  # … and nothing once centred


def test_refuses_fixed_arms_and_negative_tau():
    with pytest.raises(ValueError, match="arm_mode must be one of"):
        BatchWalker(1, "fixed", seed=0).pay_arm_swing(1.0)
    with pytest.raises(ValueError, match="tau_s must be"):
        BatchWalker(1, "normal", seed=0).pay_arm_swing(-1.0)
    BatchWalker(1, "fixed", seed=0).pay_arm_swing(0.0)  # off is fine everywhere


def tiny(train: dict):
    return tiny_config({"arm_reward_warmup_generations": 1, "arm_reward_ramp_generations": 0, **train})


def test_trainer_pays_the_swing_and_keeps_those_generations_out_of_the_candidates():
    from armswing.agent.population import make_batch_walker
    from armswing.agent.trainer import Trainer

    config = tiny({"arm_phase_guide_gain": {"normal": 0.0, "anti_normal": 0.0},
                   "arm_swing_reward_generations": {"normal": 0, "anti_normal": 2}, "arm_swing_reward_tau_s": 0.5})
    trainer = Trainer(config, "anti_normal", 0, make_batch_walker(config, "anti_normal"))
    seen = []
    for _ in range(4):
        trainer.run_generation()
        seen.append(trainer.env.arm_swing_tau_s)
        assert all(c["generation"] >= 3 for c in trainer.hall_of_fame + trainer.probe_archive)
    assert seen == [0.5, 0.5, 0.5, 0.0]  # warm-up 1 + 2 generations, then the paper's r_a1
    assert len(trainer.hall_of_fame) == 1
    normal = Trainer(config, "normal", 0, make_batch_walker(config, "normal"))
    fixed = Trainer(config, "fixed", 0, make_batch_walker(config, "fixed"))
    assert not normal.arm_swing_paid(0) and not fixed.arm_swing_paid(0)


def test_keys_only_the_paid_mode():
    on = tiny({"arm_swing_reward_generations": {"normal": 0, "anti_normal": 200}})
    off = tiny({})
    for mode in ("normal", "fixed"):  # 0 (or no shoulders) leaves the run's key as it was
        assert checkpoint_settings(on, mode) == checkpoint_settings(off, mode)
        assert not {k for k in training_settings(on, mode)["train"] if "swing" in k}
    older = copy.deepcopy(off)  # a config from before the lever: the same key as off
    for key in ("arm_swing_reward_generations", "arm_swing_reward_tau_s"):
        del older["train"][key]
    for mode in ("normal", "anti_normal", "fixed", None):
        assert training_settings(older, mode) == training_settings(off, mode)
    paid = training_settings(on, "anti_normal")["train"]
    assert paid["arm_swing_reward_generations"] == 200 and paid["arm_swing_reward_tau_s"] == 1.0
    assert checkpoint_settings(on, "anti_normal") != checkpoint_settings(off, "anti_normal")
    with pytest.raises(ConfigError, match="arm_swing_reward_generations"):
        tiny({"arm_swing_reward_generations": {"fixed": 10}})
    with pytest.raises(ConfigError, match="arm_swing_reward_tau_s"):
        tiny({"arm_swing_reward_tau_s": 0.0})
