"""A real (tiny) study: two trials, each a short ES–SAC training through armswing.agent.trainer."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml

from armswing.agent import tune

pytest.importorskip("armswing.agent.trainer")

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def tiny_config() -> dict:
    from armswing.config import load_config, validate_config

    config = load_config(REPO / "config.yaml")  # with workflow/analysis.yaml's defaults (tune)
    config["agent"].update(
        network="mlp", hidden_size=16, lstm_hidden_size=16, replay_size=2000, warm_start_steps=64
    )
    config["es"].update(population_size=4, train_epochs=1)
    config["train"].update(generations=50, max_episode_steps=20, checkpoint_every=1)
    # 3 generations: here the first SAC update follows generation 1 (the replay must hold a batch)
    # and changes generation 2's population; with fewer, the objective would not depend on λ
    config["tune"].update(n_trials=2, n_startup_trials=2, sampler_seed=0, generations=3)
    return validate_config(config)


@pytest.mark.slow
def test_real_two_trial_study(tiny_config, tmp_path):
    out = tmp_path / "tune"
    table = tune.run_study(tiny_config, out, log=lambda line: None)
    assert list(table["state"]) == ["COMPLETE", "COMPLETE"]
    assert list(table["proposal"]) == ["random", "random"]
    for _, row in table.iterrows():
        trial_dir = out / "trials" / f"trial_{row['trial']}"
        curve = pd.read_parquet(trial_dir / "learning_curve.parquet")
        assert list(curve["generation"]) == [0, 1, 2]  # tune.generations overrides train.generations
        # the objective is the mean population return over the last ceil(3/2) = 2 generations
        assert row["objective"] == pytest.approx(float(curve["pop_return_mean"].iloc[1:].mean()))
        assert (trial_dir / "policy.pt").is_file()
    best = yaml.safe_load((out / "best.yaml").read_text())["agent"]
    top = table.loc[table["objective"].idxmax()]
    assert best["batch_size"] == top["batch_size"]
    assert best["actor_lr"] == pytest.approx(top["actor_lr"])
    assert (out / "convergence.png").is_file()
