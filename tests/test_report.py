"""The HTML report from a small fixture: every table and figure, banners, and a clean headless Chromium load."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from armswing.analysis import claims
from armswing.report import build, fmt, tables
from conftest import CONFIG, synthetic_upstream

TABLE_IDS = ("claims-table", "table1-table", "arm-phase-table", "table6-table", "table6-tests", "sac-table", "table7-table", "table8-table", "energy-table",
             "collins-table", "tests-table", "beyond-table", "versions-table", "benchmarks-table")


pytestmark = pytest.mark.xdist_group("synthetic_chain")  # one chain per worker, shared with test_figures


def _chain(root, **fixture_kwargs):
    return _report(synthetic_upstream(root, **fixture_kwargs))


def _report(root):
    bench = root / "benchmarks" / "metrics"
    bench.mkdir(parents=True)
    (bench / "metrics.tsv").write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t300.1\n")
    dev = root / "DEVIATIONS.md"
    dev.write_text("# Deviations\n\n## A1 — a choice\n- **choice**: `x`\n- reason\n")
    walk = root / "walk_check"
    walk.mkdir()
    shutil.copy(root / "figures" / "fig4.png", walk / "filmstrip_normal.png")   # any PNG stands in
    out = root / "report" / "index.html"
    assert build.main(["--config", CONFIG, "--stats-dir", str(root / "stats"), "--figures-dir", str(root / "figures"),
                       "--reported", "paper/reported.yaml", "--out", str(out),
                       "--benchmarks-dir", str(root / "benchmarks"), "--deviations", str(dev),
                       "--walk-check-dir", str(walk)]) == 0
    return out


@pytest.fixture(scope="module")
def report(synthetic_chain):
    return _report(synthetic_chain)


def test_report_has_every_table_and_figure(report):
    text = report.read_text()
    for tid in TABLE_IDS:
        assert f'id="{tid}"' in text, tid
    # fig3, fig4, flat-vs-rough, stability-vs-relief, filmstrip
    assert len(re.findall(r'<img src="data:image/png;base64,', text)) == 5
    assert 'id="stability-table"' in text and 'id="table8-ladder"' in text  # issue 24's section (no data here)
    assert 'id="filmstrip_normal"' in text
    assert "http://" not in text and "https://" not in text          # self-contained
    assert "SYNTHETIC INPUT" in text and "WHAT DID NOT WALK" not in text
    assert "8760" in text and "1.5423" in text and "0.4517" in text  # the paper's numbers beside ours
    assert "<h4>A1 — a choice</h4>" in text and "0:00:12" in text


def test_every_claim_has_a_computed_verdict(report):
    text = report.read_text()
    rows = re.findall(r'<tr class="(reproduced|notreproduced|inconclusive)"><td>(C\d+)</td>', text)
    assert [r[1] for r in rows] == [c.claim_id for c in claims.CLAIMS]


def test_report_names_its_result_set_and_compares_with_the_shipped_tables(report, tmp_path):
    root = report.parents[1]
    release = tmp_path / "release"
    shutil.copytree(root / "stats", release / "stats")
    (release / "MANIFEST").write_text('set: "partial (1 runs: normal/seed0)"\ntraining_git_sha: "abc123"\n'
                                      'config_hash: "c0ffee"\nreleased_utc: "2026-12-18 02:00"\n')
    args = ["--config", CONFIG, "--stats-dir", str(root / "stats"), "--figures-dir", str(root / "figures"),
            "--reported", "paper/reported.yaml", "--release-dir", str(release), "--policies-dir", str(tmp_path)]
    assert build.main([*args, "--out", str(tmp_path / "same.html")]) == 0
    text = (tmp_path / "same.html").read_text()
    assert 'id="result-set"' in text and "every compared table is equal" in text
    assert "released 2026-12-18 02:00 UTC" in text
    table7 = (release / "stats" / "table7.csv").read_text().splitlines()
    table7[1] = table7[1].replace(table7[1].split(",")[2], "999", 1)  # one number of the first row
    (release / "stats" / "table7.csv").write_text("\n".join(table7) + "\n")
    assert build.main([*args, "--out", str(tmp_path / "differs.html")]) == 0
    text = (tmp_path / "differs.html").read_text()
    assert "every compared table is equal" not in text
    assert re.search(r"table7\.csv: <b>differs</b> in \w+", text)

def test_banner_when_policies_fall(tmp_path):
    text = _chain(tmp_path, fall_at_s=1.0).read_text()
    assert "WHAT DID NOT WALK, BY TERRAIN" in text and "100 % of the rollouts fell" in text
    assert "and 0 of 6 flat rollouts stayed up" in text


def test_relative_difference_and_formatting():
    assert fmt.rel_diff(1.1, 1.0) == pytest.approx(0.1)
    assert fmt.rel_diff(None, 1.0) is None and fmt.rel_diff(1.0, 0) is None
    assert fmt.fmt(float("nan")) == "–" and fmt.fmt(1.23456) == "1.235"
    assert fmt.markdown_to_html("## T\n- a `b`\n\ntext") == "<h4>T</h4>\n<ul>\n<li>a <code>b</code></li>\n</ul>\n<p>text</p>"



def test_markdown_continues_wrapped_bullets_and_draws_pipe_tables():
    # the decision records' shape: a bullet wrapped onto an indented line, and the summary table
    got = fmt.markdown_to_html("- **Ours:** x\n  continues\n- y\n\n| ID | key |\n|---|---|\n| D-1 | `a` |\npara")
    assert got == ("<ul>\n<li><b>Ours:</b> x continues</li>\n<li>y</li>\n</ul>\n<table>\n<tr><th>ID</th><th>key</th></tr>\n"
                   "<tr><td>D-1</td><td><code>a</code></td></tr>\n</table>\n<p>para</p>")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Debian chromium not installed (apt-get install -y chromium)")
def test_report_opens_in_headless_chromium_without_errors(report, tmp_path):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0", "--dump-dom",
           report.resolve().as_uri()]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert 'id="table8-table"' in res.stdout
    page_errors = [line for line in res.stderr.splitlines()
                   if "CONSOLE" in line or "Uncaught" in line or "Failed to load resource" in line
                   or "net::ERR" in line]
    assert page_errors == []


def test_table1_outside_by_by_hand():
    assert tables.outside_by(0.0, 1.0, -0.5, 1.5) == (0.0, 0.0)
    assert tables.outside_by(-0.7, 1.0, -0.5, 1.5) == pytest.approx((0.2, 0.0))
    assert tables.outside_by(0.0, 0.15, 0.0, 0.05) == pytest.approx((0.0, 0.1))
    numbers = {"table1": {"normal": {"reward_vertical": {"p01": 0.0, "p99": 0.15}},
                          "anti_normal": {"reward_vertical": {"p01": -0.01, "p99": 0.02}}}}
    reported = {"table1": {"rows": {"reward_vertical": {"row": "Vertical", "low": 0, "high": 0.05},
                                    "reward_arm_symmetry": {"row": "Symmetry", "low": 0, "high": 0.8}}}}
    rows = tables.table1_rows(numbers, reported)
    assert rows[0]["paper"] == "0 to 0.05" and [c["outside"] for c in rows[0]["cells"]] == [
        "above by 0.1", "below by 0.01", "–"]
    assert rows[1]["cells"][2]["outside"] == "no arm terms"


def test_report_shows_table1_and_the_arm_phase_per_seed(report):
    text = report.read_text()
    table = text[text.index('id="table1-table"'):]
    table = table[:table.index("</table>")]
    assert "-1000 to 4000" in table and "Arm–leg antiphase" in table
    phase = text[text.index('id="arm-phase-table"'):]
    phase = phase[:phase.index("</table>")]
    assert phase.count("<tr>") == 1 + 6  # a header and 3 modes × 2 seeds
    assert "arm_leg_phase_correlation" in text


def test_arm_phase_verdict_and_the_anti_normal_finding():
    numbers = {"arm_phase": {"target_corr": 0.5, "target_rom_ratio": 0.6, "median_rom_rad": {},
                             "phase_target_met": {"anti_normal": False, "normal": True}}}
    summary = tables.arm_phase_summary(numbers)
    assert summary["verdict"] == "Normal yes; Anti-normal no"  # in the modes' order
    assert summary["anti_normal_missed"] is True
    assert summary["ratio_verdict"] == "–"  # no ratio measured
    numbers["arm_phase"]["rom_ratio_met"] = False  # stats.arm_phase_numbers' verdict, e.g. 0.54 < 0.6
    assert tables.arm_phase_summary(numbers)["ratio_verdict"] == "missed"
    numbers["arm_phase"]["rom_ratio_met"] = True
    assert tables.arm_phase_summary(numbers)["ratio_verdict"] == "met"
    numbers["arm_phase"]["phase_target_met"]["anti_normal"] = True
    assert tables.arm_phase_summary(numbers)["anti_normal_missed"] is False
    assert tables.arm_phase_summary({})["verdict"] == "–" and not tables.arm_phase_summary({})["anti_normal_missed"]


def test_the_sac_half_per_seed_and_whether_it_ever_entered():
    """The SAC half (issue 24): each seed's injected generations; 'never' only when counted and all 0."""
    runs = [{"mode": "normal", "seed": 1, "sac_injected": 0.0, "generations": 850},
            {"mode": "normal", "seed": 0, "sac_injected": 0.0, "generations": 850},
            {"mode": "fixed", "seed": 0, "sac_injected": float("nan"), "generations": 850}]
    sac = tables.sac_rows({"runs": runs})
    assert sac["rows"] == [{"mode": "Normal", "cells": "seed 0: 0 of 850; seed 1: 0 of 850"},
                           {"mode": "Fixed arms", "cells": "seed 0: –"}]
    assert sac["recorded"] and sac["never"]
    runs[0]["sac_injected"] = 149.0
    sac = tables.sac_rows({"runs": runs})
    assert not sac["never"] and sac["rows"][0]["cells"] == "seed 0: 0 of 850; seed 1: 149 of 850"
    assert tables.sac_rows({"runs": runs[2:]}) == {"rows": [{"mode": "Fixed arms", "cells": "seed 0: –"}],
                                                  "recorded": False, "never": False}


