"""The one rule for integers and real numbers at every door (``priorlab.checks``)."""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from priorlab.checks import (
    check_discrete_space,
    check_integer,
    check_path,
    check_real,
    check_real_array,
    is_integer,
    is_real,
)

INTEGERS = [0, 3, -2, 2**70, np.int64(3), np.int8(-1), np.uint8(7), np.uint64(2**63)]
NOT_INTEGERS = [
    True,
    False,
    np.True_,
    np.bool_(False),
    3.0,
    np.float64(3.0),
    "3",
    None,
    1j,
    np.array(3),
    np.array([3]),
    [3],
    Fraction(3, 1),
]


@pytest.mark.parametrize("value", INTEGERS, ids=repr)
def test_is_integer_accepts_python_and_numpy_integers(value: object) -> None:
    """Python's and numpy's integers (any width, signed or not) are integers and reals."""
    assert is_integer(value)
    assert is_real(value)


@pytest.mark.parametrize("value", NOT_INTEGERS, ids=repr)
def test_is_integer_refuses_bools_floats_and_the_rest(value: object) -> None:
    """A bool is not 1, a float is not truncated, an array is not its element."""
    assert not is_integer(value)


@pytest.mark.parametrize(
    "value", [0.5, -1e300, math.nan, math.inf, np.float32(0.5), np.float64(2.0), Fraction(1, 3)]
)
def test_is_real_accepts_floats(value: object) -> None:
    """Floats of every kind are real numbers (finiteness is checked elsewhere)."""
    assert is_real(value)


@pytest.mark.parametrize(
    "value", [True, np.False_, "0.5", None, 1j, np.complex128(1), np.array(0.5), [0.5]], ids=repr
)
def test_is_real_refuses_bools_strings_complex_and_arrays(value: object) -> None:
    """A bool, a numeric string, None, a complex number or an array is not a real number."""
    assert not is_real(value)


def test_check_integer_returns_a_python_int() -> None:
    """What passes comes back as a plain ``int``, whatever integer type went in."""
    for value in (np.int64(2), np.uint8(2), 2):
        out = check_integer("n", value, 0, 3)
        assert out == 2 and type(out) is int


@pytest.mark.parametrize(
    ("value", "low", "high", "message"),
    [
        (3, 0, 3, r"^s must be an integer >= 0 and < 3; got 3$"),
        (-1, 0, 3, r"^s must be an integer >= 0 and < 3; got -1$"),
        (np.int64(-1), 0, None, r"^s must be an integer >= 0; got -1$"),
        (0, 1, None, r"^s must be an integer >= 1; got 0$"),
        (True, 0, 3, r"^s must be an integer >= 0 and < 3; got True \(bool\)$"),
        (2.0, 0, 3, r"^s must be an integer >= 0 and < 3; got 2.0 \(float\)$"),
        ("1", 0, None, r"^s must be an integer >= 0; got '1' \(str\)$"),
        (None, 0, None, r"^s must be an integer >= 0; got None \(NoneType\)$"),
        (np.array(1), 0, None, r"^s must be an integer >= 0; got array\(1\) \(ndarray\)$"),
    ],
)
def test_check_integer_names_the_parameter_the_range_and_the_type(
    value: object, low: int, high: int | None, message: str
) -> None:
    """Each refusal names the parameter and the range, and the type when it is the type."""
    with pytest.raises(ValueError, match=message):
        check_integer("s", value, low, high)


def test_check_real_returns_a_python_float() -> None:
    """What passes comes back as a plain ``float``."""
    for value in (np.float32(0.5), np.int64(1), 1, Fraction(1, 2)):
        out = check_real("x", value)
        assert type(out) is float


@pytest.mark.parametrize(
    ("value", "kwargs", "message"),
    [
        (True, {}, r"^g must be a real number; got True \(bool\)$"),
        ("0.5", {}, r"^g must be a real number; got '0.5' \(str\)$"),
        (None, {}, r"^g must be a real number; got None \(NoneType\)$"),
        (1j, {}, r"^g must be a real number; got 1j \(complex\)$"),
        (math.nan, {}, r"^g must be a finite real number; got nan$"),
        (-math.inf, {}, r"^g must be a finite real number; got -inf$"),
        (10**400, {}, r"^g must be a finite real number; got 1000"),
        (0.0, {"low": 0.0, "high": 1.0, "low_open": True}, r"^g must lie in \(0, 1\]; got 0.0$"),
        (1.5, {"low": 0.0, "high": 1.0}, r"^g must lie in \[0, 1\]; got 1.5$"),
        (-0.1, {"low": 0.0}, r"^g must lie in \[0, inf\); got -0.1$"),
        (2.0, {"high": 1.0}, r"^g must lie in \(-inf, 1\]; got 2.0$"),
    ],
)
def test_check_real_names_the_parameter_and_the_range(
    value: object, kwargs: dict, message: str
) -> None:
    """Each refusal names the parameter and, for a value out of range, the interval."""
    with pytest.raises(ValueError, match=message):
        check_real("g", value, **kwargs)


