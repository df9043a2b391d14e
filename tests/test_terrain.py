"""Rough terrain statistics, determinism and the flat start."""

import numpy as np
import pytest

from armswing.sim.terrain import correlation_length, make_heightmap


def _rough(seed, **kw):
    heights, meta = make_heightmap(seed, **kw)
    return heights, heights[meta.rough_from_row :], meta


def test_shape_and_flat_start():
    heights, _, meta = _rough(0)
    assert heights.shape == (1001, 61)  # 50 m / 0.05 m + 1 rows along y, 3 m / 0.05 m + 1 columns along x
    flat_rows = int(round((meta.flat_until_y_m - meta.y_min_m) / meta.resolution_m)) + 1
    assert np.all(heights[:flat_rows] == 0.0)


@pytest.mark.parametrize("rms", [0.01, 0.03])
def test_rms_height(rms):
    _, rough, _ = _rough(1, rms_height_m=rms)
    assert np.sqrt(np.mean(rough**2)) == pytest.approx(rms, rel=0.05)


def test_correlation_length():
    along, across = [], []
    for seed in range(6):
        _, rough, meta = _rough(seed)
        along.append(correlation_length(rough, meta.resolution_m, axis=0))
        across.append(correlation_length(rough, meta.resolution_m, axis=1))
    for values in (along, across):
        assert np.mean(values) == pytest.approx(1.0, rel=0.2)
        assert all(0.6 < v < 1.4 for v in values)
    _, rough, meta = _rough(0, correlation_length_m=0.5, feature_density_per_m2=0.0)
    assert correlation_length(rough, meta.resolution_m) == pytest.approx(0.5, rel=0.25)


def test_correlation_length_of_a_known_field():
    # h(y) = cos(2π y / λ): autocorrelation cos(2π r / λ) falls to 1/e at r = λ·acos(1/e)/(2π).
    lam, res = 4.0, 0.01
    y = np.arange(0, 400, res)
    field = np.repeat(np.cos(2 * np.pi * y / lam)[:, None], 3, axis=1)
    assert correlation_length(field, res) == pytest.approx(
        lam * np.arccos(np.exp(-1)) / (2 * np.pi), rel=0.01
    )


def test_determinism_and_seed_dependence():
    a, _ = make_heightmap(3)
    b, _ = make_heightmap(3)
    c, _ = make_heightmap(4)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_features_are_present():
    _, meta = make_heightmap(0, feature_density_per_m2=0.2)
    assert meta.n_features > 10  # Poisson(0.2 · 150 m²) = 30 on average


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"seed": -1}, "seed"),
        ({"seed": 0, "rms_height_m": 0.0}, "rms_height_m"),
        ({"seed": 0, "correlation_length_m": -1.0}, "correlation_length_m"),
    ],
)
def test_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        make_heightmap(**kwargs)
