"""Kruskal–Wallis, η²_H, corrections, Table 8's aggregation order, claims — against hand calculations."""

import json

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from armswing.analysis import claims, inference, stats


def test_kruskal_and_eta_squared_by_hand():
    # ranks 1-3 | 4-6 | 7-9: H = 12/(9·10)·(6²+15²+24²)/3 − 3·10 = 7.2; η²_H = (7.2 − 3 + 1)/(9 − 3)
    r = inference.kruskal_eta({"a": [1, 2, 3], "b": [4, 5, 6], "c": [7, 8, 9]})
    assert r["statistic"] == pytest.approx(7.2)
    assert r["eta2_H"] == pytest.approx(5.2 / 6)
    assert r["p"] == pytest.approx(np.exp(-7.2 / 2))      # χ²(2) survival = e^(−H/2)
    assert r["p"] == pytest.approx(sps.kruskal([1, 2, 3], [4, 5, 6], [7, 8, 9]).pvalue)


def test_kruskal_matches_scipy_with_ties():
    g = {"n": [8.1, 8.7, 8.7, 9.0, 8.5], "a": [7.9, 8.0, 8.2, 8.7, 7.2]}
    r = inference.kruskal_eta(g)
    ref = sps.kruskal(*g.values())
    assert r["statistic"] == pytest.approx(ref.statistic) and r["p"] == pytest.approx(ref.pvalue)
    assert r["eta2_H"] == pytest.approx((ref.statistic - 2 + 1) / (10 - 2))


@pytest.mark.parametrize("groups, note", [
    ({"a": [1.0, 1.0], "b": [1.0, 1.0]}, "identical"),
    ({"a": [1.0, 2.0]}, "fewer than 2 groups"),
    ({"a": [1.0], "b": [2.0]}, "n - k"),
    ({"a": [np.nan, np.nan], "b": [1.0, 2.0]}, "fewer than 2 groups"),
])
def test_kruskal_degenerate_is_nan_with_note(groups, note):
    r = inference.kruskal_eta(groups)
    assert np.isnan(r["p"]) and np.isnan(r["eta2_H"]) and note in r["note"]


def test_pvalue_corrections_by_hand():
    p = [0.01, 0.04, 0.03, float("nan")]
    assert inference.adjust_pvalues(p, "holm")[:3] == pytest.approx([0.03, 0.06, 0.06])
    assert inference.adjust_pvalues(p, "bonferroni")[:3] == pytest.approx([0.03, 0.12, 0.09])
    assert np.isnan(inference.adjust_pvalues(p, "holm")[3])
    assert inference.adjust_pvalues(p, "none")[:3] == pytest.approx(p[:3])
    with pytest.raises(ValueError, match="pairwise_correction"):
        inference.adjust_pvalues(p, "sidak")


def test_summary_iqm_and_seeded_bootstrap():
    x = [1.0, 2.0, 3.0, 4.0, 100.0]
    s1 = inference.summarise(x, resamples=500, seed=3)
    assert s1["iqm"] == pytest.approx(3.0)                # trim_mean(x, 0.25) drops 1 and 100
    assert s1["median"] == 3.0 and s1["q1"] == 2.0 and s1["q3"] == 4.0
    assert s1["sd"] == pytest.approx(np.std(x, ddof=1))
    assert s1 == inference.summarise(x, resamples=500, seed=3)
    assert s1["ci_low"] <= s1["iqm"] <= s1["ci_high"]
    one = inference.summarise([2.0])
    assert one["n"] == 1 and one["median"] == 2.0 and np.isnan(one["sd"]) and np.isnan(one["ci_low"])


def _gm(values_by_mode_terrain):
    rows = []
    for (mode, terrain), vals in values_by_mode_terrain.items():
        for seed, v in enumerate(vals):
            row = {m: float(v) for m in claims.ALL_METRICS}
            rows.append({"mode": mode, "seed": seed, "terrain": terrain, "terrain_seed": -1, "fell": False, **row})
    return pd.DataFrame(rows)


OPT = inference.StatsOptions(resamples=200)


def test_table8_is_median_over_seeds_then_across_terrains():
    # per terrain the policy-seed medians are 1, 1, 9 → Table 8 median 1 (the pooled median would be 9)
    gm = _gm({("normal", "rough0"): [1, 1, 9], ("normal", "rough1"): [1, 1, 9], ("normal", "rough2"): [9, 9, 9]})
    pooled = np.median(gm["V_y"])
    row = stats.table8(gm, OPT).set_index("metric").loc["V_y"]
    assert pooled == 9.0
    assert row["median"] == 1.0 and row["n"] == 3
    assert row["q1"] == 1.0 and row["q3"] == 5.0 and row["iqr"] == 4.0


