"""Tests of Q-learning with a single-layer perceptron (Sec. 4.1.2), Eq. (1) as semi-gradient."""

import numpy as np
import pytest

from priorlab.jit import compiled
from priorlab.learners.linear_q import (
    LinearQ,
    active_bins,
    fill_active_bins,
    linear_q_update,
    q_values,
    q_values_jit,
    update_jit,
)
from priorlab.learners.tabular import q_learning_target as td_target
from priorlab.learners.tabular import q_learning_update


def test_active_bins_skip_absent_objects():
    """Object j's bin b is input j * 64 + b; an absent object (code 64) has none."""
    assert active_bins([45, 64, 18]).tolist() == [45, 146]
    assert active_bins([0, 63, 0]).tolist() == [0, 127, 128]


FILL = pytest.mark.parametrize("fill", [fill_active_bins, compiled(fill_active_bins)])
Q_VALUES = pytest.mark.parametrize("q_values_form", [q_values, q_values_jit])
UPDATE = pytest.mark.parametrize("update", [linear_q_update, update_jit])


@FILL
def test_fill_active_bins_by_hand_in_both_forms(fill):
    """Codes (45, 64, 18): bins 45 and 2 * 64 + 18 = 146; the absent object adds none."""
    out = np.full(3, -1, dtype=np.int64)
    assert fill(np.array([45, 64, 18]), out, 64) == 2
    assert out[:2].tolist() == [45, 146]


@Q_VALUES
def test_q_values_by_hand_in_both_forms(q_values_form):
    """Q(s, .) = columns 1 and 3 summed: (2 + 4, 0.5 + 2) = (6, 2.5)."""
    w = np.array([[1.0, 2.0, 3.0, 4.0], [-1.0, 0.5, 0.0, 2.0]])
    out = np.full(2, np.nan)
    q_values_form(w, np.array([1, 3, 0]), 2, out)
    assert out.tolist() == [6.0, 2.5]


@UPDATE
def test_linear_q_update_by_hand_in_both_forms(update):
    """Q(s={0}, 0) = 0.2, max Q(s'={1, 2}, .) = 1: delta = 0.9 - 0.2 = 0.7, w[0, 0] += 0.35."""
    w = np.array([[0.2, 0.0, 1.0], [0.0, 0.4, 0.0]])
    scratch = np.zeros(2)
    delta = update(w, np.array([0]), 1, 0, 0.0, np.array([1, 2]), 2, False, 0.5, 0.9, scratch)
    assert delta == pytest.approx(0.7)
    np.testing.assert_allclose(w, [[0.55, 0.0, 1.0], [0.0, 0.4, 0.0]])
    delta = update(w, np.array([1]), 1, 1, 1.0, np.array([0]), 1, True, 0.5, 0.9, scratch)
    assert delta == pytest.approx(0.6)  # terminal: target r = 1, Q(s={1}, 1) = 0.4


def test_q_values_sum_the_active_columns():
    """Q(s, a) = w_a . x(s): with x one-hot, the sum of the active bins' weights."""
    q = LinearQ(n_features=4, n_actions=2)
    q.w = np.array([[1.0, 2.0, 3.0, 4.0], [-1.0, 0.5, 0.0, 2.0]])
    assert q.q_values(np.array([1, 3])).tolist() == [6.0, 2.5]
    assert q.q_values(np.array([], dtype=np.int64)).tolist() == [0.0, 0.0]


def test_terminal_update_by_hand():
    """Zero weights, r = 1, terminal: delta = 1, each active weight of action a gets alpha."""
    q = LinearQ(n_features=6, n_actions=3, alpha=0.1, gamma=0.9)
    delta = q.update(np.array([0, 4]), 2, 1.0, np.array([1, 5]), terminal=True)
    assert delta == 1.0
    expected = np.zeros((3, 6))
    expected[2, [0, 4]] = 0.1
    assert np.array_equal(q.w, expected)


