"""`train.walk_restarts` (DEVIATIONS D-walk-23): a run whose walk probe never passed trains afresh."""

import json

import numpy as np
import pandas as pd
import pytest

from agent_stub_env import stub_factory, stub_levers_off
from armswing.agent import run as trainer_mod
from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.run import attempt_dir, attempt_rank, attempt_seed, run_training, walk_restarts
from armswing.agent.trainer import CURVE_COLUMNS, Trainer
from armswing.config import checkpoint_settings, training_settings, validate_config


def config(restarts, generations=4, **train):
    return validate_config(stub_levers_off({
        "agent": {"network": "mlp", "hidden_size": 8, "lstm_hidden_size": 8, "sequence_length": 4, "burn_in": 2,
                  "batch_size": 16, "warm_start_steps": 32, "replay_size": 5000},
        "es": {"population_size": 4, "train_epochs": 2},
        "train": {"generations": generations, "max_episode_steps": 20, "checkpoint_every": 1,
                  "late_episode_steps": 0, "late_episode_from_generation": 0, "walk_probe_every": 2,
                  "walk_restarts": restarts, **train},
        # the stub env's actor cannot drive walk-check's MuJoCo rollouts (select.method walk)
        "select": {"method": "training_return"},
    }))


def probe_passing_for(seeds, generations=(3,)):
    """A stand-in for Trainer.walk_probe (a MuJoCo rollout the stub actor cannot drive): it passes for
    a trainer whose seed is in ``seeds`` at the given generations, and fails everywhere else."""

    def walk_probe(self, params, obs_mean, obs_var):
        g = self.next_generation
        walks = self.seed in seeds and g in generations
        return {"probe_vy_mps": 1.5 if walks else 0.1, "probe_distance_m": 30.0 if walks else 1.0,
                "probe_walks": float(walks)}

    return walk_probe


def train(tmp_path, cfg, seed=3, name="run"):
    curve = run_training(cfg, "normal", seed, tmp_path / name, tmp_path / f"ck_{name}", progress=False,
                         env_factory=stub_factory)
    return curve, json.loads((tmp_path / name / "provenance.json").read_text())


def test_attempt_seeds_and_folders(tmp_path):
    assert trainer_mod.ATTEMPT_SEED_STRIDE == 1000
    assert [attempt_seed(4, k) for k in range(3)] == [4, 1004, 2004]
    assert attempt_dir(tmp_path, 0) == tmp_path and attempt_dir(tmp_path, 2) == tmp_path / "attempt2"


def test_a_run_that_never_walks_trains_every_attempt_and_returns_the_best_ranked(tmp_path, monkeypatch):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=()))
    curve, prov = train(tmp_path, config(2))
    assert [a["seed"] for a in prov["attempts"]] == [3, 1003, 2003]
    assert [a["probe_passes"] for a in prov["attempts"]] == [0, 0, 0]
    assert prov["time_to_walk"] is None
    for k in range(3):  # each attempt's checkpoint holds its own seed and all generations
        state = load_checkpoint(attempt_dir(tmp_path / "ck_run", k))
        assert state["seed"] == attempt_seed(3, k) and state["next_generation"] == 4
    # none walked: the attempt whose returned policy survives most (then the longest distance, then the earliest)
    best = min(prov["attempts"], key=attempt_rank)
    assert prov["returned_policy"]["attempt"] == best["attempt"]
    assert prov["returned_policy"]["training_seed"] == attempt_seed(3, best["attempt"])
    assert list(curve.columns) == list(CURVE_COLUMNS) and len(curve) == 4
    assert prov["wall_s_all_attempts"] == pytest.approx(sum(a["wall_s"] for a in prov["attempts"]))


