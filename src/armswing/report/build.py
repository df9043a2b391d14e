"""The self-contained HTML report: gait clips and a per-terrain banner first, then our Tables 6–8 beside
the paper's, computed claim verdicts, the Collins 2009 comparison, figures (embedded PNG), provenance and
deviations.

``armswing report --config FILE --stats-dir DIR --figures-dir DIR --reported paper/reported.yaml
--out FILE [--benchmarks-dir DIR] [--deviations FILE] [--walk-check-dir DIR] [--clips-dir DIR]
[--protocol-dir DIR] [--arm-ablation-dir DIR]``

Every number comes from ``numbers.json`` (ours), ``reported.yaml`` (the paper's) or walk-check's
``summary.json``; the row builders live in :mod:`armswing.report.tables`, the banner in
:mod:`armswing.report.banner`, the result-set comparison in :mod:`armswing.report.comparison`, and the
template (``templates/index.html.j2`` and its ``_*.html.j2`` sections) only formats them.
"""

from __future__ import annotations

import argparse
import base64
import json
import sys
from pathlib import Path
from typing import Any

import jinja2
import yaml

from armswing.figures.stability_figures import sensitivity_context
from armswing.io import atomic_write
from armswing.report import tables
from armswing.report.arm_ablation_table import arm_ablation_section
from armswing.report.banner import banner
from armswing.report.comparison import result_set
from armswing.report.fmt import (
    METRIC_LABEL,
    MODE_LABEL,
    MODES,
    TABLE_METRICS,
    _get,
    fmt,
    fmt_p,
    markdown_to_html,
)
from armswing.report.protocol_table import protocol_rows
from armswing.report.provenance import git_info, package_versions, timing_by_rule
from armswing.resultset import read_benchmarks

FIGURES = (("fig3", "Figure 3 — learning, steady-state gait and energy economy (flat)"),
           ("fig4", "Figure 4 — event-aligned phase portraits"),
           ("fig_flat_vs_rough", "Beyond the paper — seed-level metrics, flat vs rough"),
           ("fig_stability_relief", "Beyond the paper — stability vs relief, by arm mode (issue 24)"))


def embed_png(path: Path) -> str | None:
    return f"data:image/png;base64,{base64.b64encode(path.read_bytes()).decode()}" if path.is_file() else None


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


def walk_summary(walk_dir: Path | None) -> dict | None:
    """walk-check's ``summary.json`` in ``walk_dir``, or None."""
    path = walk_dir / "summary.json" if walk_dir is not None else None
    return json.loads(path.read_text()) if path is not None and path.is_file() else None


def clip_cards(clips_dir: Path | None, out: Path) -> list[dict[str, Any]]:
    """Per mode, its clips (``armswing clips``' ``clips.json`` in ``clips_dir``) with captions and their paths
    relative to the report ``out`` (the clips are released beside it)."""
    doc_path = clips_dir / "clips.json" if clips_dir is not None else None
    if doc_path is None or not doc_path.is_file():
        return []
    doc = json.loads(doc_path.read_text())
    cards = []
    for mode in MODES:
        rec = doc["modes"].get(mode)
        if rec is None:
            continue
        walks = (f"passes walk-check, walks from {rec['walks_from']} of {rec['start_states']} other start states"
                 if rec["passes_walk_check"] else "no seed of this mode passes walk-check; the closest")
        card = {"mode": MODE_LABEL[mode], "id": f"clips-{mode}", "seed": rec["seed"], "walks": walks, "clips": []}
        for kind in ("flat", "relief"):
            c = rec.get(kind)
            if c is None:
                continue
            path = clips_dir / c["file"]
            rel = Path(path.resolve()).relative_to(out.resolve().parent) if path.resolve().is_relative_to(
                out.resolve().parent) else path.resolve()
            window = f"t = {c['from_s']:g}–{c['to_s']:g} s"
            fate = (f"fell at {c['rollout_s']:g} s, {c['distance_m']:g} m ({c['termination_reason'] or 'fall'})"
                    if c["fell"] else f"{c['mean_vy_mps']:.2f} m/s")
            if kind == "flat":
                label = f"flat ground, {window}, {fate}"
            else:
                level = f"relief level {1000 * c['rms_m']:g} mm RMS (terrain seed {c['terrain_seed']})"
                rule = ("the lowest ladder level where it covers 20 m" if c["covers"]
                        else "it covers 20 m on no level: the lowest level")
                label = f"{level}, {rule}; {window}, {fate}"
            card["clips"].append({"kind": kind, "src": rel.as_posix(), "label": label,
                                  "kb": round(c["bytes"] / 1e3)})
        cards.append(card)
    return cards


