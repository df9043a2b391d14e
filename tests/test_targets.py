"""bench/diag/targets.py: the issues' targets read from a result set, worked by hand on a tiny one."""

import importlib.util
import json
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("targets", REPO / "bench/diag/targets.py")
targets = importlib.util.module_from_spec(spec)
spec.loader.exec_module(targets)


def _write(root: Path):
    (root / "walk_check").mkdir(parents=True)
    (root / "walk_check" / "summary.json").write_text(json.dumps({"modes": {
        "normal": {"flat_passing_seeds": [0, 1], "flat_trained_seeds": [0, 1, 2]},
        "anti_normal": {"flat_passing_seeds": [], "flat_trained_seeds": [0]}}}))
    for seed, attempt, wall in ((0, 0, 600.0), (1, 1, 1800.0), (2, 0, 900.0)):
        d = root / "train" / "normal" / f"seed{seed}"
        d.mkdir(parents=True)
        ttw = {"wall_s": 240.0 * (seed + 1)} if seed < 2 else None
        (d / "provenance.json").write_text(json.dumps({"returned_policy": {"attempt": attempt},
                                                       "wall_s_all_attempts": wall, "time_to_walk": ttw}))
    for seed in (0, 1):
        d = root / "stability" / "normal" / f"seed{seed}"
        d.mkdir(parents=True)
        pd.DataFrame({"mode": "normal", "seed": seed, "survives": [True] * (15 - seed) + [False] * (1 + seed)}
                     ).to_parquet(d / "flat_60s.parquet")
        pd.DataFrame({"mode": "normal", "seed": seed, "rms_m": [0.01] * 5 + [0.02] * 5,
                      "covers": [True, True, True, seed == 0, False] + [False] * 5,
                      "distance_m": 20.0}).to_parquet(d / "relief_ladder.parquet")
        pd.DataFrame({"mode": "normal", "seed": seed, "direction": ["down", "down", "up"],
                      "tolerance_m": [0.01 + 0.02 * seed, 0.03, 0.5]}).to_parquet(d / "step_tolerance.parquet")


def test_targets_by_hand(tmp_path):
    _write(tmp_path)
    rows = {(r["target"], r["mode"]): r for r in targets.target_rows(tmp_path)}
    flat = rows[("walk-check, 20 s flat", "normal")]
    assert flat["value"] == "2 of 3 (first attempt: 1)" and flat["verdict"] == "missed"  # seed 1 on attempt 1
    # passing seeds 0 and 1 walk 60 s from 15 and 14 of 16
    assert rows[("60 s flat, fresh starts (passing seeds)", "normal")]["value"] == "seed 0: 15, seed 1: 14"
    assert rows[("60 s flat, fresh starts (passing seeds)", "normal")]["verdict"] == "met"
    relief = rows[("relief ladder: pairs covering 20 m at 10 mm RMS", "normal")]
    assert relief["value"] == "7 of 10 (70%)" and relief["verdict"] == "met"
    assert rows[("relief ladder (stretch): pairs covering 20 m at 20 mm RMS", "normal")]["verdict"] == "missed"
    # step down over seeds × phases: 0.01, 0.03, 0.03, 0.03 → median 30 mm (the up steps do not count)
    assert rows[("step down, median over seeds × phases", "normal")]["value"] == "30 mm"
    assert rows[("trainer minutes per run, all attempts (max)", "normal")]["value"] == "30.0 (median 15.0)"
    # seed 2 never walked: no median time to walk is claimed
    assert rows[("time to walk, median of seeds (min)", "normal")]["value"] == "2 of 3 walked"
    assert rows[("walk-check, 20 s flat", "fixed")]["verdict"] == "–"  # no summary for fixed
    assert rows[("shoulder range, anti-normal / normal (medians)", "anti_normal")]["verdict"] == "–"
    # a from-scratch set: no continuation, so issue 38's continuation targets do not apply
    assert rows[("returned policy's generation in its continuation", "normal")]["verdict"] == "–"
    assert rows[("continuation trainer minutes, median of runs", "normal")]["verdict"] == "–"
    # 600 + 1800 + 900 s = 55 trainer minutes over 2 cores = 0.46 h
    training = rows[("training, all runs' trainer minutes / 2 cores", "all")]
    assert training["value"] == "0.5 h (3 runs + 0 parents, 55 min)" and training["verdict"] == "met"