def test_the_report_says_when_no_run_records_injections(report):
    text = report.read_text()
    section = text[text.index('id="sac-half"'):text.index('id="table7"')]
    assert "records no injections" in section and section.count("<tr>") == 1 + 3  # header + 3 modes


def test_training_attempts_per_seed_from_provenance(tmp_path):
    """Issue 24's 'how many pass on their first attempt': read from each run's provenance.json."""
    import json

    def write(mode, seed, doc):
        d = tmp_path / mode / f"seed{seed}"
        d.mkdir(parents=True)
        (d / "provenance.json").write_text(json.dumps(doc))

    walked = {"generation": 268, "wall_s": 1200.0, "env_steps": 1, "vy_mps": 1.8}
    write("normal", 0, {"time_to_walk": walked, "returned_policy": {"attempt": 0}, "wall_s_all_attempts": 3600.0,
                        "attempts": [{"attempt": 0, "time_to_walk": walked}]})
    second = {**walked, "generation": 438, "attempt": 1, "wall_s": 2400.0}
    write("normal", 1, {"time_to_walk": second, "returned_policy": {"attempt": 1}, "wall_s_all_attempts": 4800.0,
                        "attempts": [{"attempt": 0, "time_to_walk": None}, {"attempt": 1, "time_to_walk": second}]})
    write("fixed", 0, {"time_to_walk": None, "returned_policy": {}})  # one attempt (no restarts), never walked
    config = {"modes": ["normal", "fixed"], "seeds": [0, 1], "seeds_by_mode": {}}
    got = tables.attempt_rows(config, tmp_path)
    assert [(r["mode"], r["seed"], r["attempts"], r["returned"], r["first"], r["walks_at"], r["minutes"])
            for r in got["rows"]] == [
        ("Normal", 0, 1, 0, "yes", "generation 269 of attempt 0, 20.0 min", "60.0"),
        ("Normal", 1, 2, 1, "no", "generation 439 of attempt 1, 40.0 min", "80.0"),
        ("Fixed arms", 0, 1, 0, "no", "never", "–")]  # fixed seed 1 has no provenance: left out
    assert got["summary"] == [{"mode": "Normal", "text": "2 of 2 seeds' walk probe passed; 1 on the first attempt"},
                              {"mode": "Fixed arms", "text": "0 of 1 seeds' walk probe passed; 0 on the first attempt"}]
    assert tables.attempt_rows(config, None) == {"rows": [], "summary": []}
    # the template's section renders them: one row per run, the per-mode summary in its text
    import jinja2

    template = (Path(build.__file__).parent / "templates" / "_table6.html.j2").read_text()
    block = template[template.index('<h3 id="attempts">'):template.index('<h3 id="sac-half">')]
    html_text = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(block).render(attempts=got)
    assert html_text.count("<tr>") == 1 + 3 and "1 on the first attempt" in html_text
    empty = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(block).render(
        attempts=tables.attempt_rows(config, None))
    assert "No provenance files" in empty and "<table" not in empty


