"""Figures 3 and 4 from a small synthetic fixture, through the stage CLIs."""

import numpy as np
import pytest

from armswing.analysis import metrics, stats
from armswing.analysis.synthetic import build_fixture
from armswing.figures import paper_figures

CONFIG = "config.yaml"


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    root = tmp_path_factory.mktemp("figs")
    paths = build_fixture(root / "fx", seeds=(0, 1))
    assert metrics.main(["--config", CONFIG, "--eval", *map(str, paths["eval"]),
                         "--curves", *map(str, paths["curves"]), "--out-dir", str(root / "metrics")]) == 0
    assert stats.main(["--config", CONFIG, "--metrics-dir", str(root / "metrics"), "--out-dir", str(root / "stats")]) == 0
    assert paper_figures.main(["--config", CONFIG, "--metrics-dir", str(root / "metrics"),
                               "--stats-dir", str(root / "stats"), "--out-dir", str(root / "figures")]) == 0
    return root


@pytest.mark.parametrize("name", ["fig3.png", "fig3.pdf", "fig4.png", "fig4.pdf", "fig_flat_vs_rough.png"])
def test_figure_files_written(chain, name):
    path = chain / "figures" / name
    head = path.read_bytes()[:8]
    assert head.startswith(b"\x89PNG") if name.endswith("png") else head.startswith(b"%PDF")
    assert not list((chain / "figures").glob(".*tmp*"))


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
