"""Tests of the adaptive ECM: it yields distributions, and it down-weights wall-hitting advice."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from priorlab.ecm.adaptive import (
    AdaptiveMixture,
    adapt_weights,
    adaptive_weights,
    normalise_by_max,
    source_losses,
)
from priorlab.ecm.rivals import PolicyReuse, ProductMixture, RollIn
from priorlab.jit import compiled

# The rule's functions on both forms: the readable function and its compiled twin.
FORMS = {"ids": ["readable", "compiled"]}
_NORMALISE = compiled(normalise_by_max)
LOSSES = pytest.mark.parametrize("losses", [source_losses, compiled(source_losses)], **FORMS)
NORMALISE = pytest.mark.parametrize("normalise", [normalise_by_max, _NORMALISE], **FORMS)
ADAPT = pytest.mark.parametrize(
    "adapt",
    [adapt_weights, compiled(adapt_weights, normalise_by_max=_NORMALISE)],
    **FORMS,
)
WEIGHTS = pytest.mark.parametrize(
    "weights", [adaptive_weights, compiled(adaptive_weights)], **FORMS
)

FWD, CW, CCW = 0, 1, 2


def _distributions(draw_rows: list[list[float]]) -> np.ndarray:
    p = np.asarray(draw_rows, dtype=float) + 1e-3
    return p / p.sum(axis=1, keepdims=True)


rows = st.lists(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3), min_size=3, max_size=3)
q_rows = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)


@settings(max_examples=60, deadline=None)
@given(rows, q_rows, st.integers(0, 3))
def test_every_new_rule_yields_a_distribution(raw, q, h):
    """Adaptive, product, pi-reuse and roll-in: non-negative, summing to 1, for any sources."""
    p = _distributions(raw)
    adaptive = AdaptiveMixture([1.0, 1.0, 1.0], n_states=2)
    adaptive.observe(1, np.array(q), p)
    reuse = PolicyReuse([1.0, 2.0])
    roll = RollIn([1.0, 1.0], h0=2, anneal_steps=10)
    reuse.begin_episode(0)
    roll.begin_episode(0)
    reuse.h = roll.h = h
    ecms = [adaptive, ProductMixture([1.0, 1.0, 0.5]), reuse, roll]
    for ecm in ecms:
        for dist in (ecm.distribution(p), ecm.weights_at(0) @ p / ecm.weights_at(0).sum()):
            assert np.all(dist >= 0)
            assert dist.sum() == pytest.approx(1.0)


@LOSSES
def test_losses_by_hand(losses):
    """Q = (-1, 0.5, 0.2), mean -0.1: FWD-always has regret 1 (1.5 clipped), worse 0.9."""
    q = np.array([-1.0, 0.5, 0.2])
    p = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.5, 0.5]])
    regret, worse = losses(q, p, 1.0)
    np.testing.assert_allclose(regret, [0.0, 1.0, 0.15])
    np.testing.assert_allclose(worse, [0.0, 0.9, 0.0])
    out = np.full((2, 3), np.nan)
    assert losses(q, p, 2.0, out) is None  # written in place; a loss scale of 2 halves them
    np.testing.assert_allclose(out, [[0.0, 0.75, 0.075], [0.0, 0.45, 0.0]])


@NORMALISE
def test_normalise_by_max_by_hand(normalise):
    """(2, 4, 1) / 4 = (0.5, 1, 0.25), in place."""
    w = np.array([2.0, 4.0, 1.0])
    normalise(w)
    np.testing.assert_array_equal(w, [0.5, 1.0, 0.25])


@ADAPT
def test_adapt_weights_by_hand(adapt):
    """eta = 0.5, eta_quality = 0.25: l = (1, 1 - 0.5 * 0.4) = (1, 0.8); g = (1 - 0.25, 1) / 1."""
    local, quality = np.ones(2), np.ones(2)
    adapt(local, quality, np.array([0.0, 0.4]), np.array([1.0, 0.0]), 0.5, 0.25)
    np.testing.assert_allclose(local, [1.0, 0.8])
    np.testing.assert_allclose(quality, [0.75, 1.0])


@WEIGHTS
def test_adaptive_weights_by_hand(weights):
    """w_j = g_j l_j(s): (0.5, 1) * (1, 0.8) = (0.5, 0.8)."""
    np.testing.assert_allclose(weights(np.array([1.0, 0.8]), np.array([0.5, 1.0])), [0.5, 0.8])
    out = np.empty(2)
    assert weights(np.array([1.0, 0.8]), np.array([0.5, 1.0]), out) is None
    np.testing.assert_allclose(out, [0.5, 0.8])


def test_flat_q_charges_nobody():
    """While Q is flat the prior weights rule (the paper's early exploration)."""
    ecm = AdaptiveMixture([1.0, 2.0], n_states=1)
    ecm.observe(0, np.zeros(3), np.array([[1 / 3] * 3, [1.0, 0.0, 0.0]]))
    np.testing.assert_allclose(ecm.weights_at(0), [0.5, 1.0])


@pytest.mark.parametrize("per_state", [True, False])
def test_a_source_that_always_hits_the_wall_is_down_weighted(per_state):
    """After one strike Q(s, FWD) = -1; a skill that keeps saying FWD loses weight each visit."""
    ecm = AdaptiveMixture([1.0, 1.0, 1.0], eta=0.2, per_state=per_state, n_states=4)
    q_row = np.array([-1.0, 0.0, 0.0])  # FWD strikes the wall, the turns are unexplored
    p_learner = np.array([0.0, 0.5, 0.5])  # greedy on Q
    wall = np.array([1.0, 0.0, 0.0])
    fair = np.array([0.0, 0.5, 0.5])
    before = ecm.weights_at(0)
    for _ in range(5):
        ecm.observe(2, q_row, np.stack([p_learner, wall, fair]))
    after = ecm.weights_at(0)
    assert after[1] < before[1]
    assert after[1] == pytest.approx((0.8 * (1 - 0.3 * 2 / 3)) ** 5)
    assert after[0] == after[2] == 1.0
    assert ecm.distribution(np.stack([p_learner, wall, fair]))[FWD] < 1 / 3


def test_door_checks():
    """Bad learning rates, scales and missing n_states are refused with a message."""
    with pytest.raises(ValueError, match="eta"):
        AdaptiveMixture([1.0, 1.0], eta=1.0, n_states=1)
    with pytest.raises(ValueError, match="eta_quality"):
        AdaptiveMixture([1.0, 1.0], eta_quality=-0.1, n_states=1)
    with pytest.raises(ValueError, match="loss_scale"):
        AdaptiveMixture([1.0, 1.0], loss_scale=0.0, n_states=1)
    with pytest.raises(ValueError, match="n_states"):
        AdaptiveMixture([1.0, 1.0])
    with pytest.raises(ValueError, match="weights"):
        AdaptiveMixture([0.0, 0.0], n_states=1)


def test_reset_forgets():
    """reset() puts every weight back to the prior."""
    ecm = AdaptiveMixture([1.0, 1.0], n_states=1)
    ecm.observe(0, np.array([-1.0, 0.0, 0.0]), np.array([[0, 0.5, 0.5], [1.0, 0, 0]]))
    ecm.reset()
    np.testing.assert_allclose(ecm.weights_at(0), [1.0, 1.0])
