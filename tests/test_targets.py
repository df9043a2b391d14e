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


def test_an_empty_result_set_gives_dashes_not_errors(tmp_path):
    assert {r["verdict"] for r in targets.target_rows(tmp_path)} == {"–"}
    assert targets.markdown([]).startswith("| target |")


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
