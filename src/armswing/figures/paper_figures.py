"""Figures 3 and 4 of the paper from the metrics Parquet files and ``numbers.json``.

``armswing figures --config FILE --metrics-dir DIR --stats-dir DIR --out-dir DIR`` writes
``fig3.{png,pdf}`` (twelve panels, flat terrain), ``fig4.{png,pdf}`` (phase portraits) and the
beyond-paper ``fig_flat_vs_rough.{png,pdf}`` and ``fig_stability_relief.{png,pdf}`` (issue 24). One
function per panel, named after it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats as sps  # noqa: E402

from armswing.analysis.schema import (  # noqa: E402
    GAIT_CYCLE,
    GAIT_METRICS,
    LEARNING_CURVES,
    PHASE_PORTRAITS,
    read_metadata,
    read_parquet,
)
from armswing.io import atomic_write
from armswing.modes import MODE_NAMES, arm_mode

MODES = MODE_NAMES
MODE_LABEL = {"normal": "normal", "anti_normal": "anti-normal", "fixed": "fixed arms"}
MODE_COLOR = {"normal": "#1f77b4", "anti_normal": "#d62728", "fixed": "#7f7f7f"}
REWARD_COLUMN = "pop_return_mean"
KDE_MIN_SAMPLES = 20


def _modes(df: pd.DataFrame) -> list[str]:
    return [m for m in MODES if m in set(df["mode"])]


def _empty(ax, text: str = "no data") -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")


def _kw_text(numbers: dict[str, Any], metric: str) -> str:
    for t in numbers.get("tests", []):
        if t["scope"] == "training" and t["metric"] == metric and t["test"] == "kruskal":
            if t["p"] is None:
                return f"KW: {t.get('note') or 'undefined'}"
            return f"KW (normal vs anti-normal) p = {t['p']:.3g}, η²_H = {t['eta2_H']:.3f}"
    return "KW: not computed"


# --------------------------------------------------------------------------- Figure 3
def fig3a_learning_curves(ax, curves: pd.DataFrame) -> None:
    """(a) average reward per generation: seed median with IQR band, per mode."""
    if curves.empty:
        return _empty(ax)
    for mode in _modes(curves):
        q = curves[curves["mode"] == mode].groupby("generation")[REWARD_COLUMN].quantile([0.25, 0.5, 0.75]).unstack()
        ax.plot(q.index, q[0.5], color=MODE_COLOR[mode], label=MODE_LABEL[mode])
        ax.fill_between(q.index, q[0.25], q[0.75], color=MODE_COLOR[mode], alpha=0.25, lw=0)
    ax.set(xlabel="generation", ylabel="average reward")
    ax.legend(fontsize=7)


def _seed_points(ax, runs: pd.DataFrame, metric: str, ylabel: str, numbers: dict[str, Any]) -> None:
    if runs.empty:
        return _empty(ax)
    modes = _modes(runs)
    for i, mode in enumerate(modes):
        y = runs.loc[runs["mode"] == mode, metric].to_numpy(float)
        ax.scatter(np.full(len(y), i) + np.linspace(-0.1, 0.1, len(y)), y, color=MODE_COLOR[mode], s=18)
        if len(y):
            q1, med, q3 = np.nanpercentile(y, [25, 50, 75])
            ax.errorbar(i + 0.25, med, yerr=[[med - q1], [q3 - med]], fmt="_", color="k", capsize=3)
    ax.set_xticks(range(len(modes)), [MODE_LABEL[m] for m in modes], fontsize=7)
    ax.set(ylabel=ylabel)
    ax.set_title(_kw_text(numbers, metric), fontsize=7)


def fig3b_seed_reward(ax, runs: pd.DataFrame, numbers: dict[str, Any]) -> None:
    """(b) seed-level average reward with the KW p and η²_H (normal vs anti-normal)."""
    _seed_points(ax, runs, "average_reward", "average reward (final 10 %)", numbers)


def fig3c_seed_q0(ax, runs: pd.DataFrame, numbers: dict[str, Any]) -> None:
    """(c) seed-level Q0 with the KW p and η²_H (normal vs anti-normal)."""
    _seed_points(ax, runs, "q0", "Q0 (final 10 %)", numbers)


def _cycle_panel(ax, cycle: pd.DataFrame, column: str, ylabel: str) -> None:
    flat = cycle[cycle["terrain"] == "flat"]
    if flat.empty:
        return _empty(ax)
    for mode in _modes(flat):
        q = flat[flat["mode"] == mode].groupby("cycle_pct")[column].quantile([0.25, 0.5, 0.75]).unstack()
        ax.plot(q.index, q[0.5], color=MODE_COLOR[mode], label=MODE_LABEL[mode])
        ax.fill_between(q.index, q[0.25], q[0.75], color=MODE_COLOR[mode], alpha=0.25, lw=0)
    ax.set(xlabel="gait cycle (%)", ylabel=ylabel, xlim=(0, 100))


def fig3d_forward_speed(ax, cycle):
    """(d) V_y over the gait cycle."""
    _cycle_panel(ax, cycle, "V_y", "V_y (m/s)")


def fig3e_lateral_speed(ax, cycle):
    """(e) |V_x| over the gait cycle."""
    _cycle_panel(ax, cycle, "abs_V_x", "|V_x| (m/s)")


def fig3f_vertical_displacement(ax, cycle):
    """(f) dz over the gait cycle."""
    _cycle_panel(ax, cycle, "dz", "dz (m)")


def fig3g_lateral_deviation(ax, cycle):
    """(g) |X| over the gait cycle."""
    _cycle_panel(ax, cycle, "abs_X", "|X| (m)")


def fig3h_joint_power(ax, cycle):
    """(h) |P| = Σ|τω| over the gait cycle."""
    _cycle_panel(ax, cycle, "abs_P", "|P| (W)")


def fig3i_joint_torque(ax, cycle):
    """(i) |τ| = Σ|τ| over the gait cycle."""
    _cycle_panel(ax, cycle, "abs_tau", "|τ| (N·m)")


def _box_panel(ax, gm: pd.DataFrame, column: str, ylabel: str) -> None:
    flat = gm[gm["terrain"] == "flat"]
    modes = _modes(flat)
    data = [flat.loc[flat["mode"] == m, column].dropna().to_numpy() for m in modes]
    if not any(len(d) for d in data):
        return _empty(ax)
    bp = ax.boxplot(data, patch_artist=True, widths=0.6)
    for patch, mode in zip(bp["boxes"], modes, strict=True):
        patch.set_facecolor(MODE_COLOR[mode])
        patch.set_alpha(0.5)
    ax.set_xticks(range(1, len(modes) + 1), [MODE_LABEL[m] for m in modes], fontsize=7)
    ax.set(ylabel=ylabel)


def fig3j_work_per_step(ax, gm):
    """(j) W_step = ∫|P|dt per step, box plots across seeds."""
    _box_panel(ax, gm, "W_step", "W_step (J/step)")


def fig3k_work_per_distance(ax, gm):
    """(k) W_dist = ∫|P|dt / Δy, box plots across seeds."""
    _box_panel(ax, gm, "W_dist", "W_dist (J/m)")


def fig3l_cost_of_transport(ax, gm, mass_kg: Any = None, dt_s: Any = None):
    """(l) CoT = ∫|P|dt / (m g Δy), box plots across seeds; m and T_s in the title."""
    _box_panel(ax, gm, "CoT", "CoT (-)")
    ax.set_title(f"m = {mass_kg if not isinstance(mass_kg, float) else round(mass_kg, 2)} kg, T_s = {dt_s} s",
                 fontsize=7)


def figure3(curves, runs, cycle, gm, numbers, meta) -> plt.Figure:
    fig, axes = plt.subplots(3, 4, figsize=(16, 10.5))
    a = axes.ravel()
    fig3a_learning_curves(a[0], curves)
    fig3b_seed_reward(a[1], runs, numbers)
    fig3c_seed_q0(a[2], runs, numbers)
    fig3d_forward_speed(a[3], cycle)
    fig3e_lateral_speed(a[4], cycle)
    fig3f_vertical_displacement(a[5], cycle)
    fig3g_lateral_deviation(a[6], cycle)
    fig3h_joint_power(a[7], cycle)
    fig3i_joint_torque(a[8], cycle)
    fig3j_work_per_step(a[9], gm)
    fig3k_work_per_distance(a[10], gm)
    fig3l_cost_of_transport(a[11], gm, meta.get("total_mass_kg"), meta.get("control_dt_s"))
    for ax, letter in zip(a, "abcdefghijkl", strict=True):
        ax.text(-0.12, 1.04, f"({letter})", transform=ax.transAxes, fontweight="bold")
    fig.suptitle("Figure 3 — learning, steady-state gait and energy economy (flat terrain)")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- Figure 4
def density_contours(ax, angle: np.ndarray, velocity: np.ndarray, color: str) -> str:
    """Gaussian-KDE density contours of (angle, velocity); scatter when too few or degenerate samples.
    Returns "kde" or "scatter"."""
    angle, velocity = np.asarray(angle, float), np.asarray(velocity, float)
    ok = np.isfinite(angle) & np.isfinite(velocity)
    angle, velocity = angle[ok], velocity[ok]
    if len(angle) >= KDE_MIN_SAMPLES:
        try:
            kde = sps.gaussian_kde(np.vstack([angle, velocity]))
            pad_x, pad_y = 0.1 * np.ptp(angle), 0.1 * np.ptp(velocity)
            xs = np.linspace(angle.min() - pad_x, angle.max() + pad_x, 60)
            ys = np.linspace(velocity.min() - pad_y, velocity.max() + pad_y, 60)
            gx, gy = np.meshgrid(xs, ys)
            dens = kde(np.vstack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
            if np.all(np.isfinite(dens)) and dens.max() > dens.min():
                levels = np.linspace(0.1 * dens.max(), dens.max(), 8)
                ax.contourf(gx, gy, dens, levels=levels, cmap=_cmap(color), alpha=0.9, extend="neither")
                ax.contour(gx, gy, dens, levels=levels, colors=[color], linewidths=0.4)
                return "kde"
        except (np.linalg.LinAlgError, ValueError):
            pass
    ax.scatter(angle, velocity, s=4, color=color, alpha=0.6)
    return "scatter"


def _cmap(color: str):
    from matplotlib.colors import LinearSegmentedColormap

    return LinearSegmentedColormap.from_list("m", ["#ffffff", color])


FIG4_JOINTS = ("right_shoulder", "right_hip", "right_knee", "right_ankle")


def fig4_phase_portrait(ax, portraits: pd.DataFrame, mode: str, joint: str) -> str:
    """One Figure 4 panel: flat-terrain phase portrait of ``joint`` in ``mode``."""
    sel = portraits[(portraits["mode"] == mode) & (portraits["joint"] == joint) & (portraits["terrain"] == "flat")]
    ax.set_title(f"{MODE_LABEL[mode]} — {joint.replace('_', ' ')}", fontsize=8)
    ax.set(xlabel="angle (rad)", ylabel="velocity (rad/s)")
    if sel.empty:
        _empty(ax, "locked" if joint not in arm_mode(mode).joints else "no samples")
        return "empty"
    return density_contours(ax, sel["angle_rad"].to_numpy(), sel["velocity_radps"].to_numpy(), MODE_COLOR[mode])


def figure4(portraits: pd.DataFrame) -> plt.Figure:
    fig, axes = plt.subplots(len(FIG4_JOINTS), len(MODES), figsize=(11, 12))
    for r, joint in enumerate(FIG4_JOINTS):
        for c, mode in enumerate(MODES):
            fig4_phase_portrait(axes[r, c], portraits, mode, joint)
    fig.suptitle("Figure 4 — event-aligned phase portraits (right side, flat terrain, steady-state strides)")
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------- beyond the paper
def fig_flat_vs_rough(gm: pd.DataFrame) -> plt.Figure:
    """Seed-level V_y, |X|, |P|/V_y, |τ|/V_y on flat vs rough (rough: seed median over terrains)."""
    metrics = [("V_y", "V_y (m/s)"), ("abs_X", "|X| (m)"), ("abs_P_per_V_y", "|P|/V_y (J/m)"),
               ("abs_tau_per_V_y", "|τ|/V_y (N·m·s/m)")]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.8))
    gm = gm.assign(scope=np.where(gm["terrain"] == "flat", "flat", "rough"))
    per_seed = gm.groupby(["mode", "seed", "scope"])[[m for m, _ in metrics]].median().reset_index()
    for ax, (metric, label) in zip(axes, metrics, strict=True):
        for i, mode in enumerate(_modes(per_seed)):
            for j, scope in enumerate(("flat", "rough")):
                y = per_seed.loc[(per_seed["mode"] == mode) & (per_seed["scope"] == scope), metric]
                ax.scatter(np.full(len(y), i + 0.2 * (j - 0.5)), y, color=MODE_COLOR[mode],
                           marker="o" if scope == "flat" else "^", s=20)
        ax.set_xticks(range(len(_modes(per_seed))), [MODE_LABEL[m] for m in _modes(per_seed)], fontsize=7)
        ax.set(ylabel=label)
    axes[0].set_title("o flat, ^ rough", fontsize=8)
    fig.tight_layout()
    return fig


def fig_stability_relief(stability: list[dict[str, Any]]) -> plt.Figure:
    """Stability vs relief, by arm mode (issue 24, beyond the paper): per relief level (terrain RMS) the
    fraction of a policy's terrains covered 20 m and its median distance before a fall, seed median and
    IQR (``numbers.json`` ``stability``, measures ``relief_covers@…`` and ``relief_distance@…``)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    table = pd.DataFrame(stability, columns=["measure", "mode", "median", "q1", "q3"])
    panels = [("relief_covers", "pairs covering 20 m (fraction)"), ("relief_distance", "distance before a fall (m)")]
    for ax, (prefix, label) in zip(axes, panels, strict=True):
        part = table[table["measure"].str.startswith(prefix + "@")]
        if part.empty:
            _empty(ax)
        part = part.assign(rms_mm=1000 * part["measure"].str.extract(r"@([0-9.e+-]+)m$", expand=False).astype(float))
        for k, mode in enumerate(_modes(part) if not part.empty else []):
            g = part[part["mode"] == mode].sort_values("rms_mm")
            x = g["rms_mm"] * (1 + 0.03 * (k - 1))  # a small offset so the bars do not overlap
            ax.errorbar(x, g["median"], yerr=[g["median"] - g["q1"], g["q3"] - g["median"]], marker="o",
                        capsize=3, color=MODE_COLOR[mode], label=MODE_LABEL[mode])
        ax.set(xscale="log", xlabel="terrain RMS height (mm)", ylabel=label)
    axes[0].set_title("stability vs relief, by arm mode (seed median, IQR)", fontsize=8)
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


