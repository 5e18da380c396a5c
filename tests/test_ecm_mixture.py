"""The mixture ECM of Sec. 4.2.1: both selection rules on both forms; p_ECM is a distribution."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from priorlab.ecm import Mixture
from priorlab.ecm.mixture import (
    RULE_EPSILON_GREEDY,
    RULE_SAMPLE,
    check_rule,
    check_weights,
    select_action,
    select_by_rule,
    selection_probabilities,
)
from priorlab.jit import compiled
from priorlab.sampling import categorical, index_from_uniform, uniform_argmax

N_ACTIONS = 3

# Both selection rules on both forms: the readable function and its compiled twin.
_CATEGORICAL = compiled(categorical, index_from_uniform=compiled(index_from_uniform))
_SELECT = compiled(select_action, categorical=_CATEGORICAL, uniform_argmax=compiled(uniform_argmax))
SELECT = pytest.mark.parametrize("select", [select_action, _SELECT], ids=["readable", "compiled"])


@SELECT
def test_sample_rule_by_hand(select):
    """Sampling is one categorical draw from p (by hand in test_sampling.py); epsilon is unused."""
    p = np.array([0.2, 0.5, 0.3])
    rng, twin = np.random.default_rng(5), np.random.default_rng(5)
    assert [select(rng, p, RULE_SAMPLE, 0.3) for _ in range(20)] == [
        categorical(twin, p) for _ in range(20)
    ]
    assert select(np.random.default_rng(0), np.array([0.0, 1.0, 0.0]), RULE_SAMPLE, 1.0) == 1


@SELECT
def test_epsilon_greedy_rule_by_hand(select):
    """Uniform w.p. epsilon (draws u < eps, then v: int(3 v)), else the argmax (ties by a draw)."""
    p, tied = np.array([0.2, 0.5, 0.3]), np.array([0.4, 0.4, 0.2])
    rng, twin = np.random.default_rng(6), np.random.default_rng(6)
    for _ in range(20):
        twin.random()  # u < eps = 1 always
        assert select(rng, p, RULE_EPSILON_GREEDY, 1.0) == int(3 * twin.random())
        twin.random()  # u >= eps = 0 always; then a unique greedy action: no draw
        assert select(rng, p, RULE_EPSILON_GREEDY, 0.0) == 1
        twin.random()
        assert select(rng, tied, RULE_EPSILON_GREEDY, 0.0) == int(2 * twin.random())
    assert rng.random() == twin.random()


def test_select_by_rule_names_the_codes():
    """select_by_rule(rng, p, name, eps) is select_action with the name's code."""
    p = np.array([0.2, 0.5, 0.3])
    for code, rule in enumerate(("sample", "epsilon_greedy")):
        a, b = np.random.default_rng(9), np.random.default_rng(9)
        picks = [select_by_rule(a, p, rule, 0.5) for _ in range(50)]
        assert picks == [select_action(b, p, code, 0.5) for _ in range(50)]
    with pytest.raises(ValueError):
        select_by_rule(np.random.default_rng(0), p, "softmax", 0.1)


def test_selection_probabilities_by_hand():
    """Sampling: p; epsilon-greedy, eps = 0.3, N = 3: eps / N, greedy (N - eps (N - 1)) / N = 0.8.

    Tied greedy actions share the greedy part.
    """
    p = np.array([0.2, 0.5, 0.3])
    np.testing.assert_array_equal(selection_probabilities(p, "sample", 0.3), p)
    np.testing.assert_allclose(selection_probabilities(p, "epsilon_greedy", 0.3), [0.1, 0.8, 0.1])
    tied = selection_probabilities(np.array([0.4, 0.4, 0.2]), "epsilon_greedy", 0.3)
    np.testing.assert_allclose(tied, [0.45, 0.45, 0.1])


def test_check_rule():
    """A known rule and an epsilon in [0, 1] pass; anything else is refused with a message."""
    assert check_rule("sample", 1) == 1.0
    with pytest.raises(ValueError, match="rule must be one of"):
        check_rule("greedy", 0.1)
    with pytest.raises(ValueError, match="epsilon"):
        check_rule("epsilon_greedy", -0.1)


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
