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


@pytest.mark.parametrize(
    ("weights", "message"),
    [
        ([1e308, 1e308], "sum overflows"),
        ([1.7e308, 1.7e308, 1.0], "sum overflows"),
        ([5e-324, 5e-324], "below the smallest normal float"),
        ([1e-310, 0.0], "below the smallest normal float"),
    ],
)
def test_weights_whose_sum_overflows_or_underflows_are_refused(weights, message):
    """Such weights gave p_ECM = 0 everywhere (and select always 0); the message says rescale."""
    with pytest.raises(ValueError, match=message) as info:
        Mixture(weights)
    assert "only on the ratios" in str(info.value) and "rescale" in str(info.value)


@pytest.mark.parametrize(
    "weights",
    [
        [1e308, 0.0],
        [8.9e307, 8.9e307],
        [1e-300, 1e-300],
        [2.3e-308, 0.0],
        [1.0, 5e-324],
        [5e-324, 1.5, 1.0],
        [1e300, 1e-300],
    ],
)
def test_weights_at_the_edges_of_the_float_range_still_mix(weights):
    """A finite normal sum passes, and p_ECM is then the ratios' mixture, a distribution."""
    w = np.array(weights)
    p = np.eye(w.size)
    np.testing.assert_allclose(Mixture(weights).distribution(p), w / w.sum())


def test_rescaled_weights_give_the_same_p_ecm():
    """p_ECM depends only on the ratios: (1, 3) and (1e-300, 3e-300) mix alike."""
    p = np.array([[0.2, 0.8], [0.6, 0.4]])
    np.testing.assert_allclose(
        Mixture([1e-300, 3e-300]).distribution(p), Mixture([1.0, 3.0]).distribution(p)
    )


@pytest.mark.parametrize(
    "weights",
    [[1.0, 0.0, 2.0], (1, 1), np.array([3, 0, 1]), [np.float32(0.5), np.int64(2)], [0.0, 7.5]],
)
def test_ordinary_weights_are_kept_exactly(weights):
    """Ordinary weights (zeros for some sources, ints, numpy scalars) pass, unchanged."""
    np.testing.assert_array_equal(check_weights(weights), np.asarray(weights, dtype=float))


@pytest.mark.parametrize(
    "weights", [[True, False], ["1", "2"], "12", [None, 1.0], [[1.0], [1.0, 2.0]], [10**400, 1.0]]
)
def test_weights_that_are_not_real_numbers_are_refused(weights):
    """Bools, strings, None, ragged lists and ints too large for a float: ValueError."""
    with pytest.raises(ValueError, match="weights must be an array of real numbers"):
        Mixture(weights)


def test_a_schedule_is_checked_on_every_call():
    """A schedule's weights pass through check_weights at each step, the overflow included."""
    mix = Mixture(lambda t: [1.0, 1.0] if t < 2 else [1e308, 1e308], n_sources=2)
    p = np.array([[1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(mix.distribution(p, 1), [0.5, 0.5])
    with pytest.raises(ValueError, match="sum overflows"):
        mix.distribution(p, 2)
    with pytest.raises(ValueError, match="sum overflows"):
        Mixture(lambda t: [1e308, 1e308], n_sources=2)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"epsilon": None}, "epsilon must be a real number"),
        ({"epsilon": "0.1"}, "epsilon must be a real number"),
        ({"epsilon": True}, "epsilon must be a real number"),
        ({"epsilon": 1 + 1e-12}, r"epsilon must lie in \[0, 1\]"),
        ({"epsilon": float("nan")}, "epsilon must be a finite"),
        ({"rule": None}, "rule must be one of"),
        ({"n_sources": "2"}, "n_sources must be an integer"),
        ({"n_sources": 2.0}, "n_sources must be an integer"),
    ],
)
def test_bad_mixture_arguments_name_the_parameter(kwargs, message):
    """None, strings and bools for numbers are ValueErrors naming them (no TypeError)."""
    with pytest.raises(ValueError, match=message):
        Mixture([1.0, 1.0], **kwargs)


@pytest.mark.parametrize("epsilon", [0, 0.0, 1, 1.0, np.float64(0.25)])
def test_epsilon_at_the_ends_passes(epsilon):
    """epsilon exactly 0 or 1, int or numpy float, is allowed and stored as a float."""
    mix = Mixture([1.0], rule="epsilon_greedy", epsilon=epsilon)
    assert mix.epsilon == float(epsilon) and type(mix.epsilon) is float


@pytest.mark.parametrize("t", [-1, 1.0, True, None, 2**62])
def test_bad_learning_steps_are_refused(t):
    """weights_at and select refuse a step that is not an integer in [0, 2**62)."""
    mix = Mixture([1.0, 1.0])
    with pytest.raises(ValueError, match="learning step t"):
        mix.weights_at(t)
    with pytest.raises(ValueError, match="learning step t"):
        mix.select(np.random.default_rng(0), np.eye(2), t)


@pytest.mark.parametrize("rng", [0, None, np.random.PCG64(0)])
def test_select_needs_a_generator(rng):
    """Mixture.select refuses anything but a np.random.Generator."""
    with pytest.raises(ValueError, match="rng must be a np.random.Generator"):
        Mixture([1.0, 1.0]).select(rng, np.eye(2))
    with pytest.raises(ValueError, match="rng must be a np.random.Generator"):
        Mixture([1.0, 1.0], rule="epsilon_greedy").select(rng, np.eye(2))


def test_select_by_rule_names_an_unknown_rule():
    """An unknown rule name is refused with the list of rules."""
    with pytest.raises(ValueError, match="rule must be one of"):
        select_by_rule(np.random.default_rng(0), np.array([0.5, 0.5]), "softmax", 0.1)


@pytest.mark.parametrize("weights", [[True, 1], [1, False], [np.True_, 1.0], (1.0, True)])
def test_a_bool_among_numbers_is_refused_like_all_bools(weights):
    """P19: ``Mixture([True, 1])`` is refused as ``[True, False]`` is, not read as [1, 1]."""
    with pytest.raises(ValueError, match="weights must be an array of real numbers"):
        Mixture(weights)
    with pytest.raises(ValueError, match="weights must be an array of real numbers"):
        Mixture([True, False])


def test_integer_and_numpy_weights_are_still_accepted():
    """P19 near misses: plain and numpy integers, floats and arrays pass, exactly."""
    np.testing.assert_array_equal(Mixture([1, 1]).weights, [1.0, 1.0])
    np.testing.assert_array_equal(Mixture([np.int64(1), 0.5]).weights, [1.0, 0.5])
    np.testing.assert_array_equal(Mixture(np.array([2, 1])).weights, [2.0, 1.0])