# -------------------------------------------------------------------------------- I/O
def save_figure(fig: plt.Figure, out_dir: Path, stem: str) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in ("png", "pdf"):
        paths.append(atomic_write(out_dir / f"{stem}.{ext}",
                                  lambda tmp, ext=ext: fig.savefig(tmp, dpi=120, format=ext)))
    plt.close(fig)
    return paths


def make_figures(metrics_dir: str | Path, stats_dir: str | Path, out_dir: str | Path) -> list[Path]:
    metrics_dir, stats_dir, out_dir = Path(metrics_dir), Path(stats_dir), Path(out_dir)
    curves, _ = read_parquet(metrics_dir / "learning_curves.parquet", LEARNING_CURVES)
    cycle, _ = read_parquet(metrics_dir / "gait_cycle.parquet", GAIT_CYCLE)
    gm, _ = read_parquet(metrics_dir / "gait_metrics.parquet", GAIT_METRICS)
    portraits, _ = read_parquet(metrics_dir / "phase_portraits.parquet", PHASE_PORTRAITS)
    meta = read_metadata(metrics_dir / "gait_metrics.parquet")
    numbers = json.loads((stats_dir / "numbers.json").read_text())
    runs = pd.DataFrame(numbers.get("runs", []), columns=["mode", "seed", "average_reward", "q0"])
    paths = save_figure(figure3(curves, runs, cycle, gm, numbers, meta), out_dir, "fig3")
    paths += save_figure(figure4(portraits), out_dir, "fig4")
    paths += save_figure(fig_flat_vs_rough(gm), out_dir, "fig_flat_vs_rough")
    paths += save_figure(fig_stability_relief(numbers.get("stability", [])), out_dir, "fig_stability_relief")
    return paths


def main(argv: list[str] | None = None) -> int:
    from armswing.config import load_config

    parser = argparse.ArgumentParser(prog="armswing figures", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True)
    parser.add_argument("--metrics-dir", required=True)
    parser.add_argument("--stats-dir", required=True)
    parser.add_argument("--out-dir", required=True)
    args = parser.parse_args(argv)
    load_config(args.config)
    for p in make_figures(args.metrics_dir, args.stats_dir, args.out_dir):
        print(f"armswing figures: wrote {p}", file=sys.stderr)
    return 0
