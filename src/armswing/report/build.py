"""The self-contained HTML report: our Tables 6–8 beside the paper's, computed claim verdicts,
the Collins 2009 comparison, figures (embedded PNG), provenance and deviations.

``armswing report --config FILE --stats-dir DIR --figures-dir DIR --reported paper/reported.yaml
--out FILE [--benchmarks-dir DIR] [--deviations FILE] [--walk-check-dir DIR] [--arm-ablation-dir DIR]``

Every number comes from ``numbers.json`` (ours) or ``reported.yaml`` (the paper's); the template
only formats them.
"""

from __future__ import annotations

import argparse
import base64
import csv
import html
import json
import math
import platform
import re
import sys
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

import jinja2
import yaml

from armswing.io import atomic_write
from armswing.provenance import git_state
from armswing.report.arm_ablation import arm_ablation_section

MODES = ("normal", "anti_normal", "fixed")
MODE_LABEL = {"normal": "Normal", "anti_normal": "Anti-normal", "fixed": "Fixed arms"}
TABLE_METRICS = ("V_y", "abs_V_x", "dz", "abs_X", "abs_P", "abs_P_per_V_y", "abs_tau", "abs_tau_per_V_y")
METRIC_LABEL = {
    "V_y": "V<sub>y</sub> (m/s)", "abs_V_x": "|V<sub>x</sub>| (m/s)", "dz": "dz (m)", "abs_X": "|X| (m)",
    "abs_P": "|P| (W)", "abs_P_per_V_y": "|P|/V<sub>y</sub> (J/m)", "abs_tau": "|τ| (N·m)",
    "abs_tau_per_V_y": "|τ|/V<sub>y</sub> (N·m·s/m)", "W_step": "W<sub>step</sub> (J/step)",
    "W_dist": "W<sub>dist</sub> (J/m)", "CoT": "CoT (–)", "average_reward": "average reward", "q0": "Q0",
    "free_moment_peak": "peak free moment (N·m)", "free_moment_rms": "RMS free moment (N·m)",
    "angmom_z_range": "range of L<sub>z</sub> (kg·m²/s)", "step_count": "steps", "cadence": "cadence (steps/min)",
    "stride_length": "stride length (m)", "plateau_generation": "plateau generation",
    "elite_reward": "elite reward",
}
PACKAGES = ("armswing", "numpy", "scipy", "pandas", "pyarrow", "matplotlib", "jinja2", "torch", "mujoco",
            "gymnasium", "snakemake")
FIGURES = (("fig3", "Figure 3 — learning, steady-state gait and energy economy (flat)"),
           ("fig4", "Figure 4 — event-aligned phase portraits"),
           ("fig_flat_vs_rough", "Beyond the paper — seed-level metrics, flat vs rough"),
           ("fig_stability_relief", "Beyond the paper — stability vs relief, by arm mode (issue 24)"))


