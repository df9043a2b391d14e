"""Scripted shoulder laws (issue 38): the law against hand-worked values, its pairing from modes.py, the
set-point map the env uses, and ScriptedArms' observation mapping by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armswing.arm_laws import ArmLaw, ScriptedArms, linear_rows, shoulder_law, shoulder_setpoint_map
from armswing.modes import partner_hips

ENV = {"action_mode": "setpoint", "setpoint_center": "initial_pose"}
START = math.radians(-30.0)


def test_the_ipsilateral_law_pairs_each_shoulder_with_its_own_hip_by_hand():
    right, left = shoulder_law("ipsilateral", 0.25)
    assert (right.shoulder, right.hip, left.shoulder, left.hip) == ("right_shoulder", "right_hip", "left_shoulder",
                                                                    "left_hip")
    # θ0 = 0.25 · (−(θ − (−π/6))) = −0.25 θ − 0.25 π/6
    assert right.weight == -0.25 and right.bias == pytest.approx(-0.25 * math.pi / 6)


def test_the_contralateral_law_pairs_each_shoulder_with_the_opposite_hip():
    right, left = shoulder_law("contralateral", 0.4)
    assert {"right_shoulder": right.hip, "left_shoulder": left.hip} == partner_hips("contralateral")
    assert (right.hip, left.hip) == ("left_hip", "right_hip")


def test_the_shoulder_set_point_scale_is_60_degrees_about_the_start_pose():
    scale, centre = shoulder_setpoint_map(ENV)
    assert scale == pytest.approx(math.pi / 3) and centre == 0.0
    scale, centre = shoulder_setpoint_map({**ENV, "setpoint_center": "range_mid"})
    assert scale == pytest.approx(math.pi / 3) and centre == pytest.approx(math.pi / 6)  # (−30° + 90°) / 2
    with pytest.raises(ValueError, match="action_mode"):
        shoulder_setpoint_map({"action_mode": "torque"})


def test_the_set_point_map_is_the_envs():
    from armswing.arm_laws import shoulder_setpoint_map as law_map
    from armswing.sim.batch import BatchWalker

    env = BatchWalker(1, "anti_normal", max_episode_steps=2)
    k = env.joint_names.index("right_shoulder")
    assert (env.core._ctrl_scale[k], env.core._ctrl_offset[k]) == pytest.approx(law_map(ENV))


@pytest.mark.parametrize(("phase", "hip_angles", "expected"), [
    # right hip 20° more flexed than the start (forward swing +20°), left hip 10° extended (−10°)
    ("ipsilateral", {"right_hip": math.radians(-50), "left_hip": math.radians(-20)}, (0.25 * 20 / 60, -0.25 * 10 / 60)),
    ("contralateral", {"right_hip": math.radians(-50), "left_hip": math.radians(-20)}, (-0.25 * 10 / 60, 0.25 * 20 / 60)),
])
def test_a_phase_law_in_action_units_by_hand(phase, hip_angles, expected):
    law = ArmLaw("x", "phase", phase, 0.25)
    theta = law.setpoints_rad({h: np.array([v]) for h, v in hip_angles.items()})[0]
    scale, _ = shoulder_setpoint_map(ENV)
    assert theta / scale == pytest.approx(expected)


def test_held_and_posture_laws_are_constant():
    hips = {"right_hip": np.array([-0.1, -0.9]), "left_hip": np.array([-0.5, 0.2])}
    assert ArmLaw("held", "held").setpoints_rad(hips).tolist() == [[0.0, 0.0]] * 2
    assert ArmLaw("p", "posture", posture_rad=(0.25, -0.25)).setpoints_rad(hips).tolist() == [[0.25, -0.25]] * 2


def test_bad_laws_name_the_allowed_values():
    with pytest.raises(ValueError, match="kind must be one of"):
        ArmLaw("x", "swing")
    with pytest.raises(ValueError, match="phase must be one of"):
        ArmLaw("x", "phase", "none", 0.25)


def test_linear_rows_are_the_law_on_raw_observations():
    from armswing.sim.formulas import observation_names

    names = observation_names(("right_hip", "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle",
                               "right_shoulder", "left_shoulder"))
    w, b = linear_rows("ipsilateral", 0.25, names, ENV)
    assert np.count_nonzero(w) == 2
    assert w[0, names.index("angle_right_hip")] == pytest.approx(-0.25 / (math.pi / 3))
    assert b[0] == pytest.approx(0.25 * START / (math.pi / 3))  # −0.125: a = 0 in the start pose
    obs = np.random.default_rng(0).normal(size=len(names))
    obs[names.index("angle_right_hip")] = START
    assert (w @ obs + b)[0] == pytest.approx(0.0)


class _Recorder:
    """A legs policy that records what it sees and answers 0.1 per leg joint."""

    arm_mode, obs_dim = "fixed", 31

    def __init__(self):
        self.seen, self.resets = [], 0

    def reset(self):
        self.resets += 1

    def act(self, obs):
        self.seen.append(np.array(obs))
        return np.full((len(obs), 6), 0.1)


def test_scripted_arms_hand_the_legs_policy_the_leg_entries_by_name():
    legs = _Recorder()
    policy = ScriptedArms(legs, ArmLaw("held", "held"), "anti_normal", ENV)
    obs = np.arange(37, dtype=float)
    action = policy.act(obs)
    # 37 = 13 base + 8 angles (13–20) + 8 velocities (21–28) + 8 previous torques (29–36); shoulders are 19, 20, 27, 28, 35, 36
    expected = [*range(13), *range(13, 19), *range(21, 27), *range(29, 35)]
    assert legs.seen[0].tolist() == [expected]
    assert action.tolist() == [0.1] * 6 + [0.0, 0.0]
    policy.reset()
    assert legs.resets == 1


def test_scripted_arms_act_on_a_batch_as_on_single_rows():
    law = ArmLaw("i", "phase", "ipsilateral", 0.46)
    policy = ScriptedArms(_Recorder(), law, "anti_normal", ENV)
    obs = np.random.default_rng(1).normal(size=(3, 37))
    batch = policy.act(obs)
    assert batch.shape == (3, 8)
    assert np.allclose([policy.act(o) for o in obs], batch)
    names = policy.observation_names
    hip = obs[:, names.index("angle_left_hip")]
    assert batch[:, 7] == pytest.approx(np.clip(-0.46 * (hip - START) / (math.pi / 3), -1, 1))


def test_scripted_arms_refuse_swinging_legs_and_a_fixed_body():
    legs = _Recorder()
    with pytest.raises(ValueError, match="actuated shoulders"):
        ScriptedArms(legs, ArmLaw("held", "held"), "fixed", ENV)
    legs.arm_mode = "normal"
    with pytest.raises(ValueError, match="fixed-mode policy"):
        ScriptedArms(legs, ArmLaw("held", "held"), "anti_normal", ENV)


@pytest.mark.parametrize(("mode", "phase"), [("anti_normal", "ipsilateral"), ("normal", "contralateral")])
def test_the_shared_legs_start_writes_the_same_law(mode, phase):
    """agent.shared_legs writes the mode's law into a linear actor's normalised input: the same map as
    linear_rows on raw observations, W·σ and b + W·μ."""
    from armswing.agent.shared_legs import shoulder_law as written
    from armswing.modes import JOINTS
    from armswing.sim.formulas import observation_names

    names = observation_names(JOINTS)
    rng = np.random.default_rng(2)
    mean, var = rng.normal(size=len(names)), rng.uniform(0.01, 0.5, size=len(names))
    w, b = linear_rows(phase, 0.25, names, ENV)
    w_norm, b_norm = written(mode, list(JOINTS), names, 0.25, mean, var)
    sd = np.sqrt(var + 1e-8)
    assert w_norm == pytest.approx(w * sd, rel=1e-6, abs=1e-7)
    assert b_norm == pytest.approx(b + w @ mean, rel=1e-5, abs=1e-6)