def test_an_empty_result_set_gives_dashes_not_errors(tmp_path):
    assert {r["verdict"] for r in targets.target_rows(tmp_path)} == {"–"}
    assert targets.markdown([]).startswith("| issue | target |")


def test_a_released_set_is_read_from_its_gathered_files(tmp_path):
    """paper/results/ ships the gathered stability/<measure>.parquet (schema-checked, as ``gather``
    writes it), not the per-run files."""
    from armswing.analysis.schema import write_parquet
    from armswing.analysis.stability import SCHEMAS

    fill = {"float64": 0.0, "int64": 0, "bool": False, "string": ""}
    _write(tmp_path)
    per_run = {(r["target"], r["mode"]): r["value"] for r in targets.target_rows(tmp_path)}
    for measure in ("flat_60s", "relief_ladder", "step_tolerance"):
        files = sorted((tmp_path / "stability").glob(f"*/seed*/{measure}.parquet"))
        df = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)
        for c in SCHEMAS[measure].columns:  # the columns the fixture leaves out, at a neutral value
            if c.name not in df:
                df[c.name] = fill[c.dtype]
        write_parquet(df, tmp_path / "stability" / f"{measure}.parquet", SCHEMAS[measure], {"measure": measure})
        for f in files:
            f.unlink()
    gathered = {(r["target"], r["mode"]): r["value"] for r in targets.target_rows(tmp_path)}
    assert gathered == per_run and gathered[("relief ladder: pairs covering 20 m at 10 mm RMS", "normal")] == "7 of 10 (70%)"


def _parquet(path: Path, **columns):
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(columns).to_parquet(path)


def _ladder(mode: str, levels: dict[float, int], pairs: int = 10) -> pd.DataFrame:
    """``pairs`` rows per level, the first ``levels[rms]`` of them covering 20 m."""
    return pd.DataFrame([{"mode": mode, "seed": k % 2, "rms_m": rms, "covers": k < n}
                         for rms, n in levels.items() for k in range(pairs)])


