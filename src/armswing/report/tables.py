"""The report's tables as rows for the template: Tables 1 and 6–8 beside the paper's, the energy, tests,
Collins, arm-phase, SAC-half, training-attempt, stability and relief-ladder tables. Every number comes from
``numbers.json`` (ours) or ``reported.yaml`` (the paper's)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from armswing.report.fmt import (
    METRIC_LABEL,
    MODE_LABEL,
    MODES,
    TABLE_METRICS,
    _get,
    fmt,
    fmt_p,
    fmt_paper,
    fmt_pct,
    rel_diff,
)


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
