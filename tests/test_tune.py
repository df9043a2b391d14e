"""Tests of the Bayesian-optimisation study (armswing.agent.tune) with a cheap synthetic objective."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from armswing.agent import tune

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def base_config() -> dict:
    from armswing.config import load_config

    config = load_config(REPO / "config.yaml")  # with workflow/analysis.yaml's defaults (tune)
    config["tune"].update(n_trials=3, n_startup_trials=2, sampler_seed=0)
    return config


def synthetic(params: dict, trial_dir: Path) -> float:
    """A smooth bowl with its top at Table 4's values (batch 256, actor 1e-4, critic 5e-4)."""
    return -(
        (math.log10(params["actor_lr"]) + 4.0) ** 2
        + (math.log10(params["critic_lr"]) - math.log10(5e-4)) ** 2
        + (math.log2(params["batch_size"]) - 8.0) ** 2 / 10.0
    )


class Counting:
    def __init__(self, fn=synthetic):
        self.fn, self.calls = fn, []

    def __call__(self, params, trial_dir):
        self.calls.append(dict(params))
        return self.fn(params, trial_dir)


def quiet(_line: str) -> None:
    pass


@pytest.fixture(scope="module")
def straight_run(base_config, tmp_path_factory):
    """An uninterrupted 3-trial study (2 random + 1 GP)."""
    out = tmp_path_factory.mktemp("straight")
    table = tune.run_study(base_config, out, objective=synthetic, log=quiet)
    return out, table


PARAM_COLS = ["batch_size", "actor_lr", "critic_lr"]


# ----------------------------------------------------------------------------- pure functions


def test_objective_is_mean_over_last_half_of_generations():
    five = pd.DataFrame({"generation": [0, 1, 2, 3, 4], "pop_return_mean": [1.0, 2.0, 3.0, 4.0, 5.0]})
    assert tune.objective_from_curve(five) == pytest.approx(4.0)  # mean(3, 4, 5): last ceil(5/2)=3
    four = pd.DataFrame({"generation": [3, 2, 1, 0], "pop_return_mean": [10.0, 6.0, -1.0, -7.0]})
    assert tune.objective_from_curve(four) == pytest.approx(8.0)  # generations 2, 3 -> mean(6, 10)
    one = pd.DataFrame({"generation": [0], "pop_return_mean": [-2.5]})
    assert tune.objective_from_curve(one) == pytest.approx(-2.5)
    with pytest.raises(ValueError, match="pop_return_mean"):
        tune.objective_from_curve(pd.DataFrame({"generation": [0], "sac_return": [1.0]}))
    with pytest.raises(ValueError, match="at least one"):
        tune.objective_from_curve(pd.DataFrame({"pop_return_mean": []}))


def test_trial_config_overrides_agent_and_generations(base_config):
    config = copy.deepcopy(base_config)
    config["tune"]["generations"] = 7
    out = tune.trial_config(config, {"batch_size": 100, "actor_lr": 2e-4, "critic_lr": 3e-3})
    assert out["agent"]["batch_size"] == 100 and isinstance(out["agent"]["batch_size"], int)
    assert out["agent"]["actor_lr"] == 2e-4 and out["agent"]["critic_lr"] == 3e-3
    assert out["train"]["generations"] == 7
    assert config["agent"]["batch_size"] == 256  # the input is not modified
    assert out["agent"]["polyak_tau"] == config["agent"]["polyak_tau"]


def test_training_seed_defaults_to_first_seed(base_config):
    config = copy.deepcopy(base_config)
    config["seeds"] = [3, 4]
    assert tune.training_seed(config) == 3
    config["tune"]["train_seed"] = 11
    assert tune.training_seed(config) == 11


def test_search_space_is_log_scaled_and_contains_table4(base_config):
    space = tune.search_space(base_config["tune"])
    assert list(space) == ["batch_size", "actor_lr", "critic_lr"]
    assert (space["batch_size"].low, space["batch_size"].high, space["batch_size"].log) == (64, 512, True)
    assert (space["actor_lr"].low, space["actor_lr"].high, space["actor_lr"].log) == (1e-5, 1e-3, True)
    assert (space["critic_lr"].low, space["critic_lr"].high) == (5e-5, 5e-3)


