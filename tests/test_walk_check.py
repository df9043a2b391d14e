"""walk-check: gait detection and issue 4's criteria on hand-made cases, and the CLI on a real policy."""

import json
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml

from armswing.analysis.walk_check import (
    Rollout,
    alternation_fraction,
    flat_passes,
    heel_strikes,
    main,
    robustness_reset_seeds,
    summarise,
)
from armswing.config import ConfigError, validate_config

CRIT = validate_config({})["walk_check"]


def test_heel_strikes_and_alternation_by_hand():
    right = np.array([1, 1, 0, 0, 1, 1, 0, 0, 1], bool)  # rises at 4 and 8
    left = np.array([0, 0, 1, 1, 0, 0, 1, 1, 0], bool)  # rises at 2 and 6
    assert list(heel_strikes(right)) == [4, 8] and list(heel_strikes(left)) == [2, 6]
    assert alternation_fraction(right, left) == 1.0  # L R L R
    hop = np.array([0, 1, 0, 1, 0, 1], bool)
    assert alternation_fraction(hop, hop) == 0.0  # both feet together: no alternation
    assert alternation_fraction(np.zeros(5, bool), np.zeros(5, bool)) == 0.0

    # the same R-L gait with a one-sample contact dropout in each right stance: raw R R L R R L …
    right = np.array([1, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 0, 1], bool)
    left = np.array([0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 0], bool)
    assert alternation_fraction(right, left) == 0.8  # R2 L4 R8 R10 L12 R16: 4 of 5 switch
    assert alternation_fraction(right, left, debounce_steps=1) == 1.0


def walker(**kw):
    base = dict(mode="normal", seed=0, terrain="flat", steps=800, duration_s=20.0, fell=False,
                termination_reason="", distance_m=24.0, mean_vy_mps=1.2, mean_abs_x_m=0.1,
                step_frequency_hz=1.8, alternation=1.0, arm_phase_corr_right=0.7, arm_phase_corr_left=0.6,
                shoulder_range_rad=0.5)
    return Rollout(**{**base, **kw})


def test_flat_criterion_each_clause():
    good = walker()
    assert flat_passes(good, CRIT)
    assert not flat_passes(replace(good, fell=True), CRIT)
    assert not flat_passes(replace(good, mean_vy_mps=0.99), CRIT)  # normal needs 1.0 m/s
    assert flat_passes(replace(good, mode="fixed", mean_vy_mps=0.85, arm_phase_corr_right=float("nan"),
                               arm_phase_corr_left=float("nan")), CRIT)
    assert not flat_passes(replace(good, mean_abs_x_m=0.6), CRIT)
    assert not flat_passes(replace(good, alternation=0.5), CRIT)
    assert not flat_passes(replace(good, arm_phase_corr_right=-0.2), CRIT)  # an arm in the wrong phase
    assert not flat_passes(replace(good, arm_phase_corr_left=-0.2), CRIT)  # either side (the weaker decides)
    assert not flat_passes(replace(good, arm_phase_corr_left=float("nan")), CRIT)  # an arm that never moves
    anti = replace(good, mode="anti_normal", arm_phase_corr_right=0.6, arm_phase_corr_left=0.3)
    assert flat_passes(anti, CRIT) and not flat_passes(replace(anti, arm_phase_corr_left=-0.1), CRIT)


def test_min_arm_phase_corr_requires_both_sides_at_the_bound():
    good = walker(arm_phase_corr_right=0.7, arm_phase_corr_left=0.45)
    assert good.arm_phase_corr == 0.45
    assert flat_passes(good, CRIT) and flat_passes(good, CRIT, 0.45) and not flat_passes(good, CRIT, 0.5)
    fixed = walker(mode="fixed", mean_vy_mps=0.85, arm_phase_corr_right=float("nan"), arm_phase_corr_left=float("nan"))
    assert flat_passes(fixed, CRIT, 0.5)  # fixed arms have no arm clause


