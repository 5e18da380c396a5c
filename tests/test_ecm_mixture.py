"""The mixture ECM of Sec. 4.2.1: a mixture of distributions is a distribution (property test)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from priorlab.ecm import Mixture
from priorlab.ecm.mixture import check_weights

N_ACTIONS = 3


@st.composite
def sources_and_weights(draw):
    """Random source distributions p[j, a] and non-negative weights, not all zero."""
    n = draw(st.integers(1, 5))
    raw = draw(arrays(float, (n, N_ACTIONS), elements=st.floats(0.0, 10.0)))
    raw[:, 0] += 1e-3  # every row has mass
    p = raw / raw.sum(axis=1, keepdims=True)
    w = draw(arrays(float, (n,), elements=st.floats(0.0, 100.0)))
    w[draw(st.integers(0, n - 1))] += 0.5
    return p, w


@settings(max_examples=200, deadline=None)
@given(sources_and_weights())
def test_mixture_is_a_distribution(data):
    """p_ECM = w^T p / sum w is non-negative and sums to 1, for any sources and weights."""
    p, w = data
    p_ecm = Mixture(w).distribution(p)
    assert p_ecm.shape == (N_ACTIONS,)
    assert np.all(p_ecm >= 0)
    assert p_ecm.sum() == pytest.approx(1.0, abs=1e-12)


@settings(max_examples=100, deadline=None)
@given(sources_and_weights(), st.integers(0, 2**32 - 1))
def test_both_rules_select_a_valid_action(data, seed):
    """Sampling and epsilon-greedy on p_ECM both return an action index."""
    p, w = data
    for rule in ("sample", "epsilon_greedy"):
        a = Mixture(w, rule=rule, epsilon=0.3).select(np.random.default_rng(seed), p)
        assert 0 <= a < N_ACTIONS


def test_hand_computed_mixture():
    """Weights (1, 1, 2) on three sources: the weighted average, by hand."""
    p = np.array([[1 / 3, 1 / 3, 1 / 3], [1.0, 0.0, 0.0], [0.2, 0.3, 0.5]])
    np.testing.assert_allclose(
        Mixture([1.0, 1.0, 2.0]).distribution(p),
        [(1 / 3 + 1 + 0.4) / 4, (1 / 3 + 0.6) / 4, (1 / 3 + 1.0) / 4],
    )


@pytest.mark.parametrize("weights", [[-1.0, 1.0], [0.0, 0.0], [], [np.nan, 1.0]])
def test_bad_weights_are_refused(weights):
    """Negative, all-zero, empty or non-finite weights raise ValueError."""
    with pytest.raises(ValueError, match="weights"):
        check_weights(weights)


def test_wrong_number_of_weights_is_refused():
    """A weight per source: the wrong length is refused."""
    with pytest.raises(ValueError):
        Mixture([1.0, 1.0], n_sources=3)
