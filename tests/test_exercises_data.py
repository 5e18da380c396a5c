"""Tests of priorlab.exercises.data: answers as data, and data a hostile kernel might send."""

import json
import math

import numpy as np
import pytest

from priorlab.exercises.data import (
    MAX_ANSWER_BYTES,
    MAX_DEPTH,
    MAX_NODES,
    Opaque,
    Probe,
    Tabulated,
    TooSlow,
    dumps,
    from_data,
    loads,
)
from priorlab.exercises.sending import to_data
from priorlab.experiments.tag.sweep import Increment


def _round_trip(value, probe=None):
    return from_data(loads(dumps(to_data(value, probe))))


@pytest.mark.parametrize(
    "value",
    [
        None, True, 0, -3, 2**70, 1.5, "text", [1, 2.5, None], (1, 2), {"a": 1, 2: [3]},
        {0.1: "FWD", 0.5: "CW"}, {1, 2}, frozenset({3}), np.int64(4), np.float32(0.25),
        np.bool_(True), np.array([[1, 2], [3, 4]]), np.array([0.5, np.nan]), [float("inf")],
    ],
    ids=repr,
)  # fmt: skip
def test_values_travel_as_they_were(value):
    """Types and values survive the trip, NumPy's included."""
    back = _round_trip(value)
    assert type(back) is type(value)
    if isinstance(value, np.ndarray):
        assert back.dtype == value.dtype and back.shape == value.shape
        np.testing.assert_array_equal(back, value)
    elif isinstance(value, list) and value and isinstance(value[0], float):
        assert math.isinf(back[0])
    else:
        assert back == value
        if isinstance(value, np.generic):
            assert back.dtype == value.dtype


def test_an_allowed_dataclass_is_rebuilt_through_its_door():
    """notebook 03's Increment comes back as one; bad fields are refused by its constructor."""
    inc = Increment(n_runners=1, defender=False, games=100)
    assert _round_trip(inc) == inc
    bad = to_data(inc)
    bad["fields"]["games"] = -5
    assert isinstance(from_data(bad), Opaque)


def test_other_objects_become_opaque_with_their_type():
    """A class, a set of objects, a function where none is asked: names only, nothing runs."""

    class Thing:
        def __repr__(self):
            return "<thing>"

    back = _round_trip(Thing())
    assert isinstance(back, Opaque) and back.type_name.endswith("Thing") and repr(back) == "<thing>"
    assert isinstance(_round_trip(len), Opaque)
    assert isinstance(_round_trip(np.array(["a", "b"])), Opaque)  # strings: not a number array


def test_a_function_is_asked_its_probe_and_answers_from_the_table():
    """Answers, errors and a too-slow call travel; an input not asked is a KeyError."""

    def f(x):
        if x == 2:
            raise ValueError("two")
        return x * 10

    tab = _round_trip(f, Probe((0, 1, 2, 3)))
    assert isinstance(tab, Tabulated) and tab.name == "f"
    assert [tab(0), tab(1), tab(3)] == [0, 10, 30]
    with pytest.raises(Exception, match="two") as info:
        tab(2)
    assert type(info.value).__name__ == "ValueError"
    with pytest.raises(KeyError):
        tab(99)

    def slow(x):
        while True:
            pass

    tab = _round_trip(slow, Probe((0, 1), seconds_per_call=0.2, seconds_in_all=1))
    with pytest.raises(TooSlow):
        tab(0)
    assert 1 not in tab.answers  # asking stops at the first call that is too slow


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"$": "nope"}, "unknown tag"),
        ({"no": "tag"}, "unknown tag"),
        (float("nan"), "bare nan"),
        ({"$": "ndarray", "dtype": "<f8", "shape": [3], "v": [1, 2]}, "do not fill"),
        ({"$": "ndarray", "dtype": "|O", "shape": [1], "v": [1]}, "not boolean"),
        ({"$": "ndarray", "dtype": "<f8", "shape": [-1], "v": []}, "impossible shape"),
        ({"$": "dict", "v": [[[1, 2], 3]]}, "cannot be a key"),
        ({"$": "dict", "v": [[1]]}, "not a pair"),
        ({"$": "int", "v": "9" * 500}, "400 digits"),
        ({"$": "function", "name": "f", "inputs": [1], "outputs": [1, 2]}, "more answers"),
        ({"$": "tuple", "v": "not a list"}, "missing or not a list"),
    ],
)
def test_hostile_data_is_refused_with_a_reason(data, message):
    """Data no kernel of ours makes: a ValueError that says what, never a crash."""
    with pytest.raises(ValueError, match=message):
        from_data(data)


def test_caps_on_size_and_depth():
    """Too deep, too many values, too many bytes: refused or sent as too large, never unbounded."""
    deep: list = []
    for _ in range(MAX_DEPTH + 5):
        deep = [deep]
    sent = to_data(deep)
    assert "toolarge" in json.dumps(sent)
    nested = "[" * 100_000 + "]" * 100_000
    with pytest.raises(ValueError, match="nested|readable"):
        from_data(loads(nested))
    big = to_data(list(range(MAX_NODES + 10)))
    assert "toolarge" in json.dumps(big)
    with pytest.raises(ValueError, match="over"):
        loads(" " * (MAX_ANSWER_BYTES + 1))
    many = {"$": "tuple", "v": [0] * (MAX_NODES + 1)}
    with pytest.raises(ValueError, match="more than"):
        from_data(many)