def test_bootstrapped_update_by_hand():
    """Non-terminal: target r + gamma max_a' Q(s', a'), computed before the update."""
    q = LinearQ(n_features=3, n_actions=2, alpha=0.5, gamma=0.9)
    q.w = np.array([[0.2, 0.0, 1.0], [0.0, 0.4, 0.0]])
    # Q(s={0}, 0) = 0.2; Q(s'={1, 2}, .) = [1.0, 0.4]; target = 0 + 0.9 * 1.0; delta = 0.7
    delta = q.update(np.array([0]), 0, 0.0, np.array([1, 2]), terminal=False)
    assert delta == pytest.approx(0.7)
    assert q.w[0, 0] == pytest.approx(0.2 + 0.5 * 0.7)


def test_one_hot_over_states_is_tabular_eq_1():
    """With one active input per state, the update is tabular Q-learning, Eq. (1)."""
    rng = np.random.default_rng(0)
    n_s, n_a = 5, 3
    lin = LinearQ(n_features=n_s, n_actions=n_a, alpha=0.3, gamma=0.8)
    table = np.zeros((n_s, n_a))
    for _ in range(200):
        s, a, s2 = rng.integers(n_s), rng.integers(n_a), rng.integers(n_s)
        r, term = float(rng.normal()), bool(rng.random() < 0.2)
        lin.update(np.array([s]), a, r, np.array([s2]), term)
        q_learning_update(table, s, a, r, s2, term, 0.3, 0.8)
    np.testing.assert_allclose(lin.w.T, table, rtol=0, atol=1e-12)


def test_fast_form_equals_reference_bit_for_bit():
    """q_values_jit and update_jit give exactly the reference's numbers."""
    rng = np.random.default_rng(1)
    ref = LinearQ(n_features=192, n_actions=8, alpha=0.2, gamma=0.95)
    w = ref.w.copy()
    q = np.zeros(8)
    scratch = np.zeros(8)
    for _ in range(500):
        act = np.sort(rng.choice(192, size=3, replace=False))
        nxt = np.sort(rng.choice(192, size=2, replace=False))
        a, r, term = int(rng.integers(8)), float(rng.choice([-1.0, 0.0, 1.0])), rng.random() < 0.1
        d_ref = ref.update(act, a, r, nxt, term)
        d_fast = update_jit(w, act, 3, a, r, nxt, 2, term, 0.2, 0.95, scratch)
        assert d_ref == d_fast
        q_values_jit(w, act, 3, q)
        assert np.array_equal(q, ref.q_values(act))
    assert np.array_equal(w, ref.w)


def test_td_target():
    """The target is r on a terminal transition, else r + gamma max Q(s')."""
    assert td_target(1.0, 5.0, True, 0.9) == 1.0
    assert td_target(1.0, 5.0, False, 0.9) == pytest.approx(5.5)


def test_distribution_and_act():
    """p_0 is epsilon-greedy with ties shared; act samples it."""
    q = LinearQ(n_features=2, n_actions=4)
    q.w[1, 0] = 1.0
    p = q.distribution(np.array([0]), epsilon=0.2)
    np.testing.assert_allclose(p, [0.05, 0.85, 0.05, 0.05])
    assert q.act(np.random.default_rng(0), np.array([0]), epsilon=0.0) == 1


@pytest.mark.parametrize(
    "kw",
    [
        {"n_features": 0, "n_actions": 2},
        {"n_features": 2, "n_actions": 2, "alpha": 0.0},
        {"n_features": 2, "n_actions": 2, "gamma": 1.5},
        {"n_features": 2, "n_actions": 2, "w0": float("nan")},
    ],
)
def test_bad_parameters(kw):
    """Bad sizes or step sizes raise ValueError."""
    with pytest.raises(ValueError):
        LinearQ(**kw)


def test_bad_inputs():
    """Out-of-range inputs or actions raise ValueError."""
    q = LinearQ(n_features=3, n_actions=2)
    with pytest.raises(ValueError, match="input indices"):
        q.q_values(np.array([3]))
    with pytest.raises(ValueError, match="action"):
        q.update(np.array([0]), 2, 0.0, np.array([1]), False)
