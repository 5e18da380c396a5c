"""Tests of the multiplexing ECM (Sec. 3.2, 4.1): switching schedule, many sources, interface."""

import numpy as np
import pytest

from priorlab.ecm import ECM, Mixture, Multiplexor
from priorlab.ecm.base import MAX_STEP
from priorlab.ecm.multiplexor import MAX_CYCLE, active_source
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


def test_huge_periods_are_refused_before_they_overflow():
    """Periods (2**62, 2**62) made cycle negative; now the constructor refuses them."""
    with pytest.raises(ValueError, match="below MAX_CYCLE"):
        Multiplexor([2**62, 2**62])
    with pytest.raises(ValueError, match="below MAX_CYCLE"):
        Multiplexor(2**61)  # two sources of 2**61 each: the sum is 2**62
    with pytest.raises(ValueError, match="below MAX_CYCLE"):
        Multiplexor([2**62 - 1, 1])
    with pytest.raises(ValueError, match="sequence of ints"):
        Multiplexor([10**400, 1.0e400])


@ACTIVE
def test_the_largest_allowed_cycle_works(active):
    """A cycle of 2**62 - 1 steps passes; the last allowed step 2**62 - 1 is the learner's."""
    assert MAX_CYCLE == MAX_STEP == 2**62
    mux = Multiplexor([2**62 - 2, 1])
    assert mux.cycle == 2**62 - 1 and mux.cycle > 0
    assert mux.active(0) == 1
    assert mux.active(1) == 0
    assert mux.active(2**62 - 2) == 0
    assert mux.active(2**62 - 1) == 1  # one full cycle later
    assert active(2**62 - 1, mux.periods, 1) == 1
    assert Multiplexor([2**62 - 1]).active(2**62 - 1) == 0


@pytest.mark.parametrize(
    ("t", "message"),
    [
        (2**70, "below MAX_STEP"),
        (2**62, "below MAX_STEP"),
        (-1, ">= 0"),
        (1.0, "non-negative integer"),
        (True, "non-negative integer"),
        (None, "non-negative integer"),
        ("3", "non-negative integer"),
    ],
)
def test_bad_steps_are_value_errors(t, message):
    """active(2**70) raised OverflowError; a float step was truncated; now ValueError."""
    mux = Multiplexor(periods=(2, 3))
    with pytest.raises(ValueError, match=message):
        mux.active(t)
    with pytest.raises(ValueError, match=message):
        mux.weights_at(t)
    with pytest.raises(ValueError, match=message):
        mux.select(np.random.default_rng(0), np.eye(2), t)


def test_numpy_integers_are_steps_periods_and_starts():
    """np.int64 steps, periods and start are accepted; integer-valued float periods too."""
    mux = Multiplexor(np.array([2, 3]), start=np.int64(1))
    assert [mux.active(np.int64(t)) for t in range(6)] == [1, 1, 1, 0, 0, 1]
    assert Multiplexor(np.int64(4)).periods.tolist() == [4, 4]
    assert Multiplexor([2.0, 3.0]).periods.tolist() == [2, 3]


@pytest.mark.parametrize(
    "kw",
    [
        {"periods": ["2", "3"]},
        {"periods": [True, True]},
        {"periods": None},
        {"periods": [2, None]},
        {"periods": [2, float("nan")]},
        {"periods": (2, 2), "start": 1.0},
        {"periods": (2, 2), "start": "1"},
        {"periods": (2, 2), "start": -1},
    ],
)
def test_non_integers_are_refused(kw):
    """Strings, bools, None and NaN as periods, and a non-index start: ValueError."""
    with pytest.raises(ValueError, match="periods must be|start must be"):
        Multiplexor(**kw)


@pytest.mark.parametrize("rng", [0, None, np.random.PCG64(0)])
def test_select_needs_a_generator(rng):
    """select refuses anything but a np.random.Generator."""
    with pytest.raises(ValueError, match="rng must be a np.random.Generator"):
        Multiplexor(periods=2).select(rng, np.eye(2), 0)
