"""Reading a student's answer: the small parsers and describers the notebook checkers share.

Each parser returns what it read, or ``None`` (with the reason to show the student, a hint
that names what was given and what is asked, where the parser has one). None of them prints or
raises on the answers a student can hand over; printing a verdict is the checkers' job
(:func:`say`, and :func:`not_yet` for the common form), and :func:`never_raises` turns a
checker's unexpected error into a verdict too.
"""

from __future__ import annotations

import functools
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from numbers import Real
from typing import Any

import numpy as np

from priorlab.exercises.data import Opaque

__all__ = [
    "article",
    "choice",
    "collected",
    "describe",
    "finite_number",
    "finite_numbers",
    "is_real",
    "items",
    "never_raises",
    "not_yet",
    "say",
    "verdict",
    "whole_number",
]


def article(value: Any) -> str:
    """The type of ``value`` with its article: ``"a list"``, ``"an ellipsis"``, ``"an ndarray"``.

    Args:
        value: Anything.

    Returns:
        The type's name after ``"a"`` or ``"an"``.
    """
    name = _type_name(value)
    return f"an {name}" if name[0] in "aeiou" or name == "ndarray" else f"a {name}"


def _type_name(value: Any) -> str:
    """The name of ``value``'s type; for a value that did not travel, the type it had."""
    if isinstance(value, Opaque):
        return value.type_name.rsplit(".", 1)[-1]
    return type(value).__name__


def describe(value: Any, limit: int | None = 60) -> str:
    """A short description of ``value`` for a hint: ``"the string 'x'"``, ``"list [1, 2]"``.

    Args:
        value: Anything.
        limit: Cut the ``type repr`` form after this many characters (``None``: never cut).
            Strings and bools are never cut.

    Returns:
        ``the string ...`` for a string, ``the bool ...`` for a bool (NumPy's too), else the
        type's name and the repr.
    """
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, bool | np.bool_):
        return f"the bool {value}"
    return f"{_type_name(value)} {value!r}"[:limit]


def is_real(value: Any) -> bool:
    """Whether ``value`` is a real number (Python's or NumPy's), not a bool.

    Args:
        value: Anything.

    Returns:
        ``True`` for an ``int``, ``float``, ``Fraction``, NumPy integer or float; ``False`` for
        bools (``np.bool_`` too), arrays and everything else.
    """
    return isinstance(value, Real) and not isinstance(value, bool | np.bool_)


def finite_number(answer: Any) -> tuple[float | None, str]:
    """Read a finite real number.

    A 0-d array (what some NumPy reductions return) counts as its one value.

    Args:
        answer: Anything.

    Returns:
        ``(value, "")`` for a finite real number, else ``(None, why it is not one)``: ``None``,
        bools (``np.bool_`` too), strings, arrays of another shape, other types, NaN and inf
        are refused.
    """
    if answer is None:
        return None, "replace None with your answer"
    if isinstance(answer, bool | np.bool_):
        return None, f"give a number, not {answer}"
    if isinstance(answer, str):
        return None, f"give a number, not the string {answer!r}"
    if isinstance(answer, np.ndarray):
        if answer.shape != ():
            return None, f"give one number, not an array of shape {answer.shape}"
        answer = answer[()]
    if not isinstance(answer, Real) or isinstance(answer, np.bool_):
        return None, f"give a number, not {article(answer)}"
    value = float(answer)
    if not np.isfinite(value):
        return None, f"give a finite number, not {value}"
    return value, ""


def whole_number(answer: Any) -> int | None:
    """Read a whole number (``3``, ``3.0``, ``np.int64(3)``), as :func:`finite_number` reads it.

    Args:
        answer: Anything.

    Returns:
        The number as an ``int``, or ``None`` for what :func:`finite_number` refuses and for a
        number with a fractional part.
    """
    value, _ = finite_number(answer)
    if value is None or value != int(value):
        return None
    return int(value)


def choice(answer: Any, options: tuple[str, ...]) -> str | None:
    """Read one of ``options`` from a string, ignoring case and the spaces around it.

    Args:
        answer: Anything.
        options: The answers asked for, spelled as the checker spells them.

    Returns:
        The option as spelled in ``options`` (``" gh-wrong"`` reads as ``"GH-WRONG"``), or
        ``None`` for a string that is none of them and for anything that is not a string.
    """
    if not isinstance(answer, str):
        return None
    text = answer.strip().upper()
    return next((o for o in options if o.upper() == text), None)


