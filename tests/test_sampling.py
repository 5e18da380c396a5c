"""Tests of priorlab.sampling: inverse-CDF draws and uniform tie-breaking, on both forms."""

import numpy as np
import pytest

from priorlab.checks import MAX_RUNS
from priorlab.jit import compiled
from priorlab.sampling import (
    categorical,
    check_rng,
    index_from_uniform,
    spawn_generators,
    uniform_argmax,
)

# Each function on both forms: the readable function and its compiled twin (priorlab.jit).
_INDEX = compiled(index_from_uniform)
FORMS = {"ids": ["readable", "compiled"]}
INDEX = pytest.mark.parametrize("index", [index_from_uniform, _INDEX], **FORMS)
CATEGORICAL = pytest.mark.parametrize(
    "draw", [categorical, compiled(categorical, index_from_uniform=_INDEX)], **FORMS
)
ARGMAX = pytest.mark.parametrize("argmax", [uniform_argmax, compiled(uniform_argmax)], **FORMS)


@INDEX
def test_index_from_uniform_by_hand(index):
    """p = (0.2, 0, 0.8): u < 0.2 -> 0, else 2; a zero-probability index is never drawn."""
    p = np.array([0.2, 0.0, 0.8])
    assert index(p, 0.0) == 0
    assert index(p, 0.1999) == 0
    assert index(p, 0.2) == 2
    assert index(p, 0.9999999999) == 2
    assert index(np.array([0.5, 0.5, 0.0]), 1.0) == 1


@CATEGORICAL
def test_categorical_uses_one_draw(draw):
    """One rng.random() per sample, read through the inverse CDF of p = (0.25, 0.5, 0.25)."""
    p = np.array([0.25, 0.5, 0.25])
    rng, twin = np.random.default_rng(4), np.random.default_rng(4)
    for _ in range(20):
        u = twin.random()
        assert draw(rng, p) == (0 if u < 0.25 else 1 if u < 0.75 else 2)
    assert rng.random() == twin.random()


def test_categorical_frequencies():
    """Empirical frequencies match p within sampling error."""
    rng = np.random.default_rng(0)
    p = np.array([0.1, 0.6, 0.3])
    draws = np.array([categorical(rng, p) for _ in range(20_000)])
    np.testing.assert_allclose(np.bincount(draws, minlength=3) / draws.size, p, atol=0.015)


@ARGMAX
def test_uniform_argmax_by_hand(argmax):
    """Ties (1, 2) of (1, 5, 5, 0): the int(u * 2)-th; a unique maximum consumes no draw."""
    rng, twin = np.random.default_rng(1), np.random.default_rng(1)
    values = np.array([1.0, 5.0, 5.0, 0.0])
    for _ in range(20):
        assert argmax(rng, values) == (1, 2)[int(twin.random() * 2)]
    assert argmax(rng, np.array([0.0, 2.0, 1.0])) == 1
    assert rng.random() == twin.random()


def test_uniform_argmax_breaks_ties_uniformly():
    """Ties are split evenly."""
    rng = np.random.default_rng(1)
    values = np.array([1.0, 5.0, 5.0, 0.0])
    picks = np.array([uniform_argmax(rng, values) for _ in range(10_000)])
    assert set(picks.tolist()) == {1, 2}
    assert abs((picks == 1).mean() - 0.5) < 0.02


@pytest.mark.parametrize(
    "bad", [0, np.int64(3), None, True, 1.5, "0", np.random.PCG64(0), np.random.RandomState(0)]
)
def test_check_rng_refuses_what_is_not_a_generator(bad):
    """A seed, None, a bit generator or the legacy RandomState is refused, naming the type."""
    message = f"rng must be a np.random.Generator.*{type(bad).__name__}"
    with pytest.raises(ValueError, match=message):
        check_rng(bad)


def test_check_rng_returns_the_generator():
    """A Generator passes through unchanged; an int is told how to make one from it."""
    rng = np.random.default_rng(0)
    assert check_rng(rng) is rng
    with pytest.raises(ValueError, match=r"default_rng\(7\)"):
        check_rng(7)


def test_spawn_generators_is_capped_at_one_generator_per_run():
    """n up to MAX_RUNS is made; one more is refused at once (10**9 ran out of memory)."""
    assert len(spawn_generators(0, MAX_RUNS)) == MAX_RUNS
    assert spawn_generators(0, 0) == []
    for n in (MAX_RUNS + 1, 10**9):
        with pytest.raises(ValueError, match=rf"^n must lie in 0\.\.{MAX_RUNS} \(one generator"):
            spawn_generators(0, n)
    with pytest.raises(ValueError, match=rf"^n must lie in 0\.\.{MAX_RUNS} \(.*\); got -1$"):
        spawn_generators(0, -1)
    for n in (2.0, None, True):
        with pytest.raises(ValueError, match=rf"^n must be an integer in 0\.\.{MAX_RUNS}; got"):
            spawn_generators(0, n)