def _write_shared_legs(root: Path):
    """A tiny shared-legs set: normal seeds 0–1, anti-normal 0–4, fixed 0–1 (with their parents)."""
    seeds = {"normal": [0, 1], "anti_normal": [0, 1, 2, 3, 4], "fixed": [0, 1]}
    (root / "walk_check").mkdir(parents=True)
    (root / "walk_check" / "summary.json").write_text(json.dumps({"modes": {
        "normal": {"flat_passing_seeds": [0, 1], "flat_trained_seeds": [0, 1]},
        "anti_normal": {"flat_passing_seeds": [0, 1, 2, 3], "flat_trained_seeds": [0, 1, 2, 3, 4]},
        "fixed": {"flat_passing_seeds": [0], "flat_trained_seeds": [0, 1]}}}))
    generation = {"normal": [25, 19], "anti_normal": [20, 30, 40, 50, 60], "fixed": [99, 99]}
    minutes = {"normal": [10, 30], "anti_normal": [5, 10, 15, 20, 25], "fixed": [10, 10]}
    for mode, mode_seeds in seeds.items():
        for seed in mode_seeds:
            d = root / "train" / mode / f"seed{seed}"
            d.mkdir(parents=True)
            (d / "provenance.json").write_text(json.dumps({
                "init": {"from": "shared_legs", "parent": f"results/train/fixed/seed{seed}/parent/policy.pt"},
                "returned_policy": {"generation": generation[mode][seed], "attempt": 0},
                "wall_s_all_attempts": 60.0 * minutes[mode][seed], "time_to_walk": None}))
    for seed, wall in ((0, 3600.0), (1, 7200.0)):
        d = root / "train" / "fixed" / f"seed{seed}" / "parent"
        d.mkdir(parents=True)
        (d / "provenance.json").write_text(json.dumps({"init": {"from": "scratch"}, "wall_s_all_attempts": wall}))
    arm = [{"mode": "normal", "seed": 0, "walked": True, "arm_phase_corr_right": 0.9, "arm_phase_corr_left": 0.8},
           {"mode": "normal", "seed": 1, "walked": True, "arm_phase_corr_right": 0.6, "arm_phase_corr_left": 0.4}]
    arm += [{"mode": "anti_normal", "seed": s, "walked": True, "arm_phase_corr_right": 0.7,
             "arm_phase_corr_left": 0.5 if s < 4 else 0.2} for s in seeds["anti_normal"]]
    (root / "stats").mkdir()
    (root / "stats" / "numbers.json").write_text(json.dumps({"arm_phase": {
        "rows": arm, "median_rom_rad": {"anti_normal": 0.65, "normal": 1.2},
        "rom_ratio_anti_normal_to_normal": 0.65 / 1.2}}))
    stab = root / "stability"
    _ladder("normal", {0.0025: 9, 0.005: 8, 0.01: 6, 0.02: 3}).to_parquet(
        _mkdir(stab / "normal" / "seed0") / "relief_ladder.parquet")
    _ladder("anti_normal", {0.01: 3}).to_parquet(_mkdir(stab / "anti_normal" / "seed0") / "relief_ladder.parquet")
    _ladder("fixed", {0.01: 5}).to_parquet(_mkdir(stab / "fixed" / "seed0") / "relief_ladder.parquet")
    _ladder("fixed", {0.01: 4}).to_parquet(_mkdir(stab / "fixed" / "seed0" / "parent") / "relief_ladder.parquet")
    for seed, lateral in ((0, [10.0, 11.0, 30.5, 31.0, 32.0]), (1, [9.0, 9.5, 11.5])):
        _parquet(stab / "normal" / f"seed{seed}" / "push_tolerance.parquet", mode="normal", seed=seed,
                 direction=["lateral"] * len(lateral) + ["sagittal"], tolerance_ns=lateral + [1.0])
    _parquet(stab / "fixed" / "seed0" / "push_tolerance.parquet", mode="fixed", seed=0,
             direction=["lateral", "lateral"], tolerance_ns=[7.0, 8.0])
    _parquet(stab / "normal" / "seed0" / "sensitivity.parquet", mode="normal", seed=[0, 1, 2],
             gait_sensitivity=[1.0, 2.0, 3.0])
    _parquet(stab / "anti_normal" / "seed0" / "sensitivity.parquet", mode="anti_normal", seed=[0, 1],
             gait_sensitivity=[4.0, 6.0])
    _parquet(root / "before.parquet", mode=["normal"] * 3 + ["anti_normal", "fixed"], seed=[0, 1, 2, 0, 0],
             gait_sensitivity=[2.4, 2.6, 2.5, 5.5, 1.0])


def _mkdir(path: Path) -> Path:
    path.mkdir(parents=True, exist_ok=True)
    return path


