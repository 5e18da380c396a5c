"""An answer as data: what leaves a student's kernel, and what a checker is handed back.

A graded question is decided from the *values* of the student's answer variables, never from
anything else the kernel does (an output, an error, a flag; issue 21).
:func:`priorlab.exercises.sending.to_data` turns an answer into plain JSON-able data inside the
kernel; :func:`from_data` (here) turns that data back into Python values in the grader's
process, where the checker decides. The kernel's own check cells
go through the same two steps (:meth:`priorlab.exercises.questions.Question.hint`), so that a
hint and a grade are always the same verdict on the same data.

What travels, tagged with ``"$"`` where JSON has no form of its own:

* ``None``, bools, ints, finite floats and strings as themselves; ``nan``/``inf``, integers
  beyond 64 bits, tuples, sets, dicts (any hashable keys, in order), NumPy scalars (their
  dtype) and NumPy arrays of booleans, integers and floats (dtype, shape, values);
* instances of the dataclasses a question allows (:data:`DATACLASSES`, such as notebook 03's
  ``Increment``), rebuilt through their own constructor and its checks at the door;
* a function, where the question asks for one, as its answers on inputs the grader chose
  (:class:`Probe`): a :class:`Tabulated` stand-in answers the checker's calls from that table;
* anything else as :class:`Opaque` (its type's name and a short repr), which every checker
  refuses with a hint.

Nothing is unpickled and nothing runs: a hostile kernel can send any JSON it likes, and the
worst it gets is a wrong answer. Sizes are capped (:data:`MAX_ANSWER_BYTES`, :data:`MAX_NODES`,
:data:`MAX_DEPTH`, :data:`MAX_STRING`), and data over a cap is refused with what it was.
"""

from __future__ import annotations

import importlib
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "MAX_ANSWER_BYTES",
    "MAX_NODES",
    "MAX_DEPTH",
    "MAX_STRING",
    "DATACLASSES",
    "ANSWER_MIME",
    "Opaque",
    "Probe",
    "Tabulated",
    "TooSlow",
    "Budget",
    "describe_error",
    "from_data",
    "dumps",
    "loads",
]

#: The largest answer (its JSON text) a kernel may send for one question.
MAX_ANSWER_BYTES = 2_000_000
#: The most values (every list item, dict entry, array element counts) in one answer.
MAX_NODES = 200_000
#: The deepest nesting of lists, tuples and dicts in one answer.
MAX_DEPTH = 32
#: The longest string kept as it is (a longer one travels as :class:`Opaque`).
MAX_STRING = 10_000
#: The MIME type of an answer in a kernel's output (a JSON object).
ANSWER_MIME = "application/vnd.priorlab.answer+json"

#: Dataclasses an answer may hold, by qualified name: rebuilt with their own constructor.
DATACLASSES = {"priorlab.experiments.tag.sweep.Increment"}

_DTYPES = {"b", "i", "u", "f"}


class Opaque:
    """A value that did not travel: its type's name and a short repr, for the hint.

    Attributes:
        type_name: The value's type, ``module.Name``.
        text: Its ``repr``, cut to 200 characters.
    """

    def __init__(self, type_name: str, text: str) -> None:
        self.type_name = str(type_name)[:200]
        self.text = str(text)[:200]

    def __repr__(self) -> str:
        return self.text

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Opaque) and (self.type_name, self.text) == (
            other.type_name,
            other.text,
        )

    def __hash__(self) -> int:
        return hash((self.type_name, self.text))


class TooSlow(Exception):
    """A call of the student's function that took longer than its limit."""


def describe_error(exc: BaseException) -> str:
    """``Type: message`` of an exception raised by a student's code, whatever its ``str``."""
    try:
        message = str(exc)
    except Exception:  # a student's exception class may break str()
        message = ""
    return f"{type(exc).__name__}: {message[:300]}" if message else type(exc).__name__


def _raised(text: str) -> Exception:
    """What the student's function raised, rebuilt from ``Type: message`` under that name."""
    name, _, message = text.partition(": ")
    kind = type(name if name.isidentifier() else "Error", (Exception,), {})
    return kind(message)