# ------------------------------------------------------------------- issue 40: banner, timing, clips

def test_banner_says_per_terrain_what_walked_and_what_fell():
    from armswing.report.banner import banner

    numbers = {"table7": {m: {"V_y": {"n": 5, "n_fell": int(m == "anti_normal")}} for m in ("normal", "anti_normal", "fixed")},
               "table8": {m: {"V_y": {"n": 5, "n_fell": 24, "n_rollouts": 25}} for m in ("normal", "anti_normal", "fixed")}}
    summary = {"modes": {"normal": {"flat_passing_seeds": [0, 1, 2, 3, 4], "flat_trained_seeds": [0, 1, 2, 3, 4], "flat_pass": True},
                         "anti_normal": {"flat_passing_seeds": [1, 3], "flat_trained_seeds": [0, 1, 2, 3, 4], "flat_pass": False},
                         "fixed": {"flat_passing_seeds": [0, 1, 2, 3, 4], "flat_trained_seeds": [0, 1, 2, 3, 4], "flat_pass": True}},
               "criteria": {"rough_distance_m": 20.0}, "rough_success_fraction": 0.04, "rough_pass": False}
    config = {"evaluate": {"horizon_s": 20.0}, "env": {"terrain_rms_height_m": 0.02}}
    got = banner(numbers, summary, config)
    flat, rough = got["lines"]
    assert flat["text"] == ("walk-check passes 12 of 15 seeds (Normal 5 of 5, Anti-normal 2 of 5, Fixed arms 5 of 5), "
                            "and 14 of 15 flat rollouts stayed up 20 s")
    assert rough["terrain"] == "rough (Table 8's track, 20 mm RMS)"
    assert rough["text"] == "72 of 75 rollouts fell; walk-check: 4 % of its rough rollouts covered 20.0 m"
    assert flat["warn"] and rough["warn"] and got["warn"]
    summary["modes"]["anti_normal"].update(flat_passing_seeds=[0, 1, 2, 3, 4], flat_pass=True)
    numbers["table7"]["anti_normal"]["V_y"]["n_fell"] = 0
    assert not banner(numbers, summary, config)["lines"][0]["warn"]  # every seed walks, none fell: no warning