@pytest.mark.parametrize(
    ("key", "bounds", "match"),
    [
        ("batch_size", [300, 512], "tune.batch_size.*256"),  # excludes Table 4's 256
        ("actor_lr", [2e-4, 1e-3], "tune.actor_lr.*0.0001"),  # excludes 1e-4
        ("critic_lr", [1e-5, 1e-4], "tune.critic_lr.*0.0005"),  # excludes 5e-4
        ("critic_lr", [5e-3, 5e-5], "tune.critic_lr.*low < high"),
        ("actor_lr", [0.0, 1e-3], "tune.actor_lr.*low < high"),
        ("batch_size", [64], "tune.batch_size.*pair"),
        ("batch_size", [64.5, 512], "tune.batch_size.*integers"),
        ("actor_lr", ["a", 1e-3], "tune.actor_lr.*numbers"),
    ],
)
def test_bad_bounds_are_rejected_naming_the_key(base_config, tmp_path, key, bounds, match):
    config = copy.deepcopy(base_config)
    config["tune"][key] = bounds
    with pytest.raises(ValueError, match=match):
        tune.run_study(config, tmp_path / "study", objective=synthetic, log=quiet)
    assert not (tmp_path / "study").exists()  # validated before anything is written


# ----------------------------------------------------------------------------- study


def test_tiny_study_writes_every_output(straight_run, base_config):
    out, table = straight_run
    assert list(table["trial"]) == [0, 1, 2]
    assert list(table["state"]) == ["COMPLETE"] * 3
    assert list(table["proposal"]) == ["random", "random", "gp"]  # n_startup_trials = 2, then the GP
    for _, row in table.iterrows():
        assert 64 <= row["batch_size"] <= 512
        assert 1e-5 <= row["actor_lr"] <= 1e-3 and 5e-5 <= row["critic_lr"] <= 5e-3
        assert row["objective"] == pytest.approx(synthetic(row, out))
        assert (out / "trials" / f"trial_{row['trial']}").is_dir()
    assert list(table["best_so_far"]) == pytest.approx(list(np.maximum.accumulate(table["objective"])))
    assert (table["wall_s"] >= 0).all()

    stored = pd.read_parquet(out / "trials.parquet")
    assert list(stored.columns) == [f.name for f in tune.TRIALS_SCHEMA]
    assert stored["objective"].tolist() == pytest.approx(table["objective"].tolist())

    best = table.loc[table["objective"].idxmax()]
    text = (out / "best.yaml").read_text()
    assert text.startswith("# armswing tune")
    assert f"= trial {best['trial']}" in text
    assert "last 10 of 20 generations" in text  # tune.generations = 20 -> last ceil(20/2)
    merged = yaml.safe_load(text)
    assert merged == {
        "agent": {
            "batch_size": int(best["batch_size"]),
            "actor_lr": pytest.approx(best["actor_lr"]),
            "critic_lr": pytest.approx(best["critic_lr"]),
        }
    }
    assert isinstance(merged["agent"]["batch_size"], int)
    assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "study.db").is_file()
    assert not list(out.glob(".*.tmp*"))  # atomic writes leave no temporary files


def test_same_seed_proposes_same_trials_other_seed_differs(straight_run, base_config, tmp_path):
    _, first = straight_run
    again = tune.run_study(base_config, tmp_path / "again", objective=synthetic, log=quiet)
    pd.testing.assert_frame_equal(again[PARAM_COLS], first[PARAM_COLS])
    other = copy.deepcopy(base_config)
    other["tune"].update(sampler_seed=1, n_trials=1)
    third = tune.run_study(other, tmp_path / "other", objective=synthetic, log=quiet)
    assert third.loc[0, "actor_lr"] != first.loc[0, "actor_lr"]


def test_resume_runs_only_the_missing_trial_and_matches_straight_run(straight_run, base_config, tmp_path):
    _, straight = straight_run
    out = tmp_path / "resumed"
    first = Counting()
    tune.run_study(base_config, out, objective=first, n_trials=2, log=quiet)
    assert len(first.calls) == 2
    second = Counting()
    table = tune.run_study(base_config, out, objective=second, n_trials=3, log=quiet)
    assert len(second.calls) == 1
    assert list(table["state"]) == ["COMPLETE"] * 3
    # per-trial sampler seeds: the resumed study proposes what the uninterrupted one did
    pd.testing.assert_frame_equal(table[PARAM_COLS], straight[PARAM_COLS])
    third = Counting()
    tune.run_study(base_config, out, objective=third, n_trials=3, log=quiet)
    assert third.calls == []  # budget already met