@dataclass(frozen=True)
class Probe:
    """How a question asks a function for its answers: the inputs and the time allowed.

    Attributes:
        inputs: The inputs (JSON-able), in order.
        seconds_per_call: The longest one call may take.
        seconds_in_all: The longest all the calls may take together.
        inspect: ``"module:function"`` of priorlab, called in the kernel on the function to
            report something about it (notebook 03's "does it call the library's
            multiplexor?"); ``None`` for nothing. What it reports is the kernel's word only.
    """

    inputs: tuple[Any, ...]
    seconds_per_call: float = 1.0
    seconds_in_all: float = 10.0
    inspect: str | None = None

    def as_data(self) -> dict[str, Any]:
        """The probe as JSON-able data (what the grader writes into the capture cell)."""
        return {
            "inputs": list(self.inputs),
            "seconds_per_call": self.seconds_per_call,
            "seconds_in_all": self.seconds_in_all,
            "inspect": self.inspect,
        }

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> Probe:
        """The probe of :meth:`as_data`."""
        inspect = data.get("inspect")
        return cls(
            tuple(data["inputs"]),
            float(data["seconds_per_call"]),
            float(data["seconds_in_all"]),
            inspect if isinstance(inspect, str) else None,
        )


class Tabulated:
    """A student's function, known by its answers on a :class:`Probe`'s inputs.

    Calling it with a probed input returns the decoded answer, or raises what the function
    raised (as an exception whose message is ``Type: message``) or :class:`TooSlow`; calling it
    with any other input raises ``KeyError`` (the checker only asks what was probed).

    Attributes:
        name: The function's ``__name__``.
        answers: ``input -> decoded output``, or the exception it stands for.
        inspected: What the probe's ``inspect`` reported of the function (the kernel's
            word), or ``None``.
        inputs: The inputs the function was asked, in order: the probe's, as the asker
            drew them (set by :mod:`priorlab.exercises.questions`; until then the answered
            ones). A checker goes through these, so an input the kernel left out is asked and
            found unanswered.
    """

    def __init__(self, name: str, answers: dict[Any, Any], inspected: Any = None) -> None:
        self.name = str(name)[:100]
        self.__name__ = self.name
        self.answers = answers
        self.inspected = inspected
        self.inputs: tuple[Any, ...] = tuple(answers)

    def __call__(self, x: Any) -> Any:
        """The function's answer on ``x`` (or what it raised there)."""
        key = _key(x)
        if key not in self.answers:
            raise KeyError(f"{x!r} was not asked of the function")
        value = self.answers[key]
        if isinstance(value, BaseException):
            raise value
        return value

    def __repr__(self) -> str:
        return f"<function {self.name}>"


def _key(x: Any) -> Any:
    """A probe input as a dict key (ints for integral numbers)."""
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating) and float(x).is_integer():
        return int(x)
    return x


def dumps(data: Any) -> str:
    """The data as JSON text (``nan``/``inf`` already tagged, so strict JSON)."""
    return json.dumps(data, allow_nan=False, separators=(",", ":"))


class Budget:
    """Counts the values an answer holds, against :data:`MAX_NODES`."""

    def __init__(self) -> None:
        self.left = MAX_NODES

    def take(self, n: int = 1) -> bool:
        """Count ``n`` more values; whether the answer is still within the cap."""
        self.left -= n
        return self.left >= 0


class _Refused(ValueError):
    """Data that is not of the form :func:`to_data` makes."""


def loads(text: str) -> Any:
    """JSON text as data, refusing what is too large or too deep.

    Raises:
        ValueError: If the text is over :data:`MAX_ANSWER_BYTES`, not JSON, or too deep.
    """
    if len(text) > MAX_ANSWER_BYTES:
        raise ValueError(f"the answer is {len(text):,} characters, over {MAX_ANSWER_BYTES:,}")
    try:
        return json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise ValueError(f"the answer is not readable JSON ({type(exc).__name__})") from None


def from_data(data: Any) -> Any:
    """The Python value of answer data made by :func:`to_data` (see the module docstring).

    Args:
        data: The data, from JSON.

    Returns:
        The value (an :class:`Opaque` for what did not travel, a :class:`Tabulated` for a
        function).

    Raises:
        ValueError: If ``data`` is not of the form :func:`to_data` makes, or over a cap.
    """
    try:
        return _from(data, 0, Budget())
    except RecursionError:
        raise ValueError(f"the answer is nested deeper than {MAX_DEPTH} levels") from None
    except _Refused as exc:
        raise ValueError(str(exc)) from None


