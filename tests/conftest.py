"""Fixtures shared by several test modules."""

from pathlib import Path

import pytest

from armswing.analysis import metrics, stats
from armswing.analysis.synthetic import build_fixture
from armswing.figures import paper_figures

CONFIG = "config.yaml"


def synthetic_upstream(root: Path, **fixture_kwargs) -> Path:
    """A small synthetic evaluation (2 seeds per mode) through the metrics, stats and figures CLIs under `root`."""
    paths = build_fixture(root / "fx", seeds=(0, 1), **fixture_kwargs)
    assert metrics.main(["--config", CONFIG, "--eval", *map(str, paths["eval"]),
                         "--curves", *map(str, paths["curves"]), "--out-dir", str(root / "metrics")]) == 0
    assert stats.main(["--config", CONFIG, "--metrics-dir", str(root / "metrics"), "--out-dir", str(root / "stats")]) == 0
    assert paper_figures.main(["--config", CONFIG, "--metrics-dir", str(root / "metrics"),
                               "--stats-dir", str(root / "stats"), "--out-dir", str(root / "figures")]) == 0
    return root


@pytest.fixture(scope="session")
def synthetic_chain(tmp_path_factory) -> Path:
    """One synthetic chain per test worker, read by the figure and report tests (they write beside it only)."""
    return synthetic_upstream(tmp_path_factory.mktemp("synthetic_chain"))