def test_issue_38_and_39_targets_by_hand(tmp_path):
    _write_shared_legs(tmp_path)
    rows = {(r["target"], r["mode"]): r for r in targets.target_rows(tmp_path, tmp_path / "before.parquet")}

    def check(target, mode, value, verdict):
        assert (rows[(target, mode)]["value"], rows[(target, mode)]["verdict"]) == (value, verdict), (target, mode)

    # issue 38: walk-check (fixed needs 5 of 5), in phase on both sides at ≥ 0.5 (0.5 itself counts)
    check("walk-check, 20 s flat", "anti_normal", "4 of 5 (first attempt: 4)", "met")
    check("walk-check, 20 s flat", "fixed", "1 of 2 (first attempt: 1)", "missed")
    check("walk-check seeds in phase, both shoulders ≥ 0.5", "anti_normal", "4 of 5", "met")
    check("walk-check seeds in phase, both shoulders ≥ 0.5", "normal", "1 of 2", "missed")  # seed 1's left +0.4
    check("shoulder range, anti-normal (median of seeds)", "anti_normal", "0.65 rad", "met")
    check("shoulder range, anti-normal / normal (medians)", "anti_normal", "0.54", "missed")  # 0.65 / 1.2
    check("returned policy's generation in its continuation", "anti_normal",
          "seed 0: 20, seed 1: 30, seed 2: 40, seed 3: 50, seed 4: 60", "met")
    check("returned policy's generation in its continuation", "normal", "seed 0: 25, seed 1: 19", "missed")
    # continuation minutes: median of 10 and 30 is 20 (≤ 20); anti-normal's of 5 … 25 is 15
    check("continuation trainer minutes, median of runs", "normal", "20.0 (2 runs)", "met")
    check("continuation trainer minutes, median of runs", "anti_normal", "15.0 (5 runs)", "met")
    # all runs 40 + 75 + 20 min, parents 60 + 120 min: 315 min over 2 cores = 2.6 h
    check("training, all runs' trainer minutes / 2 cores", "all", "2.6 h (9 runs + 2 parents, 315 min)", "met")
    # relief at 1 cm against the parents' 4 of 10: normal +20 points, anti-normal exactly −10 (still met)
    check("relief at 10 mm vs fixed parents", "normal", "6 of 10 (60%) vs 4 of 10 (40%): +20 pts", "met")
    check("relief at 10 mm vs fixed parents", "anti_normal", "3 of 10 (30%) vs 4 of 10 (40%): -10 pts", "met")
    # issue 39: relief pooled per mode; 90 % and 60 % and 30 % exactly meet, 80 % misses
    check("relief ladder: pairs covering 20 m at 2.5 mm RMS", "normal", "9 of 10 (90%)", "met")
    check("relief ladder: pairs covering 20 m at 5 mm RMS", "normal", "8 of 10 (80%)", "missed")
    check("relief ladder: pairs covering 20 m at 10 mm RMS", "normal", "6 of 10 (60%)", "met")
    check("relief ladder: pairs covering 20 m at 20 mm RMS", "normal", "3 of 10 (30%)", "met")
    check("relief ladder (stretch): pairs covering 20 m at 20 mm RMS", "normal", "3 of 10 (30%)", "missed")
    check("relief ladder: pairs covering 20 m at 2.5 mm RMS", "anti_normal", "–", "–")
    # lateral push: seed medians 30.5 and 9.5 → 20.0 (pooled it would be 11.25); the sagittal push is left out
    check("lateral push tolerance, median of seed medians", "normal", "20.0 N·s", "met")
    check("lateral push tolerance, median of seed medians", "fixed", "7.5 N·s", "missed")
    check("lateral push tolerance, median of seed medians", "anti_normal", "–", "–")
    # gait sensitivity: normal median 2 vs before 2.5 is exactly 20 % below; anti-normal 5 vs 5.5 is 9 %
    check("gait sensitivity, median of policies", "normal", "2 vs before 2.5 (-20%)", "met")
    check("gait sensitivity, median of policies", "anti_normal", "5 vs before 5.5 (-9%)", "missed")
    check("gait sensitivity, median of policies", "fixed", "no sensitivity rows", "–")


def test_without_parents_ladder_or_baseline_the_rows_say_so(tmp_path):
    _write_shared_legs(tmp_path)
    (tmp_path / "stability" / "fixed" / "seed0" / "parent" / "relief_ladder.parquet").unlink()
    rows = {(r["target"], r["mode"]): r for r in targets.target_rows(tmp_path)}
    # compared with the set's fixed mode instead (5 of 10): anti-normal's 30 % is 20 points below
    row = rows[("relief at 10 mm vs the set's fixed mode (no parents' ladder)", "anti_normal")]
    assert (row["value"], row["verdict"]) == ("3 of 10 (30%) vs 5 of 10 (50%): -20 pts", "missed")
    row = rows[("gait sensitivity, median of policies", "normal")]
    assert (row["value"], row["verdict"]) == ("2; no baseline (none given)", "–")
    # the parents' ladder given on the command line
    parents = tmp_path / "parents.parquet"
    _ladder("fixed", {0.01: 1}).to_parquet(parents)
    rows = {(r["target"], r["mode"]): r for r in targets.target_rows(tmp_path, parents_ladder=parents)}
    assert rows[("relief at 10 mm vs fixed parents", "anti_normal")]["value"] == "3 of 10 (30%) vs 1 of 10 (10%): +20 pts"


def test_main_prints_the_table(tmp_path, capsys):
    _write_shared_legs(tmp_path)
    out = tmp_path / "targets.md"
    assert targets.main(["--results", str(tmp_path), "--baseline", str(tmp_path / "before.parquet"),
                         "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("| issue | target |") and out.read_text() == printed
    assert "| 39 | gait sensitivity, median of policies | normal | 2 vs before 2.5 (-20%) | ≤ 0.8 × before | met |" in printed
