"""The arm ablation (issue 38): its laws from config, its flat measure against the one sequential rollout,
the summary's medians and Collins ratios by hand, the matched gain's interpolation, and the stage end to end
on a tiny case (one shipped fixed policy, a second of flat ground, one push bisection)."""

from __future__ import annotations

import math
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd
import pytest
import yaml

from armswing.analysis import arm_ablation as ab
from armswing.arm_laws import ArmLaw, ScriptedArms

REPO = Path(__file__).resolve().parents[1]
PARENT = REPO / "paper/results/train/fixed/seed3/policy.pt"


@pytest.fixture(scope="module")
def tiny_config(tmp_path_factory):
    from armswing.config import load_config

    config = load_config(REPO / "paper/results/config.yaml")
    config["terrain_seeds"] = [0]
    config["walk_check"].update(rough_distance_m=0.5, rough_max_s=1.0)
    config["stability"].update(settle_s=0.5, survive_s=0.5)
    config["metrics"]["steady_state_skip_s"] = 0.25
    config["arm_ablation"].update(gains=[0.25], flat_start_states=2, flat_horizon_s=1.0, push_phases=[0.0],
                                  bisection_iterations=1, relief_ladder_m=[0.01])
    path = tmp_path_factory.mktemp("config") / "tiny.yaml"
    path.write_text(yaml.safe_dump(config))
    return path, load_config(path)


def test_the_laws_come_from_config_in_order():
    section = {"posture_rad": 0.25, "gains": [0.25, 0.46]}
    laws = ab.laws(section)
    assert [law.name for law in laws] == ["held", "posture", "ipsilateral_g0.25", "contralateral_g0.25",
                                          "ipsilateral_g0.46", "contralateral_g0.46"]
    assert laws[1].posture_rad == (0.25, -0.25)
    assert (laws[5].phase, laws[5].gain) == ("contralateral", 0.46)


def test_the_flat_measure_is_the_sequential_rollouts_reward_and_survival(tiny_config):
    """gait.rollout_batch in lockstep gives what gait.episode_steps gives one start at a time."""
    from armswing.agent.policy import load_policy
    from armswing.analysis.evaluate import make_env
    from armswing.gait import episode_steps

    _, config = tiny_config
    policy = ScriptedArms(load_policy(PARENT), ArmLaw("i", "phase", "ipsilateral", 0.25), "anti_normal",
                          config["env"])
    flat = ab.flat_rollouts(policy, 3, config, ab.body_facts(config["env"]))
    assert flat["reset_seed"].tolist() == [2000, 2001]
    # the legs policy's float32 matmul on a batch of 2 rounds apart from one row's: equal to ~1e-7
    for _, row in flat.iterrows():
        env = make_env(config, "anti_normal", "flat", 0)
        steps = list(episode_steps(env, policy, 40, int(row["reset_seed"])))
        env.close()
        assert row["episode_return"] == pytest.approx(sum(r for r, *_ in steps), rel=1e-6)
        assert row["per_step_reward_arm_antiphase"] == pytest.approx(
            np.mean([info["reward_arm_antiphase"] for *_, info in steps]), rel=1e-6)
        assert row["survives"] == (len(steps) == 40 and not steps[-1][1])
        assert np.isfinite(row["CoT"]) and row["free_moment_rms_nm"] > 0


def _tables():
    """Two parents, four laws: hand-picked values whose medians and ratios are worked out below."""
    flat = []
    for seed, scale in ((0, 1.0), (1, 2.0)):
        for law, kind, phase, gain, cot, fm in (("held", "held", "none", 0.0, 1.2, 3.0),
                                                ("ipsilateral_g0.5", "phase", "ipsilateral", 0.5, 1.5, 2.0),
                                                ("contralateral_g0.5", "phase", "contralateral", 0.5, 1.0, 2.0),
                                                ("contralateral_g0.25", "phase", "contralateral", 0.25, 9.0, 9.0)):
            for k, up in enumerate((True, True, False)):
                flat.append({"seed": seed, "law": law, "law_kind": kind, "law_phase": phase, "law_gain": gain,
                             "survives": up, "episode_return": 100.0 * (k + 1), "CoT": scale * cot if up else 99.0,
                             "free_moment_rms_nm": scale * fm if up else 99.0})
    flat = pd.DataFrame(flat)
    for c in ("mean_vy_mps", "ipsi_corr_right", "ipsi_corr_left", "shoulder_range_rad", "reward_per_step",
              "free_moment_peak_nm", *(c.name for c in ab._PER_STEP)):
        flat[c] = 1.0
    push = pd.DataFrame([{"seed": s, "law": law, "direction": d, "tolerance_ns": t}
                         for s in (0, 1) for law in flat["law"].unique() for d in ("lateral", "sagittal")
                         for t in ((2.0, 4.0, 9.0) if d == "lateral" else (1.0, 1.0))])
    relief = pd.DataFrame([{"seed": s, "law": law, "rms_m": 0.01, "covers": c}
                           for s in (0, 1) for law in flat["law"].unique() for c in (True, False, False, False)])
    return {"flat": flat, "push_tolerance": push, "relief_ladder": relief}


