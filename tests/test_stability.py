"""Issue 24's stability evaluation: the margin formulas and the bisection by hand, the step ground's
geometry, the statistics of the gathered files, the CLI on a tiny policy, and bad input."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pandas as pd
import pytest

from armswing.analysis import stability as st
from armswing.analysis.inference import StatsOptions
from armswing.analysis.stability_table import stability_claims, stability_table, table8_ladder
from armswing.sim import model as model_mod
from armswing.sim import terrain
from armswing.sim.batch import BatchWalker

# ------------------------------------------------------------------------------------ hand values


def test_leg_length_is_thigh_shank_and_ankle_to_sole():
    assert st.leg_length_m() == pytest.approx(0.375 + 0.364 + 0.082 + 0.02)


def test_xcom_is_x_plus_v_over_omega0():
    # l = 0.981 m: ω0 = √(9.81 / 0.981) = √10; 0.01 + 0.2 / √10 = 0.0732456
    assert st.xcom(np.array([0.01]), np.array([0.2]), 0.981)[0] == pytest.approx(0.0732456, abs=1e-7)


def test_mos_ml_uses_the_stance_foots_outer_edge():
    xc = np.array([0.05, 0.05, 0.05, 0.05])
    mos = st.mos_ml(xc, np.full(4, 0.2), np.full(4, -0.2), np.array([True, False, True, False]),
                    np.array([False, True, True, False]))
    assert mos[:3] == pytest.approx([0.15, 0.25, 0.15])  # right stance, left stance, double (the smaller)
    assert math.isnan(mos[3])  # flight


def test_bisection_finds_the_largest_survived_value_by_hand():
    calls = []

    def survives(x, active):
        calls.append(x[active].tolist())
        return x <= np.array([0.3, -1.0, 5.0])  # branch 1 fails undisturbed, branch 2 survives everything

    value, status = st.bisect_largest(survives, np.zeros(3), np.ones(3), 3)
    # branch 0: 1 fails; mids 0.5 (fail), 0.25 (ok), 0.375 (fail) -> 0.25
    assert value.tolist() == [0.25, 0.0, 1.0]
    assert status == ["bisected", "fails_undisturbed", "at_upper_bound"]
    assert calls[2:] == [[0.5], [0.25], [0.375]]  # only the open branch is simulated


def test_bisection_simulates_nothing_once_every_branch_failed_undisturbed():
    calls = []

    def survives(x, active):
        calls.append(int(active.sum()))
        assert active.any(), "survives called with no active branch"  # a batch of 0 robots cannot be built
        return np.zeros(len(x), bool)

    value, status = st.bisect_largest(survives, np.zeros(2), np.ones(2), 3)
    assert value.tolist() == [0.0, 0.0] and status == ["fails_undisturbed"] * 2
    assert calls == [2]  # lo only


def test_gait_timing_from_right_heel_strikes():
    contact = np.zeros(100, bool)
    for start in (10, 30, 50, 70):
        contact[start:start + 8] = True
    y = np.linspace(0.0, 2.475, 100)
    timing = st.gait_timing(contact, y, 0.025, 0.5, 0)  # strikes at 0.75, 1.25, 1.75 s after 0.5 s
    assert timing["t_strike_s"] == pytest.approx(0.75)
    assert timing["period_s"] == pytest.approx(0.5)
    assert timing["stride_m"] == pytest.approx(0.5)
    assert st.gait_timing(contact, y, 0.025, 1.6, 0) is None  # one strike left


# ------------------------------------------------------------------------------------ step ground


def _ground_z(model, data, x, y):
    geomid = np.zeros(1, np.int32)
    dist = mujoco.mj_ray(model, data, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geomid)
    return 1.0 - dist


@pytest.mark.parametrize("height", [-0.05, 0.03])
def test_step_ground_height_before_and_after_the_edge(height):
    walker = BatchWalker(1, "fixed", "step", max_episode_steps=10, seed=0)
    walker.reset()
    walker.place_step([0], 2.0, height)
    m, d = walker.model, walker.data(0)
    assert _ground_z(m, d, 0.1, 1.9) == pytest.approx(0.0, abs=1e-9)
    assert _ground_z(m, d, -0.1, 2.1) == pytest.approx(height, abs=1e-9)
    assert terrain.step_height(np.array([1.9, 2.1]), 2.0, height).tolist() == [0.0, height]
    walker.reset()  # a reset puts the edge back at the default, h = 0
    d = walker.data(0)
    assert _ground_z(m, d, 0.0, model_mod.STEP_DEFAULT_Y_M + 0.1) == pytest.approx(0.0, abs=1e-9)


def test_flat_and_rough_models_have_no_step_boxes_and_place_step_needs_the_step_ground():
    assert "step_before" not in model_mod.build_mjcf("normal", "flat")
    walker = BatchWalker(1, "fixed", "flat", max_episode_steps=10, seed=0)
    with pytest.raises(ValueError, match="place_step needs terrain 'step'"):
        walker.place_step([0], 2.0, 0.1)


# ------------------------------------------------------------------------------------ statistics


def _stability_frames():
    rows_push, rows_relief = [], []
    for mode, base in (("normal", 10.0), ("anti_normal", 5.0), ("fixed", 1.0)):
        for seed in range(3):
            for phase in (0.0, 0.5):
                rows_push.append({"mode": mode, "seed": seed, "direction": "lateral", "phase": phase,
                                  "push_time_s": 5.0, "tolerance_ns": base + seed + phase, "status": "bisected"})
            for rms in (0.005, 0.02):
                for ts in range(5):
                    covers = mode != "fixed" and rms < 0.01 and ts < 4
                    rows_relief.append({"mode": mode, "seed": seed, "rms_m": rms, "terrain_index": ts,
                                        "terrain_seed": ts, "covers": covers, "fell": not covers,
                                        "distance_m": 20.0 if covers else 3.0, "duration_s": 20.0,
                                        "mean_vy_mps": 1.0, "mean_abs_x_m": 0.1, "termination_reason": ""})
    return {"push_tolerance": pd.DataFrame(rows_push), "relief_ladder": pd.DataFrame(rows_relief)}


def test_stability_table_gives_seed_medians_and_a_kruskal_wallis_per_measure():
    table = stability_table(_stability_frames())
    push = table[table["measure"] == "push_lateral_tolerance"].set_index("mode")
    assert push.loc["normal", "median"] == pytest.approx(11.25)  # seeds 10.25, 11.25, 12.25 (median over phases)
    assert push.loc["normal", "n_seeds"] == 3
    # ranks 1-3, 4-6, 7-9: H = 12/90 · (36 + 225 + 576)/3 − 30 = 7.2; η²_H = (7.2 − 2)/(9 − 3)
    assert push["kw_p"].iloc[0] < 0.05 and push["eta2_H"].iloc[0] == pytest.approx(5.2 / 6)
    covers = table[table["measure"] == "relief_covers@0.005m"].set_index("mode")
    assert covers.loc["normal", "median"] == pytest.approx(0.8) and covers.loc["fixed", "median"] == 0.0
    claims = stability_claims(table, 0.05)
    assert claims.loc[claims["metric"] == "push_lateral_tolerance", "verdict"].item() == "reproduced"


def test_table8_ladder_columns_only_where_every_mode_walks_three_terrains():
    ladder = table8_ladder(_stability_frames()["relief_ladder"], 3, StatsOptions(resamples=50))
    assert not ladder["qualifies"].any()  # fixed walks none
    frames = _stability_frames()["relief_ladder"]
    frames = frames[frames["mode"] != "fixed"]
    ladder = table8_ladder(frames, 3, StatsOptions(resamples=50))
    assert ladder.loc[ladder["rms_m"] == 0.005, "qualifies"].all()
    assert ladder.loc[ladder["rms_m"] == 0.005, "walked_terrains"].tolist() == [4, 4, 4, 4]
    assert not ladder.loc[ladder["rms_m"] == 0.02, "qualifies"].any()
    assert ladder.loc[ladder["rms_m"] == 0.02, "median"].isna().all()


# ------------------------------------------------------------------------------------ CLI and bad input


class _StandStill:
    """A policy that holds the start pose (falls within seconds: no steady gait)."""

    def __init__(self, act_dim):
        self.act_dim = act_dim

    def reset(self):
        pass

    def act(self, obs):
        obs = np.asarray(obs)
        return np.zeros(obs.shape[:-1] + (self.act_dim,))


@pytest.fixture
def tiny_config():
    from pathlib import Path

    from armswing.config import load_config

    config = load_config(Path(__file__).resolve().parents[1] / "config.yaml")
    config["terrain_seeds"] = [0]
    config["evaluate"]["relief_ladder_m"] = [0.01]
    config["walk_check"]["rough_max_s"] = 1.0
    config["stability"].update(flat_horizon_s=1.0, flat_start_states=1, settle_s=0.5, phases=[0.0],
                               survive_s=0.5, bisection_iterations=1, step_max_s=1.0)
    return config


@pytest.mark.parametrize("measure", st.MEASURES)
def test_each_measure_writes_its_declared_schema_and_gathers(tiny_config, tmp_path, measure):
    from armswing.analysis.schema import read_parquet

    out = st.run_measure(_StandStill(6), "fixed", 3, measure, tiny_config, tmp_path / "fixed/seed3" / f"{measure}.parquet",
                         log=lambda line: None)
    df, meta = read_parquet(out, st.SCHEMAS[measure])
    assert meta["measure"] == measure and set(df["seed"]) == {3}
    if measure in ("step_tolerance", "push_tolerance"):
        assert set(df["status"]) == {"no_steady_gait"} and (df.filter(like="tolerance") == 0).all().all()
    (gathered,) = st.gather([out], tmp_path / "all")
    assert gathered.name == f"{measure}.parquet"


def test_an_unknown_measure_names_the_flag_and_the_allowed_values():
    with pytest.raises(ValueError, match=r"--measure must be one of \['relief_ladder', 'flat_60s'.*got 'walk'"):
        st.check_measure("walk")
    with pytest.raises(ValueError, match="--measure"):
        st.measure_of("results/stability/normal/seed0/walk.parquet")


def test_a_negative_ladder_level_names_the_key(tmp_path):
    from armswing.config import load_config

    with pytest.raises(ValueError, match=r"evaluate\.relief_ladder_m.*> 0, got -0\.01"):
        st.check_ladder([0.005, -0.01])
    bad = tmp_path / "bad.yaml"
    bad.write_text("evaluate:\n  relief_ladder_m: [-0.01]\n")
    with pytest.raises((ValueError, SystemExit)) as err:
        load_config(bad)
    assert "relief_ladder_m" in str(err.value)