def test_failed_and_interrupted_trials_are_retried_with_same_params(base_config, tmp_path):
    import optuna

    config = copy.deepcopy(base_config)
    config["tune"].update(n_trials=2, n_startup_trials=2)
    out = tmp_path / "study"

    def boom(params, trial_dir):
        raise RuntimeError("training crashed")

    with pytest.raises(RuntimeError, match="training crashed"):
        tune.run_study(config, out, objective=boom, log=quiet)
    crashed = pd.read_parquet(out / "trials.parquet")
    assert list(crashed["state"]) == ["FAIL"]

    # simulate a process killed mid-trial: a RUNNING trial left in the storage
    study = optuna.load_study(study_name=tune.STUDY_NAME, storage=f"sqlite:///{out / 'study.db'}")
    study.sampler = tune.make_sampler(0, 1, 2)
    stale = study.ask(tune.search_space(config["tune"]))

    lines = []
    calls = Counting()
    table = tune.run_study(config, out, objective=calls, log=lines.append)
    assert list(table["state"]) == ["FAIL", "FAIL", "COMPLETE", "COMPLETE"]
    assert table["retry_of"].isna().tolist() == [True, True, False, False]
    assert table["retry_of"].tolist()[2:] == [0, 1]
    assert list(table["proposal"])[2:] == ["retry", "retry"]
    for retry, original in ((2, 0), (3, 1)):
        assert table.loc[retry, PARAM_COLS].tolist() == table.loc[original, PARAM_COLS].tolist()
    assert calls.calls[1]["actor_lr"] == stale.params["actor_lr"]
    assert (out / "trials" / "trial_0").is_dir() and (out / "trials" / "trial_1").is_dir()
    assert not (out / "trials" / "trial_2").exists()  # a retry reuses its original trial's directory
    assert sum("evaluated again" in line for line in lines) == 2


def test_non_finite_objective_counts_as_diverged(base_config, tmp_path):
    config = copy.deepcopy(base_config)
    config["tune"].update(n_trials=2, n_startup_trials=2)
    values = iter([float("nan"), -1.5])
    table = tune.run_study(config, tmp_path / "s", objective=lambda p, d: next(values), log=quiet)
    assert list(table["state"]) == ["DIVERGED", "COMPLETE"]
    assert pd.isna(table.loc[0, "objective"]) and table.loc[1, "objective"] == -1.5
    assert "= -1.5" in (tmp_path / "s" / "best.yaml").read_text()


def test_resume_with_a_different_config_starts_afresh(base_config, tmp_path):
    config = copy.deepcopy(base_config)
    config["tune"].update(n_trials=1)
    out = tmp_path / "s"
    tune.run_study(config, out, objective=synthetic, log=quiet)
    config["tune"]["n_trials"] = 2  # the budget may change ...
    config["stats"]["alpha"] = 0.01  # ... and sections the trials do not depend on
    grown = Counting()
    assert len(tune.run_study(config, out, objective=grown, log=quiet)) == 2
    assert len(grown.calls) == 1
    config["agent"]["gamma"] = 0.95  # ... anything else starts a new study; the old one is kept
    lines, fresh = [], Counting()
    table = tune.run_study(config, out, objective=fresh, log=lines.append)
    assert len(fresh.calls) == 2 and list(table["trial"]) == [0, 1]
    (stale,) = out.glob("stale-*")
    assert (stale / "study.db").is_file() and (stale / "trials" / "trial_1").is_dir()
    assert any("another config" in line for line in lines)


def test_main_cli_with_injected_objective(base_config, tmp_path, monkeypatch, capsys):
    config_path = tmp_path / "config.yaml"
    config_path.write_text(yaml.safe_dump(base_config))
    monkeypatch.setattr(tune, "make_training_objective", lambda config: synthetic)
    log = tmp_path / "logs" / "tune.log"
    rc = tune.main(
        [
            "--config",
            str(config_path),
            "--out-dir",
            str(tmp_path / "out"),
            "--n-trials",
            "1",
            "--log",
            str(log),
        ]
    )
    assert rc == 0
    assert capsys.readouterr().out.strip().endswith("best.yaml")
    assert "tune: trial 1/1 (#0, random)" in log.read_text()
    assert len(pd.read_parquet(tmp_path / "out" / "trials.parquet")) == 1