def test_the_report_banner_names_both_terrains(report):
    text = report.read_text()
    banner = text[text.index('id="banner"'):text.index('<h2 id="summary">')]
    assert 'id="banner-flat"' in banner and 'id="banner-rough"' in banner
    assert "<b>flat:</b>" in banner and "<b>rough (Table 8&#39;s track" in banner
    assert 'href="#table8-ladder"' in banner


def test_timing_table_has_one_row_per_rule_and_folds_the_jobs(report):
    from armswing.report.provenance import hms, timing_by_rule

    jobs = [{"rule": "evaluate", "job": "evaluate/normal/seed0/flat", "s": "61.2", "max_rss": "300.5"},
            {"rule": "evaluate", "job": "evaluate/normal/seed0/rough0", "s": "3600.4", "max_rss": "NA"},
            {"rule": "report", "job": "report/report", "s": "NA", "max_rss": "NA"}]
    assert timing_by_rule(jobs) == [
        {"rule": "evaluate", "jobs": 2, "total": "1:02:42", "max": "1:00:00", "max_rss": "300"},
        {"rule": "report", "jobs": 1, "total": "–", "max": "–", "max_rss": "–"}]
    assert hms(59.6) == "0:01:00"
    text = report.read_text()
    timing = text[text.index('id="timing-table"'):]
    assert timing[:timing.index("</table>")].count("<tr>") == 1 + 1  # header + the one rule (metrics)
    details = text[text.index('id="timing-table"'):text.index('<h3>Configuration</h3>')]
    assert "<details><summary>1 jobs, one row each</summary>" in details and 'id="benchmarks-table"' in details