def test_summary_counts_seeds_and_rough_pairs():
    rows = [walker(seed=s) for s in range(4)] + [walker(seed=4, fell=True)]
    rows += [walker(seed=s, terrain=f"rough{k}", distance_m=20.0 if (s + k) % 2 else 5.0, fell=not (s + k) % 2)
             for s in range(5) for k in range(2)]
    out = summarise(rows, ["normal"], CRIT)
    assert out["modes"]["normal"]["flat_passing_seeds"] == [0, 1, 2, 3] and out["modes"]["normal"]["flat_pass"]
    assert out["rough_success_fraction"] == 0.5 and not out["rough_pass"] and not out["all_pass"]
    # two trained seeds that both walk, of five configured: 2 < 4 passing seeds, so the mode fails
    two = summarise([walker(seed=0), walker(seed=1)], ["normal"], CRIT, n_seeds=5, missing=["a", "b", "c"])
    assert two["modes"]["normal"]["flat_passing_seeds"] == [0, 1] and not two["modes"]["normal"]["flat_pass"]
    assert two["modes"]["normal"]["flat_trained_seeds"] == [0, 1] and two["missing_policies"] == ["a", "b", "c"]


def test_cli_on_a_trained_policy(tmp_path):
    from armswing.agent.run import run_training

    config = validate_config({
        "modes": ["normal"], "seeds": [0], "terrain_seeds": [0],
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": 1, "max_episode_steps": 10, "walk_restarts": 0},
        "walk_check": {"flat_horizon_s": 1.0, "rough_max_s": 1.0, "rough_distance_m": 2.0,
                       "robustness_start_states": 3},
    })
    run_training(config, "normal", 0, tmp_path / "train" / "normal" / "seed0", tmp_path / "ck", progress=False)
    cfg_path = tmp_path / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(config))
    assert main(["--config", str(cfg_path), "--train-dir", str(tmp_path / "train"),
                 "--out-dir", str(tmp_path / "wc"), "--no-filmstrip"]) == 0
    table = pd.read_csv(tmp_path / "wc" / "walk_check.csv")
    assert list(table.terrain) == ["flat", "rough0"]
    summary = json.loads((tmp_path / "wc" / "summary.json").read_text())
    # an untrained policy (mean head ×0.01: it roughly holds the start pose) does not walk: the measured
    # verdict says so
    flat = table.iloc[0]
    assert flat.mean_vy_mps < 1.0 and flat.distance_m < 1.0
    assert not summary["modes"]["normal"]["flat_pass"] and not summary["all_pass"]
    assert summary["time_to_walk"] == {"normal": {"0": None}}  # the trainer's probe never passed
    # the other start states: reset seeds 100-102, and the holding policy walks from none of them
    assert summary["robustness"] == {"reset_seeds": [100, 101, 102], "flat_walks_from": {"normal": {"0": 0}}}

    # a config naming an untrained seed: an error, or with --skip-missing a listed, non-walking seed
    cfg_path.write_text(yaml.safe_dump({**config, "seeds": [0, 1]}))
    args = ["--config", str(cfg_path), "--train-dir", str(tmp_path / "train"), "--out-dir", str(tmp_path / "wc2"),
            "--no-filmstrip"]
    with pytest.raises(FileNotFoundError, match="seed1"):
        main(args)
    assert main([*args, "--skip-missing"]) == 0
    summary = json.loads((tmp_path / "wc2" / "summary.json").read_text())
    assert summary["missing_policies"] == [str(tmp_path / "train" / "normal" / "seed1" / "policy.pt")]


