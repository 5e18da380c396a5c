"""Tests of the multiplexing ECM (Sec. 3.2, 4.1): switching schedule, many sources, interface."""

import numpy as np
import pytest

from priorlab.ecm import ECM, Mixture, Multiplexor
from priorlab.ecm.multiplexor import active_source
from priorlab.jit import compiled

ACTIVE = pytest.mark.parametrize(
    "active", [active_source, compiled(active_source)], ids=["readable", "compiled"]
)


@ACTIVE
def test_switching_rule_by_hand(active):
    """Periods (2, 3) from source 1: 1, 1, 1, 0, 0, ...; (1, 2, 3) from 2: 2, 2, 2, 0, 1, 1."""
    two = np.array([2, 3], dtype=np.int64)
    assert [active(t, two, 1) for t in range(7)] == [1, 1, 1, 0, 0, 1, 1]
    three = np.array([1, 2, 3], dtype=np.int64)
    assert [active(t, three, 2) for t in range(7)] == [2, 2, 2, 0, 1, 1, 2]


def test_two_sources_prior_first():
    """Periods (2, 3): the prior (1) acts 3 steps, then the learner (0) 2 steps, and again."""
    mux = Multiplexor(periods=(2, 3))
    assert [mux.active(t) for t in range(10)] == [1, 1, 1, 0, 0, 1, 1, 1, 0, 0]
    assert mux.cycle == 5 and mux.n_sources == 2


def test_int_period_means_two_sources_alternating():
    """An int period is the paper's case: learner and prior, that many steps each."""
    mux = Multiplexor(periods=4)
    assert [mux.active(t) for t in range(12)] == [1] * 4 + [0] * 4 + [1] * 4


def test_three_sources_cycle_from_start():
    """Three sources with periods (1, 2, 3), starting at the learner: 0, 1, 1, 2, 2, 2, 0, ..."""
    mux = Multiplexor(periods=[1, 2, 3], start=0)
    assert [mux.active(t) for t in range(8)] == [0, 1, 1, 2, 2, 2, 0, 1]
    mux = Multiplexor(periods=[1, 2, 3], start=2)
    assert [mux.active(t) for t in range(7)] == [2, 2, 2, 0, 1, 1, 2]


def test_single_source_is_the_learner_alone():
    """One source: the learner is always in control (tabula rasa)."""
    mux = Multiplexor(periods=[7])
    assert {mux.active(t) for t in range(30)} == {0}


def test_active_source_function_matches_method():
    """The plain function used by the compiled kernel is the method's rule."""
    mux = Multiplexor(periods=[3, 1, 2], start=1)
    assert [active_source(t, mux.periods, 1) for t in range(20)] == [
        mux.active(t) for t in range(20)
    ]


def test_shares_the_ecm_interface_with_mixture():
    """A multiplexor is an ECM whose weights are one-hot; a Mixture with that schedule agrees."""
    mux = Multiplexor(periods=(2, 1, 1))
    assert isinstance(mux, ECM)
    mix = Mixture(mux.weights_at, n_sources=3)
    p = np.array([[0.5, 0.5, 0.0], [0.0, 1.0, 0.0], [0.1, 0.2, 0.7]])
    for t in range(8):
        w = mux.weights_at(t)
        assert w.sum() == 1.0 and w[mux.active(t)] == 1.0
        assert np.array_equal(mux.distribution(p, t), p[mux.active(t)])
        assert np.array_equal(mux.distribution(p, t), mix.distribution(p, t))


def test_select_samples_the_active_source_with_one_draw():
    """select draws once from the active source's distribution."""
    mux = Multiplexor(periods=(1, 1))
    p = np.array([[1.0, 0.0], [0.0, 1.0]])
    rng = np.random.default_rng(0)
    assert [mux.select(rng, p, t) for t in range(4)] == [1, 0, 1, 0]
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    mux.select(a, p, 0)
    b.random()
    assert a.random() == b.random()


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"periods": 0}, ">= 1"),
        ({"periods": []}, "at least one"),
        ({"periods": [3, -1]}, ">= 1"),
        ({"periods": [1.5, 2]}, "sequence of ints"),
        ({"periods": "ab"}, "sequence of ints"),
        ({"periods": (2, 2), "start": 2}, "source index"),
        ({"periods": (2, 2), "start": True}, "source index"),
        ({"periods": [4], "start": 1}, "source index"),
    ],
)
def test_bad_arguments(kw, match):
    """Bad periods or start raise ValueError naming the problem."""
    with pytest.raises(ValueError, match=match):
        Multiplexor(**kw)


def test_bad_calls():
    """A negative step or source distributions of the wrong shape raise ValueError."""
    mux = Multiplexor(periods=3)
    with pytest.raises(ValueError, match=">= 0"):
        mux.active(-1)
    with pytest.raises(ValueError, match="shape"):
        mux.distribution(np.ones((3, 2)) / 2, 0)
