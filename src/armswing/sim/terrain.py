"""Seeded rough terrain: a spatially correlated random height map for the 50 m × 3 m track (§4, Figure 5).

The paper shows uneven ground with centimetre-scale relief and rounded humps and depressions but
gives no statistics; every statistic here is a parameter (config ``env.terrain_*``, set in
workflow/analysis.yaml: the robots train on flat ground, D-sim-12).

Grid layout: ``heights_m[i, j]`` is the height at ``y = y_min_m + i * resolution_m`` (rows along the
walking direction) and ``x = -width_m / 2 + j * resolution_m`` (columns across the track).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter

TRACK_START_Y_M = -1.0
"""The height map starts 1 m behind the robot's start position (y = 0)."""

FLAT_START_UNTIL_Y_M = 1.0
"""Ground is exactly flat (height 0) for y < 1 m, so every episode starts on level ground."""

BLEND_LENGTH_M = 1.0
"""Between y = 1 m and y = 2 m the rough surface fades in with a raised-cosine ramp."""


@dataclass(frozen=True)
class HeightmapMeta:
    """Geometry of a height map (all lengths in metres)."""

    resolution_m: float
    y_min_m: float
    x_min_m: float
    length_m: float
    width_m: float
    flat_until_y_m: float
    rough_from_y_m: float
    n_features: int

    @property
    def rough_from_row(self) -> int:
        """First row index that is fully rough (no flattening or blending)."""
        return int(np.ceil((self.rough_from_y_m - self.y_min_m) / self.resolution_m))


def _check_positive(name: str, value: float) -> None:
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


def correlated_noise(
    rng: np.random.Generator, shape: tuple[int, int], correlation_length_cells: float
) -> np.ndarray:
    """Unit-RMS, zero-mean Gaussian random field with correlation length ``correlation_length_cells``.

    White noise filtered by a Gaussian kernel of standard deviation σ has the autocorrelation
    exp(−r² / 4σ²), which falls to 1/e at r = 2σ; hence σ = L / 2 for correlation length L.
    """
    sigma = correlation_length_cells / 2.0
    pad = int(np.ceil(4.0 * sigma))  # generate on a larger grid so the crop has no edge effects
    noise = rng.standard_normal((shape[0] + 2 * pad, shape[1] + 2 * pad))
    field = gaussian_filter(noise, sigma=sigma, mode="wrap")[pad : pad + shape[0], pad : pad + shape[1]]
    field -= field.mean()
    return field / field.std()


def rounded_features(
    rng: np.random.Generator,
    shape: tuple[int, int],
    resolution_m: float,
    count: int,
    height_m: float,
    radius_m: float,
) -> np.ndarray:
    """Sum of ``count`` cosine caps h·(1 + cos(π r / R)) / 2 for r < R, each a hump or a depression.

    Centres are uniform over the grid, signs ±1 with equal probability, radii uniform in
    [0.5 R, 1.5 R] and heights uniform in [0.5 h, 1.5 h].
    """
    n_rows, n_cols = shape
    out = np.zeros(shape)
    rows = np.arange(n_rows)[:, None] * resolution_m
    cols = np.arange(n_cols)[None, :] * resolution_m
    centre_y = rng.uniform(0.0, (n_rows - 1) * resolution_m, count)
    centre_x = rng.uniform(0.0, (n_cols - 1) * resolution_m, count)
    radius = radius_m * rng.uniform(0.5, 1.5, count)
    height = height_m * rng.uniform(0.5, 1.5, count) * rng.choice([-1.0, 1.0], count)
    for cy, cx, r, h in zip(centre_y, centre_x, radius, height, strict=True):
        dist = np.hypot(rows - cy, cols - cx)
        out += np.where(dist < r, h * 0.5 * (1.0 + np.cos(np.pi * np.minimum(dist / r, 1.0))), 0.0)
    return out