def test_the_first_attempt_whose_probe_passes_is_returned_and_stops_the_restarts(tmp_path, monkeypatch):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=(1003,)))
    curve, prov = train(tmp_path, config(2))
    assert [a["seed"] for a in prov["attempts"]] == [3, 1003]  # attempt 2 is never trained
    assert not attempt_dir(tmp_path / "ck_run", 2).exists()
    assert prov["returned_policy"]["attempt"] == 1 and prov["returned_policy"]["training_seed"] == 1003
    ttw = prov["time_to_walk"]
    assert ttw["attempt"] == 1 and ttw["generation"] == 3
    # the time-to-walk counts the whole of attempt 0 and attempt 1 up to its first pass
    assert ttw["wall_s"] == pytest.approx(prov["attempts"][0]["wall_s"] + ttw["attempt_wall_s"])
    assert list(curve["probe_walks"].fillna(0)) == [0, 0, 0, 1]  # attempt 1's curve


def test_attempt_zero_is_the_run_without_restarts(tmp_path, monkeypatch):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=(3,)))
    with_restarts, prov = train(tmp_path, config(2), name="with")
    without, prov0 = train(tmp_path, config(0), name="without")
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(with_restarts[cols], without[cols])
    assert len(prov["attempts"]) == 1 and "attempts" not in prov0
    # the key does not change the checkpoint's key (only which attempts are trained)
    assert checkpoint_settings(config(2), "normal") == checkpoint_settings(config(0), "normal")
    assert training_settings(config(2), "normal")["train"]["walk_restarts"] == 2


def test_resuming_a_finished_restarted_run_gives_the_same_outputs(tmp_path, monkeypatch):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=(1003,)))
    first, prov = train(tmp_path, config(1))
    calls = []
    monkeypatch.setattr(Trainer, "run_generation", lambda self: calls.append(self.seed))
    again, prov2 = train(tmp_path, config(1))
    assert calls == []  # both attempts resumed at their last generation
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(first[cols], again[cols])
    assert prov2["returned_policy"]["attempt"] == 1 and prov2["time_to_walk"] == prov["time_to_walk"]


def test_restarts_are_off_under_an_env_step_budget_and_need_the_probe():
    assert walk_restarts(config(2, max_env_steps=100)) == 0  # the ablation's budget binds the run
    assert walk_restarts(config(2)) == 2
    with pytest.raises(ValueError, match=r"train\.walk_restarts.*train\.walk_probe_every"):
        walk_restarts(config(2, walk_probe_every=0))
    assert walk_restarts(config(0, walk_probe_every=0)) == 0
    cfg = config(1)
    cfg["seeds"] = [0, 1000]
    with pytest.raises(ValueError, match="seeds must be below 1000"):
        walk_restarts(cfg)


def test_a_negative_restart_count_names_the_field():
    from armswing.config import ConfigError

    with pytest.raises(ConfigError, match="walk_restarts"):
        config(-1)


def test_the_trial_of_a_tuning_study_never_restarts():
    from armswing.agent.tune import trial_config

    cfg = validate_config({"train": {"walk_restarts": 2}})
    assert trial_config(cfg, {"batch_size": 64, "actor_lr": 1e-4, "critic_lr": 1e-4})["train"]["walk_restarts"] == 0


def test_an_attempt_that_has_not_walked_by_the_abort_generation_ends_there(tmp_path, monkeypatch):
    """`train.walk_abort_generation` (D-walk-30): attempt 0 ends at G without a probe pass; the last
    attempt trains the whole schedule; a resumed checkpoint at G does not train on."""
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=()))
    cfg = config(1, generations=6, walk_abort_generation=2)
    _, prov = train(tmp_path, cfg)
    assert [a["generations"] for a in prov["attempts"]] == [2, 6]
    assert load_checkpoint(attempt_dir(tmp_path / "ck_run", 0))["next_generation"] == 2
    assert trainer_mod.walk_abort_generation(cfg, 0, 1) == 2 and trainer_mod.walk_abort_generation(cfg, 1, 1) is None
    # rerun over the finished checkpoints: attempt 0 is not trained past G
    _, again = train(tmp_path, cfg)
    assert [a["generations"] for a in again["attempts"]] == [2, 6]
    # keying: a rerun trigger when on, never a checkpoint's key; at 0 neither (LEVER_DEFAULTS)
    assert checkpoint_settings(cfg, "normal") == checkpoint_settings(config(1, generations=6), "normal")
    assert training_settings(cfg, "normal")["train"]["walk_abort_generation"] == 2
    assert "walk_abort_generation" not in training_settings(config(1, generations=6), "normal")["train"]


