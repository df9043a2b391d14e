"""ES: σ schedule, Eq (3.1) sampling, elite selection and weighted mixing against hand values."""

import math

import numpy as np
import pytest

from armswing.agent import es


def test_sigma_schedules():
    assert es.sigma_at(0, 3, 0.25, 0.02, "exponential") == pytest.approx(0.25)
    assert es.sigma_at(1, 3, 0.25, 0.02, "exponential") == pytest.approx(math.sqrt(0.25 * 0.02))
    assert es.sigma_at(2, 3, 0.25, 0.02, "exponential") == pytest.approx(0.02)
    assert es.sigma_at(1, 3, 0.25, 0.02, "linear") == pytest.approx(0.135)
    assert es.sigma_at(0, 1, 0.25, 0.02, "linear") == pytest.approx(0.25)
    with pytest.raises(ValueError, match="sigma_schedule"):
        es.sigma_at(0, 3, 0.25, 0.02, "cosine")
    with pytest.raises(ValueError, match="generation"):
        es.sigma_at(3, 3, 0.25, 0.02, "linear")


def test_elite_indices_best_first_with_stable_ties():
    assert list(es.elite_indices(np.array([5.0, 1.0, 9.0, 7.0]), 0.5)) == [2, 3]
    assert list(es.elite_indices(np.array([1.0, 3.0, 3.0, 0.0]), 0.5)) == [1, 2]
    assert es.n_elites(24, 0.5) == 12
    assert es.n_elites(3, 0.1) == 1


def test_log_rank_weights_hand_values():
    w = es.elite_weights(3, "log_rank")
    raw = np.array([math.log(4 / 1), math.log(4 / 2), math.log(4 / 3)])
    assert np.allclose(w, raw / raw.sum())
    assert np.allclose(w, [0.585645, 0.292823, 0.121532], atol=2e-6)
    assert np.allclose(es.elite_weights(4, "uniform"), 0.25)
    with pytest.raises(ValueError, match="elite_weighting"):
        es.elite_weights(3, "softmax")


def test_weighted_mixing_hand_values():
    params = np.array([[0, 0], [1, 2], [10, 20], [3, 3]], np.float32)
    fitness = np.array([5.0, 1.0, 9.0, 7.0])
    # elites: member 2 (rank 1), member 3 (rank 2); w ∝ (log 3, log 1.5)
    w1, w2 = math.log(3) / math.log(4.5), math.log(1.5) / math.log(4.5)
    mixed = es.weighted_mixing(params, fitness, 0.5, "log_rank")
    assert np.allclose(mixed, [w1 * 10 + w2 * 3, w1 * 20 + w2 * 3], atol=1e-5)
    assert np.allclose(es.weighted_mixing(params, fitness, 0.5, "uniform"), [6.5, 11.5])


def test_sample_population_eq_3_1():
    rng = np.random.default_rng(0)
    centre = np.array([1.0, -2.0], np.float32)
    pop = es.sample_population(centre, 0.5, np.array([1.0, 2.0], np.float32), 20000, rng)
    assert pop.shape == (20000, 2) and pop.dtype == np.float32
    assert np.allclose(pop.mean(0), centre, atol=0.03)
    assert np.allclose(pop.std(0), [0.5, 1.0], rtol=0.03)
    again = es.sample_population(centre, 0.5, np.array([1.0, 2.0], np.float32), 3, np.random.default_rng(1))
    assert np.array_equal(again, es.sample_population(centre, 0.5, np.array([1.0, 2.0], np.float32), 3,
                                                      np.random.default_rng(1)))


def test_parameter_scale_relative_and_absolute():
    tensors = [np.array([1.0, -1.0]), np.zeros(3), np.array([2.0, -2.0, 2.0, -2.0])]
    rel = es.parameter_scale(tensors, "relative")
    assert np.allclose(rel, [1, 1, 1.5, 1.5, 1.5, 2, 2, 2, 2])  # zero-spread tensor: mean of the others
    assert np.allclose(es.parameter_scale(tensors, "absolute"), 1.0)
    with pytest.raises(ValueError, match="sigma_scale"):
        es.parameter_scale(tensors, "per_layer")


