"""The checks at the door: what counts as an integer and as a real number, in one place.

Every public function of priorlab checks its arguments before it computes, so that a bad value
gets a ``ValueError`` naming the parameter instead of a ``TypeError`` (or a silent conversion)
deep inside a formula. The rule is the same everywhere:

- an **integer** is a Python ``int`` or a numpy integer scalar (``np.int64(3)``, what numpy's
  sums and ``Discrete.sample()`` return); a ``bool`` (Python counts ``True`` as 1) and a float,
  even ``2.0``, are not;
- a **real number** is any of those or a Python or numpy float; a ``bool``, a string, ``None``
  and a complex number are not.

:func:`is_integer` and :func:`is_real` are the rule; :func:`check_integer` and
:func:`check_real` add a range and the message. :func:`check_path` is the same door for a file
the user names (a map, a skill), :func:`check_real_array` for a table of numbers (a model, a
skill's probabilities) and :func:`check_discrete_space` for the size of a Gymnasium ``Discrete``
space whose elements are used as indices. Modules with a message of their own (an action and
its names, a learning step and its cap) use the predicates with their own words.
"""

from __future__ import annotations

import functools
import math
import numbers
import os
import reprlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "is_integer",
    "is_real",
    "check_integer",
    "check_real",
    "check_path",
    "check_real_array",
    "check_discrete_space",
    "MAX_RUNS",
    "check_seed",
    "check_count",
    "renamed_fields",
]


def is_integer(value: object) -> bool:
    """Whether ``value`` is an integer in priorlab's sense: ``int`` or numpy integer, not bool.

    Args:
        value: Any value.

    Returns:
        ``True`` for ``3``, ``np.int64(3)``, ``np.uint8(3)``; ``False`` for ``True``,
        ``np.True_``, ``3.0``, ``"3"``, ``None`` and arrays (even 0-d ones).

    Example:
        >>> is_integer(3), is_integer(np.int64(3)), is_integer(True), is_integer(3.0)
        (True, True, False, False)
    """
    if type(value) is int:  # the common case, without the abstract-class check
        return True
    return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)


def is_real(value: object) -> bool:
    """Whether ``value`` is a real number in priorlab's sense: an integer or a float, not bool.

    Args:
        value: Any value.

    Returns:
        ``True`` for ``0.5``, ``np.float32(0.5)``, ``2`` and ``np.int64(2)`` (also for ``nan``
        and ``inf``: finiteness is :func:`check_real`'s business); ``False`` for ``True``,
        ``"0.5"``, ``None``, ``1j`` and arrays.

    Example:
        >>> is_real(0.5), is_real(2), is_real(False), is_real("0.5")
        (True, True, False, False)
    """
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def check_integer(name: str, value: object, low: int = 0, high: int | None = None) -> int:
    """Check that ``value`` is an integer (:func:`is_integer`) in ``[low, high)``.

    So a state ``-1`` cannot silently mean the last one, and ``True`` cannot mean run 1.

    Args:
        name: The parameter's name, for the message.
        value: The value given.
        low: Smallest allowed value.
        high: One past the largest allowed value (``None``: no upper bound).

    Returns:
        ``value`` as a Python ``int``.

    Raises:
        ValueError: Naming the parameter and the range ("s must be an integer >= 0 and < 3;
            got 3"), if ``value`` is not an integer (the message adds its type) or lies
            outside ``[low, high)``.
    """
    upper = "" if high is None else f" and < {high}"
    if type(value) is not int:
        if not is_integer(value):
            raise ValueError(
                f"{name} must be an integer >= {low}{upper}; got {value!r} ({type(value).__name__})"
            )
        value = int(value)  # type: ignore[call-overload]
    if value < low or (high is not None and value >= high):
        raise ValueError(f"{name} must be an integer >= {low}{upper}; got {value}")
    return value


