"""Evaluation rollouts on the real environment with a stand-in policy and with a saved policy.pt."""

import numpy as np
import pandas as pd
import pytest

from armswing.analysis import evaluate, metrics
from armswing.analysis.schema import read_parquet
from armswing.config import load_config


@pytest.fixture
def config():
    cfg = load_config("config.yaml")
    cfg["evaluate"]["horizon_s"] = 1.0            # 40 control steps
    return cfg


class ZeroPolicy:
    def __init__(self, act_dim):
        self.act_dim, self.resets = act_dim, 0

    def reset(self):
        self.resets += 1

    def act(self, obs):
        return np.zeros(self.act_dim)


def test_parse_terrain_indexes_config_terrain_seeds():
    assert evaluate.parse_terrain("flat", [7, 8]) == ("flat", -1)
    assert evaluate.parse_terrain("rough1", [7, 8]) == ("rough", 8)
    with pytest.raises(ValueError, match="rough0..rough1"):
        evaluate.parse_terrain("rough2", [7, 8])
    with pytest.raises(ValueError, match="--terrain"):
        evaluate.parse_terrain("bumpy", [7, 8])


@pytest.mark.parametrize("mode, act_dim", [("normal", 8), ("fixed", 6)])
def test_zero_policy_rollout_is_deterministic_and_valid(config, tmp_path, mode, act_dim):
    pol = ZeroPolicy(act_dim)
    a = evaluate.evaluate(config, pol, mode, "rough0", tmp_path / "a.parquet", 0, "zero")
    b = evaluate.evaluate(config, pol, mode, "rough0", tmp_path / "b.parquet", 0, "zero")
    df, meta = read_parquet(a)
    pd.testing.assert_frame_equal(df, read_parquet(b)[0])
    assert pol.resets == 2
    assert meta["terrain_seed"] == config["terrain_seeds"][0] and meta["mode"] == mode
    assert 40 <= meta["total_mass_kg"] <= 45 and len(df) <= 40
    assert ("q_right_shoulder_rad" in df) == (mode != "fixed")
    assert df["t_s"].iloc[0] == pytest.approx(config["env"]["control_dt_s"])
    np.testing.assert_allclose(df[[c for c in df if c.startswith("reward_")]].sum(axis=1), df["reward"], atol=1e-9)
    if len(df) < 40:                               # terminated early: a fall is flagged on the last row only
        assert not df["fell"].iloc[:-1].any()
    m = metrics.rollout_metrics(df, meta, skip_s=0.0)
    assert np.isfinite(m["abs_P"]) and m["duration_s"] == pytest.approx(df["t_s"].iloc[-1])


def test_cli_with_a_saved_policy(config, tmp_path):
    import yaml

    from armswing.agent.networks import Actor
    from armswing.agent.policy import save_policy

    cfg_path = tmp_path / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(config))
    policy = tmp_path / "normal" / "seed3" / "policy.pt"
    policy.parent.mkdir(parents=True)
    save_policy(policy, Actor(37, 8, 16, 16, "mlp"), None, None, "normal", 3, config["env"])
    out = tmp_path / "eval" / "flat.parquet"
    assert evaluate.main(["--config", str(cfg_path), "--policy", str(policy), "--mode", "normal",
                          "--terrain", "flat", "--out", str(out)]) == 0
    df, meta = read_parquet(out)
    assert meta["seed"] == 3 and meta["terrain"] == "flat" and len(df) >= 1
    with pytest.raises(ValueError, match="arm_mode"):
        evaluate.main(["--config", str(cfg_path), "--policy", str(policy), "--mode", "fixed",
                       "--terrain", "flat", "--out", str(tmp_path / "x.parquet")])
