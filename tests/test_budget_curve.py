"""bench/perf/budget_curve.py and bench/diag/attempt_returns.py on a tiny real run's checkpoint."""

import importlib.util
from pathlib import Path

import pytest

from armswing.agent.checkpoint import load_checkpoint
from armswing.agent.run import early_return, run_training
from tiny_config import tiny_config

REPO = Path(__file__).resolve().parents[1]


def _load(rel: str):
    spec = importlib.util.spec_from_file_location(Path(rel).stem, REPO / rel)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("budget")
    config = tiny_config({"checkpoint_every": 2, "walk_restarts": 0}, generations=4, max_episode_steps=10)
    config["stability"]["flat_start_states"] = 2
    config["terrain_seeds"] = [0]
    run_training(config, "normal", 0, root / "train" / "normal" / "seed0",
                 root / "checkpoints" / "normal" / "seed0" / "key", progress=False)
    return config, root


def test_budget_curve_rolls_out_every_kth_snapshot_and_names_walk_checks_clauses(tiny_run):
    config, root = tiny_run
    state = load_checkpoint(root / "checkpoints" / "normal" / "seed0" / "key")
    assert [h["generation"] for h in state["centre_history"]] == [1, 3]  # a snapshot per checkpoint
    budget = _load("bench/perf/budget_curve.py")
    lines = []
    df = budget.snapshot_rows(config, "normal", 0, state, every=2, rms=[0.01], log=lines.append)
    assert list(df["generation"]) == [3]  # every 2nd snapshot, and always the last
    row = df.iloc[0]
    assert row["flat_60s_starts"] == 2 and 0 <= row["flat_60s_walked"] <= 2
    assert 0 <= row["covers_10mm"] <= 1  # one terrain seed
    assert not row["walk_check_pass"] and row["walk_check_fell"]  # 4 generations do not walk
    assert {"walk_check_arm_phase_r", "walk_check_arm_phase_l", "walk_check_alternation"} <= set(df.columns)
    assert lines[0].startswith("generation    4 |") and "arms" in lines[0]


def test_attempt_returns_reads_each_attempts_early_best_return(tiny_run, capsys):
    _, root = tiny_run
    diag = _load("bench/diag/attempt_returns.py")
    assert diag.main(["--checkpoints", str(root / "checkpoints"), "--at", "2", "4"]) == 0
    out = capsys.readouterr().out
    curve = load_checkpoint(root / "checkpoints" / "normal" / "seed0" / "key")["curve"]
    assert early_return(curve, 4) is None  # fewer than 10 generations: the rule cannot fire yet
    assert "normal/seed0/key" in out and "best_return_before_4" in out


def test_budget_tradeoff_schedule_estimate_is_minutes_to_l_plus_late_generations():
    """--schedule G:L: the curve's minutes before generation L + (G − L) × its median late s/gen."""
    import pandas as pd

    tradeoff = _load("bench/perf/budget_tradeoff.py")
    # generations 0–5 take 1, 1, 1, 2 s, then 4 and 6 s from the curve's own late switch at 4
    curve = pd.DataFrame({"generation": range(6), "wall_s": [1.0, 2.0, 3.0, 5.0, 9.0, 15.0]})
    # 10 generations, late from 3: (1 + 1 + 1) + 7 × median(4, 6) = 3 + 35 = 38 s
    assert tradeoff.schedule_minutes(curve, 10, 3, 4) == pytest.approx(38.0 / 60.0)
    assert tradeoff.schedule_minutes(curve.iloc[:4], 10, 3, 4) != tradeoff.schedule_minutes(curve.iloc[:4], 10, 3, 4)  # NaN