def check_real(
    name: str,
    value: object,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """Check that ``value`` is a finite real number (:func:`is_real`), optionally in a range.

    Args:
        name: The parameter's name, for the message.
        value: The value given.
        low: Smallest allowed value (``None``: no lower bound).
        high: Largest allowed value (``None``: no upper bound); always included.
        low_open: Whether ``low`` itself is excluded.

    Returns:
        ``value`` as a Python ``float``.

    Raises:
        ValueError: Naming the parameter, if ``value`` is not a real number, is not finite
            (an integer too large for a float included) or lies outside the range ("gamma
            must lie in (0, 1]; got 1.5").
    """
    if type(value) is not float:
        if not is_real(value):
            raise ValueError(
                f"{name} must be a real number; got {value!r} ({type(value).__name__})"
            )
        try:
            value = float(value)  # type: ignore[arg-type]
        except OverflowError:
            raise ValueError(f"{name} must be a finite real number; got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite real number; got {value}")
    too_low = low is not None and (value <= low if low_open else value < low)
    if too_low or (high is not None and value > high):
        left = "-inf" if low is None else f"{low:g}"
        right = "inf)" if high is None else f"{high:g}]"
        interval = f"{'(' if low_open or low is None else '['}{left}, {right}"
        raise ValueError(f"{name} must lie in {interval}; got {value}")
    return value


def check_path(value: object, what: str, name: str = "path") -> Path:
    """``value`` as a :class:`~pathlib.Path`, if it is a non-empty text path.

    ``Path("")`` is the current folder, so an empty path would otherwise be reported later as
    "a folder".

    Args:
        value: The path given.
        what: What it should name, for the message (``"a map file"``).
        name: The argument's name, for the message.

    Returns:
        ``Path(value)``.

    Raises:
        ValueError: If ``value`` is not a ``str`` or ``os.PathLike`` of text (``None``, a
            number and bytes are refused), is empty, or holds a NUL character.

    Example:
        >>> check_path("maps/room.txt", "a map file").name
        'room.txt'
    """
    if not isinstance(value, str | os.PathLike):
        raise ValueError(
            f"{name} must be a path (str or os.PathLike); got {value!r} ({type(value).__name__})"
        )
    text = os.fspath(value)
    if not isinstance(text, str):
        raise ValueError(f"{name} must be a text path (str), not bytes; got {value!r}")
    if not text:
        raise ValueError(f"{name} is empty; name {what}")
    if "\0" in text:
        raise ValueError(f"{name} {text!r} contains a NUL character")
    return Path(text)


def check_real_array(name: str, value: object, copy: bool = True) -> np.ndarray:
    """``value`` as a float array, if every entry is a real number (an integer or a float).

    Bools (``True`` is not the number 1 in a table of probabilities), complex numbers (whose
    imaginary part a conversion would drop), strings, ``None`` and other objects are refused,
    not converted. A list is read entry by entry, so a bool among numbers (``[1, True]``, which
    numpy would read as the integers ``[1, 1]``) is refused like ``[True, False]``.

    Args:
        name: The argument's name, for the message.
        value: An array or a (nested) sequence of numbers.
        copy: Whether the result is always a new array, so that a caller may make it
            read-only or keep it without touching what it was given; with ``False`` a float64
            array is returned as it is (a check on a hot path that only reads it).

    Returns:
        ``value`` as a float array (a new one unless ``copy=False``).

    Raises:
        ValueError: Naming the argument, if an entry is not a real number, the sequence is
            ragged, or an integer is too large for a float.

    Example:
        >>> check_real_array("p", [[0.5, 0.5], [1, 0]]).dtype
        dtype('float64')
    """
    head = f"{name} must be an array of real numbers"
    tail = "(bools, complex numbers, strings, None and other objects are refused, not converted)"
    try:
        # A list is read as objects, so that a bool among integers stays a bool.
        array = value if isinstance(value, np.ndarray) else np.asarray(value, dtype=object)
        if array.dtype.kind == "O":
            for x in array.ravel().tolist():
                if not is_real(x):
                    raise ValueError(
                        f"{head}; got {reprlib.repr(value)}, which holds {x!r} "
                        f"({type(x).__name__}) {tail}"
                    )
        elif array.dtype.kind not in "iuf":
            raise ValueError(f"{head}; got dtype {array.dtype} {tail}")
        return array.astype(float, copy=copy)
    except (TypeError, OverflowError) as exc:  # an integer beyond float's range
        raise ValueError(f"{head}; got {reprlib.repr(value)} ({exc})") from None


def check_discrete_space(space: object, name: str) -> int:
    """The size ``n`` of a Gymnasium ``Discrete`` space whose elements are ``0 .. n - 1``.

    Tables (a learner's ``Q``, a model's ``P``) are indexed by the space's elements, so a space
    that starts elsewhere (``Discrete(5, start=1)``) would shift every state by one. The check
    reads what makes a space ``Discrete``: an integer ``n``, elements that are scalars (shape
    ``()``; a ``MultiBinary`` has an ``n`` too, but its elements are vectors) and ``start``;
    a hand-made space with only ``n`` (a toy-text env's own) counts as starting at 0.

    Args:
        space: The space (``env.observation_space``, ``env.action_space``).
        name: What it is, for the message.

    Returns:
        ``space.n`` as an ``int``.

    Raises:
        ValueError: Naming the space, if it is not a ``Discrete`` space (a ``Box``, a
            ``MultiBinary``, ``None``), does not start at 0, or has no element.
    """
    n = getattr(space, "n", None)
    if n is None or tuple(getattr(space, "shape", None) or ()) != ():
        raise ValueError(f"{name} must be a Discrete space; got {space!r}")
    start = getattr(space, "start", 0)
    if not is_integer(start) or start != 0:
        raise ValueError(
            f"{name} must be a Discrete space starting at 0 (its elements are used as the "
            f"indices 0..n-1); got start={start!r}"
        )
    return check_integer(f"{name}.n", n, low=1)


#: The most independent runs per condition ``priorlab reproduce --runs`` accepts: each is a
#: learning run of up to 3,000,000 steps (25x25 grid world), so 1,000 of them take about a day
#: on two cores and hold every evaluation row in memory; more is a typo, not an experiment.
MAX_RUNS = 1000


def check_seed(seed: object, name: str = "seed") -> int:
    """A seed as a Python ``int``: any integer type (``np.int64`` too), >= 0.

    Args:
        seed: The value given.
        name: Its name, for the message.

    Returns:
        ``int(seed)``.

    Raises:
        ValueError: If ``seed`` is not an integer (a bool, float, string or ``None``), or < 0.
    """
    return check_integer(name, seed, 0)


def check_count(name: str, value: object, cap: int, why: str, low: int = 1) -> int:
    """A number of runs, maps or seeds as a Python ``int``: an integer in ``low..cap``.

    The one door of every cap on repeated work (:data:`MAX_RUNS`, :data:`MAX_MAPS`): a count
    above the cap is refused with the cap and why it is there.

    Args:
        name: The count's name, for the message.
        value: The value given.
        cap: The largest count allowed.
        why: Why the cap is there, for the message (what one more costs).
        low: The smallest count allowed.

    Returns:
        ``int(value)``.

    Raises:
        ValueError: If ``value`` is not an integer (a bool, float, string or ``None``), or lies
            outside ``low..cap`` ("runs must lie in 1..1000 (why); got 0").
    """
    if not is_integer(value):
        raise ValueError(
            f"{name} must be an integer in {low}..{cap}; got {value!r} ({type(value).__name__})"
        )
    if not low <= value <= cap:
        raise ValueError(f"{name} must lie in {low}..{cap} ({why}); got {value}")
    return int(value)


def renamed_fields(renames: dict[str, str]) -> Callable[[type], type]:
    """A class decorator: a field's old name, given or read, is a clear error naming the new one.

    For a (data)class whose field was renamed: ``Cls(old=...)``, ``dataclasses.replace(obj,
    old=...)`` and ``obj.old`` raise, saying what the field is called now and why, instead of
    ``TypeError: unexpected keyword`` or a silent default.

    Args:
        renames: Old name -> ``"new_name: why"`` (the message's tail).

    Returns:
        The decorator.
    """

    def decorate(cls: type) -> type:
        init = cls.__init__

        def message(old: str) -> str:
            new, _, why = renames[old].partition(":")
            return f"{cls.__name__}.{old} is now {new.strip()}: {why.strip()}"

        @functools.wraps(init)
        def __init__(self: Any, *args: Any, **kwargs: Any) -> None:  # noqa: N807
            for old in renames:
                if old in kwargs:
                    raise ValueError(message(old))
            init(self, *args, **kwargs)

        def __getattr__(self: Any, name: str) -> Any:  # noqa: N807
            if name in renames:
                raise AttributeError(message(name))
            raise AttributeError(f"{cls.__name__!r} object has no attribute {name!r}")

        cls.__init__ = __init__  # type: ignore[misc]
        cls.__getattr__ = __getattr__  # type: ignore[attr-defined]
        return cls

    return decorate