def test_check_real_keeps_both_ends_of_a_closed_range() -> None:
    """The ends of a closed range are allowed; ``high`` is always included."""
    assert check_real("g", 0.0, 0.0, 1.0) == 0.0
    assert check_real("g", 1.0, 0.0, 1.0, low_open=True) == 1.0


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (None, r"path must be a path \(str or os.PathLike\); got None \(NoneType\)"),
        (3, r"got 3 \(int\)"),
        (b"maps/room.txt", r"got b'maps/room.txt' \(bytes\)"),
        ("", "path is empty; name a map file"),
        ("maps/\0room.txt", "contains a NUL character"),
    ],
)
def test_check_path_refuses_what_names_no_file(value, message):
    """None, numbers, bytes, the empty string ('' would be the current folder) and NULs."""
    with pytest.raises(ValueError, match=message):
        check_path(value, "a map file")


def test_check_path_refuses_a_path_like_of_bytes():
    """An os.PathLike whose path is bytes is refused (priorlab's messages and maps are text)."""

    class Raw:
        def __fspath__(self):
            return b"maps/room.txt"

    with pytest.raises(ValueError, match="not bytes"):
        check_path(Raw(), "a map file")


def test_check_path_accepts_text_paths():
    """A str, a Path and any os.PathLike of text become a Path, unchanged."""

    class Named:
        def __fspath__(self):
            return "maps/room.txt"

    for value in ("maps/room.txt", Path("maps/room.txt"), Named()):
        assert check_path(value, "a map file") == Path("maps/room.txt")


def test_check_path_names_the_argument():
    """The argument's name, when given, is the one in the message."""
    with pytest.raises(ValueError, match=r"^map_file must be a path \(str or os.PathLike\); got 3"):
        check_path(3, "a map file", "map_file")
    with pytest.raises(ValueError, match="^map_file is empty; name a map file$"):
        check_path("", "a map file", "map_file")


@pytest.mark.parametrize(
    "value",
    [[[0.5, 0.5]], np.array([1, 2], dtype=np.int8), np.array([0.5], dtype=np.float32), 3],
    ids=["list", "int8", "float32", "scalar"],
)
def test_check_real_array_converts_real_numbers_to_a_copy(value):
    """Integers and floats of any width become float64, in a new array (never the caller's)."""
    array = check_real_array("p", value)
    assert array.dtype == np.float64
    np.testing.assert_array_equal(array, np.asarray(value, dtype=float))
    if isinstance(value, np.ndarray):
        assert not np.shares_memory(array, value)
    given = np.array([0.25, 0.75])
    check_real_array("p", given).setflags(write=False)
    assert given.flags.writeable
    assert check_real_array("p", given, copy=False) is given  # a hot path's read-only check


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.array([True, False]), r"dtype bool \(bools"),
        ([1, True], r"\[1, True\], which holds True \(bool\)"),  # numpy would read [1, 1]
        ([[0.5, 0.5], [np.True_, 0]], r"which holds np.True_ \(bool\)"),
        (np.array([1 + 1j]), r"dtype complex128"),
        ([0.5, 1j], r"which holds 1j \(complex\)"),
        (["0.5"], r"which holds '0.5' \(str\)"),
        ([None], r"which holds None \(NoneType\)"),
        (np.array([0.5, None], dtype=object), r"which holds None \(NoneType\)"),
        ([[1.0], [1.0, 2.0]], r"which holds \[1.0\] \(list\)"),
        ([10**400], "int too large to convert to float"),
    ],
)
def test_check_real_array_refuses_what_is_not_real_numbers(value, message):
    """Bools (one among numbers too), complex numbers, strings, None and ragged lists."""
    with pytest.raises(ValueError, match=rf"^p must be an array of real numbers; got .*{message}"):
        check_real_array("p", value)


def test_check_real_array_accepts_an_object_array_of_numbers():
    """An object array (or list) of Python and numpy numbers is read entry by entry."""
    given = np.array([1, np.int64(2), 0.5, np.float32(0.25)], dtype=object)
    assert check_real_array("p", given).tolist() == [1.0, 2.0, 0.5, 0.25]


def test_check_discrete_space_reads_a_discrete_space():
    """Discrete(n) gives n; a hand-made space with only an integer n counts as starting at 0."""
    import gymnasium

    assert check_discrete_space(gymnasium.spaces.Discrete(4), "x") == 4
    assert type(check_discrete_space(gymnasium.spaces.Discrete(4), "x")) is int

    class Handmade:
        n = 2

    assert check_discrete_space(Handmade(), "x") == 2


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda g: g.spaces.Box(0.0, 1.0, (2,)), "^x must be a Discrete space; got Box"),
        (lambda g: g.spaces.MultiBinary(3), "^x must be a Discrete space; got MultiBinary"),
        (lambda g: g.spaces.MultiDiscrete([2, 2]), "^x must be a Discrete space; got Multi"),
        (lambda g: None, "^x must be a Discrete space; got None$"),
        (lambda g: g.spaces.Discrete(3, start=1), r"^x must be a Discrete space starting at 0"),
        (lambda g: g.spaces.Discrete(3, start=-1), r"starting at 0 .*; got start=np.int64\(-1\)"),
    ],
)
def test_check_discrete_space_refuses_other_spaces(make, message):
    """Vector spaces, no space and a Discrete space that does not start at 0 are named."""
    import gymnasium

    with pytest.raises(ValueError, match=message):
        check_discrete_space(make(gymnasium), "x")


def test_check_discrete_space_refuses_a_size_that_is_not_a_count():
    """A hand-made space whose n is not an integer >= 1 is refused by name."""

    class Bad:
        def __init__(self, n):
            self.n = n

    for n in (0, 2.0, True, "3"):
        with pytest.raises(ValueError, match=r"^x\.n must be an integer >= 1"):
            check_discrete_space(Bad(n), "x")