def make_heightmap(
    seed: int,
    length_m: float = 50.0,
    width_m: float = 3.0,
    resolution_m: float = 0.05,
    rms_height_m: float = 0.02,
    correlation_length_m: float = 1.0,
    feature_density_per_m2: float = 0.2,
    feature_height_m: float = 0.03,
    feature_radius_m: float = 0.3,
) -> tuple[np.ndarray, HeightmapMeta]:
    """Return the rough-terrain height map (metres) for ``seed`` and its geometry.

    Steps: (1) Gaussian-filtered white noise scaled to unit RMS with the requested correlation
    length; (2) plus ``feature_density_per_m2 · area`` rounded humps/depressions whose heights are
    ``feature_height_m / rms_height_m`` in units of the field's RMS; (3) the sum re-normalised to zero
    mean and exactly ``rms_height_m`` RMS; (4) the start region (y < 1 m) set flat at 0 and blended in
    over the next metre. Same seed ⇒ bit-identical array (``numpy.random.default_rng(seed)``).
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed (terrain_seed) must be an integer >= 0, got {seed!r}")
    for name, value in [
        ("length_m", length_m),
        ("width_m", width_m),
        ("resolution_m", resolution_m),
        ("rms_height_m", rms_height_m),
        ("correlation_length_m", correlation_length_m),
        ("feature_radius_m", feature_radius_m),
    ]:
        _check_positive(name, value)
    if feature_density_per_m2 < 0 or feature_height_m < 0:
        raise ValueError(
            f"feature_density_per_m2 and feature_height_m must be >= 0, got "
            f"{feature_density_per_m2!r}, {feature_height_m!r}"
        )
    rng = np.random.default_rng(int(seed))
    shape = (int(round(length_m / resolution_m)) + 1, int(round(width_m / resolution_m)) + 1)
    field = correlated_noise(rng, shape, correlation_length_m / resolution_m)
    n_features = int(rng.poisson(feature_density_per_m2 * length_m * width_m))
    field = field + rounded_features(
        rng, shape, resolution_m, n_features, feature_height_m / rms_height_m, feature_radius_m
    )
    field -= field.mean()
    heights = field * (rms_height_m / field.std())

    y = TRACK_START_Y_M + np.arange(shape[0]) * resolution_m
    ramp = np.clip((y - FLAT_START_UNTIL_Y_M) / BLEND_LENGTH_M, 0.0, 1.0)
    heights *= (0.5 - 0.5 * np.cos(np.pi * ramp))[:, None]
    meta = HeightmapMeta(
        resolution_m=resolution_m,
        y_min_m=TRACK_START_Y_M,
        x_min_m=-width_m / 2.0,
        length_m=length_m,
        width_m=width_m,
        flat_until_y_m=FLAT_START_UNTIL_Y_M,
        rough_from_y_m=FLAT_START_UNTIL_Y_M + BLEND_LENGTH_M,
        n_features=n_features,
    )
    return heights, meta


def correlation_length(heights_m: np.ndarray, resolution_m: float, axis: int = 0) -> float:
    """Lag (m) along ``axis`` at which the normalised autocorrelation first drops below 1/e.

    The autocorrelation is the unbiased 2-D estimate (global mean removed, each lag divided by its
    number of overlapping pairs, via zero-padded FFTs); the crossing is linearly interpolated.
    """
    h = np.asarray(heights_m, dtype=float)
    h = h - h.mean()
    padded = (2 * h.shape[0], 2 * h.shape[1])

    def autocorrelation(a: np.ndarray) -> np.ndarray:
        spectrum = np.fft.rfft2(a, s=padded)
        return np.fft.irfft2(np.abs(spectrum) ** 2, s=padded)[: h.shape[0], : h.shape[1]]

    acf = autocorrelation(h) / np.maximum(autocorrelation(np.ones_like(h)), 1.0)
    acf = acf[:, 0] if axis == 0 else acf[0, :]
    acf = acf / acf[0]
    below = np.nonzero(acf < np.exp(-1.0))[0]
    if below.size == 0:
        return float("inf")
    k = below[0]
    frac = (acf[k - 1] - np.exp(-1.0)) / (acf[k - 1] - acf[k])
    return float((k - 1 + frac) * resolution_m)


class TangentPlanes:
    """Keeps one mocap plane per foot sphere on the terrain's tangent plane below the sphere.

    MuJoCo's height field is a union of prisms whose cell edges give a sphere tilted, doubled
    contacts even where every height is 0 (DEVIATIONS D-walk-14). Here each foot sphere touches only
    its own plane (``model._tangent_planes``), placed before every physics step at the height map's
    bilinear height h(x, y) below the sphere's centre, with the normal (−∂h/∂x, −∂h/∂y, 1) from the
    map's central differences, interpolated the same way. Where the map is flat the planes are the
    plane z = h, so the flat limit is exactly the plane's contact. The sphere positions are those of
    MuJoCo's last kinematics pass (≤ one physics step old, ≤ 1.5 cm at 3 m/s; on a surface with 1 m
    correlation length the tangent plane's error over that distance is second order, < 0.2 mm).
    """

    def __init__(self, heights_m: np.ndarray, meta: HeightmapMeta, sphere_geom_ids, mocap_ids):
        self.h = np.asarray(heights_m, dtype=np.float64)
        self.dh_dy, self.dh_dx = np.gradient(self.h, meta.resolution_m)
        self.meta = meta
        self.geoms = np.asarray(sphere_geom_ids, dtype=np.intp)
        self.mocap = np.asarray(mocap_ids, dtype=np.intp)
        if self.geoms.shape != self.mocap.shape:
            raise ValueError("one mocap plane per foot sphere is required")
        self._max = (self.h.shape[1] - 1, self.h.shape[0] - 1)
        # (h, ∂h/∂x, ∂h/∂y) of each grid node, row-major, so that one gather reads all three
        self._cols = self.h.shape[1]
        self._hxy = np.stack([self.h, self.dh_dx, self.dh_dy], axis=-1).reshape(-1, 3)

    def _interp(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(len(x), 3) bilinear (h, ∂h/∂x, ∂h/∂y) at points (x, y); outside the map the edge values hold.
        The same operations in the same order on each value as three separate interpolations, so
        the same bits, in a tenth of the numpy calls (``place`` runs before every physics step)."""
        res = self.meta.resolution_m
        u = np.minimum(np.maximum((x - self.meta.x_min_m) / res, 0.0), self._max[0])
        v = np.minimum(np.maximum((y - self.meta.y_min_m) / res, 0.0), self._max[1])
        j = np.minimum(u.astype(np.intp), self._max[0] - 1)
        i = np.minimum(v.astype(np.intp), self._max[1] - 1)
        fu, fv = (u - j)[:, None], (v - i)[:, None]
        w00, w01, w10, w11 = (1 - fv) * (1 - fu), (1 - fv) * fu, fv * (1 - fu), fv * fu
        node, a = i * self._cols + j, self._hxy
        return w00 * a[node] + w01 * a[node + 1] + w10 * a[node + self._cols] + w11 * a[node + self._cols + 1]

    def surface(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Bilinear (h, ∂h/∂x, ∂h/∂y) at points (x, y); outside the map the edge values hold."""
        hxy = self._interp(np.asarray(x, dtype=np.float64).ravel(), np.asarray(y, dtype=np.float64).ravel())
        return hxy[:, 0], hxy[:, 1], hxy[:, 2]

    def placements(self, sphere_xpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The planes' mocap positions and quaternions, (..., spheres, 3) and (..., spheres, 4), under
        foot spheres at ``sphere_xpos`` (..., spheres, 3): one row of ``mocap_pos`` / ``mocap_quat``
        per sphere (``self.mocap``) for any number of robots, each value by the same operations."""
        p = np.array(sphere_xpos, dtype=np.float64, order="C")
        flat = p.reshape(-1, 3)  # a view of p (C order)
        hxy = self._interp(flat[:, 0], flat[:, 1])
        hx, hy = hxy[:, 1], hxy[:, 2]
        flat[:, 2] = hxy[:, 0]
        # Unit quaternion turning +z onto n = (−hx, −hy, 1)/|·|: (1 + n_z, −n_y, n_x, 0), normalised.
        norm = np.sqrt(1.0 + hx * hx + hy * hy)
        q = np.zeros((len(norm), 4))
        q[:, 0] = 1.0 + 1.0 / norm
        q[:, 1] = hy / norm
        q[:, 2] = -hx / norm
        q = q / np.linalg.norm(q, axis=1, keepdims=True)
        return p, q.reshape(*p.shape[:-1], 4)

    def place(self, data) -> None:
        """Move ``data``'s (an MjData's) tangent planes under the foot spheres' current positions."""
        pos, quat = self.placements(data.geom_xpos[self.geoms])
        data.mocap_pos[self.mocap] = pos
        data.mocap_quat[self.mocap] = quat


def step_height(y_m: np.ndarray | float, step_y_m: float, step_height_m: float) -> np.ndarray:
    """Ground height (m) of the ``step`` terrain at forward positions ``y_m``: 0 before the edge at
    ``step_y_m``, ``step_height_m`` from it on (> 0 a step up, < 0 a step down)."""
    return np.where(np.asarray(y_m, dtype=float) < step_y_m, 0.0, float(step_height_m))
