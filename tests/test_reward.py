"""Reward terms (Eq 3.6–3.8, Tables 1–3) against hand calculations, and reward == Σ terms in the env."""

import numpy as np
import pytest

from armswing.sim import reward as R
from armswing.sim.env import WalkerEnv
from armswing.sim.params import EnvParams

WEIGHTS = {
    k: getattr(EnvParams(), k)
    for k in (
        "duration_reward",
        "duration_reward_weight",
        "forward_reward_weight",
        "lateral_penalty_weight",
        "vertical_penalty_weight",
        "power_penalty_weight",
        "arm_antiphase_weight",
        "arm_symmetry_weight",
    )
}

# A known state: joints in JOINTS order [Rh, Rk, Ra, Lh, Lk, La, Rs, Ls].
ANGLE = np.array([[0.4, 0.3, 0.0, -0.5, 0.2, 0.1, 0.3, -0.2]])
TORQUE = np.array([[10.0, -20.0, 5.0, 0.0, 0.0, 0.0, 2.0, -2.0]])
VELOCITY = np.array([[1.0, 0.5, -2.0, 0.0, 0.0, 0.0, 3.0, 1.0]])


def _terms(arm_mode, power_penalty="signed", upright=True):
    return R.reward_terms(
        arm_mode=arm_mode,
        weights=WEIGHTS,
        upright=np.array([upright]),
        v_y_mps=np.array([1.2]),
        x_m=np.array([0.1]),
        v_z_mps=np.array([0.2]),
        torque_nm=TORQUE,
        velocity_radps=VELOCITY,
        joint_angle_rad=ANGLE,
        power_penalty=power_penalty,
    )


def test_locomotion_terms_by_hand():
    t = _terms("normal")
    assert t["reward_duration"][0] == pytest.approx(0.025)  # 1 · 0.025
    assert t["reward_forward"][0] == pytest.approx(2.4)  # 2 · 1.2
    assert t["reward_lateral"][0] == pytest.approx(-0.05)  # −5 · 0.1²
    assert t["reward_vertical"][0] == pytest.approx(-0.4)  # −10 · 0.2²
    # P = 10·1 − 20·0.5 + 5·(−2) + 2·3 − 2·1 = −6 W  →  −0.0005 · (−6) = +0.003
    assert t["reward_power"][0] == pytest.approx(0.003)
    assert _terms("normal", "absolute")["reward_power"][0] == pytest.approx(-0.0005 * 38.0)
    assert _terms("normal", upright=False)["reward_duration"][0] == 0.0


def test_arm_terms_by_hand():
    # θRs = 0.3, θLs = −0.2, θRh = 0.4, θLh = −0.5
    normal = _terms("normal")  # θRs·(−θLh) + θLs·(−θRh) = 0.3·0.5 + (−0.2)(−0.4) = 0.23
    assert normal["reward_arm_antiphase"][0] == pytest.approx(0.23)
    anti = _terms("anti_normal")  # θRs·θLh + θLs·θRh = −0.15 − 0.08
    assert anti["reward_arm_antiphase"][0] == pytest.approx(-0.23)
    assert normal["reward_arm_symmetry"][0] == pytest.approx(-1.0 * (0.3 - 0.2) ** 2)
    fixed = _terms("fixed")
    assert fixed["reward_arm_antiphase"][0] == 0.0 and fixed["reward_arm_symmetry"][0] == 0.0


def test_antiphase_rewards_the_intended_coordination():
    # Human gait: right arm forward (+) while the left leg is forward (hip flexion, −) and vice versa.
    rs, ls, rh, lh = 0.4, -0.4, 0.3, -0.3
    assert R.arm_antiphase(rs, ls, rh, lh, R.HIP_SIGN_NORMAL) > 0
    assert R.arm_antiphase(rs, ls, rh, lh, R.HIP_SIGN_ANTI_NORMAL) < 0
    # Ipsilateral (anti-normal) gait: right arm forward with the right leg forward (θRh < 0).
    assert R.arm_antiphase(rs, ls, -0.3, 0.3, R.HIP_SIGN_ANTI_NORMAL) > 0


def test_vectorised_over_batch():
    out = R.power(np.ones((5, 8)), np.full((5, 8), 2.0), "signed")
    assert out.shape == (5,) and np.all(out == 16.0)
    with pytest.raises(ValueError, match="power_penalty"):
        R.power(TORQUE, VELOCITY, "squared")


@pytest.mark.parametrize("arm_mode", ["normal", "anti_normal", "fixed"])
@pytest.mark.parametrize("power_penalty", ["signed", "absolute"])
def test_env_reward_is_sum_of_terms_recomputed_from_info(arm_mode, power_penalty):
    env = WalkerEnv(arm_mode=arm_mode, power_penalty=power_penalty)
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(40):
        _, reward, terminated, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        terms = [info[name] for name in R.TERM_NAMES]
        assert reward == sum(terms[1:], terms[0])
        assert info["reward_forward"] == pytest.approx(2.0 * info["torso_vel_mps"][1])
        assert info["reward_lateral"] == pytest.approx(-5.0 * info["torso_pos_m"][0] ** 2)
        assert info["reward_vertical"] == pytest.approx(-10.0 * info["torso_vel_mps"][2] ** 2)
        power = (
            info["joint_power_w"].sum() if power_penalty == "signed" else np.abs(info["joint_power_w"]).sum()
        )
        assert info["reward_power"] == pytest.approx(-0.0005 * power)
        assert info["reward_duration"] == (0.0 if info["fell"] else 0.025)
        q = info["joint_angle_rad"]
        if arm_mode == "fixed":
            assert info["reward_arm_antiphase"] == 0.0 and info["reward_arm_symmetry"] == 0.0
        else:
            s = -1.0 if arm_mode == "normal" else 1.0
            assert info["reward_arm_antiphase"] == pytest.approx(q[6] * s * q[3] + q[7] * s * q[0])
            assert info["reward_arm_symmetry"] == pytest.approx(-((q[6] + q[7]) ** 2))
        if terminated:
            env.reset()