# ---------------------------------------------------------------------------- formatting
def fmt(x: Any, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; '–' for missing/NaN."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}g}"


def fmt_paper(x: Any) -> str:
    """A transcribed paper value exactly as written in reported.yaml."""
    return "–" if x is None else str(x)


def rel_diff(ours: Any, paper: Any) -> float | None:
    """(ours − paper) / |paper|; None when either is missing or the paper's value is 0."""
    if ours is None or paper is None or not paper:
        return None
    if isinstance(ours, float) and not math.isfinite(ours):
        return None
    return (float(ours) - float(paper)) / abs(float(paper))


def fmt_pct(x: float | None) -> str:
    return "–" if x is None else f"{100 * x:+.1f} %"


def fmt_p(p: Any) -> str:
    if p is None or (isinstance(p, float) and not math.isfinite(p)):
        return "–"
    return f"{p:.2g}" if p < 0.001 else f"{p:.3f}"


def markdown_to_html(text: str) -> str:
    """A small Markdown subset, escaped: headings, bullet lists (an indented line continues the item above),
    pipe tables, paragraphs, `code` and **bold**."""
    out: list[str] = []
    para: list[str] = []
    items: list[str] = []
    table: list[list[str]] = []

    def inline(s: str) -> str:
        s = html.escape(s)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)

    def flush():
        if para:
            out.append(f"<p>{inline(' '.join(para))}</p>")
            para.clear()
        if items:
            out.append("<ul>\n" + "\n".join(f"<li>{inline(item)}</li>" for item in items) + "\n</ul>")
            items.clear()
        if table:
            head, body = table[0], [r for r in table[1:] if not all(re.fullmatch(r":?-+:?", c) for c in r)]
            rows = ["<tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>"]
            rows += ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>" for r in body]
            out.append("<table>\n" + "\n".join(rows) + "\n</table>")
            table.clear()

    for line in text.splitlines():
        m = re.match(r"^(#{1,6})\s+(.*)", line)
        if m:
            flush()
            level = min(6, len(m.group(1)) + 2)
            out.append(f"<h{level}>{inline(m.group(2))}</h{level}>")
        elif line.lstrip().startswith("|") and line.rstrip().endswith("|"):
            if not table:
                flush()
            table.append([c.strip() for c in line.strip()[1:-1].split("|")])
        elif re.match(r"^\s*[-*]\s+", line):
            if para or table:
                flush()
            items.append(re.sub(r"^\s*[-*]\s+", "", line))
        elif not line.strip():
            flush()
        elif items and line[:1].isspace():
            items[-1] += " " + line.strip()
        else:
            if items or table:
                flush()
            para.append(line.strip())
    flush()
    return "\n".join(out)


