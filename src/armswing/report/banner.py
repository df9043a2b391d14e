"""The report's opening banner: what walked and what fell, per terrain, in the project's own terms.

"Walks" keeps the one meaning :mod:`armswing.gait` gives it: walk-check's flat criterion
(``flat_passes``, counted in walk-check's ``summary.json``). Beside it the banner counts the evaluation's
flat rollouts that stayed up for ``evaluate.horizon_s`` (Table 7's ``n_fell``) and the rough rollouts of
Table 8's track that fell (Table 8's ``n_fell`` of ``n_rollouts``). A terrain on which something did not
walk or fell gets the warning style.
"""

from __future__ import annotations

from typing import Any

from armswing.report.fmt import MODE_LABEL, MODES, _get


def _count(numbers: dict, table: str, key: str | None) -> tuple[int, int]:
    """(rollouts that fell, rollouts) over the modes of Table 7 or 8 (V_y's ``n_fell`` and ``key``); with
    ``key`` None, one rollout per run of ``numbers["runs"]`` (Table 7's ``n`` counts only the seeds with a
    steady-state value, so a seed that fell early is not in it)."""
    fell = total = 0
    for mode in MODES:
        rec = _get(numbers, table, mode, "V_y")
        if rec:
            fell += int(rec.get("n_fell") or 0)
            if key is not None:
                total += int(rec.get(key) or 0)
            else:
                runs = sum(r.get("mode") == mode for r in numbers.get("runs", []))
                total += runs or int(rec.get("n") or 0)
    return fell, total


def flat_line(numbers: dict, summary: dict | None, horizon_s: Any) -> dict[str, Any]:
    """The flat terrain's sentence: walk-check's passing seeds (overall and per mode) and the evaluation's
    flat rollouts that stayed up."""
    parts, warn = [], False
    if summary and summary.get("modes"):
        modes = [m for m in MODES if m in summary["modes"]]
        passing = {m: len(summary["modes"][m].get("flat_passing_seeds", [])) for m in modes}
        trained = {m: len(summary["modes"][m].get("flat_trained_seeds", [])) for m in modes}
        per_mode = ", ".join(f"{MODE_LABEL[m]} {passing[m]} of {trained[m]}" for m in modes)
        parts.append(f"walk-check passes {sum(passing.values())} of {sum(trained.values())} seeds ({per_mode})")
        warn |= any(passing[m] < trained[m] for m in modes) or not all(summary["modes"][m].get("flat_pass") for m in modes)
    else:
        parts.append("walk-check was not run for this report")
    fell, total = _count(numbers, "table7", None)
    if total:
        parts.append(f"{total - fell} of {total} flat rollouts stayed up {horizon_s:g} s" if isinstance(horizon_s, (int, float))
                     else f"{total - fell} of {total} flat rollouts stayed up")
        warn |= fell > 0
    return {"terrain": "flat", "text": "; ".join(parts[:1]) + (", and " + parts[1] if len(parts) > 1 else ""),
            "warn": warn, "ladder": False}


def rough_line(numbers: dict, summary: dict | None, rms_m: Any) -> dict[str, Any]:
    """The rough terrain's sentence (Table 8's track): the evaluation's rough rollouts that fell, and
    walk-check's share of rough rollouts that covered 20 m."""
    fell, total = _count(numbers, "table8", "n_rollouts")
    parts = [f"{fell} of {total} rollouts fell" if total else "no rough rollouts"]
    if summary and summary.get("rough_success_fraction") is not None:
        frac = summary["rough_success_fraction"]
        if isinstance(frac, float) and frac == frac:
            parts.append(f"walk-check: {100 * frac:.0f} % of its rough rollouts covered "
                         f"{float(_get(summary, 'criteria', 'rough_distance_m', default=20)):g} m")
    label = "rough (Table 8's track" + (f", {1000 * float(rms_m):g} mm RMS" if rms_m is not None else "") + ")"
    return {"terrain": label, "text": "; ".join(parts), "warn": fell > 0 or (summary or {}).get("rough_pass") is False,
            "ladder": True}


def banner(numbers: dict, summary: dict | None, config: dict) -> dict[str, Any]:
    """The banner's lines (flat, then rough) and whether any of them warns."""
    lines = [flat_line(numbers, summary, _get(config, "evaluate", "horizon_s", default="–")),
             rough_line(numbers, summary, _get(config, "env", "terrain_rms_height_m"))]
    return {"lines": lines, "warn": any(line["warn"] for line in lines)}