def items(answer: Any, n: int, what: str, noun: str = "items") -> tuple[list | None, str]:
    """Read the ``n`` entries of a list, a tuple or a 1-D array.

    Args:
        answer: Anything.
        n: How many entries are asked for.
        what: What the answer is, for the hint (``"a pair of booleans"``).
        noun: What the entries are called in the hint on a wrong count.

    Returns:
        ``(entries, "")``, else ``(None, why)``.
    """
    if answer is None:
        return None, f"replace None with {what}"
    if isinstance(answer, np.ndarray):
        if answer.ndim != 1:
            return None, f"give {what} (shape ({n},)), not an array of shape {answer.shape}"
        entries = list(answer)
    elif isinstance(answer, list | tuple):
        entries = list(answer)
    else:
        return None, f"give {what}, not {article(answer)}"
    if len(entries) != n:
        return None, f"give {what}: {n} {noun}, not {len(entries)}"
    return entries, ""


def finite_numbers(answer: Any, n: int, what: str) -> tuple[np.ndarray | None, str]:
    """Read ``n`` finite real numbers from a list, a tuple or a 1-D array.

    Args:
        answer: Anything.
        n: How many numbers are asked for.
        what: What the answer is, for the hint (``"the values (V(0), V(1), V(2))"``).

    Returns:
        ``(array of the n numbers, "")``, else ``(None, why)``; each entry is read by
        :func:`finite_number`.
    """
    entries, why = items(answer, n, what, noun="numbers")
    if entries is None:
        return None, why
    values = []
    for entry in entries:
        value, why = finite_number(entry)
        if value is None:
            return None, f"{why} (in {what})"
        values.append(value)
    return np.array(values), ""


_SINK = threading.local()


@contextmanager
def collected() -> Iterator[list[str]]:
    """Within the block, this thread's verdict lines are kept in a list instead of printed.

    The grader decides many submissions at once, one thread each: every verdict line a checker
    says (:func:`say`) lands in its own thread's list.

    Yields:
        The list the lines are appended to.
    """
    lines: list[str] = []
    previous = getattr(_SINK, "lines", None)
    _SINK.lines = lines
    try:
        yield lines
    finally:
        _SINK.lines = previous


def say(message: str) -> None:
    """Print ``message`` and its newline in one write (``print`` writes the newline apart).

    Inside :func:`collected`, append it to the block's list instead.

    Args:
        message: A verdict, or a line of one.
    """
    lines = getattr(_SINK, "lines", None)
    if lines is not None:
        lines.append(message)
    else:
        sys.stdout.write(message + "\n")


def not_yet(message: str) -> bool:
    """Print the verdict ``Not yet: <message>``.

    Args:
        message: The hint.

    Returns:
        ``False``, the verdict, so a checker can ``return not_yet(...)``.
    """
    say(f"Not yet: {message}")
    return False


def verdict(right: bool, correct: str, hint: str) -> bool:
    """Print ``Correct! <correct>`` if ``right``, else the verdict ``Not yet: <hint>``.

    Args:
        right: Whether the answer is right.
        correct: What a right answer is told.
        hint: What a wrong answer is told.

    Returns:
        ``right``, so a checker can ``return verdict(...)``.
    """
    if not right:
        return not_yet(hint)
    say(f"Correct! {correct}")
    return True


def never_raises(
    hint: str = "the checker could not use this answer ({kind}).",
) -> Callable[[Callable[..., bool]], Callable[..., bool]]:
    """Make a checker print a ``Not yet`` verdict, not raise, on an error it did not expect.

    A checker never raises in a notebook's check cell, whatever it is handed: an exception
    (an ``Exception``; ``KeyboardInterrupt`` and ``SystemExit`` still stop the cell) becomes
    the verdict ``Not yet: <hint>`` and the result ``False``.

    Args:
        hint: The hint, a format string that may name ``{kind}`` (the exception's type name)
            and ``{error}`` (the exception, as ``str`` shows it); by default, that the checker
            could not use the answer.

    Returns:
        A decorator; the checker it wraps returns ``bool(...)`` of what the checker returns.
    """

    def decorator(check: Callable[..., bool]) -> Callable[..., bool]:
        @functools.wraps(check)
        def wrapper(*args: Any, **kwargs: Any) -> bool:
            try:
                return bool(check(*args, **kwargs))
            except Exception as error:  # a checker never raises
                return not_yet(hint.format(kind=type(error).__name__, error=error))

        return wrapper

    return decorator
