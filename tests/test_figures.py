"""Figures 3 and 4 from a small synthetic fixture, through the stage CLIs."""

import numpy as np
import pytest

from armswing.figures import paper_figures

pytestmark = pytest.mark.xdist_group("synthetic_chain")  # one chain per worker, shared with test_report


@pytest.mark.parametrize("name", ["fig3.png", "fig3.pdf", "fig4.png", "fig4.pdf", "fig_flat_vs_rough.png"])
def test_figure_files_written(synthetic_chain, name):
    path = synthetic_chain / "figures" / name
    head = path.read_bytes()[:8]
    assert head.startswith(b"\x89PNG") if name.endswith("png") else head.startswith(b"%PDF")
    assert not list((synthetic_chain / "figures").glob(".*tmp*"))


def test_one_function_per_figure3_panel():
    names = [n for n in dir(paper_figures) if n.startswith("fig3") and n[4:5].isalpha() and n[5:6] == "_"]
    assert sorted(n[4] for n in names) == list("abcdefghijkl")


def test_density_contours_fall_back_to_scatter():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    rng = np.random.default_rng(0)
    assert paper_figures.density_contours(ax, rng.normal(size=200), rng.normal(size=200), "k") == "kde"
    assert paper_figures.density_contours(ax, [0.1, 0.2], [1.0, 2.0], "k") == "scatter"
    assert paper_figures.density_contours(ax, np.zeros(50), np.zeros(50), "k") == "scatter"   # singular
    plt.close(fig)


def _inputs(synthetic_chain):
    import json

    import pandas as pd

    from armswing.analysis.schema import (
        GAIT_CYCLE,
        GAIT_METRICS,
        LEARNING_CURVES,
        PHASE_PORTRAITS,
        read_parquet,
    )

    m = synthetic_chain / "metrics"
    curves, _ = read_parquet(m / "learning_curves.parquet", LEARNING_CURVES)
    cycle, _ = read_parquet(m / "gait_cycle.parquet", GAIT_CYCLE)
    gm, _ = read_parquet(m / "gait_metrics.parquet", GAIT_METRICS)
    portraits, _ = read_parquet(m / "phase_portraits.parquet", PHASE_PORTRAITS)
    numbers = json.loads((synthetic_chain / "stats" / "numbers.json").read_text())
    runs = pd.DataFrame(numbers.get("runs", []), columns=["mode", "seed", "average_reward", "q0"])
    return curves, cycle, gm, portraits, numbers, runs


def test_figure3_draws_the_data_it_is_given(synthetic_chain):
    import matplotlib.pyplot as plt

    curves, cycle, gm, _, numbers, runs = _inputs(synthetic_chain)
    fig = paper_figures.figure3(curves, runs, cycle, gm, numbers, {"total_mass_kg": 1.0, "control_dt_s": 0.025})
    a = fig.axes
    # (a): one median line per mode over the curves' generations
    modes = sorted(set(curves["mode"]))
    assert len(a[0].lines) == len(modes)
    for line in a[0].lines:
        assert np.array_equal(np.sort(line.get_xdata()), np.sort(curves["generation"].unique()))
    # (b): one point per run, at the runs' average rewards
    from matplotlib.collections import PathCollection

    points = np.concatenate([c.get_offsets()[:, 1] for c in a[1].collections if isinstance(c, PathCollection)])
    assert np.allclose(np.sort(points), np.sort(runs["average_reward"].to_numpy(float)))
    # (d): the V_y medians over a 0-100 % gait cycle, inside the data's range
    flat = cycle[cycle["terrain"] == "flat"]
    assert a[3].get_xlim() == (0.0, 100.0)
    for line in a[3].lines:
        y = np.asarray(line.get_ydata(), float)
        assert flat["V_y"].min() - 1e-9 <= np.nanmin(y) and np.nanmax(y) <= flat["V_y"].max() + 1e-9
    plt.close(fig)


def test_figure4_shows_locked_shoulders_for_fixed_arms_and_densities_elsewhere(synthetic_chain):
    import matplotlib.pyplot as plt

    portraits = _inputs(synthetic_chain)[3]
    fig = paper_figures.figure4(portraits)
    axes = np.array(fig.axes).reshape(len(paper_figures.FIG4_JOINTS), len(paper_figures.MODES))
    fixed_shoulder = axes[0, paper_figures.MODES.index("fixed")]
    assert [t.get_text() for t in fixed_shoulder.texts] == ["locked"]
    normal_hip = axes[1, paper_figures.MODES.index("normal")]
    assert normal_hip.collections, "the normal mode's hip portrait draws nothing"
    plt.close(fig)


def test_flat_vs_rough_plots_one_point_per_seed_and_scope(synthetic_chain):
    import matplotlib.pyplot as plt
    from matplotlib.collections import PathCollection

    gm = _inputs(synthetic_chain)[2]
    fig = paper_figures.fig_flat_vs_rough(gm)
    scopes = np.where(gm["terrain"] == "flat", "flat", "rough")
    expected = len(gm.assign(scope=scopes).groupby(["mode", "seed", "scope"]))
    for ax in fig.axes:
        assert sum(len(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)) == expected
    plt.close(fig)