def test_an_attempt_that_walked_before_the_abort_generation_is_the_attempt_without_it(tmp_path, monkeypatch):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=(3,), generations=(1,)))
    with_abort, prov = train(tmp_path, config(1, generations=6, walk_abort_generation=2), name="with")
    without, _ = train(tmp_path, config(1, generations=6), name="without")
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(with_abort[cols], without[cols])
    assert [a["generations"] for a in prov["attempts"]] == [6]


def test_early_return_is_the_mean_best_return_of_the_ten_generations_before():
    curve = [{"generation": g, "pop_return_max": float(g)} for g in range(12)]
    assert trainer_mod.early_return(curve, 12) == pytest.approx(np.mean(range(2, 12)))  # 6.5
    assert trainer_mod.early_return(curve, 10) == pytest.approx(4.5)
    assert trainer_mod.early_return(curve, 9) is None  # fewer than 10 generations before it


def test_an_attempt_whose_best_return_is_low_at_the_return_abort_generation_ends_there(tmp_path, monkeypatch):
    """`train.return_abort` (D-walk-31): below min_return at G without a probe pass, attempt 0 ends at G;
    the last attempt trains the whole schedule; a rerun over the checkpoints trains nothing more."""
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=()))
    low = config(1, generations=12, return_abort={"generation": 10, "min_return": 1e9})
    _, prov = train(tmp_path, low)
    assert [a["generations"] for a in prov["attempts"]] == [10, 12]
    assert trainer_mod.return_abort(low, 0, 1) == (10, 1e9) and trainer_mod.return_abort(low, 1, 1) is None
    _, again = train(tmp_path, low)
    assert [a["generations"] for a in again["attempts"]] == [10, 12]
    # keying: a rerun trigger when on, never a checkpoint's key; at its default neither (LEVER_DEFAULTS)
    plain = config(1, generations=12)
    assert checkpoint_settings(low, "normal") == checkpoint_settings(plain, "normal")
    assert training_settings(low, "normal")["train"]["return_abort"] == {"generation": 10, "min_return": 1e9}
    assert "return_abort" not in training_settings(plain, "normal")["train"]


@pytest.mark.parametrize("walks", [False, True])
def test_an_attempt_that_walked_or_whose_return_is_high_is_the_attempt_without_the_return_abort(tmp_path, monkeypatch,
                                                                                                walks):
    monkeypatch.setattr(Trainer, "walk_probe", probe_passing_for(seeds=(3,) if walks else (), generations=(1,)))
    rule = {"generation": 10, "min_return": 1e9 if walks else -1e9}  # walked: the rule never fires
    with_rule, prov = train(tmp_path, config(1, generations=12, return_abort=rule), name="with")
    without, prov_without = train(tmp_path, config(1, generations=12), name="without")
    cols = [c for c in CURVE_COLUMNS if c != "wall_s"]
    pd.testing.assert_frame_equal(with_rule[cols], without[cols])
    assert [a["generations"] for a in prov["attempts"]] == [a["generations"] for a in prov_without["attempts"]]


def test_a_return_abort_with_an_unknown_field_is_named():
    from armswing.config import ConfigError

    with pytest.raises(ConfigError, match="return_abort"):
        config(1, return_abort={"generation": 10, "min_retrun": 3.0})