def test_table7_mean_sd_over_seeds():
    gm = _gm({("fixed", "flat"): [1.0, 2.0, 3.0, 6.0]})
    row = stats.table7(gm, OPT).set_index("metric").loc["V_y"]
    assert row["mean"] == 3.0 and row["sd"] == pytest.approx(np.std([1, 2, 3, 6], ddof=1))
    assert row["median"] == 2.5


def test_claim_verdicts_follow_the_data():
    faster = _gm({("normal", "flat"): [1.0, 1.1, 1.2, 1.3, 1.4], ("anti_normal", "flat"): [2.0, 2.1, 2.2, 2.3, 2.4]})
    claim = next(c for c in claims.CLAIMS if c.claim_id == "C1")     # anti-normal faster than normal (flat)
    r = claims.evaluate_claim(claim, claims.seed_values(faster, "flat", "V_y"), 0.05)
    assert r["verdict"] == "reproduced" and r["p"] == pytest.approx(1 / 252)   # exact one-sided MWU
    slower = _gm({("normal", "flat"): [2.0, 2.1, 2.2, 2.3, 2.4], ("anti_normal", "flat"): [1.0, 1.1, 1.2, 1.3, 1.4]})
    assert claims.evaluate_claim(claim, claims.seed_values(slower, "flat", "V_y"), 0.05)["verdict"] == "not reproduced"
    mixed = _gm({("normal", "flat"): [1.0, 2.0, 3.0, 4.0, 5.0], ("anti_normal", "flat"): [1.5, 2.5, 3.5, 4.5, 0.5]})
    assert claims.evaluate_claim(claim, claims.seed_values(mixed, "flat", "V_y"), 0.05)["verdict"] == "inconclusive"


def test_training_kw_claim_uses_normal_vs_anti_normal():
    runs = pd.DataFrame({"mode": ["normal"] * 5 + ["anti_normal"] * 5 + ["fixed"] * 5, "seed": list(range(5)) * 3,
                         "average_reward": [10, 11, 12, 13, 14, 1, 2, 3, 4, 5, 100, 100, 100, 100, 100],
                         "q0": [1.0] * 15, "elite_reward": [1.0] * 15, "plateau_generation": [1.0] * 15})
    claim = next(c for c in claims.CLAIMS if c.claim_id == "C9")
    r = claims.evaluate_claim(claim, claims._groups_for(claim, pd.DataFrame(), runs), 0.05)
    ref = sps.kruskal([10, 11, 12, 13, 14], [1, 2, 3, 4, 5])
    assert r["verdict"] == "reproduced" and r["p"] == pytest.approx(ref.pvalue)
    q0 = claims.evaluate_claim(next(c for c in claims.CLAIMS if c.claim_id == "C10"),
                              {"normal": runs["q0"][:5].to_numpy(), "anti_normal": runs["q0"][5:10].to_numpy()}, 0.05)
    assert q0["verdict"] == "inconclusive"             # all equal: KW undefined, never a crash


def test_plateau_generation_and_final_window():
    curve = pd.DataFrame({"generation": np.arange(100), "pop_return_mean": np.minimum(np.arange(100), 50.0)})
    # start 0, final 50: running mean (window 5) first reaches 45 at generation 47
    assert stats.plateau_generation(curve) == 47.0
    assert len(stats.final_window(curve)) == 10


def test_full_stats_on_synthetic_fixture_write_valid_json(tmp_path):
    from armswing.analysis import metrics
    from armswing.analysis.synthetic import build_fixture
    from armswing.config import load_config

    cfg = load_config("config.yaml")
    cfg["stats"]["bootstrap_resamples"] = 200
    paths = build_fixture(tmp_path / "fx", seeds=(0, 1, 2))
    tables = metrics.compute_all(paths["eval"], paths["curves"], cfg)
    metrics.write_all(tables, tmp_path / "metrics")
    gm, curves, meta = stats.load_metrics(tmp_path / "metrics")
    res = stats.compute_stats(gm, curves, cfg)
    stats.write_stats(res, tmp_path / "stats", {"metrics_metadata": meta})
    numbers = json.loads((tmp_path / "stats" / "numbers.json").read_text())   # strict JSON: no NaN
    assert set(numbers["table7"]) == {"normal", "anti_normal", "fixed"}
    assert numbers["table8"]["normal"]["V_y"]["n"] == 2      # two terrain seeds
    assert len(numbers["claims"]) == len(claims.CLAIMS)
    assert numbers["walk"]["walked"] is True
    for name in ("table6", "table7", "table8", "tests"):
        assert (tmp_path / "stats" / f"{name}.csv").stat().st_size > 0


