"""`armswing ablation`: ES-SAC against its halves at one env-step budget (issue 4)."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from armswing.agent.run import run_training
from armswing.analysis.ablation import final_return, main, on_grid
from armswing.config import validate_config


def test_on_grid_is_a_step_function_of_env_steps():
    curves = pd.DataFrame({"algorithm": ["es"] * 3 + ["sac"] * 2, "seed": [0, 0, 0, 0, 0],
                           "env_steps": [10, 20, 30, 15, 40], "pop_return_max": [1.0, 2.0, 3.0, 5.0, 6.0]})
    got = on_grid(curves, "pop_return_max", np.array([5, 10, 25, 40]))
    np.testing.assert_array_equal(got["es"], [[np.nan, 1.0, 2.0, 3.0]])
    np.testing.assert_array_equal(got["sac"], [[np.nan, np.nan, 5.0, 6.0]])


def test_final_return_averages_the_last_tenth():
    run = pd.DataFrame({"pop_return_max": np.arange(20, dtype=float)})
    assert final_return(run) == 18.5  # the last 2 of 20 generations
    assert final_return(run.iloc[:3]) == 2.0  # at least one generation


def test_cli_on_two_tiny_runs(tmp_path):
    config = validate_config({
        "agent": {"hidden_size": 8, "lstm_hidden_size": 8, "batch_size": 16, "warm_start_steps": 32},
        "es": {"population_size": 4, "train_epochs": 1},
        "train": {"generations": 50, "max_episode_steps": 10, "walk_probe_every": 0},
        "ablation": {"algorithms": ["es_sac", "es"], "seeds": [0], "env_steps": 120},
        "walk_check": {"flat_horizon_s": 0.5},
    })
    for alg in ("es_sac", "es"):
        cfg = validate_config({**config, "agent": {**config["agent"], "algorithm": alg},
                               "train": {**config["train"], "max_env_steps": 120}})
        run_training(cfg, "normal", 0, tmp_path / "runs" / alg / "seed0", tmp_path / f"ck_{alg}", progress=False)
    cfg_path = tmp_path / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(config))
    assert main(["--config", str(cfg_path), "--runs-dir", str(tmp_path / "runs"), "--out-dir", str(tmp_path / "out")]) == 0
    table = pd.read_csv(tmp_path / "out" / "ablation.csv")
    assert list(table.algorithm) == ["es_sac", "es"] and (table.env_steps >= 120).all()
    assert (table.flat_steps >= 1).all() and not table.flat_walks.any()  # untrained: measured, not claimed
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["env_step_budget"] == 120 and set(summary["algorithms"]) == {"es_sac", "es"}
    assert (tmp_path / "out" / "ablation_curves.png").stat().st_size > 10_000
    assert summary["missing_runs"] == []
    # a run not trained yet: an error naming it, unless --skip-missing, which lists it and goes on
    config["ablation"]["algorithms"] = ["es_sac", "es", "sac"]
    cfg_path.write_text(yaml.safe_dump(config))
    args = ["--config", str(cfg_path), "--runs-dir", str(tmp_path / "runs"), "--out-dir", str(tmp_path / "out2")]
    with pytest.raises(FileNotFoundError, match=r"sac/seed0.*--skip-missing"):
        main(args)
    assert not (tmp_path / "out2").exists()
    assert main([*args, "--skip-missing"]) == 0
    summary = json.loads((tmp_path / "out2" / "summary.json").read_text())
    assert summary["missing_runs"] == [{"algorithm": "sac", "seed": 0}]
    assert set(summary["algorithms"]) == {"es_sac", "es"}


def test_ablation_runs_switch_the_late_episode_schedule_off():
    """The default's late 20 s episodes (D-walk-21) would reach only plain SAC (its generations are
    short), so every ablation run keeps the base cap: its settings are those of the schedule off."""
    from armswing.config import checkpoint_settings, validate_config, with_run_overrides

    default = validate_config({})
    assert default["train"]["late_episode_steps"] == 800
    off = validate_config({"train": {"late_episode_steps": 0, "late_episode_from_generation": 0}})
    run = with_run_overrides(default, algorithm="sac", max_env_steps=10, generations=5, late_episodes=False)
    assert run["train"]["late_episode_steps"] == 0
    assert checkpoint_settings(run, "normal") == checkpoint_settings(
        with_run_overrides(off, algorithm="sac", max_env_steps=10, generations=5), "normal")
    assert default["train"]["late_episode_steps"] == 800  # the config itself is not changed