def test_time_to_walk_reads_provenance(tmp_path):
    from armswing.analysis.walk_check import time_to_walk

    run = tmp_path / "normal" / "seed3"
    run.mkdir(parents=True)
    (run / "provenance.json").write_text(json.dumps({"time_to_walk": {"generation": 41, "wall_s": 612.5,
                                                                      "env_steps": 9000, "vy_mps": 1.2}}))
    got = time_to_walk(tmp_path, [("normal", 3), ("fixed", 3)])
    assert got == {"normal": {"3": {"generation": 41, "wall_s": 612.5, "env_steps": 9000, "vy_mps": 1.2}},
                   "fixed": {"3": None}}


def test_training_attempts_read_provenance(tmp_path):
    from armswing.analysis.walk_check import training_attempts

    for seed, doc in ((0, {"returned_policy": {"attempt": 1},
                           "attempts": [{"attempt": 0, "wall_s": 600.0}, {"attempt": 1, "wall_s": 930.0}]}),
                      (1, {"returned_policy": {}})):  # a run trained without train.walk_restarts
        run = tmp_path / "anti_normal" / f"seed{seed}"
        run.mkdir(parents=True)
        (run / "provenance.json").write_text(json.dumps(doc))
    got = training_attempts(tmp_path, [("anti_normal", 0), ("anti_normal", 1), ("anti_normal", 2)])
    assert got == {"anti_normal": {"0": {"trained": 2, "returned": 1, "minutes": [10.0, 15.5]},
                                   "1": {"trained": 1, "returned": 0, "minutes": None}, "2": None}}


def test_filmstrip_renders_saved_states(tmp_path):
    import gymnasium as gym

    from armswing.analysis.walk_check import render_filmstrip

    env = gym.make("armswing/Walker-v0", arm_mode="fixed", terrain="flat")
    env.reset(seed=0)
    states = []
    for _ in range(12):  # a short rollout that ends before the default 2 s start of the strip
        env.step(np.zeros(6, dtype=np.float32))
        states.append(env.unwrapped.core.qpos[0].copy())
    out = tmp_path / "filmstrip_fixed.png"
    render_filmstrip(np.array(states), "fixed", {}, out, every_s=0.05, n_frames=3)
    assert out.stat().st_size > 1000 and out.read_bytes()[:4] == b"\x89PNG"


def test_robustness_start_states_are_never_walk_checks_or_a_selections():
    assert robustness_reset_seeds({**CRIT, "robustness_start_states": 0}) == []
    seeds = robustness_reset_seeds({**CRIT, "robustness_start_states": 900})
    assert seeds[0] == 100 and seeds[-1] == 999  # above the policy seeds, below select.method walk's ≥ 1000
    with pytest.raises(ConfigError, match=r"walk_check\.robustness_start_states.*900"):
        validate_config({"walk_check": {"robustness_start_states": 901}})


def test_a_batch_of_one_is_the_one_robot_rollout_bit_for_bit():
    """gait.rollout_batch (the batched choice's rollout) with one robot equals gait.rollout_policy for
    the same start state; with two robots each equals it up to the batched actor's float rounding."""
    from pathlib import Path

    from armswing import gait
    from armswing.agent.policy import load_policy

    path = Path(__file__).resolve().parents[1] / "paper/results/train/normal/seed4/policy.pt"
    if not path.is_file():
        pytest.skip("no shipped normal policy")
    policy = load_policy(path)
    env = validate_config({})["env"]
    single = [gait.rollout_policy(policy, "normal", s, "flat", 0, env, 3.0, contact_debounce_s=0.05)[0]
              for s in (100, 101)]
    policy.reset()
    assert gait.rollout_batch(policy.act, "normal", [100], env, 3.0, contact_debounce_s=0.05) == single[:1]
    policy.reset()
    pair = gait.rollout_batch(policy.act, "normal", [100, 101], env, 3.0, contact_debounce_s=0.05)
    for one, many in zip(single, pair, strict=True):
        assert (one.seed, one.steps, one.fell) == (many.seed, many.steps, many.fell)
        assert many.distance_m == pytest.approx(one.distance_m, abs=1e-3)
