"""Evolution strategy of §3.1–3.2: Gaussian perturbation (Eq 3.1), elites, weighted mixing (the paper's step,
``es.population_update: weighted_mixing``), the antithetic finite-difference step (the default, D-walk-8), σ schedule.

All functions are pure numpy on flat parameter vectors (the layout of ``networks.get_flat_params``).

Perturbation scale (``es.sigma_scale``): the paper's σ = 0.25 is an absolute standard deviation in
MATLAB; added to every weight of a 256-wide network (whose default init has std ≈ 1/√(3·256) ≈ 0.036)
it would replace the weights by noise. With ``relative`` (default) the noise of each parameter
tensor is scaled by that tensor's standard deviation at initialisation, so σ = 0.25 perturbs every
layer by 25 % of its own weight scale (the default σ is 0.5, D-walk-9); ``absolute`` uses σ as is.
"""

from __future__ import annotations

import math

import numpy as np

SIGMA_SCHEDULES = ("linear", "exponential")
SIGMA_SCALES = ("absolute", "relative")
ELITE_WEIGHTINGS = ("log_rank", "uniform")


def sigma_at(generation: int, generations: int, sigma_init: float, sigma_final: float, schedule: str) -> float:
    """σ for ``generation`` (0-based) of ``generations``: σ_init at the first, σ_final at the last.

    linear: σ_init + (σ_final − σ_init)·x; exponential: σ_init·(σ_final/σ_init)^x, x = g/(G−1).
    """
    if schedule not in SIGMA_SCHEDULES:
        raise ValueError(f"sigma_schedule must be one of {SIGMA_SCHEDULES}, got {schedule!r}")
    if generations < 1 or not 0 <= generation < generations:
        raise ValueError(f"generation must be in [0, {generations}), got {generation}")
    x = generation / max(generations - 1, 1)
    if schedule == "linear":
        return sigma_init + (sigma_final - sigma_init) * x
    if sigma_init <= 0.0 or sigma_final <= 0.0:
        raise ValueError("an exponential sigma_schedule needs sigma_init > 0 and sigma_final > 0")
    return sigma_init * math.exp(x * math.log(sigma_final / sigma_init))


def parameter_scale(tensors: list[np.ndarray], mode: str) -> np.ndarray:
    """Per-parameter noise scale (D,): 1 (absolute) or each tensor's std at init (relative).

    ``tensors`` are the initial parameter tensors in flat-vector order. A tensor with zero spread
    (e.g. a constant-initialised bias) gets the mean scale of the others.
    """
    if mode not in SIGMA_SCALES:
        raise ValueError(f"sigma_scale must be one of {SIGMA_SCALES}, got {mode!r}")
    if mode == "absolute":
        return np.ones(sum(t.size for t in tensors), np.float32)
    stds = [float(np.std(t)) for t in tensors]
    fallback = float(np.mean([s for s in stds if s > 0.0])) if any(s > 0.0 for s in stds) else 1.0
    return np.concatenate([np.full(t.size, s if s > 0.0 else fallback, np.float32) for t, s in zip(tensors, stds, strict=True)])


def sample_population(
    center: np.ndarray, sigma: float, scale: np.ndarray, n: int, rng: np.random.Generator
) -> np.ndarray:
    """θ_i = θ_c + ε_i, ε_i ~ N(0, diag((σ·scale)²)), for i = 1..n   (Eq 3.1); returns (n, D) float32."""
    eps = rng.standard_normal((n, center.size), dtype=np.float32)
    return (center[None, :] + (sigma * scale)[None, :] * eps).astype(np.float32)


def n_elites(population_size: int, elite_fraction: float) -> int:
    """Number of elites μ = round(fraction·N), at least 1 (§4: 50 % of 24 = 12)."""
    if not 0.0 < elite_fraction <= 1.0:
        raise ValueError(f"elite_fraction must be in (0, 1], got {elite_fraction}")
    return max(1, int(round(elite_fraction * population_size)))


def elite_indices(fitness: np.ndarray, elite_fraction: float) -> np.ndarray:
    """Indices of the μ fittest individuals, best first (ties keep the lower index first)."""
    fitness = np.asarray(fitness, np.float64)
    order = np.argsort(-fitness, kind="stable")
    return order[: n_elites(fitness.size, elite_fraction)]