def _from(data: Any, depth: int, budget: Budget) -> Any:
    if depth > MAX_DEPTH + 2:
        raise _Refused(f"the answer is nested deeper than {MAX_DEPTH} levels")
    if not budget.take():
        raise _Refused(f"the answer holds more than {MAX_NODES:,} values")
    if data is None or isinstance(data, bool | str):
        return data
    if isinstance(data, int):
        return data
    if isinstance(data, float):
        if not math.isfinite(data):
            raise _Refused("a bare nan or inf")
        return data
    if isinstance(data, list):
        return [_from(x, depth + 1, budget) for x in data]
    if not isinstance(data, dict):
        raise _Refused(f"unexpected {type(data).__name__}")
    tag = data.get("$")
    if tag == "float":
        return float({"nan": "nan", "inf": "inf", "-inf": "-inf"}[_need(data, "v", str)])
    if tag == "int":
        text = _need(data, "v", str)
        if len(text) > 400:
            raise _Refused("an integer of more than 400 digits")
        return int(text)
    if tag == "tuple":
        return tuple(_from(x, depth + 1, budget) for x in _need(data, "v", list))
    if tag in ("set", "frozenset"):
        members = [_from(x, depth + 1, budget) for x in _need(data, "v", list)]
        try:
            return (set if tag == "set" else frozenset)(members)
        except TypeError:
            raise _Refused("a set of values that cannot be in a set") from None
    if tag == "dict":
        out = {}
        for pair in _need(data, "v", list):
            if not isinstance(pair, list) or len(pair) != 2:
                raise _Refused("a dict entry that is not a pair")
            key = _from(pair[0], depth + 1, budget)
            try:
                hash(key)
            except TypeError:
                raise _Refused("a dict key that cannot be a key") from None
            out[key] = _from(pair[1], depth + 1, budget)
        return out
    if tag == "np":
        dtype = _dtype(_need(data, "dtype", str))
        inner = _from(data.get("v"), depth + 1, budget)
        return dtype.type(inner)
    if tag == "ndarray":
        dtype = _dtype(_need(data, "dtype", str))
        shape = _need(data, "shape", list)
        if not all(isinstance(n, int) and 0 <= n <= MAX_NODES for n in shape) or len(shape) > 32:
            raise _Refused("an array of an impossible shape")
        values = _need(data, "v", list)
        if not budget.take(len(values)) or math.prod(shape) != len(values):
            raise _Refused("an array whose values do not fill its shape, or too many")
        flat = [_from(v, depth + 1, budget) for v in values]
        return np.array(flat, dtype=dtype).reshape(shape)
    if tag == "dataclass":
        return _dataclass(_need(data, "type", str), _need(data, "fields", dict), depth, budget)
    if tag == "function":
        return _tabulated(data, depth, budget)
    if tag == "object":
        return Opaque(str(data.get("type", "object")), str(data.get("repr", "")))
    if tag == "toolarge":
        return Opaque("too large", f"<too large to grade: {str(data.get('what', ''))[:100]}>")
    if tag == "missing":
        return Opaque("missing", f"<{str(data.get('name', ''))[:100]} is not defined>")
    raise _Refused(f"unknown tag {str(tag)[:40]!r}")


def _need(data: dict, key: str, kind: type) -> Any:
    value = data.get(key)
    if not isinstance(value, kind):
        raise _Refused(f"{key!r} missing or not a {kind.__name__}")
    return value


def _dtype(text: str) -> np.dtype:
    try:
        dtype = np.dtype(text)
    except TypeError:
        raise _Refused(f"unknown dtype {text[:20]!r}") from None
    if dtype.kind not in _DTYPES:
        raise _Refused(f"dtype {text[:20]!r} is not boolean, integer or float")
    return dtype


def _dataclass(name: str, fields: dict, depth: int, budget: Budget) -> Any:
    if name not in DATACLASSES:
        return Opaque(name, f"<{name} object>")
    module, _, qualname = name.rpartition(".")
    kind = getattr(importlib.import_module(module), qualname)
    values = {str(k): _from(v, depth + 1, budget) for k, v in fields.items()}
    try:
        return kind(**values)
    except Exception as exc:  # the class's own door refuses the fields
        return Opaque(name, f"<{qualname} refused: {describe_error(exc)[:150]}>")


def _tabulated(data: dict, depth: int, budget: Budget) -> Tabulated:
    inputs = _need(data, "inputs", list)
    outputs = _need(data, "outputs", list)
    if len(outputs) > len(inputs):
        raise _Refused("more answers than inputs")
    answers: dict[Any, Any] = {}
    for x, y in zip(inputs, outputs, strict=False):
        key = _key(_from(x, depth + 1, budget))
        if isinstance(y, dict) and y.get("$") == "raised":
            answers[key] = _raised(str(y.get("v", ""))[:400])
        elif isinstance(y, dict) and y.get("$") == "tooslow":
            answers[key] = TooSlow()
        else:
            answers[key] = _from(y, depth + 1, budget)
    inspected = data.get("inspected")
    if isinstance(inspected, dict) and inspected.get("$") == "raised":
        inspected = None
    elif inspected is not None:
        inspected = _from(inspected, depth + 1, budget)
    return Tabulated(str(data.get("name", "function")), answers, inspected)