# ------------------------------------------------------------------------------- content
def _get(d: dict, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def table6_rows(numbers: dict, reported: dict) -> list[dict[str, str]]:
    rows = []
    for mode in MODES:
        ours = _get(numbers, "table6", mode)
        if ours is None:
            continue
        paper = _get(reported, "table6", "rows", mode, default={})
        row = {"mode": MODE_LABEL[mode]}
        for q in ("average_reward", "q0"):
            o, p = ours.get(q, {}), paper.get(q, {})
            row[f"{q}_ours"] = f"{fmt(o.get('median'))} [{fmt(o.get('q1'))}–{fmt(o.get('q3'))}] (n = {o.get('n')})"
            row[f"{q}_paper"] = (f"{fmt_paper(p.get('median'))} [{fmt_paper(p.get('q1'))}–{fmt_paper(p.get('q3'))}]"
                                 if p else "–")
            row[f"{q}_diff"] = fmt_pct(rel_diff(o.get("median"), p.get("median")))
        rows.append(row)
    return rows


def sac_rows(numbers: dict) -> dict[str, Any]:
    """The SAC half (issue 24): per mode, each seed's generations in which the SAC actor replaced the
    ES centre θ_c, and whether it ever did in any run."""
    rows, any_known, total = [], False, 0.0
    for mode in MODES:
        runs = sorted((r for r in numbers.get("runs", []) if r.get("mode") == mode), key=lambda r: r["seed"])
        if not runs:
            continue
        cells = []
        for r in runs:
            k = r.get("sac_injected")
            known = isinstance(k, (int, float)) and k == k
            any_known |= known
            total += k if known else 0.0
            cells.append(f"seed {r['seed']}: {int(k)} of {r['generations']}" if known else f"seed {r['seed']}: –")
        rows.append({"mode": MODE_LABEL[mode], "cells": "; ".join(cells)})
    return {"rows": rows, "recorded": any_known, "never": any_known and total == 0}


def attempt_rows(config: dict, policies_dir: Path | None) -> dict[str, Any]:
    """Training attempts per run (issue 24: how many seeds walk on their first attempt), from each run's
    ``provenance.json``: the attempts trained (``train.walk_restarts``, D-walk-23), the one returned, and
    when the trainer's walk probe (walk-check's flat criterion on the best member) first passed, on the
    trainer's clock with the earlier attempts' time included. Per mode: seeds whose probe passed, and of
    them those that passed on the first attempt."""
    from armswing.config import runs

    rows, counts = [], {}
    for mode, seed in runs(config) if policies_dir is not None else []:
        path = policies_dir / mode / f"seed{seed}" / "provenance.json"
        if not path.is_file():
            continue
        doc = json.loads(path.read_text())
        attempts = doc.get("attempts") or [{"attempt": 0, "time_to_walk": doc.get("time_to_walk")}]
        ttw = doc.get("time_to_walk")
        first = attempts[0].get("time_to_walk") is not None
        n, walked, first_walked = counts.get(mode, (0, 0, 0))
        counts[mode] = (n + 1, walked + (ttw is not None), first_walked + first)
        wall = doc.get("wall_s_all_attempts")
        rows.append({"mode": MODE_LABEL[mode], "seed": seed, "attempts": len(attempts),
                     "returned": (doc.get("returned_policy") or {}).get("attempt", 0),
                     "first": "yes" if first else "no",
                     "walks_at": (f"generation {ttw['generation'] + 1} of attempt {ttw.get('attempt', 0)}, "
                                  f"{ttw['wall_s'] / 60:.1f} min" if ttw is not None else "never"),
                     "minutes": f"{wall / 60:.1f}" if isinstance(wall, (int, float)) else "–"})
    summary = [{"mode": MODE_LABEL[m], "text": f"{w} of {n} seeds' walk probe passed; {f} on the first attempt"}
               for m in MODES if m in counts for n, w, f in [counts[m]]]
    return {"rows": rows, "summary": summary}


def table6_tests(numbers: dict, reported: dict) -> list[dict[str, str]]:
    rows = []
    for t in numbers.get("tests", []):
        if t["scope"] == "training" and t["metric"] in ("average_reward", "q0"):
            paper = _get(reported, "table6", "tests", t["metric"], default={})
            rows.append({"metric": METRIC_LABEL[t["metric"]], "p": fmt_p(t["p"]), "eta": fmt(t["eta2_H"], 3),
                         "paper_p": fmt_paper(paper.get("p")), "paper_eta": fmt_paper(paper.get("eta2_H")),
                         "note": t.get("note") or ""})
    return rows


def table7_rows(numbers: dict, reported: dict) -> list[dict[str, Any]]:
    rows = []
    for mode in MODES:
        ours = _get(numbers, "table7", mode)
        if ours is None:
            continue
        paper = _get(reported, "table7", "rows", mode, default={})
        cells = []
        for m in TABLE_METRICS:
            o = ours.get(m, {})
            cells.append({"mean_sd": f"{fmt(o.get('mean'))} ± {fmt(o.get('sd'), 2)}",
                          "median_iqr": f"{fmt(o.get('median'))} [{fmt(o.get('q1'), 3)}–{fmt(o.get('q3'), 3)}]",
                          "paper": fmt_paper(paper.get(m)), "diff": fmt_pct(rel_diff(o.get("mean"), paper.get(m)))})
        rows.append({"mode": MODE_LABEL[mode], "n": ours.get("V_y", {}).get("n"),
                     "n_fell": ours.get("V_y", {}).get("n_fell"), "cells": cells})
    return rows


def table8_rows(numbers: dict, reported: dict) -> list[dict[str, Any]]:
    rows = []
    for mode in MODES:
        ours = _get(numbers, "table8", mode)
        if ours is None:
            continue
        paper = _get(reported, "table8", "rows", mode, default={})
        cells = []
        for m in TABLE_METRICS:
            o, p = ours.get(m, {}), paper.get(m, {}) or {}
            cells.append({"ours": f"{fmt(o.get('median'))} [{fmt(o.get('iqr'), 2)}]",
                          "paper": f"{fmt_paper(p.get('median'))} [{fmt_paper(p.get('iqr'))}]" if p else "–",
                          "diff": fmt_pct(rel_diff(o.get("median"), p.get("median")))})
        rows.append({"mode": MODE_LABEL[mode], "n": ours.get("V_y", {}).get("n"),
                     "n_fell": ours.get("V_y", {}).get("n_fell"),
                     "n_rollouts": ours.get("V_y", {}).get("n_rollouts"), "cells": cells})
    return rows


def energy_rows(numbers: dict, reported: dict) -> list[dict[str, Any]]:
    rows = []
    for mode in MODES:
        ours = _get(numbers, "table7", mode)
        if ours is None:
            continue
        paper = _get(reported, "figure3_energy", "rows", mode, default={})
        cells = [{"ours": f"{fmt(ours.get(m, {}).get('median'))} [{fmt(ours.get(m, {}).get('q1'), 3)}–"
                          f"{fmt(ours.get(m, {}).get('q3'), 3)}]",
                  "iqm": f"{fmt(ours.get(m, {}).get('iqm'))} ({fmt(ours.get(m, {}).get('ci_low'), 3)}–"
                         f"{fmt(ours.get(m, {}).get('ci_high'), 3)})",
                  "paper": fmt_paper(paper.get(m)),
                  "diff": fmt_pct(rel_diff(ours.get(m, {}).get("median"), paper.get(m)))}
                 for m in ("W_step", "W_dist", "CoT")]
        rows.append({"mode": MODE_LABEL[mode], "cells": cells})
    return rows


def beyond_rows(numbers: dict) -> list[dict[str, Any]]:
    """IQM with bootstrap CI for every metric, flat and rough."""
    rows = []
    for table, scope in (("table7", "flat"), ("table8", "rough")):
        for mode in MODES:
            for metric, rec in (_get(numbers, table, mode) or {}).items():
                rows.append({"scope": scope, "mode": MODE_LABEL[mode], "metric": METRIC_LABEL.get(metric, metric),
                             "median": fmt(rec.get("median")), "iqm": fmt(rec.get("iqm")),
                             "ci": f"{fmt(rec.get('ci_low'), 3)}–{fmt(rec.get('ci_high'), 3)}", "n": rec.get("n")})
    return rows


def test_rows(numbers: dict) -> list[dict[str, str]]:
    return [{"scope": t["scope"], "metric": METRIC_LABEL.get(t["metric"], t["metric"]), "test": t["test"],
             "groups": (t.get("groups") or "").replace("|", " vs "), "statistic": fmt(t.get("statistic")),
             "p": fmt_p(t.get("p")), "p_adj": fmt_p(t.get("p_adjusted")), "eta": fmt(t.get("eta2_H"), 3),
             "note": t.get("note") or ""} for t in numbers.get("tests", [])]


def collins_rows(numbers: dict) -> list[dict[str, str]]:
    return [{"comparison": c["comparison"], "metric": METRIC_LABEL.get(c["metric"], c["metric"]),
             "human": f"+{c['collins_2009_pct']:.0f} %", "ours": "–" if c["ours_pct"] is None else f"{c['ours_pct']:+.1f} %",
             "p": fmt_p(c.get("p_two_sided")), "same": "yes" if c.get("same_direction") else "no"}
            for c in numbers.get("collins", [])]


def outside_by(ours_low: float, ours_high: float, paper_low: float, paper_high: float) -> tuple[float, float]:
    """How far our range [ours_low, ours_high] reaches outside the paper's [paper_low, paper_high]:
    (below, above), each ≥ 0; (0, 0) when ours lies inside."""
    return max(0.0, float(paper_low) - float(ours_low)), max(0.0, float(ours_high) - float(paper_high))


def table1_rows(numbers: dict, reported: dict) -> list[dict[str, Any]]:
    """Table 1 reproduced: per reward term (the paper's order) and mode, our unweighted term's
    1st–99th percentile (stats' ``table1``) beside the paper's range, and how far ours lies outside it."""
    rows = []
    for term, paper in (_get(reported, "table1", "rows", default={}) or {}).items():
        cells = []
        for mode in MODES:
            ours = _get(numbers, "table1", mode, term)
            if ours is None:
                cells.append({"ours": "–", "outside": "no arm terms" if mode == "fixed" and "arm" in term else "–"})
                continue
            below, above = outside_by(ours["p01"], ours["p99"], paper["low"], paper["high"])
            parts = ([f"below by {fmt(below, 3)}"] if below > 0 else []) + ([f"above by {fmt(above, 3)}"] if above > 0 else [])
            cells.append({"ours": f"{fmt(ours['p01'], 3)} to {fmt(ours['p99'], 3)}",
                          "outside": "; ".join(parts) or "inside"})
        rows.append({"term": paper.get("row", term), "paper": f"{fmt_paper(paper['low'])} to {fmt_paper(paper['high'])}",
                     "cells": cells})
    return rows


def arm_phase_rows(numbers: dict) -> list[dict[str, Any]]:
    """Per mode and seed (flat evaluation): each shoulder's range of motion and its arm–leg phase
    correlation in the mode's phase (``modes.arm_leg_phase_correlation``, the definition walk-check prints)."""
    phase = numbers.get("arm_phase") or {}
    rows = []
    for r in sorted(phase.get("rows", []), key=lambda r: (MODES.index(r["mode"]), r["seed"])):
        swinging = r["arm_phase"] != "none"
        rows.append({"mode": MODE_LABEL[r["mode"]], "seed": r["seed"], "phase": r["arm_phase"],
                     "walked": "yes" if r["walked"] else "no (fell)",
                     "rom": (f"{fmt(r['shoulder_rom_right_rad'], 3)} / {fmt(r['shoulder_rom_left_rad'], 3)}"
                             if swinging else "– (locked)"),
                     "corr": (f"{fmt(r['arm_phase_corr_right'], 2)} / {fmt(r['arm_phase_corr_left'], 2)}"
                              if swinging else "–"),
                     "meets": ("yes" if r["meets_phase_target"] else "no") if swinging else "–"})
    return rows


def arm_phase_summary(numbers: dict) -> dict[str, str]:
    """The targets and each swinging mode's median shoulder range of motion, as the report quotes them."""
    phase = numbers.get("arm_phase") or {}
    ratio = phase.get("rom_ratio_anti_normal_to_normal")
    return {"target_corr": fmt(phase.get("target_corr"), 2), "target_rom_ratio": fmt(phase.get("target_rom_ratio"), 2),
            "median_rom": ", ".join(f"{MODE_LABEL[m]} {fmt(v, 3)} rad"
                                    for m, v in sorted((phase.get("median_rom_rad") or {}).items(),
                                                       key=lambda kv: MODES.index(kv[0]))) or "–",
            "ratio": "–" if ratio is None else fmt(ratio, 3),
            "ratio_verdict": {True: "met", False: "missed"}.get(phase.get("rom_ratio_met"), "–"),
            "verdict": "; ".join(f"{MODE_LABEL[m]} {'yes' if ok else 'no'}" for m, ok in
                                 sorted((phase.get("phase_target_met") or {}).items(),
                                        key=lambda kv: MODES.index(kv[0]))) or "–",
            "anti_normal_missed": (phase.get("phase_target_met") or {}).get("anti_normal") is False}


def embed_png(path: Path) -> str | None:
    return f"data:image/png;base64,{base64.b64encode(path.read_bytes()).decode()}" if path.is_file() else None


def read_benchmarks(bench_dir: Path | None) -> list[dict[str, str]]:
    """Wall time per stage from Snakemake benchmark TSVs (``benchmarks/<rule>/<wildcards>.tsv``)."""
    if bench_dir is None or not bench_dir.is_dir():
        return []
    rows = []
    for tsv in sorted(bench_dir.rglob("*.tsv")):
        with tsv.open() as fh:
            recs = list(csv.DictReader(fh, delimiter="\t"))
        if recs:
            rel = tsv.relative_to(bench_dir)
            rows.append({"rule": rel.parts[0] if len(rel.parts) > 1 else "", "job": str(rel.with_suffix("")),
                         "s": recs[-1].get("s", ""), "hms": recs[-1].get("h:m:s", ""),
                         "max_rss": recs[-1].get("max_rss", "")})
    return rows


def git_info() -> dict[str, str]:
    """The code's git state for the report header (SHA, dirty yes/no/unknown)."""
    git = git_state()
    return {"sha": git["sha"] or "unknown", "dirty": {True: "yes", False: "no", None: "unknown"}[git["dirty"]]}


def package_versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def filmstrip_figures(walk_dir: Path | None) -> list[dict[str, Any]]:
    """Figure 2 equivalents: walk-check side-view filmstrips ``filmstrip_{mode}.png`` (optional)."""
    if walk_dir is None or not walk_dir.is_dir():
        return []
    out = []
    for mode in MODES:
        path = walk_dir / f"filmstrip_{mode}.png"
        if path.is_file():
            out.append({"stem": f"filmstrip_{mode}", "src": embed_png(path),
                        "title": f"Figure 2 equivalent — side-view filmstrip, {MODE_LABEL[mode]} (walk-check, flat)"})
    return out


#: the stats tables a report compares with the shipped set's, and the columns that name a row
COMPARED_TABLES = {"table6.csv": ("mode",), "table7.csv": ("mode",), "table8.csv": ("mode",),
                   "tests.csv": ("scope", "metric", "test", "groups")}


def _csv_rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _keyed(rows: list[dict[str, str]], key_cols: tuple[str, ...]) -> dict[str, list[dict[str, str]]]:
    """Rows grouped by their key columns' values, joined with ' · '."""
    out: dict[str, list[dict[str, str]]] = {}
    for row in rows:
        out.setdefault(" · ".join(row.get(c, "") for c in key_cols if c in row) or "(row)", []).append(row)
    return out


def compare_tables(stats_dir: Path, shipped_stats: Path) -> list[dict[str, Any]]:
    """Per compared table: equal to the shipped set's, or the rows (by their key columns) that differ,
    are missing here or are new here. Values are compared as written (the CSVs' full precision)."""
    out = []
    for name, key_cols in COMPARED_TABLES.items():
        ours_path, theirs_path = stats_dir / name, shipped_stats / name
        if not theirs_path.is_file() or not ours_path.is_file():
            out.append({"table": name, "equal": None, "differs": [], "note": "not in both sets"})
            continue
        ours, theirs = _csv_rows(ours_path), _csv_rows(theirs_path)
        a, b = _keyed(ours, key_cols), _keyed(theirs, key_cols)
        differs = [k for k in a if k in b and a[k] != b[k]]
        differs += [f"{k} (only here)" for k in a if k not in b] + [f"{k} (only shipped)" for k in b if k not in a]
        same_columns = bool(ours) and bool(theirs) and list(ours[0]) == list(theirs[0])
        out.append({"table": name, "equal": not differs and (same_columns or ours == theirs), "differs": differs,
                    "note": ""})
    return out


def result_set(config: dict, policies_dir: Path | None, release_dir: Path | None, stats_dir: Path) -> dict[str, Any]:
    """Which result set the report shows: the policies' source and training commit, and how its tables
    compare with the shipped set's (release_dir, D-pipeline-6)."""
    from armswing.config import runs
    from armswing.release import read_manifest

    shas: set[str] = set()
    if policies_dir is not None:
        for mode, seed in runs(config):
            prov = policies_dir / mode / f"seed{seed}" / "provenance.json"
            if prov.is_file():
                doc = json.loads(prov.read_text())
                shas.add(f"{doc.get('git_sha')}{' (dirty)' if doc.get('git_dirty') else ''}")
    manifest = {}
    if release_dir is not None and (release_dir / "MANIFEST").is_file():
        manifest, _ = read_manifest(release_dir / "MANIFEST")
    shipped_stats = release_dir / "stats" if release_dir is not None else None
    comparison = compare_tables(stats_dir, shipped_stats) if shipped_stats and shipped_stats.is_dir() else []
    return {"policies": config.get("policies", "trained"), "policies_dir": str(policies_dir or "–"),
            "runs": [f"{m}/seed{s}" for m, s in runs(config)], "training_git_sha": ", ".join(sorted(shas)) or "unknown",
            "manifest": {k: manifest.get(k) for k in ("set", "training_git_sha", "config_hash", "released_utc")}
            if manifest else None, "release_dir": str(release_dir or "–"), "comparison": comparison,
            "all_equal": bool(comparison) and all(c["equal"] for c in comparison)}


def stability_rows(numbers: dict) -> list[dict[str, Any]]:
    """The stability table (issue 24): one row per measure, seed median [IQR] per mode, KW p and η²_H."""
    rows: dict[str, dict[str, Any]] = {}
    for r in numbers.get("stability", []):
        row = rows.setdefault(r["measure"], {"measure": r["measure"], "unit": r["unit"], "cells": {},
                                             "p": fmt_p(r.get("kw_p")), "eta2_H": fmt(r.get("eta2_H"), 3),
                                             "note": r.get("note") or ""})
        row["cells"][r["mode"]] = f"{fmt(r.get('median'))} [{fmt(r.get('q1'), 3)}–{fmt(r.get('q3'), 3)}] (n = {r['n_seeds']})"
    return [{**r, "cells": [r["cells"].get(m, "–") for m in MODES]} for r in rows.values()]


def ladder_rows(numbers: dict) -> dict[str, Any]:
    """Table 8's ladder columns: the qualifying relief levels and, per mode, V_y and |X| there."""
    recs = numbers.get("table8_ladder", [])
    levels = sorted({r["rms_m"] for r in recs})
    qualifying = sorted({r["rms_m"] for r in recs if r["qualifies"]})
    walked = {(r["rms_m"], r["mode"]): r["walked_terrains"] for r in recs}
    rows = []
    for mode in MODES:
        cells = []
        for rms in qualifying:
            for metric in ("V_y", "abs_X"):
                r = next((x for x in recs if x["rms_m"] == rms and x["mode"] == mode and x["metric"] == metric), {})
                cells.append(f"{fmt(r.get('median'))} [{fmt(r.get('q1'), 3)}–{fmt(r.get('q3'), 3)}]")
        if any((lv, mode) in walked for lv in levels):
            rows.append({"mode": MODE_LABEL[mode], "cells": cells,
                         "walked": ", ".join(f"{1000 * lv:g} mm: {walked.get((lv, mode), '–')}" for lv in levels)})
    return {"levels_mm": [f"{1000 * lv:g}" for lv in levels], "qualifying_mm": [f"{1000 * lv:g}" for lv in qualifying],
            "rows": rows}


def build_context(numbers: dict, reported: dict, config: dict, figures_dir: Path,
                  bench_dir: Path | None, deviations: Path | None, walk_dir: Path | None = None,
                  policies_dir: Path | None = None, release_dir: Path | None = None,
                  stats_dir: Path | None = None, arm_ablation_dir: str | Path | None = None) -> dict[str, Any]:
    walk = numbers.get("walk", {})
    prov = numbers.get("provenance", {}).get("metrics_metadata", {})
    synthetic = bool(prov.get("synthetic"))
    figures = [{"stem": s, "title": t, "src": embed_png(figures_dir / f"{s}.png")} for s, t in FIGURES]
    figures += filmstrip_figures(walk_dir)
    dev_html = markdown_to_html(deviations.read_text()) if deviations and deviations.is_file() else ""
    return {
        "walk": walk, "synthetic": synthetic, "claim_counts": numbers.get("claim_counts", {}),
        "claims": [{**c, "p_fmt": fmt_p(c.get("p"))} for c in numbers.get("claims", [])],
        "table6": table6_rows(numbers, reported), "table6_tests": table6_tests(numbers, reported),
        "sac": sac_rows(numbers), "attempts": attempt_rows(config, policies_dir),
        "table7": table7_rows(numbers, reported), "table8": table8_rows(numbers, reported),
        "stability": stability_rows(numbers), "ladder": ladder_rows(numbers),
        "ladder_min": config.get("stability", {}).get("ladder_min_walked_terrains", "–"),
        "energy": energy_rows(numbers, reported), "beyond": beyond_rows(numbers), "tests": test_rows(numbers),
        "table1": table1_rows(numbers, reported), "arm_phase": arm_phase_rows(numbers),
        "arm_phase_summary": arm_phase_summary(numbers),
        "collins": collins_rows(numbers), "collins_caveat": _get(reported, "collins_2009", "caveat", default=""),
        "metric_headers": [METRIC_LABEL[m] for m in TABLE_METRICS], "figures": figures,
        "config_yaml": yaml.safe_dump(config, sort_keys=False), "git": git_info(),
        "versions": package_versions(), "benchmarks": read_benchmarks(bench_dir), "deviations_html": dev_html,
        "options": numbers.get("options", {}), "final_window_fraction": numbers.get("final_window_fraction"),
        "reward_column": numbers.get("reward_column"),
        "mass_kg": fmt(prov.get("total_mass_kg")) if isinstance(prov.get("total_mass_kg"), float)
        else prov.get("total_mass_kg"), "skip_s": prov.get("steady_state_skip_s"),
        "result_set": result_set(config, policies_dir, release_dir, stats_dir) if stats_dir is not None else None,
        "arm_ablation": arm_ablation_section(arm_ablation_dir),
    }


def render(context: dict[str, Any]) -> str:
    env = jinja2.Environment(loader=jinja2.PackageLoader("armswing.report", "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]), undefined=jinja2.StrictUndefined)
    return env.get_template("index.html.j2").render(**context)


def build_report(config: dict, stats_dir: Path, figures_dir: Path, reported_path: Path, out: Path,
                 bench_dir: Path | None = None, deviations: Path | None = None,
                 walk_dir: Path | None = None, policies_dir: Path | None = None,
                 release_dir: Path | None = None, arm_ablation_dir: str | Path | None = None) -> Path:
    numbers = json.loads((stats_dir / "numbers.json").read_text())
    if not reported_path.is_file():
        raise ValueError(f"--reported {str(reported_path)!r} does not exist")
    reported = yaml.safe_load(reported_path.read_text())
    text = render(build_context(numbers, reported, config, figures_dir, bench_dir, deviations, walk_dir,
                                policies_dir, release_dir, stats_dir, arm_ablation_dir))
    return atomic_write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def main(argv: list[str] | None = None) -> int:
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing report", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--stats-dir", required=True)
    parser.add_argument("--figures-dir", required=True)
    parser.add_argument("--reported", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--benchmarks-dir", default=None,
                        help="Snakemake benchmark TSVs (default: ./benchmarks when it exists)")
    parser.add_argument("--deviations", default=None,
                        help="deviations Markdown to render (default: paper/DEVIATIONS.md when it exists)")
    parser.add_argument("--walk-check-dir", default=None,
                        help="armswing walk-check output whose filmstrip_{mode}.png to embed (optional)")
    parser.add_argument("--policies-dir", default=None,
                        help="where the report's policies came from (their provenance.json names the training commit)")
    parser.add_argument("--release-dir", default=None,
                        help="the shipped result set whose MANIFEST and stats tables the report compares with")
    parser.add_argument("--arm-ablation-dir", default=None, help="armswing arm-ablation-gather's output (summary.csv)")
    args = parser.parse_args(argv)
    config = load_config(args.config)
    deviations = Path(args.deviations) if args.deviations else None
    if deviations is None and Path("paper/DEVIATIONS.md").is_file():
        deviations = Path("paper/DEVIATIONS.md")
    bench = Path(args.benchmarks_dir) if args.benchmarks_dir else None
    if bench is None and Path("benchmarks").is_dir():
        bench = Path("benchmarks")
    out = build_report(config, Path(args.stats_dir), Path(args.figures_dir), Path(args.reported), Path(args.out),
                       bench, deviations, Path(args.walk_check_dir) if args.walk_check_dir else None,
                       Path(args.policies_dir) if args.policies_dir else None,
                       Path(args.release_dir) if args.release_dir else None, args.arm_ablation_dir)
    print(f"armswing report: wrote {out}", file=sys.stderr)
    return 0
