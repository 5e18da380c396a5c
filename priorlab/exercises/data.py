"""An answer as data: what leaves a student's kernel, and what a checker is handed back.

A graded question is decided from the *values* of the student's answer variables, never from
anything else the kernel does (an output, an error, a flag; issue 21). :func:`to_data` turns an
answer into plain JSON-able data inside the kernel; :func:`from_data` turns that data back into
Python values in the grader's process, where the checker decides. The kernel's own check cells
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

import dataclasses
import importlib
import json
import math
import signal
import threading
from collections.abc import Callable, Sequence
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
    "to_data",
    "from_data",
    "dumps",
    "loads",
    "emit",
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


# --- to data (inside the student's kernel) -------------------------------------------------


class _Budget:
    """Counts the values an answer holds, against :data:`MAX_NODES`."""

    def __init__(self) -> None:
        self.left = MAX_NODES

    def take(self, n: int = 1) -> bool:
        self.left -= n
        return self.left >= 0


def _opaque(value: Any) -> dict[str, Any]:
    kind = type(value)
    try:
        text = repr(value)
    except Exception:  # a student's class may break repr()
        text = f"<{kind.__name__} object>"
    return {"$": "object", "type": f"{kind.__module__}.{kind.__qualname__}", "repr": text[:200]}


def _float(x: float) -> Any:
    if math.isfinite(x):
        return x
    return {"$": "float", "v": "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")}


def _int(x: int) -> Any:
    return x if -(2**63) <= x < 2**63 else {"$": "int", "v": str(x)[:400]}


def to_data(value: Any, probe: Probe | None = None) -> Any:
    """The answer ``value`` as JSON-able data (see the module docstring).

    Args:
        value: The answer, anything.
        probe: For a question whose answer is a function: the inputs to ask it.

    Returns:
        The data.
    """
    return _to(value, probe, 0, _Budget())


def _to(value: Any, probe: Probe | None, depth: int, budget: _Budget) -> Any:
    if not budget.take():
        return {"$": "toolarge", "what": f"more than {MAX_NODES:,} values"}
    if depth > MAX_DEPTH:
        return {"$": "toolarge", "what": f"nested deeper than {MAX_DEPTH} levels"}
    kind = type(value)
    if value is None or kind is bool:
        return value
    if kind is int:
        return _int(value)
    if kind is float:
        return _float(value)
    if kind is str:
        if len(value) > MAX_STRING:
            return {"$": "object", "type": "builtins.str", "repr": f"a string of {len(value):,}"}
        return value
    if isinstance(value, np.generic) and value.dtype.kind in _DTYPES:
        item = value.item()
        inner = _int(item) if value.dtype.kind in "iu" else item
        if value.dtype.kind == "f":
            inner = _float(item)
        return {"$": "np", "dtype": value.dtype.str, "v": inner}
    if kind is np.ndarray:
        if value.dtype.kind not in _DTYPES:
            return _opaque(value)
        if not budget.take(value.size):
            return {"$": "toolarge", "what": f"an array of {value.size:,} values"}
        flat = [_float(x) if isinstance(x, float) else x for x in value.ravel().tolist()]
        return {"$": "ndarray", "dtype": value.dtype.str, "shape": list(value.shape), "v": flat}
    if kind is list:
        return [_to(x, None, depth + 1, budget) for x in value]
    if kind is tuple:
        return {"$": "tuple", "v": [_to(x, None, depth + 1, budget) for x in value]}
    if kind is set or kind is frozenset:
        return {"$": kind.__name__, "v": [_to(x, None, depth + 1, budget) for x in value]}
    if kind is dict:
        return {
            "$": "dict",
            "v": [
                [_to(k, None, depth + 1, budget), _to(v, None, depth + 1, budget)]
                for k, v in value.items()
            ],
        }
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        name = f"{kind.__module__}.{kind.__qualname__}"
        if name in DATACLASSES:
            fields = {
                f.name: _to(getattr(value, f.name), None, depth + 1, budget)
                for f in dataclasses.fields(value)
                if f.init
            }
            return {"$": "dataclass", "type": name, "fields": fields}
    if probe is not None and callable(value) and not isinstance(value, type):
        return _ask(value, probe, budget)
    return _opaque(value)


def _describe_error(exc: BaseException) -> str:
    try:
        message = str(exc)
    except Exception:  # a student's exception class may break str()
        message = ""
    return f"{type(exc).__name__}: {message[:300]}" if message else type(exc).__name__


def _call_with_limit(fn: Callable[[Any], Any], x: Any, seconds: float) -> Any:
    """``fn(x)``, stopped with :class:`TooSlow` after ``seconds`` (main thread: SIGALRM)."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(
        signal, "setitimer"
    ):
        return fn(x)

    def alarm(signum: int, frame: Any) -> None:
        raise TooSlow

    previous = signal.signal(signal.SIGALRM, alarm)
    # repeat every 0.1 s after the first alarm, in case the student's code swallows one
    signal.setitimer(signal.ITIMER_REAL, seconds, 0.1)
    try:
        return fn(x)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _ask(fn: Callable[[Any], Any], probe: Probe, budget: _Budget) -> dict[str, Any]:
    """Ask ``fn`` each input of ``probe``; stop at the first call that is too slow."""
    import time

    outputs: list[Any] = []
    deadline = time.monotonic() + probe.seconds_in_all
    for x in probe.inputs:
        left = deadline - time.monotonic()
        try:
            if left <= 0:
                raise TooSlow
            got = _call_with_limit(fn, x, min(probe.seconds_per_call, left))
        except TooSlow:
            outputs.append({"$": "tooslow"})
            break
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # the student's code: report whatever it raises
            outputs.append({"$": "raised", "v": _describe_error(exc)})
            continue
        outputs.append(_to(got, None, 1, budget))
    name = getattr(fn, "__name__", type(fn).__name__)
    found = {
        "$": "function",
        "name": str(name)[:100],
        "inputs": list(probe.inputs[: len(outputs)]),
        "outputs": outputs,
    }
    if probe.inspect is not None:
        module, _, function = probe.inspect.partition(":")
        try:
            found["inspected"] = _to(
                getattr(importlib.import_module(module), function)(fn), None, 1, budget
            )
        except Exception as exc:  # an object too odd to inspect: judged by its answers
            found["inspected"] = {"$": "raised", "v": _describe_error(exc)}
    return found


