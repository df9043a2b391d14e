"""The returned policy's choice (`select` section, DEVIATIONS D-agent-16, D-walk-20)."""

import copy
import json

import numpy as np
import pytest

from agent_stub_env import stub_factory, stub_levers_off
from armswing.agent.run import run_training
from armswing.agent.selection import candidate, probe_archive_rank, select_best
from armswing.agent.trainer import Trainer
from armswing.config import ConfigError, checkpoint_settings, validate_config


def test_select_best_by_hand():
    returns = [5.0, 9.0, 7.0, 8.0]
    # training_return: the highest mean return, whatever survived
    assert select_best(returns) == 1
    # with survived fractions: candidates 2 and 3 survived 3 of 4 episodes, candidate 1 only 1 of 4; 3 has the higher return
    assert select_best(returns, [0.5, 0.25, 0.75, 0.75]) == 3
    # a full tie goes to the first candidate
    assert select_best([1.0, 1.0], [1.0, 1.0]) == 0


def test_probe_archive_rank_by_hand():
    c = [
        {"probe_walks": 0.0, "probe_distance_m": 30.0, "generation": 5},
        {"probe_walks": 1.0, "probe_distance_m": 21.0, "generation": 9},
        {"probe_walks": 1.0, "probe_distance_m": 25.0, "generation": 12},
        {"probe_walks": 1.0, "probe_distance_m": 25.0, "generation": 3},
        {"probe_walks": 0.0, "probe_distance_m": float("nan"), "generation": 1},
    ]
    # probes that met the criterion first, longest distance next, earlier generation on a tie; NaN last
    assert [x["generation"] for x in sorted(c, key=probe_archive_rank)] == [3, 12, 9, 5, 1]


def tiny(select, generations=3):
    return validate_config(stub_levers_off({
        "agent": {"network": "mlp", "hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16,
                  "warm_start_steps": 32, "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": generations, "max_episode_steps": 20, "checkpoint_every": 1,
                  "walk_restarts": 0},  # one attempt: test_restarts.py tests the restarts
        "select": select,
    }))


def test_probe_archive_keeps_the_best_probes_only(monkeypatch):
    config = tiny({"probe_candidates": 2})
    config["train"].update(walk_probe_every=1, arm_reward_warmup_generations=0, arm_reward_ramp_generations=0)
    trainer = Trainer(config, "normal", 0, stub_factory)
    distances = iter([3.0, 7.0, 5.0])
    monkeypatch.setattr(Trainer, "walk_probe", lambda self, p, m, v: {
        "probe_vy_mps": 1.0, "probe_distance_m": next(distances), "probe_walks": 0.0})
    trainer.warm_start()
    for _ in range(3):
        trainer.run_generation()
    assert [(c["generation"], c["probe_distance_m"]) for c in trainer.probe_archive] == [(1, 7.0), (2, 5.0)]
    # the archive travels with the checkpoint
    other = Trainer(config, "normal", 0, stub_factory)
    other.load_state_dict(trainer.state_dict())
    assert [c["generation"] for c in other.probe_archive] == [1, 2]
    np.testing.assert_array_equal(other.probe_archive[0]["params"], trainer.probe_archive[0]["params"])


def test_training_return_uses_the_training_horizon(tmp_path):
    config = tiny({"method": "training_return"})
    run_training(config, "normal", 0, tmp_path / "out", tmp_path / "ck", progress=False, env_factory=stub_factory)
    info = json.loads((tmp_path / "out" / "provenance.json").read_text())["returned_policy"]
    assert info["reevaluation_steps"] == 20 and info["reevaluation_episodes"] == 1  # ⌊4 / 4⌋
    assert info["reevaluation_return_mean"] == max(c["return_mean"] for c in info["candidates"])


def test_a_changed_choice_reuses_the_finished_checkpoint(tmp_path):
    first = tiny({"method": "training_return"})
    second = copy.deepcopy(first)
    second["select"]["episodes"] = 3
    assert checkpoint_settings(first, "normal") == checkpoint_settings(second, "normal")
    a = run_training(first, "normal", 0, tmp_path / "a", tmp_path / "ck", progress=False, env_factory=stub_factory)
    b = run_training(validate_config(second), "normal", 0, tmp_path / "b", tmp_path / "ck", progress=False,
                     env_factory=stub_factory)
    assert a["pop_return_mean"].tolist() == b["pop_return_mean"].tolist()  # resumed, not retrained
    info = json.loads((tmp_path / "b" / "provenance.json").read_text())["returned_policy"]
    assert info["method"] == "training_return"


def test_bad_method_names_the_field_and_the_choices():
    with pytest.raises(ConfigError, match=r"select\.method.*training_return.*walk"):
        validate_config({"select": {"method": "best"}})