def test_guard_seed_is_the_passing_seed_that_walks_from_most_start_states():
    from armswing.resultset import guard_seed

    summary = {"modes": {"anti_normal": {"flat_passing_seeds": [1, 3, 4]}, "fixed": {"flat_passing_seeds": []}},
               "robustness": {"flat_walks_from": {"anti_normal": {"0": 16, "1": 10, "3": 12, "4": 12},
                                                  "fixed": {"0": 2, "1": 5}}}}
    assert guard_seed(summary, "anti_normal", [0, 1, 2, 3, 4]) == (3, True)  # 0 walks from more but fails; tie 3 vs 4
    assert guard_seed(summary, "anti_normal", [0, 1]) == (1, True)
    assert guard_seed(summary, "fixed", [0, 1]) == (1, False)  # none passes: the closest
    assert guard_seed(summary, "normal", []) == (None, False)


def test_relief_choice_is_the_lowest_level_it_covers_and_the_clip_window():
    from armswing.report.clips import clip_window, relief_choice

    rows = [{"mode": "normal", "seed": 2, "rms_m": rms, "terrain_index": k, "terrain_seed": 10 + k, "covers": cov}
            for rms, k, cov in ((0.005, 0, False), (0.005, 1, True), (0.0025, 0, False), (0.0025, 1, False),
                                (0.0025, 2, True), (0.01, 0, True))]
    assert relief_choice(rows, "normal", 2) == {"rms_m": 0.0025, "terrain_index": 2, "terrain_seed": 12, "covers": True}
    none = [{**r, "covers": False} for r in rows]
    assert relief_choice(none, "normal", 2) == {"rms_m": 0.0025, "terrain_index": 0, "terrain_seed": 10, "covers": False}
    assert relief_choice(rows, "fixed", 2) is None
    # 20 s at 40 Hz, 6 s from 2 s at 20 fps: every 2nd state of 80..319; a 3 s rollout shows its last 3 s
    assert clip_window(800, 0.025, 2.0, 6.0, 20) == list(range(80, 320, 2))
    assert clip_window(120, 0.025, 2.0, 6.0, 20) == list(range(0, 120, 2))


SHIPPED = Path(__file__).resolve().parents[1] / "paper" / "results"


@pytest.fixture(scope="module")
def shipped_clips(tmp_path_factory):
    """The real clips CLI on one shipped mode with a short window and small frames (fast; EGL as the filmstrips)."""
    if not (SHIPPED / "walk_check" / "summary.json").is_file() or not (SHIPPED / "stability" / "relief_ladder.parquet").is_file():
        pytest.skip("no released result set with walk-check and relief ladder at paper/results")
    import yaml

    from armswing.report import clips

    root = tmp_path_factory.mktemp("clips")
    config = yaml.safe_load((SHIPPED / "config.yaml").read_text())
    config.update(modes=["anti_normal"], clips={"start_s": 2.0, "duration_s": 1.0, "fps": 10, "width": 96, "height": 72,
                                                "quality": 50})
    cfg = root / "config.yaml"
    cfg.write_text(yaml.safe_dump(config))
    assert clips.main(["--config", str(cfg), "--policies-dir", str(SHIPPED / "train"),
                       "--walk-check-summary", str(SHIPPED / "walk_check" / "summary.json"),
                       "--relief-ladder", str(SHIPPED / "stability" / "relief_ladder.parquet"),
                       "--out-dir", str(root / "report")]) == 0
    return root / "report"