def dumps(data: Any) -> str:
    """The data as JSON text (``nan``/``inf`` already tagged, so strict JSON)."""
    return json.dumps(data, allow_nan=False, separators=(",", ":"))


def emit(question: str, names: Sequence[str], namespace: dict[str, Any], probes: Any) -> None:
    """Send the answers of ``question`` out of the kernel (the grader's capture cell calls it).

    Args:
        question: ``"NN:qK"``.
        names: The answer variables, in the order of the checker's arguments.
        namespace: Where they live (the notebook's globals).
        probes: ``{name: Probe.as_data()}`` for the answers that are functions.
    """
    from IPython.display import publish_display_data

    answers = []
    for name in names:
        if name in namespace:
            probe = probes.get(name)
            answers.append(to_data(namespace[name], Probe.from_data(probe) if probe else None))
        else:
            answers.append({"$": "missing", "name": name})
    text = dumps({"question": question, "answers": answers})
    if len(text) > MAX_ANSWER_BYTES:
        text = dumps({"question": question, "toolarge": len(text)})
    publish_display_data(
        {ANSWER_MIME: json.loads(text), "text/plain": f"(the answer of {question}, for the grader)"}
    )


# --- from data (in the grader's process) ----------------------------------------------------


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
        return _from(data, 0, _Budget())
    except RecursionError:
        raise ValueError(f"the answer is nested deeper than {MAX_DEPTH} levels") from None
    except _Refused as exc:
        raise ValueError(str(exc)) from None


def _from(data: Any, depth: int, budget: _Budget) -> Any:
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


def _dataclass(name: str, fields: dict, depth: int, budget: _Budget) -> Any:
    if name not in DATACLASSES:
        return Opaque(name, f"<{name} object>")
    module, _, qualname = name.rpartition(".")
    kind = getattr(importlib.import_module(module), qualname)
    values = {str(k): _from(v, depth + 1, budget) for k, v in fields.items()}
    try:
        return kind(**values)
    except Exception as exc:  # the class's own door refuses the fields
        return Opaque(name, f"<{qualname} refused: {_describe_error(exc)[:150]}>")


def _tabulated(data: dict, depth: int, budget: _Budget) -> Tabulated:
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