def test_claims_end_to_end_on_five_synthetic_seeds(tmp_path):
    """Synthetic fixed-arm walkers are 1.01 vs 1.54/1.62 m/s with lower torques: C7, C17, C18 must be
    reproduced; the equal synthetic dz (-0.05 m in every mode) leaves C22 inconclusive."""
    from armswing.analysis import metrics
    from armswing.analysis.synthetic import build_fixture
    from armswing.config import load_config

    cfg = load_config("config.yaml")
    cfg["stats"]["bootstrap_resamples"] = 100
    paths = build_fixture(tmp_path, seeds=(0, 1, 2, 3, 4), terrains=("flat",), horizon_s=6.0, generations=20)
    tables = metrics.compute_all(paths["eval"], paths["curves"], cfg)
    verdicts = stats.compute_stats(tables["gait_metrics"], tables["learning_curves"], cfg)["claims"]
    verdicts = verdicts.set_index("claim_id")["verdict"]
    assert verdicts["C7"] == verdicts["C17"] == verdicts["C18"] == "reproduced"
    assert verdicts["C22"] == "inconclusive"
    assert verdicts["C2"] == "inconclusive"            # no rough rollouts at all


def test_one_mode_one_seed_never_crashes(tmp_path):
    from armswing.analysis import metrics
    from armswing.analysis.synthetic import build_fixture
    from armswing.config import load_config

    cfg = load_config("config.yaml")
    paths = build_fixture(tmp_path, modes=("normal",), seeds=(0,), horizon_s=4.0, generations=5)
    tables = metrics.compute_all(paths["eval"], paths["curves"], cfg)
    res = stats.compute_stats(tables["gait_metrics"], tables["learning_curves"], cfg)
    assert set(res["claims"]["verdict"]) == {"inconclusive"}
    kw = res["tests"][(res["tests"]["test"] == "kruskal") & (res["tests"]["scope"] == "flat")]
    assert kw["p"].isna().all() and kw["note"].str.contains("fewer than 2 groups").all()


def test_arm_phase_table_and_numbers_by_hand():
    arm = pd.DataFrame({
        "mode": ["normal", "normal", "anti_normal", "anti_normal", "fixed", "normal"],
        "seed": [0, 1, 0, 1, 0, 0], "terrain": ["flat"] * 5 + ["rough0"],
        "arm_phase": ["contralateral", "contralateral", "ipsilateral", "ipsilateral", "none", "contralateral"],
        "shoulder_rom_right_rad": [1.0, 0.6, 0.5, 0.1, np.nan, 9.0],
        "shoulder_rom_left_rad": [0.8, 0.6, 0.3, 0.1, np.nan, 9.0],
        "arm_phase_corr_right": [0.9, 0.7, 0.6, -0.2, np.nan, 0.0],
        "arm_phase_corr_left": [0.6, 0.4, 0.5, 0.3, np.nan, 0.0],
        "window_s": [18.0] * 6})
    gm = pd.DataFrame({"mode": ["normal", "normal", "anti_normal", "anti_normal", "fixed"], "seed": [0, 1, 0, 1, 0],
                       "terrain": ["flat"] * 5, "fell": [False, False, False, True, False]})
    t = stats.arm_phase_table(arm, gm)
    assert list(t["mode"]) == ["anti_normal", "anti_normal", "fixed", "normal", "normal"]  # the rough row is left out
    row = t[(t["mode"] == "normal") & (t["seed"] == 0)].iloc[0]
    assert row["shoulder_rom_rad"] == pytest.approx(0.9) and row["arm_phase_corr"] == 0.6 and row["meets_phase_target"]
    assert not t[(t["mode"] == "normal") & (t["seed"] == 1)].iloc[0]["meets_phase_target"]  # left side 0.4 < 0.5
    n = stats.arm_phase_numbers(t)
    # median ROM: normal (0.9, 0.6) → 0.75, anti-normal (0.4, 0.1) → 0.25; ratio 1/3 < 0.6
    assert n["median_rom_rad"] == pytest.approx({"normal": 0.75, "anti_normal": 0.25})
    assert n["rom_ratio_anti_normal_to_normal"] == pytest.approx(1 / 3) and n["rom_ratio_met"] is False
    # anti-normal's only walking seed (0) meets 0.5 on both sides; normal's seed 1 does not
    assert n["phase_target_met"] == {"anti_normal": True, "normal": False}
    assert "fixed" not in n["median_rom_rad"]


def test_sac_injected_generations_by_hand():
    import pandas as pd

    assert stats.sac_injected_generations(pd.DataFrame({"sac_injected": [0.0, 1.0, 1.0, 0.0]})) == 2.0
    assert stats.sac_injected_generations(pd.DataFrame({"sac_injected": [0.0, 0.0]})) == 0.0
    assert np.isnan(stats.sac_injected_generations(pd.DataFrame({"sac_injected": [np.nan, np.nan]})))
    assert np.isnan(stats.sac_injected_generations(pd.DataFrame({"generation": [0, 1]})))