def elite_weights(n_elite: int, weighting: str) -> np.ndarray:
    """Mixing weights for ranks 1..μ, summing to 1.

    log_rank (CEM-RL, apourchot/CEM-RL ES.py): w_i ∝ log((μ + 1)/i); uniform: w_i = 1/μ.
    """
    if weighting not in ELITE_WEIGHTINGS:
        raise ValueError(f"elite_weighting must be one of {ELITE_WEIGHTINGS}, got {weighting!r}")
    if weighting == "uniform":
        return np.full(n_elite, 1.0 / n_elite)
    w = np.log((n_elite + 1) / np.arange(1, n_elite + 1))
    return w / w.sum()


def weighted_mixing(params: np.ndarray, fitness: np.ndarray, elite_fraction: float, weighting: str) -> np.ndarray:
    """New centre θ_c = Σ_i w_i θ_(i) over the elites, θ_(1) the fittest ("weighted mixing", §4)."""
    idx = elite_indices(fitness, elite_fraction)
    w = elite_weights(idx.size, weighting)
    return (w[:, None] * np.asarray(params, np.float64)[idx]).sum(0).astype(np.float32)


# ---------------------------------------------------------------- antithetic update (an option, not the paper's)

POPULATION_UPDATES = ("weighted_mixing", "antithetic")


def sample_antithetic(
    center: np.ndarray, sigma: float, scale: np.ndarray, n: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """``n`` members as mirrored pairs θ_c ± σ·scale⊙ε_k (k = 1..n//2), plus θ_c itself when n is odd.

    Returns (params (n, D) float32, eps (n//2, D)): rows 2k and 2k+1 are the + and − member of pair k.
    """
    pairs = n // 2
    eps = rng.standard_normal((pairs, center.size), dtype=np.float32)
    step = (sigma * scale)[None, :] * eps
    params = np.empty((n, center.size), np.float32)
    params[0 : 2 * pairs : 2] = center[None, :] + step
    params[1 : 2 * pairs : 2] = center[None, :] - step
    if n % 2:
        params[-1] = center
    return params, eps


def centered_ranks(fitness: np.ndarray) -> np.ndarray:
    """Ranks mapped linearly onto [−0.5, 0.5] (worst −0.5, best +0.5; Salimans et al. 2017)."""
    fitness = np.asarray(fitness, np.float64)
    if fitness.size < 2:
        return np.zeros_like(fitness)
    ranks = np.empty(fitness.size)
    ranks[np.argsort(fitness, kind="stable")] = np.arange(fitness.size)
    return ranks / (fitness.size - 1) - 0.5


def antithetic_step(
    center: np.ndarray, eps: np.ndarray, fitness: np.ndarray, scale: np.ndarray, step_size: float,
    top_directions: int = 0,
) -> np.ndarray:
    """One mirrored finite-difference step on θ_c; ``fitness`` holds the pairs' returns in
    ``sample_antithetic`` order (+, −, +, −, …). Instead of the paper's weighted mixing of the elites:

    - ``top_directions`` = 0 (OpenAI-ES, Salimans et al. 2017): θ_c + step_size·scale ⊙ Σ_k (u⁺_k − u⁻_k) ε_k / K,
      u = centered ranks of the 2K paired members;
    - ``top_directions`` = b > 0 (ARS V2-t, Mania et al. 2018): only the b pairs with the largest
      max(r⁺_k, r⁻_k) step, by their raw return differences over the standard deviation σ_R of
      those 2b returns: θ_c + step_size·scale ⊙ Σ_{k∈top b} (r⁺_k − r⁻_k) ε_k / (b·σ_R).
    """
    k = eps.shape[0]
    f = np.asarray(fitness, np.float64)[: 2 * k]
    if top_directions < 0:
        raise ValueError(f"es.top_directions must be >= 0, got {top_directions}")
    if top_directions:
        b = min(int(top_directions), k)
        rp, rm = f[0::2], f[1::2]
        best = np.argsort(-np.maximum(rp, rm), kind="stable")[:b]
        sd = float(np.concatenate([rp[best], rm[best]]).std())
        diff = (rp[best] - rm[best]) / (b * sd if sd > 0 else b)
        grad = (diff[:, None] * eps[best].astype(np.float64)).sum(0)
    else:
        u = centered_ranks(f)
        diff = u[0::2] - u[1::2]
        grad = (diff[:, None] * eps.astype(np.float64)).sum(0) / max(k, 1)
    return (center.astype(np.float64) + step_size * scale * grad).astype(np.float32)
