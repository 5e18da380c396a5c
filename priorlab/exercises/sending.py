"""Sending an answer out of a student's kernel: :func:`to_data`, and :func:`emit`.

The kernel side of :mod:`priorlab.exercises.data` (its module docstring describes the form):
:func:`to_data` turns an answer into JSON-able data, asking a function answer the inputs of its
:class:`~priorlab.exercises.data.Probe` one call at a time under a time limit, and
:func:`emit` (what the grader's capture cell calls) sends a question's answers out of the
kernel as one output of MIME type :data:`~priorlab.exercises.data.ANSWER_MIME`. This code runs
where the student's code runs, so it is trusted for nothing: whatever it sends is only an
answer, and the grader reads it with :func:`~priorlab.exercises.data.from_data`.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
import signal
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from priorlab.exercises.data import (
    ANSWER_MIME,
    DATACLASSES,
    MAX_ANSWER_BYTES,
    MAX_DEPTH,
    MAX_NODES,
    MAX_STRING,
    Budget,
    Probe,
    TooSlow,
    describe_error,
    dumps,
)

__all__ = ["to_data", "emit"]

_DTYPES = {"b", "i", "u", "f"}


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
    return _to(value, probe, 0, Budget())


def _to(value: Any, probe: Probe | None, depth: int, budget: Budget) -> Any:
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


def _ask(fn: Callable[[Any], Any], probe: Probe, budget: Budget) -> dict[str, Any]:
    """Ask ``fn`` each input of ``probe``; stop at the first call that is too slow."""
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
            outputs.append({"$": "raised", "v": describe_error(exc)})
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
            found["inspected"] = {"$": "raised", "v": describe_error(exc)}
    return found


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
