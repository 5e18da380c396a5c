"""Tests of priorlab.sampling: inverse-CDF draws and uniform tie-breaking."""

import numpy as np

from priorlab.sampling import categorical, index_from_uniform, uniform_argmax


def test_index_from_uniform_by_hand():
    """p = (0.2, 0, 0.8): u < 0.2 -> 0, else 2; a zero-probability index is never drawn."""
    p = np.array([0.2, 0.0, 0.8])
    assert index_from_uniform(p, 0.0) == 0
    assert index_from_uniform(p, 0.1999) == 0
    assert index_from_uniform(p, 0.2) == 2
    assert index_from_uniform(p, 0.9999999999) == 2
    assert index_from_uniform(np.array([0.5, 0.5, 0.0]), 1.0) == 1


def test_categorical_frequencies():
    """Empirical frequencies match p within sampling error."""
    rng = np.random.default_rng(0)
    p = np.array([0.1, 0.6, 0.3])
    draws = np.array([categorical(rng, p) for _ in range(20_000)])
    np.testing.assert_allclose(np.bincount(draws, minlength=3) / draws.size, p, atol=0.015)


def test_uniform_argmax_breaks_ties_uniformly_and_draws_only_on_ties():
    """Ties are split evenly; a unique maximum consumes no random number."""
    rng = np.random.default_rng(1)
    values = np.array([1.0, 5.0, 5.0, 0.0])
    picks = np.array([uniform_argmax(rng, values) for _ in range(10_000)])
    assert set(picks.tolist()) == {1, 2}
    assert abs((picks == 1).mean() - 0.5) < 0.02
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    assert uniform_argmax(a, np.array([0.0, 2.0, 1.0])) == 1
    assert a.random() == b.random()