def test_select_best_with_walked_by_hand():
    distance = [40.0, 30.0, 45.0, 35.0]
    # walked first: candidates 1 and 3 walked 2 of 4; of these both survived 3 of 4; 3 went farther
    assert select_best(distance, [1.0, 0.75, 1.0, 0.75], [0.25, 0.5, 0.0, 0.5]) == 3
    # equal walked: the survival fraction decides before the distance
    assert select_best(distance, [0.5, 1.0, 0.5, 0.5], [0.5, 0.5, 0.5, 0.5]) == 1
    # none walked with the arm bar: walk-check's criterion alone decides before survival (D-walk-27)
    assert select_best(distance, [1.0, 0.75, 1.0, 1.0], [0.0] * 4, [0.0, 0.5, 0.25, 0.0]) == 1
    assert select_best(distance, [1.0, 0.75, 1.0, 1.0], [0.0, 0.0, 0.25, 0.0], [0.0, 0.5, 0.25, 0.0]) == 2


def _rollout(duration_s, vy, fell=False, contra=0.5):
    from armswing.analysis.walk_check import Rollout

    return Rollout(mode="normal", seed=0, terrain="flat", steps=int(round(duration_s / 0.025)),
                   duration_s=duration_s, fell=fell, termination_reason="fell_tilt" if fell else "",
                   distance_m=vy * duration_s, mean_vy_mps=vy, mean_abs_x_m=0.1, step_frequency_hz=2.0,
                   alternation=1.0, arm_phase_corr_right=contra, arm_phase_corr_left=contra, shoulder_range_rad=1.0)


def test_walk_rolls_every_candidate_from_the_same_resets_and_picks_the_most_walked(monkeypatch):
    from armswing.agent import selection

    config = tiny({"method": "walk", "episodes": 3, "horizon_s": 20.0})
    trainer = Trainer(config, "normal", 0, stub_factory)
    centre = trainer.es_centre()
    trainer.hall_of_fame = [candidate(centre + k, 1.0, k, 0, None, None) for k in (1, 2)]
    trainer.probe_archive = [candidate(centre + 3, 1.0, 3, 0, None, None,
                                       probe_distance_m=30.0, probe_walks=1.0)]
    # per candidate (hall of fame ×2, probe archive, final θ_c), 3 episodes each:
    script = [
        # 1 of 3 walked (the 2nd falls at 12 s, the 3rd is too slow), 2 of 3 survived
        _rollout(20.0, 1.5), _rollout(12.0, 1.5, fell=True), _rollout(20.0, 0.5),
        # 2 of 3 walked, 2 of 3 survived, the longest distance of the walkers
        _rollout(20.0, 1.2), _rollout(20.0, 1.1), _rollout(15.0, 1.6, fell=True),
        # 2 of 3 walked; the 3rd swings its arms in the wrong phase: survived but not walked.
        # 3 of 3 survived: wins over the second on survival, before distance
        _rollout(20.0, 1.1), _rollout(20.0, 1.0), _rollout(20.0, 1.6, contra=-0.4),
        # 0 walked, 0 survived, the longest distance
        _rollout(19.0, 3.0, fell=True), _rollout(19.0, 3.0, fell=True), _rollout(19.0, 3.0, fell=True),
    ]
    calls = []

    def fake(trainer, cands, resets):  # the choice's rollouts, candidate by candidate
        calls.extend(resets for _ in cands)
        return [script[c * len(resets):(c + 1) * len(resets)] for c in range(len(cands))]

    monkeypatch.setattr(selection, "_batched_walk_rollouts", fake)
    _, info = trainer.select_returned_policy()
    assert len(calls) == 4
    resets = [r for rs in calls for r in rs]
    assert resets[0:3] == resets[3:6] == resets[6:9] == resets[9:12] == info["reevaluation_reset_seeds"]
    assert min(resets) >= 1000  # never walk-check's (policy seed) or the evaluation's (0) start state
    assert info["method"] == "walk" and info["chosen"] == "probe_archive" and info["generation"] == 3
    assert [c["walk_fraction"] for c in info["candidates"]] == pytest.approx([1 / 3, 2 / 3, 2 / 3, 0.0])
    assert [c["survived_fraction"] for c in info["candidates"]] == pytest.approx([2 / 3, 2 / 3, 1.0, 0.0])
    assert info["candidates"][0]["distance_mean_m"] == pytest.approx((30 + 18 + 10) / 3)
    assert info["candidates"][-1]["source"] == "final_centre"


def _real_trainer(select):
    from armswing.agent.population import make_batch_walker
    from test_train import tiny_config

    config = tiny_config(network="linear")
    config["select"].update(method="walk", episodes=2, horizon_s=1.0, **select)
    config = validate_config(config)
    return Trainer(config, "normal", 0, make_batch_walker(config, "normal"))


