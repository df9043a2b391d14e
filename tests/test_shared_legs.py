"""Shared legs (D-walk-33): the phase law against hand-worked values, the parent's legs carried over by
observation name, the phase penalty, the keys, and a continuation end to end on a tiny budget."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from armswing.agent import shared_legs
from armswing.agent.networks import Actor
from armswing.agent.policy import Policy, load_policy, load_policy_file
from armswing.agent.run import run_training
from armswing.config import (
    checkpoint_settings,
    continuation_config,
    scratch_config,
    training_settings,
    validate_config,
)
from armswing.modes import JOINTS, LEG_JOINTS, partner_hips
from armswing.sim.formulas import observation_names
from tiny_config import tiny_config

ROOT = Path(__file__).resolve().parents[1]
PARENT = ROOT / "paper/results/train/fixed/seed3/policy.pt"


def test_partner_hips():
    assert partner_hips("contralateral") == {"right_shoulder": "left_hip", "left_shoulder": "right_hip"}
    assert partner_hips("ipsilateral") == {"right_shoulder": "right_hip", "left_shoulder": "left_hip"}
    assert partner_hips("none") == {}
    with pytest.raises(ValueError, match="phase must be one of"):
        partner_hips("sideways")


def test_shoulder_law_hand_worked():
    names = observation_names(JOINTS)
    mean, var = np.zeros(len(names)), np.ones(len(names))
    k_r, k_l = names.index("angle_right_hip"), names.index("angle_left_hip")
    mean[k_r], var[k_r] = -0.4, 0.04  # s = 0.2
    mean[k_l], var[k_l] = -0.6, 0.09  # s = 0.3
    # a = g·(−(μ − θ0) − s·x)/h, g = 0.25, θ0 = −30° = −0.5236 rad, h = 60° = 1.0472 rad
    w, b = shared_legs.shoulder_law("anti_normal", list(JOINTS), names, 0.25, mean, var)
    assert w.shape == (2, len(names)) and np.count_nonzero(w) == 2
    assert w[0, k_r] == pytest.approx(-0.25 * 0.2 / 1.047198, rel=1e-5)          # right shoulder ← right hip
    assert b[0] == pytest.approx(-0.25 * (-0.4 + 0.523599) / 1.047198, rel=1e-5)  # −0.029508
    assert w[1, k_l] == pytest.approx(-0.25 * 0.3 / 1.047198, rel=1e-5)
    w, b = shared_legs.shoulder_law("normal", list(JOINTS), names, 0.25, mean, var)
    assert w[0, k_l] == pytest.approx(-0.071620, rel=1e-4) and w[0, k_r] == 0.0  # right shoulder ← left hip
    assert b[1] == pytest.approx(-0.25 * (-0.4 + 0.523599) / 1.047198, rel=1e-5)  # left shoulder ← right hip
    # at the hip's start angle the law holds the arm at its start (a = 0)
    x = np.zeros(len(names))
    x[k_r] = (math.radians(-30.0) - mean[k_r]) / 0.2
    w, b = shared_legs.shoulder_law("anti_normal", list(JOINTS), names, 0.25, mean, var)
    assert (w @ x + b)[0] == pytest.approx(0.0, abs=1e-6)


def test_phase_penalty_value():
    assert shared_legs.phase_penalty_value(0.8, 2000.0, 0.5) == 0.0
    assert shared_legs.phase_penalty_value(0.3, 2000.0, 0.5) == pytest.approx(400.0)
    assert shared_legs.phase_penalty_value(-0.2, 2000.0, 0.5) == pytest.approx(1400.0)
    assert shared_legs.phase_penalty_value(float("nan"), 2000.0, 0.5) == pytest.approx(3000.0)  # c = −1


def test_init_keeps_the_parents_legs_by_observation_name():
    parent = load_policy_file(PARENT)
    fixed = load_policy(PARENT)
    names = observation_names(JOINTS)
    omap = shared_legs.observation_map(names, shared_legs.parent_observation_names(parent))
    assert (omap >= 0).sum() == parent["obs_dim"] and (omap < 0).sum() == 6  # the shoulders' angle, velocity, torque
    mean, m2 = shared_legs.prior_stats(parent, omap, 100)
    var = m2 / 100
    var[omap < 0] = 1.0
    actor = Actor(len(names), len(JOINTS), network="linear")
    shared_legs.init_from_parent(actor, parent, "anti_normal", list(JOINTS), names, 0.25, mean, var)
    child = Policy(actor, mean.astype(np.float32), var.astype(np.float32), {})
    rng = np.random.default_rng(0)
    obs_p = parent["obs_mean"] + rng.standard_normal((5, parent["obs_dim"])) * np.sqrt(parent["obs_var"])
    obs_c = rng.standard_normal((5, len(names)))  # the shoulder entries: anything (their weights are 0 on the legs)
    obs_c[:, omap >= 0] = obs_p[:, omap[omap >= 0]]
    a_c, a_p = child.act(obs_c.astype(np.float32)), fixed.act(obs_p.astype(np.float32))
    np.testing.assert_allclose(a_c[:, :6], a_p, atol=1e-5)
    # the log-std head's shoulder rows are the mean of its leg rows
    torch.testing.assert_close(actor.log_std_head.weight[6], actor.log_std_head.weight[:6].mean(0))
    # the shoulders follow the same-side hip: forward swing of the right hip moves the right arm forward
    a_fwd, a_back = obs_c[:1].copy(), obs_c[:1].copy()
    k = names.index("angle_right_hip")
    a_fwd[0, k], a_back[0, k] = -0.8, -0.2  # hip flexion is negative: −0.8 is further forward
    assert child.act(a_fwd.astype(np.float32))[0, 6] > child.act(a_back.astype(np.float32))[0, 6]


def test_parent_digest_follows_weights_and_statistics():
    parent = load_policy_file(PARENT)
    d = shared_legs.parent_digest(parent)
    other = {**parent, "obs_mean": parent["obs_mean"] + 1e-3}
    assert len(d) == 12 and shared_legs.parent_digest(other) != d
    with pytest.raises(ValueError, match="linear fixed-mode policy"):
        shared_legs.parent_observation_names({**parent, "arm_mode": "normal"})


def test_keys_scratch_runs_keep_theirs_continuations_get_their_own():
    base = validate_config({"train": {"init": "scratch"}})
    legs = validate_config({"train": {"init": "shared_legs"}})
    for mode in ("normal", "anti_normal", "fixed"):
        # a parent trained under init shared_legs is the from-scratch run: same settings, same checkpoint
        assert training_settings(scratch_config(legs), mode) == training_settings(base, mode)
        assert checkpoint_settings(scratch_config(legs), mode) == checkpoint_settings(base, mode)
        assert "phase_penalty" not in training_settings(base, mode)["train"]
        cont = training_settings(continuation_config(legs), mode)
        assert cont != training_settings(base, mode) and cont["train"]["shared_legs"]["arm_gain"] == 0.25
    cont = training_settings(continuation_config(legs), "anti_normal")["train"]
    assert cont["phase_penalty"] == {"weight": 2000.0, "bar": 0.5} and cont["walk_probe_min_arm_phase_corr"] == 0.5
    assert cont["generations"] == 100 and cont["arm_reward_warmup_generations"] == 0
    assert "phase_penalty" not in training_settings(continuation_config(legs), "fixed")["train"]


def test_a_continuation_trains_every_generation_at_its_parents_20_s_episodes():
    """D-walk-35 (pilot P16): the continuation's episode cap is the parent's late cap, 800 steps (20 s at 0.025 s),
    from its generation 0, while the from-scratch run keeps 400 steps until generation 700."""
    from armswing.agent.schedules import episode_cap_at

    legs = validate_config({"train": {"init": "shared_legs"}})
    cont, base = continuation_config(legs)["train"], scratch_config(legs)["train"]
    caps = [episode_cap_at(g, t["max_episode_steps"], t["late_episode_steps"], t["late_episode_from_generation"])
            for t in (cont, base) for g in (0, 99, 699, 700)]
    assert caps == [800, 800, 800, 800, 400, 400, 400, 800]
    assert 800 * legs["env"]["control_dt_s"] == pytest.approx(legs["walk_check"]["flat_horizon_s"])


def test_shared_legs_needs_the_linear_actor():
    with pytest.raises(ValueError, match="agent.network must be linear"):
        continuation_config(validate_config({"agent": {"network": "lstm"}, "train": {"init": "shared_legs"}}))


def test_continuation_end_to_end(tmp_path):
    """Two generations of an anti-normal continuation from a shipped fixed parent (real walker, tiny)."""
    cfg = tiny_config({"init": "shared_legs", "walk_probe_every": 0,
                       "shared_legs": {"generations": 2, "obs_prior_samples": 40}}, max_episode_steps=20)
    cfg["select"]["method"] = "training_return"
    curve = run_training(cfg, "anti_normal", 3, tmp_path / "out", tmp_path / "ck", progress=False, parent=PARENT)
    assert list(curve["generation"]) == [0, 1]
    # the penalty is on: the ES fitness lies below the Table 3 return unless every member holds the phase
    assert (curve["pop_fitness_mean"] <= curve["pop_return_mean"] + 1e-9).all()
    digest = shared_legs.parent_digest(load_policy_file(PARENT))
    assert (tmp_path / "ck" / f"parent-{digest}" / "checkpoint.pt").is_file()
    prov = json.loads((tmp_path / "out" / "provenance.json").read_text())
    assert prov["init"]["from"] == "shared_legs" and prov["init"]["parent_digest"] == digest
    assert prov["config"]["train"]["generations"] == 2 and prov["config"]["train"]["init"] == "shared_legs"
    pol = load_policy(tmp_path / "out" / "policy.pt")
    assert pol.obs_dim == 37 and pol.act_dim == 8 and pol.meta["arm_mode"] == "anti_normal"
    # a second call resumes the finished continuation instead of training afresh
    again = run_training(cfg, "anti_normal", 3, tmp_path / "out2", tmp_path / "ck", progress=False, parent=PARENT)
    np.testing.assert_array_equal(again["pop_return_mean"], curve["pop_return_mean"])
    assert set(LEG_JOINTS) < set(JOINTS)


def test_c23_is_not_tested_under_shared_legs():
    import pandas as pd

    from armswing.analysis.claims import ALL_METRICS, evaluate_claims

    runs = pd.DataFrame({"mode": ["normal"] * 5 + ["anti_normal"] * 5, "plateau_generation": [10.0] * 5 + [90.0] * 5,
                         "average_reward": [2.0] * 5 + [1.0] * 5, "q0": [1.0] * 10})
    gm = pd.DataFrame({c: [] for c in ("mode", "seed", "terrain", *ALL_METRICS)})
    scratch = evaluate_claims(gm, runs, 0.05).set_index("claim_id")
    legs = evaluate_claims(gm, runs, 0.05, "shared_legs").set_index("claim_id")
    assert scratch.loc["C23", "verdict"] == "reproduced"
    assert legs.loc["C23", "verdict"] == "inconclusive" and "shared legs" in legs.loc["C23", "medians"]
    assert legs.loc["C9", "verdict"] == scratch.loc["C9", "verdict"]