def _frames(path):
    from PIL import Image, ImageSequence

    return np.stack([np.asarray(f.convert("RGB"), dtype=float) for f in ImageSequence.Iterator(Image.open(path))])


def test_clips_are_present_and_their_frames_are_not_blank(shipped_clips):
    import json

    doc = json.loads((shipped_clips / "clips.json").read_text())
    rec = doc["modes"]["anti_normal"]
    summary = json.loads((SHIPPED / "walk_check" / "summary.json").read_text())
    from armswing.resultset import guard_seed, trained_seeds

    assert rec["seed"] == guard_seed(summary, "anti_normal", trained_seeds(SHIPPED / "train", "anti_normal"))[0]
    assert rec["relief"]["covers"] and rec["relief"]["rms_m"] > 0
    for kind in ("flat", "relief"):
        frames = _frames(shipped_clips / f"clip_anti_normal_{kind}.webp")
        assert frames.shape == (10, 72, 96, 3) and rec[kind]["frames"] == 10
        assert frames.std(axis=(1, 2, 3)).min() > 10  # every frame shows something: pixels vary within it
        assert np.abs(frames[1:] - frames[:-1]).mean(axis=(1, 2, 3)).min() > 0.5  # and the robot moves between frames


def test_the_report_shows_the_clips_first(shipped_clips, synthetic_chain):
    root = synthetic_chain
    out = shipped_clips / "index.html"  # beside the clips, as in results/report/
    assert build.main(["--config", CONFIG, "--stats-dir", str(root / "stats"), "--figures-dir", str(root / "figures"),
                       "--reported", "paper/reported.yaml", "--clips-dir", str(shipped_clips), "--out", str(out)]) == 0
    text = out.read_text()
    assert text.index('id="clips"') < text.index('<h2 id="summary">')
    assert '<img src="clip_anti_normal_flat.webp"' in text and '<img src="clip_anti_normal_relief.webp"' in text
    assert "relief level" in text and "mm RMS" in text


def test_the_protocol_section_shows_the_comparison_summary(synthetic_chain, tmp_path):
    """Issue 38: the report shows `armswing protocol`'s summary.csv (both protocols, both swinging modes) when given."""
    from armswing.report.protocol_table import protocol_rows

    proto = tmp_path / "protocol"
    proto.mkdir()
    (proto / "summary.csv").write_text(
        "protocol,mode,seeds,V_y,abs_X,abs_P_per_V_y,abs_tau_per_V_y,CoT,arm_phase_corr_right,arm_phase_corr_left,"
        "shoulder_rom_rad,covers_10mm\n"
        "this set (train.init shared_legs),anti_normal,5,1.31,0.1,400,180,1.0,0.77,0.74,1.07,0.2\n"
        "from scratch (protocol.scratch_dir),anti_normal,5,1.36,0.1,420,182,1.0,0.03,0.09,0.79,0.08\n")
    rows = protocol_rows(proto)
    assert [r["mode"] for r in rows["rows"]] == ["anti_normal", "anti_normal"] and rows["rows"][0]["cells"][-1] == "20%"
    assert protocol_rows(tmp_path / "none") is None
    out = tmp_path / "index.html"
    assert build.main(["--config", CONFIG, "--stats-dir", str(synthetic_chain / "stats"),
                       "--figures-dir", str(synthetic_chain / "figures"), "--reported", "paper/reported.yaml",
                       "--out", str(out), "--protocol-dir", str(proto)]) == 0
    text = out.read_text()
    assert 'id="protocol-table"' in text and "this set (train.init shared_legs)" in text and "1.07" in text
