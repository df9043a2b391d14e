"""Formatting for the report: numbers, paper values, relative differences, p values, a Markdown subset,
and the modes' and metrics' labels. No I/O."""

from __future__ import annotations

import html
import math
import re
from typing import Any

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

