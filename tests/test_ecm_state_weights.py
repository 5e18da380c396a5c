"""Tests of priorlab.ecm.state_weights: weights that vary over the state space (Sec. 6)."""

import numpy as np
import pytest

from priorlab.ecm.base import mixture_distribution
from priorlab.ecm.state_weights import StateMixture, masked_weights
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments.ablations.sweep import STATE_CONDITIONS
from priorlab.experiments.gridworld import kernel

P = np.array([[0.2, 0.3, 0.5], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def test_each_state_mixes_with_its_own_weights_by_hand():
    """State 0 follows the learner and skill 1 equally; state 1 skill 2 alone."""
    table = np.array([[1.0, 1.0, 0.0], [0.0, 0.0, 2.0]])
    ecm = StateMixture(table)
    ecm.observe(0, np.zeros(3), P)
    np.testing.assert_allclose(ecm.distribution(P), [0.6, 0.15, 0.25])
    ecm.observe(1, np.zeros(3), P)
    np.testing.assert_allclose(ecm.distribution(P), [0.0, 0.0, 1.0])
    assert ecm.select(np.random.default_rng(0), P) == 2


def test_masked_weights_by_hand_and_its_doors():
    """A mask keeps a source's weight where it holds; no state may be left without a source."""
    table = masked_weights([1.0, 2.0, 3.0], [None, np.array([True, False]), None])
    np.testing.assert_array_equal(table, [[1.0, 2.0, 3.0], [1.0, 0.0, 3.0]])
    with pytest.raises(ValueError, match="one mask per source"):
        masked_weights([1.0, 1.0], [None])
    with pytest.raises(ValueError, match="1-D arrays over the same states"):
        masked_weights([1.0, 1.0], [None, None])
    with pytest.raises(ValueError, match="1-D arrays over the same states"):
        masked_weights([1.0, 1.0], [np.ones(2, bool), np.ones(3, bool)])
    with pytest.raises(ValueError, match="every state needs a source"):
        masked_weights([0.0, 1.0], [None, np.array([True, False])])


@pytest.mark.parametrize(
    "table, message",
    [
        (np.ones(3), "shape"),
        (np.array([[1.0, -1.0]]), "finite, >= 0"),
        (np.array([[0.0, 0.0]]), "positive sum"),
        (np.array([[np.nan, 1.0]]), "finite, >= 0"),
        ("weights", "table"),
    ],
)
def test_a_bad_table_is_refused(table, message):
    """Wrong shape, negative or all-zero rows, NaN and non-numbers are refused at the door."""
    with pytest.raises(ValueError, match=message):
        StateMixture(table)


def test_a_state_outside_the_table_is_refused():
    """observe checks the state against the table's rows."""
    ecm = StateMixture(np.ones((2, 3)))
    for bad in (2, -1, 1.0, True):
        with pytest.raises(ValueError, match="state must be an integer"):
            ecm.observe(bad, np.zeros(3), P)


def test_the_compiled_choice_is_the_readable_one():
    """The compiled hook and select draw the same actions from the same generator."""
    table = np.random.default_rng(3).uniform(0.1, 2.0, size=(4, 3))
    readable = StateMixture(table, "epsilon_greedy", 0.3)
    params, tab = readable.kernel_arrays(3)
    choose = kernel.compiled(StateMixture.kernel_choose, **kernel.TWINS)
    rng_a, rng_b = np.random.default_rng(9), np.random.default_rng(9)
    for t in range(200):
        s = t % 4
        readable.observe(s, np.zeros(3), P)
        b = choose(rng_b, s, np.zeros(3), P, params, tab, 1, 0.3, np.empty(3))
        assert readable.select(rng_a, P, t) == b
    np.testing.assert_allclose(readable.distribution(P), mixture_distribution(table[3], P))


def test_the_grid_world_runs_it_alike_in_both_forms():
    """The ablations' STATE:OA+GH condition on 10x10: readable and compiled runs bit for bit."""
    (cond,) = STATE_CONDITIONS
    config = gw.GridConfig()
    setup, seeds = ab.prepare_world_cached(ab.paper_worlds(runs=2)[0], config, 0, 0)
    for seed in seeds[:2]:
        fast = ab.run_fast(setup, cond, config, np.random.default_rng(seed), 4_000)
        slow = ab.run_reference(setup, cond, config, np.random.default_rng(seed), 4_000)
        for a, b in zip(fast, slow, strict=True):
            np.testing.assert_array_equal(a, b)