def test_batched_walk_rollouts_match_walk_checks_one_robot_rollouts():
    """The choice's rollouts: every candidate × reset in one BatchWalker gives walk-check's one-robot
    rollouts (equal up to the batched actor's float rounding over 1 s), and pushes change them."""
    from armswing import gait
    from armswing.agent.selection import _batched_walk_rollouts

    def one_robot(trainer, cand, resets):
        policy = trainer.candidate_policy(cand["params"], cand["obs_mean"], cand["obs_var"])
        return [gait.rollout_policy(policy, trainer.mode, r, "flat", 0, trainer.config["env"], 1.0,
                                    contact_debounce_s=trainer.config["metrics"]["contact_debounce_s"])[0]
                for r in resets]

    trainer = _real_trainer({"push_max_impulse_ns": 0.0})
    centre = trainer.es_centre()
    cands = [candidate(centre + 0.05 * k, 1.0, k, 0, None, None) for k in (1, 2)]
    resets = [1001, 1002]
    batched = _batched_walk_rollouts(trainer.selection_run(), cands, resets)
    for cand, rolls in zip(cands, batched, strict=True):
        for one, many in zip(one_robot(trainer, cand, resets), rolls, strict=True):
            assert (one.seed, one.steps, one.fell) == (many.seed, many.steps, many.fell)
            assert many.distance_m == pytest.approx(one.distance_m, abs=1e-4)
    pushed = _real_trainer({"push_max_impulse_ns": 40.0, "push_interval_s": 0.05})
    kicked = _batched_walk_rollouts(pushed.selection_run(), cands, resets)
    assert any(abs(a.mean_abs_x_m - b.mean_abs_x_m) > 1e-3
               for ra, rb in zip(batched, kicked, strict=True) for a, b in zip(ra, rb, strict=True))


def test_min_arm_phase_corr_counts_only_episodes_in_the_modes_phase(monkeypatch):
    """select.min_arm_phase_corr (D-walk-27): the same rollouts, but walking now needs the weaker
    shoulder's phase correlation ≥ 0.5: the candidate whose arms follow their hips wins."""
    from armswing.agent import selection

    config = tiny({"method": "walk", "episodes": 2, "horizon_s": 20.0, "min_arm_phase_corr": 0.5})
    trainer = Trainer(config, "normal", 0, stub_factory)
    centre = trainer.es_centre()
    trainer.hall_of_fame = [candidate(centre + 1, 1.0, 1, 0, None, None)]
    trainer.probe_archive = []
    script = [  # hall of fame: fast, arms barely in phase (0.2); final θ_c: slower, arms in phase (0.7)
        _rollout(20.0, 1.6, contra=0.2), _rollout(20.0, 1.6, contra=0.2),
        _rollout(20.0, 1.1, contra=0.7), _rollout(20.0, 1.1, contra=0.7),
    ]
    calls = []

    def fake(trainer, cands, resets):
        calls.append(resets)
        return [script[c * len(resets):(c + 1) * len(resets)] for c in range(len(cands))]

    monkeypatch.setattr(selection, "_batched_walk_rollouts", fake)
    _, info = trainer.select_returned_policy()
    assert [c["walk_fraction"] for c in info["candidates"]] == [0.0, 1.0]
    assert info["chosen"] == "final_centre"
    assert [c["walk_check_fraction"] for c in info["candidates"]] == [1.0, 1.0]
    # a bar neither meets: walk-check's criterion ranks next, so the arms in the mode's phase at all win
    # over the fast one whose arms are out of phase, though it goes farther
    script[:] = [_rollout(20.0, 1.6, contra=-0.2), _rollout(20.0, 1.6, contra=-0.2),
                 _rollout(20.0, 1.1, contra=0.3), _rollout(20.0, 1.1, contra=0.3)]
    calls.clear()
    _, info = trainer.select_returned_policy()
    assert [c["walk_fraction"] for c in info["candidates"]] == [0.0, 0.0]
    assert [c["walk_check_fraction"] for c in info["candidates"]] == [0.0, 1.0]
    assert info["chosen"] == "final_centre" and info["reevaluation_walk_check_fraction"] == 1.0
    script[:] = [_rollout(20.0, 1.6, contra=0.2), _rollout(20.0, 1.6, contra=0.2),
                 _rollout(20.0, 1.1, contra=0.7), _rollout(20.0, 1.1, contra=0.7)]
    # off (paper.yaml's 0): both walk, and the longer distance wins
    config["select"]["min_arm_phase_corr"] = 0.0
    calls.clear()
    _, info = trainer.select_returned_policy()
    assert [c["walk_fraction"] for c in info["candidates"]] == [1.0, 1.0] and info["chosen"] == "hall_of_fame"