def test_the_summary_by_hand():
    table = ab.summary(_tables()).set_index("law")
    held = table.loc["held"]
    assert (held["flat_up"], held["flat_n"], held["parents"]) == (4, 6, 2)
    assert held["CoT"] == pytest.approx(1.8)  # parents 1.2 and 2.4 (the fall's 99 is left out)
    assert held["episode_return"] == pytest.approx(200.0)  # every start counts
    assert held["push_lateral_ns"] == pytest.approx(4.0) and held["relief_1cm"] == pytest.approx(0.25)
    # held against the contralateral law at the largest gain (0.5): +20 % CoT, +50 % free moment in both parents
    assert held["CoT_vs_contralateral_pct"] == pytest.approx(20.0)
    assert held["free_moment_rms_nm_vs_contralateral_pct"] == pytest.approx(50.0)
    # a phase law against the contralateral law at its own gain
    assert table.loc["ipsilateral_g0.5", "CoT_vs_contralateral_pct"] == pytest.approx(50.0)
    assert table.loc["contralateral_g0.25", "CoT_vs_contralateral_pct"] == pytest.approx(0.0)


def test_the_matched_gain_interpolates_the_median_range(monkeypatch):
    ranges = {0: {0.2: 0.3, 0.4: 0.6, 0.6: 0.9}, 1: {0.2: 0.5, 0.4: 0.7, 0.6: 1.3}, 2: {0.2: 0.1, 0.4: 0.8, 0.6: 1.0}}
    monkeypatch.setattr(ab, "eval_rom_rad", lambda policy, config: ranges[policy.legs][policy.law.gain])

    class Legs(int):
        arm_mode = "fixed"

    config = {"arm_ablation": {"calibration_gains": [0.2, 0.4, 0.6]}, "env": {}}
    table, gain = ab.calibrate_gain([(s, Legs(s)) for s in ranges], config, target_rom_rad=0.85)
    # medians over parents: 0.3, 0.7, 1.0 -> 0.85 lies halfway between g = 0.4 and g = 0.6
    assert table.groupby("gain")["rom_rad"].median().tolist() == pytest.approx([0.3, 0.7, 1.0])
    assert gain == pytest.approx(0.5)
    assert math.isnan(ab.calibrate_gain([(s, Legs(s)) for s in ranges], config, target_rom_rad=1.5)[1])


def test_the_stage_end_to_end_on_a_tiny_case(tiny_config, tmp_path):
    from armswing.report.arm_ablation_table import arm_ablation_section

    path, config = tiny_config
    assert ab.main(["--config", str(path), "--policy", str(PARENT), "--out-dir", str(tmp_path / "seed3")]) == 0
    files = [tmp_path / "seed3" / f"{m}.parquet" for m in ab.MEASURES]
    assert ab.gather_main(["--inputs", *map(str, files), "--out-dir", str(tmp_path / "all")]) == 0
    flat = pd.read_parquet(tmp_path / "all/flat.parquet")
    assert sorted(flat["law"].unique()) == sorted(law.name for law in ab.laws(config["arm_ablation"]))
    assert len(flat) == 4 * 2  # four laws x two flat starts
    push = pd.read_parquet(tmp_path / "all/push_tolerance.parquet")
    assert set(push["direction"]) == {"lateral", "sagittal"} and len(push) == 4 * 2
    summary = pd.read_csv(tmp_path / "all/summary.csv")
    assert summary["law"].tolist() == ["held", "posture", "ipsilateral_g0.25", "contralateral_g0.25"]
    section = arm_ablation_section(tmp_path / "all")
    assert [r["law"] for r in section["rows"]] == summary["law"].tolist()
    assert [c["law"] for c in section["collins"]] == ["held", "ipsilateral_g0.25", "held"]
    assert arm_ablation_section(tmp_path / "nothing") is None
    env = jinja2.Environment(loader=jinja2.PackageLoader("armswing.report", "templates"),
                             undefined=jinja2.StrictUndefined)
    html = env.get_template("_arm_ablation.html.j2").render(arm_ablation=section)
    assert 'id="arm-ablation-table"' in html and "contralateral_g0.25" in html and "+26 %" in html
    assert 'id="arm-ablation-none"' in env.get_template("_arm_ablation.html.j2").render(arm_ablation=None)


def test_the_stage_refuses_a_swinging_parent(tiny_config, tmp_path):
    path, _ = tiny_config
    with pytest.raises(ValueError, match="arm_mode must be 'fixed'"):
        ab.main(["--config", str(path), "--policy", str(REPO / "paper/results/train/normal/seed3/policy.pt"),
                 "--out-dir", str(tmp_path)])