def build_context(numbers: dict, reported: dict, config: dict, figures_dir: Path,
                  bench_dir: Path | None, deviations: Path | None, walk_dir: Path | None = None,
                  policies_dir: Path | None = None, release_dir: Path | None = None,
                  stats_dir: Path | None = None, clips_dir: Path | None = None,
                  out: Path | None = None, protocol_dir: Path | None = None,
                  arm_ablation_dir: Path | None = None) -> dict[str, Any]:
    walk = numbers.get("walk", {})
    jobs = read_benchmarks(bench_dir)
    prov = numbers.get("provenance", {}).get("metrics_metadata", {})
    synthetic = bool(prov.get("synthetic"))
    figures = [{"stem": s, "title": t, "src": embed_png(figures_dir / f"{s}.png")} for s, t in FIGURES]
    figures += filmstrip_figures(walk_dir)
    dev_html = markdown_to_html(deviations.read_text()) if deviations and deviations.is_file() else ""
    return {
        "walk": walk, "synthetic": synthetic, "banner": banner(numbers, walk_summary(walk_dir), config),
        "clips": clip_cards(clips_dir, out or Path("index.html")), "claim_counts": numbers.get("claim_counts", {}),
        "claims": [{**c, "p_fmt": fmt_p(c.get("p"))} for c in numbers.get("claims", [])],
        "table6": tables.table6_rows(numbers, reported), "table6_tests": tables.table6_tests(numbers, reported),
        "sac": tables.sac_rows(numbers), "attempts": tables.attempt_rows(config, policies_dir),
        "table7": tables.table7_rows(numbers, reported), "table8": tables.table8_rows(numbers, reported),
        "stability": tables.stability_rows(numbers), "ladder": tables.ladder_rows(numbers),
        "ladder_min": config.get("stability", {}).get("ladder_min_walked_terrains", "–"),
        "energy": tables.energy_rows(numbers, reported), "beyond": tables.beyond_rows(numbers), "tests": tables.test_rows(numbers),
        "table1": tables.table1_rows(numbers, reported), "arm_phase": tables.arm_phase_rows(numbers),
        "arm_phase_summary": tables.arm_phase_summary(numbers), "protocol": protocol_rows(protocol_dir),
        "arm_ablation": arm_ablation_section(arm_ablation_dir),
        "collins": tables.collins_rows(numbers), "collins_caveat": _get(reported, "collins_2009", "caveat", default=""),
        "metric_headers": [METRIC_LABEL[m] for m in TABLE_METRICS], "figures": figures,
        "config_yaml": yaml.safe_dump(config, sort_keys=False), "git": git_info(),
        "versions": package_versions(), "benchmarks": jobs,
        "timing": timing_by_rule(jobs), "deviations_html": dev_html,
        "options": numbers.get("options", {}), "final_window_fraction": numbers.get("final_window_fraction"),
        "reward_column": numbers.get("reward_column"),
        "mass_kg": fmt(prov.get("total_mass_kg")) if isinstance(prov.get("total_mass_kg"), float)
        else prov.get("total_mass_kg"),
        "skip_s": prov.get("steady_state_skip_s"),
        "result_set": result_set(config, policies_dir, release_dir, stats_dir) if stats_dir is not None else None,
    }


def render(context: dict[str, Any]) -> str:
    env = jinja2.Environment(loader=jinja2.PackageLoader("armswing.report", "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]), undefined=jinja2.StrictUndefined)
    return env.get_template("index.html.j2").render(**context)


def build_report(config: dict, stats_dir: Path, figures_dir: Path, reported_path: Path, out: Path,
                 bench_dir: Path | None = None, deviations: Path | None = None,
                 walk_dir: Path | None = None, policies_dir: Path | None = None,
                 release_dir: Path | None = None, clips_dir: Path | None = None,
                 protocol_dir: Path | None = None, sensitivity_before: str | Path | None = None,
                 arm_ablation_dir: Path | None = None) -> Path:
    numbers = json.loads((stats_dir / "numbers.json").read_text())
    if not reported_path.is_file():
        raise ValueError(f"--reported {str(reported_path)!r} does not exist")
    reported = yaml.safe_load(reported_path.read_text())
    text = render({**build_context(numbers, reported, config, figures_dir, bench_dir, deviations, walk_dir,
                                   policies_dir, release_dir, stats_dir, clips_dir, out, protocol_dir, arm_ablation_dir),
                   **sensitivity_context(numbers, sensitivity_before, figures_dir)})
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
    parser.add_argument("--clips-dir", default=None,
                        help="armswing clips' output (clips.json and its WebP clips, beside the report) to show first")
    parser.add_argument("--policies-dir", default=None,
                        help="where the report's policies came from (their provenance.json names the training commit)")
    parser.add_argument("--sensitivity-before", default=None, help="issue 39's frozen gait-sensitivity baseline (Parquet)")
    parser.add_argument("--protocol-dir", default=None,
                        help="armswing protocol's output (summary.csv): the training protocol's effect (issue 38)")
    parser.add_argument("--arm-ablation-dir", default=None,
                        help="armswing arm-ablation-gather's output (summary.csv): the arms alone on identical legs")
    parser.add_argument("--release-dir", default=None,
                        help="the shipped result set whose MANIFEST and stats tables the report compares with")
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
                       Path(args.release_dir) if args.release_dir else None,
                       Path(args.clips_dir) if args.clips_dir else None,
                       Path(args.protocol_dir) if args.protocol_dir else None, args.sensitivity_before,
                       Path(args.arm_ablation_dir) if args.arm_ablation_dir else None)
    print(f"armswing report: wrote {out}", file=sys.stderr)
    return 0