def test_antithetic_pairs_mirror_the_centre():
    from armswing.agent.es import sample_antithetic

    centre, scale = np.array([1.0, -2.0, 0.5], np.float32), np.array([1.0, 2.0, 0.5], np.float32)
    params, eps = sample_antithetic(centre, 0.1, scale, 5, np.random.default_rng(0))
    assert params.shape == (5, 3) and eps.shape == (2, 3)
    np.testing.assert_allclose(params[0] + params[1], 2 * centre, rtol=0, atol=1e-6)
    np.testing.assert_allclose(params[2] + params[3], 2 * centre, rtol=0, atol=1e-6)
    np.testing.assert_allclose(params[0] - centre, 0.1 * scale * eps[0], rtol=1e-6)
    np.testing.assert_array_equal(params[4], centre)  # odd n: the centre itself


def test_centered_ranks_by_hand():
    from armswing.agent.es import centered_ranks

    np.testing.assert_allclose(centered_ranks(np.array([3.0, -1.0, 10.0])), [0.0, -0.5, 0.5])
    np.testing.assert_allclose(centered_ranks(np.array([5.0])), [0.0])


def test_antithetic_step_by_hand():
    from armswing.agent.es import antithetic_step

    centre, scale = np.zeros(2, np.float32), np.array([1.0, 2.0], np.float32)
    eps = np.array([[1.0, 0.0], [0.0, 1.0]], np.float32)
    # pair 0: + wins (fitness 4 > 1); pair 1: − wins (0 < 3). Ranks of [4, 1, 0, 3] → [0.5, −1/6, −0.5, 1/6]
    new = antithetic_step(centre, eps, np.array([4.0, 1.0, 0.0, 3.0]), scale, 0.3)
    # grad = ((0.5 + 1/6)·[1, 0] + (−0.5 − 1/6)·[0, 1]) / 2 = [1/3, −1/3]; step = 0.3·scale⊙grad
    np.testing.assert_allclose(new, [0.3 * 1.0 / 3, -0.3 * 2.0 / 3], rtol=1e-6)


def test_ars_top_directions_step_by_hand():
    from armswing.agent.es import antithetic_step

    centre, scale = np.zeros(2, np.float32), np.array([1.0, 2.0], np.float32)
    eps = np.array([[1.0, 0.0], [0.0, 1.0]], np.float32)
    fitness = np.array([4.0, 1.0, 0.0, 3.0])  # pair 0 (+4, −1), pair 1 (+0, −3)
    # b = 1: pair 0 has the larger max(r+, r−) = 4; σ_R = std([4, 1]) = 1.5; step 0.3·(4 − 1)/1.5·ε_0
    np.testing.assert_allclose(antithetic_step(centre, eps, fitness, scale, 0.3, 1), [0.6, 0.0], rtol=1e-6)
    # b = 2: σ_R = std([4, 1, 0, 3]) = √2.5; grad = [3, −3]/(2√2.5) = ±0.948683
    np.testing.assert_allclose(antithetic_step(centre, eps, fitness, scale, 0.3, 2),
                               [0.3 * 0.948683, -0.3 * 2.0 * 0.948683], rtol=1e-5)
    with pytest.raises(ValueError, match="top_directions"):
        antithetic_step(centre, eps, fitness, scale, 0.3, -1)


def test_antithetic_step_climbs_a_linear_fitness():
    from armswing.agent.es import antithetic_step, sample_antithetic

    rng, centre, scale = np.random.default_rng(1), np.zeros(4, np.float32), np.ones(4, np.float32)
    for _ in range(30):
        params, eps = sample_antithetic(centre, 0.1, scale, 16, rng)
        centre = antithetic_step(centre, eps, params @ np.array([1.0, 0.0, 0.0, -1.0]), scale, 0.05)
    assert centre[0] > 0.5 and centre[3] < -0.5 and abs(centre[1]) < 0.5
