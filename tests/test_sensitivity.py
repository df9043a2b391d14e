"""Issue 39's gait sensitivity (D-analysis-16) and fall causes (D-analysis-17): the formulas against hand-worked
values, the slope under a foot on a hand-made height map, the clones' identity before a disturbance, and the
measure end to end on a short horizon."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from armswing.analysis import fall_cause as fc
from armswing.analysis import sensitivity as sn
from armswing.analysis.stability_table import stability_table
from armswing.sim import terrain

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "paper/results/train/normal/seed4/policy.pt"


def _contact(t_len: int, right: list[tuple[int, int]], left: list[tuple[int, int]]) -> np.ndarray:
    c = np.zeros((t_len, 2), bool)
    for side, runs in ((0, right), (1, left)):
        for a, b in runs:
            c[a:b, side] = True
    return c


# ------------------------------------------------------------------------------------ hand values
def test_steps_alternate_a_foot_that_comes_down_twice_is_one_step():
    # right down at 10 and again at 17 (a 4-sample gap > debounce 2) before the left's 30, then right at 50
    c = _contact(60, [(10, 13), (17, 22), (50, 58)], [(30, 40)])
    samples, feet = sn.merged_strikes(c, 2)
    assert samples.tolist() == [10, 30, 50] and feet.tolist() == [0, 1, 0]  # the right's 17 is no new step
    # a right-left tie puts the right foot first
    s2, f2 = sn.merged_strikes(_contact(20, [(5, 9)], [(5, 9)]), 0)
    assert s2.tolist() == [5, 5] and f2.tolist() == [0, 1]


def test_strike_indicators_step_time_length_and_roll():
    samples, feet = np.array([10, 30, 52]), np.array([0, 1, 0])
    ankle_y = np.array([[0.5, 0.1], [0.5, 1.2], [1.9, 1.2]])  # [right, left] at each strike
    out = sn.strike_indicators(samples, feet, ankle_y, np.array([0.01, -0.02, 0.03]), 0.025)
    assert math.isnan(out[0, 0]) and out[1:, 0] == pytest.approx([0.5, 0.55])
    assert out[:, 1] == pytest.approx([0.4, 0.7, 0.7])  # striking ankle − the other
    assert out[:, 2] == pytest.approx([0.01, -0.02, 0.03])


def test_copy_norm_normalises_each_indicator_and_the_disturbance():
    # two strikes; scales 0.5 s, 0.6 m, 0.5 rad; ê = 0.01
    delta = np.array([[0.025, 0.0, 0.01], [0.0, 0.03, -0.005]])
    total, parts = sn.copy_norms(delta, np.array([0.5, 0.6, 0.5]), 0.01)
    # z = [[0.05, 0, 0.02], [0, 0.05, -0.01]]: parts √0.0025, √0.0025, √0.0005 over 0.01
    assert parts == pytest.approx([5.0, 5.0, math.sqrt(0.0005) / 0.01])
    assert total == pytest.approx(math.sqrt(0.0025 + 0.0025 + 0.0005) / 0.01)


def test_cap_and_the_headline_combination():
    assert sn.cap_value(30, 3, 0.003 / 0.841) == pytest.approx(math.sqrt(90) * 0.841 / 0.003)
    # floor copies 3 and 4 (RMS √12.5), push copies 1 and 1 (RMS 1): √((12.5 + 1) / 2)
    assert sn.combine({"floor_step": [3.0, 4.0], "lateral_push": [1.0, 1.0]}) == pytest.approx(math.sqrt(6.75))


def test_half_peak_strides_counts_from_the_disturbance():
    # envelopes per stride 0.1, 0.2, 0.15, 0.09: peak at stride 2, below 0.1 first at stride 4
    assert sn.half_peak_strides(np.array([0.1, -0.05, 0.2, 0.1, -0.15, 0.0, 0.09, 0.01])) == 4
    assert sn.half_peak_strides(np.array([0.1, 0.0, 0.2, 0.0, 0.15, 0.0])) == 4  # never below 0.1: 3 + 1
    assert sn.half_peak_strides(np.array([0.3, 0.0, 0.1, 0.0])) == 2  # peak at once, half by the next stride
    assert sn.half_peak_strides(np.zeros(6)) == 4  # no response: no peak to halve


def test_edge_lies_midway_between_stance_toe_and_landing_heel():
    stance = np.array([[0.0, 0.0, 0.0], [0.0, 0.3, 0.0]])
    landing = np.array([[0.0, 0.6, 0.0], [0.0, 0.9, 0.0]])
    edge, gap = sn.edge_between(stance, landing, 0.02)  # front 0.32, back 0.58
    assert edge == pytest.approx(0.45) and gap == pytest.approx(0.26)


def test_fall_ending_names_the_axis_at_the_tilt_limit():
    assert fc.ending("fell_tilt", np.array([0.1, -0.53, 0.0]), False, 0.5236) == "roll"
    assert fc.ending("fell_tilt", np.array([0.6, 0.0, 0.0]), False, 0.5236) == "pitch"
    assert fc.ending("", np.zeros(3), True, 0.5236) == "covered"
    assert fc.ending("", np.zeros(3), False, 0.5236) == "horizon"
    assert fc.ending("fell_height", np.zeros(3), False, 0.5236) == "fell_height"


def test_roll_reference_and_the_first_large_deviation():
    feet = np.array([0, 1, 0, 1, 0, 1])
    roll = np.array([0.01, -0.01, 0.03, -0.03, 0.02, -0.02])
    means, spread = fc.roll_reference(feet, roll)
    assert means == pytest.approx([0.02, -0.02])
    assert spread == pytest.approx(math.sqrt((4 * 1e-4 + 0) / 6))  # deviations ±0.01 (4 of them) and 0 (2)
    samples = np.array([5, 25, 45, 65, 85])
    rough_roll = np.array([0.09, -0.02, 0.021, -0.06, 0.2])
    assert fc.first_large(samples, feet[:5], rough_roll, means, 0.03, 20) == 3  # strike 0 is before sample 20
    assert fc.first_large(samples, feet[:5], rough_roll, means, 0.5, 0) is None


def test_slope_under_a_foot_on_a_hand_made_height_map():
    # a tilted plane h = 0.02 x + 0.01 y, 0.05 m grid; the foot's six spheres somewhere on it
    res = 0.05
    ys, xs = np.arange(-1.0, 3.0 + 1e-9, res), np.arange(-1.5, 1.5 + 1e-9, res)
    heights = 0.02 * xs[None, :] + 0.01 * ys[:, None]
    meta = terrain.HeightmapMeta(res, -1.0, -1.5, 4.0, 3.0, 1.0, 2.0, 0)
    planes = terrain.TangentPlanes(heights, meta, np.arange(6), np.arange(6))
    px = np.array([0.21, 0.21, 0.21, -0.01, -0.01, -0.01])
    py = np.array([1.005, 1.305, 1.368, 1.005, 1.305, 1.368])
    z, _, _ = planes.surface(px, py)
    slope, cross = fc.plane_slope_deg(px, py, z)
    assert slope == pytest.approx(math.degrees(math.atan(math.hypot(0.02, 0.01))), abs=1e-9)
    assert cross == pytest.approx(math.degrees(math.atan(0.02)), abs=1e-9)


def test_the_stability_table_gets_the_sensitivity_rows():
    rows = [{"mode": m, "seed": s, "gait_sensitivity": base + s, "gsn_floor_step": 1.0, "gsn_lateral_push": 1.0,
             "gsn_hw": 1.0, "roll_half_peak_strides_floor_step": 3.0, "roll_half_peak_strides_lateral_push": 4.0}
            for m, base in (("normal", 10.0), ("fixed", 20.0)) for s in range(3)]
    table = stability_table({"sensitivity": pd.DataFrame(rows)})
    gs = table[table["measure"] == "gait_sensitivity"].set_index("mode")
    assert gs.loc["normal", "median"] == 11.0 and gs.loc["fixed", "q1"] == 20.5
    assert set(table["measure"]) == {r[0] for r in sn.STABILITY_ROWS}


# ------------------------------------------------------------------------------------ end to end
def _config():
    from armswing.config import load_config

    config = load_config(REPO / "paper/results/config.yaml")
    config["stability"]["settle_s"] = 3.0
    config["stability"]["sensitivity"].update(horizon_strides=2, starts=1, max_s=10.0, margin_s=1.0)
    return config


@pytest.mark.skipif(not SHIPPED.is_file(), reason="needs the shipped normal seed 4")
def test_the_measure_end_to_end_on_a_short_horizon_of_a_walking_policy():
    from armswing.agent.policy import load_policy

    lines = []
    df = sn.sensitivity(load_policy(SHIPPED), "normal", 4, _config(), log=lines.append)
    row = df.iloc[0]
    assert row["status"] == "ok" and row["n_capped_floor_step"] == 0 and row["n_capped_lateral_push"] == 0
    assert 0 < row["gait_sensitivity"] < row["cap_lateral_push"]
    assert row["gait_sensitivity"] == pytest.approx(math.sqrt((row["gsn_floor_step"] ** 2 + row["gsn_lateral_push"] ** 2) / 2))
    parts = [row[f"floor_step_{i}"] for i in sn.INDICATORS]
    assert row["gsn_floor_step"] == pytest.approx(math.sqrt(sum(p * p for p in parts)))
    assert 1 <= row["roll_half_peak_strides_lateral_push"] <= 3 and row["nominal_step_time_s"] > 0
    assert row["floor_edge_gap_min_m"] > 0  # the edge lies between the feet


@pytest.mark.skipif(not SHIPPED.is_file(), reason="needs the shipped normal seed 4")
def test_the_twin_and_a_copy_are_the_same_state_until_the_push():
    from armswing.agent.policy import load_policy
    from armswing.analysis.batch_rollout import BatchRollout, Recorder

    batch = BatchRollout(load_policy(SHIPPED), "normal", _config(), 2, "step", 60, rowwise=True)
    rec = Recorder(batch.walker)

    def before(k):
        if k == 0:
            batch.walker.place_step([0, 1], 70.0, 0.0)
        if k == 40:
            batch.walker.push([1], np.array([[1.5, 0.0, 0.0]]))

    batch.run(60, before, None, rec)
    q = rec.arrays()["qpos"]
    assert np.array_equal(q[:40, 0], q[:40, 1])  # bit for bit before the push
    assert not np.array_equal(q[40, 0], q[40, 1])


def test_a_policy_without_a_gait_gets_the_cap_everywhere():
    config = _config()

    class Still:
        def reset(self):
            pass

        def act(self, obs):  # Policy.act's contract: one observation (obs_dim,) or a batch (B, obs_dim)
            obs = np.asarray(obs)
            return np.zeros(8) if obs.ndim == 1 else np.zeros((len(obs), 8))

    row = sn.sensitivity(Still(), "normal", 0, config, log=lambda line: None).iloc[0]
    assert row["status"] in ("no_steady_gait", "fails_undisturbed")
    assert row["gsn_floor_step"] == row["cap_floor_step"] and row["gsn_lateral_push"] == row["cap_lateral_push"]
    assert row["roll_half_peak_strides_floor_step"] == 3  # horizon 2 strides + 1


def test_the_fall_cause_figure_and_the_before_column(tmp_path):
    from armswing.analysis.schema import write_parquet
    from armswing.figures import stability_figures as sf

    rows = [{"mode": m, "seed": 0, "rms_m": lv, "ending": e, "fell": e != "covered",
             "strides_large_roll_to_fall": 2.0 if e != "covered" else math.nan}
            for m in ("normal", "fixed") for lv in (0.0025, 0.02) for e in ("covered", "roll", "fell_height")]
    fig = sf.fig_fall_cause(pd.DataFrame(rows))
    top = fig.axes[0]
    assert [round(p.get_height()) for p in top.patches[:2]] == [1, 1]  # one covered rollout at each level
    before = pd.DataFrame([{c.name: (0.0 if c.dtype == "float64" else 0 if c.dtype == "int64" else "ok")
                            for c in sn.SCHEMA.columns} | {"mode": "normal", "seed": s, "gait_sensitivity": 100.0 + s}
                           for s in range(3)])
    path = write_parquet(before, tmp_path / "before.parquet", sn.SCHEMA, {})
    numbers = {"stability": [{"measure": "gait_sensitivity", "mode": "normal", "median": 80.8, "q1": 80.0, "q3": 90.0,
                              "n_seeds": 3}]}
    ctx = sf.sensitivity_context(numbers, path, tmp_path)["sensitivity"]
    cell = ctx["rows"][0]["cells"][0]
    assert ctx["rows"][0]["measure"] == "gait_sensitivity" and ctx["has_before"]
    assert cell["before"] == "101 [100–102] (n = 3)" and cell["change"] == "-20 %"  # IQR to 3 digits
    assert ctx["rows"][0]["cells"][2]["now"] == "–" and ctx["fall_cause_src"] is None