def test_attempt_rank_by_hand():
    """Walks (with the arm bar), then walk-check's criterion alone, then survival, then distance; an old
    record without the walk-check fraction counts its walk fraction for it."""
    def rec(k, walk, check, survived, dist):
        info = {"reevaluation_walk_fraction": walk, "reevaluation_survived_fraction": survived,
                "reevaluation_distance_mean_m": dist}
        if check is not None:
            info["reevaluation_walk_check_fraction"] = check
        return {"attempt": k, "returned_policy": info}

    attempts = [rec(0, 0.0, 0.0, 1.0, 40.0), rec(1, 0.0, 0.5, 0.5, 20.0), rec(2, 0.0, 0.5, 0.75, 10.0)]
    assert [a["attempt"] for a in sorted(attempts, key=attempt_rank)] == [2, 1, 0]
    assert min([rec(0, 0.25, None, 0.5, 1.0), rec(1, 0.0, 0.5, 1.0, 50.0)], key=attempt_rank)["attempt"] == 0


def test_a_return_abort_generation_below_its_window_is_refused_before_any_work(tmp_path):
    with pytest.raises(ValueError, match=r"train\.return_abort\.generation \(5\).*allowed 0 \(off\) or at least 10"):
        train(tmp_path, config(1, return_abort={"generation": 5, "min_return": 300.0}))
    assert not (tmp_path / "run").exists() and not (tmp_path / "ck_run").exists()


@pytest.mark.parametrize("bar, walks", [(0.0, True), (0.5, False), (0.3, True)])
def test_the_walk_probe_counts_a_walk_only_at_its_modes_phase_bar(monkeypatch, bar, walks):
    """`train.walk_probe_min_arm_phase_corr` (pilot P10): the probe's rollout walks by walk-check's criterion
    with the weaker shoulder at corr 0.3; it counts only where this mode's bar is ≤ 0.3."""
    from armswing import gait
    from armswing.gait import Rollout

    rollout = Rollout(mode="normal", seed=0, terrain="flat", steps=800, duration_s=20.0, fell=False,
                      termination_reason="", distance_m=24.0, mean_vy_mps=1.2, mean_abs_x_m=0.1,
                      step_frequency_hz=1.8, alternation=1.0, arm_phase_corr_right=0.3, arm_phase_corr_left=0.9,
                      shoulder_range_rad=0.5)
    monkeypatch.setattr(gait, "rollout_policy", lambda *a, **kw: (rollout, None))
    cfg = config(0, walk_probe_min_arm_phase_corr={"normal": bar, "anti_normal": 0.9})
    trainer = Trainer(cfg, "normal", 3, stub_factory)
    assert trainer.walk_probe(trainer.es_centre(), None, None)["probe_walks"] == float(walks)


def test_the_probe_phase_bar_keys_only_its_own_mode_and_off_keys_nothing():
    on = config(0, walk_probe_min_arm_phase_corr={"normal": 0.5, "anti_normal": 0.0})
    off = config(0)
    assert off["train"]["walk_probe_min_arm_phase_corr"] == {"normal": 0.0, "anti_normal": 0.0}  # LEVER_DEFAULTS
    assert validate_config({})["train"]["walk_probe_min_arm_phase_corr"] == {"normal": 0.5, "anti_normal": 0.0}  # D-walk-32
    for mode in ("anti_normal", "fixed"):  # a bar of 0 (or no shoulders) leaves the run's key as it was
        assert checkpoint_settings(on, mode) == checkpoint_settings(off, mode)
        assert "walk_probe_min_arm_phase_corr" not in training_settings(on, mode)["train"]
    # normal: one number in its settings, and a checkpoint of the other bar is not resumed (its probe
    # readings and restarts differ)
    assert training_settings(on, "normal")["train"]["walk_probe_min_arm_phase_corr"] == 0.5
    assert checkpoint_settings(on, "normal") != checkpoint_settings(off, "normal")


def test_a_probe_phase_bar_out_of_range_is_named():
    from armswing.config import ConfigError

    with pytest.raises(ConfigError, match="walk_probe_min_arm_phase_corr"):
        config(0, walk_probe_min_arm_phase_corr={"normal": 1.5, "anti_normal": 0.0})
    with pytest.raises(ConfigError, match="walk_probe_min_arm_phase_corr"):
        config(0, walk_probe_min_arm_phase_corr={"fixed": 0.5})
