"""The shared answer parsers of the notebook checkers, on small hand-made answers."""

from fractions import Fraction

import numpy as np
import pytest

from priorlab.exercises.answers import (
    article,
    choice,
    describe,
    finite_number,
    finite_numbers,
    is_real,
    items,
    never_raises,
    not_yet,
    say,
    verdict,
    whole_number,
)


def test_article():
    """An article that fits the type's name (an ndarray too)."""
    assert article([]) == "a list"
    assert article(...) == "an ellipsis"
    assert article(np.zeros(2)) == "an ndarray"
    assert article(object()) == "an object"


@pytest.mark.parametrize(
    ("answer", "value"),
    [(0.5, 0.5), (3, 3.0), (np.float32(0.25), 0.25), (np.int64(2), 2.0), (Fraction(1, 4), 0.25)],
)
def test_finite_number_reads_real_numbers(answer, value):
    """Python and NumPy reals and fractions read as floats."""
    assert finite_number(answer) == (value, "")


def test_finite_number_reads_a_0d_array():
    """A 0-d array is its one value."""
    assert finite_number(np.array(0.5)) == (0.5, "")


@pytest.mark.parametrize(
    ("answer", "why"),
    [
        (None, "replace None with your answer"),
        (True, "give a number, not True"),
        (np.bool_(False), "give a number, not False"),
        ("0.5", "give a number, not the string '0.5'"),
        (np.array([0.5]), "give one number, not an array of shape (1,)"),
        (float("nan"), "give a finite number, not nan"),
        (-np.inf, "give a finite number, not -inf"),
        (1 + 0j, "give a number, not a complex"),
        (object(), "give a number, not an object"),
        (np.array(True), "give a number, not a bool"),
    ],
)
def test_finite_number_refuses_and_says_why(answer, why):
    """None, bools, strings, arrays, NaN, inf, complex, objects: refused with a hint."""
    assert finite_number(answer) == (None, why)


def test_finite_numbers_reads_lists_tuples_and_1d_arrays():
    """A list, a tuple and a 1-D array of numbers read alike."""
    for answer in ([1, 0.5], (1, 0.5), np.array([1.0, 0.5])):
        values, why = finite_numbers(answer, 2, "a pair")
        assert why == ""
        np.testing.assert_array_equal(values, [1.0, 0.5])


@pytest.mark.parametrize(
    ("answer", "why"),
    [
        (None, "replace None with a pair"),
        ("ab", "give a pair, not a str"),
        (np.zeros((2, 1)), "give a pair (shape (2,)), not an array of shape (2, 1)"),
        (np.array(0.5), "give a pair (shape (2,)), not an array of shape ()"),
        ([1.0], "give a pair: 2 numbers, not 1"),
        ([1.0, None], "replace None with your answer (in a pair)"),
        ([1.0, True], "give a number, not True (in a pair)"),
        ([np.nan, 1.0], "give a finite number, not nan (in a pair)"),
        ([1.0, 1j], "give a number, not a complex (in a pair)"),
    ],
)
def test_finite_numbers_refuses_and_says_why(answer, why):
    """Wrong containers, shapes, lengths and entries are refused with a hint."""
    assert finite_numbers(answer, 2, "a pair") == (None, why)


def test_items_keeps_entries_and_counts_them():
    """Entries are kept as given; a wrong count or container is named."""
    assert items((True, "x"), 2, "a pair") == ([True, "x"], "")
    assert items([1, 2, 3], 2, "a pair") == (None, "give a pair: 2 items, not 3")
    assert items({1, 2}, 2, "a pair") == (None, "give a pair, not a set")


def test_describe():
    """Strings and bools are named; the rest is type and repr, cut at the limit."""
    assert describe("x") == "the string 'x'"
    assert describe(True) == "the bool True"
    assert describe(np.bool_(False)) == "the bool False"
    assert describe(None) == "NoneType None"
    assert describe(0.5) == "float 0.5"
    assert describe(list(range(100))) == f"list {list(range(100))!r}"[:60]
    assert describe(list(range(100)), limit=None) == f"list {list(range(100))!r}"


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (1, True),
        (0.5, True),
        (np.float64(0.5), True),
        (np.int8(1), True),
        (Fraction(1, 2), True),
        (True, False),
        (np.bool_(True), False),
        (None, False),
        ("1", False),
        (1j, False),
        (np.array(0.5), False),
        (object(), False),
    ],
)
def test_is_real(value, expected):
    """Reals are numbers; bools, strings, complex and arrays are not."""
    assert is_real(value) is expected


def test_not_yet_prints_and_returns_false(capsys):
    """The verdict line is printed and the verdict is False."""
    assert not_yet("try again.") is False
    assert capsys.readouterr().out == "Not yet: try again.\n"


@pytest.mark.parametrize(
    ("answer", "value"),
    [(3, 3), (3.0, 3), (np.int64(3), 3), (np.array(2.0), 2), (-1, -1), (Fraction(4, 2), 2)],
)
def test_whole_number_reads_whole_numbers(answer, value):
    """Python and NumPy whole numbers, floats without a fraction and 0-d arrays read as ints."""
    assert whole_number(answer) == value
    assert type(whole_number(answer)) is int


@pytest.mark.parametrize("answer", [2.5, "3", True, None, np.nan, np.inf, [3], np.array([3])])
def test_whole_number_refuses_the_rest(answer):
    """A fraction, what finite_number refuses, and containers are not whole numbers."""
    assert whole_number(answer) is None


def test_choice_reads_an_option_whatever_its_case():
    """Case and surrounding spaces do not matter; the option comes back as spelled."""
    options = ("WALL", "GH-WRONG", "safe")
    assert choice(" gh-wrong ", options) == "GH-WRONG"
    assert choice("SAFE", options) == "safe"
    assert choice("wal", options) is None
    assert choice(["WALL"], options) is None
    assert choice(None, options) is None


def test_say_writes_the_line_once(capsys):
    """One line, ended by its newline."""
    say("Correct! 3.")
    assert capsys.readouterr().out == "Correct! 3.\n"


def test_verdict_prints_the_right_line(capsys):
    """Right: ``Correct! ...`` and True; wrong: ``Not yet: ...`` and False."""
    assert verdict(True, "well done.", "try again.") is True
    assert capsys.readouterr().out == "Correct! well done.\n"
    assert verdict(False, "well done.", "try again.") is False
    assert capsys.readouterr().out == "Not yet: try again.\n"


def test_never_raises_turns_an_error_into_a_verdict(capsys):
    """An unexpected error prints the hint with its type and message and scores False."""

    @never_raises("checking failed with {kind}: {error}")
    def check(answer):
        """A checker that trusts its answer."""
        return 1 / answer > 0

    assert check(2) is True
    assert check.__doc__ == "A checker that trusts its answer."
    assert check(0) is False
    assert (
        capsys.readouterr().out
        == "Not yet: checking failed with ZeroDivisionError: division by zero\n"
    )
    assert never_raises()(check.__wrapped__)(0) is False
    assert (
        capsys.readouterr().out
        == "Not yet: the checker could not use this answer (ZeroDivisionError).\n"
    )


def test_never_raises_lets_an_interrupt_through():
    """Ctrl-C (and SystemExit) still stop the cell."""

    @never_raises()
    def check(answer):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        check(1)
