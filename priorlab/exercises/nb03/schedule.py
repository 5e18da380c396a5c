"""Questions 1 and 2 of notebook 03: the multiplexor's schedule (Sec. 3.2).

* :func:`q1`: which source a multiplexor hands control to at given learning steps (givens:
  :func:`q1_givens`), recomputed with :class:`priorlab.ecm.Multiplexor`;
* :func:`q2`: a multiplexor schedule written by the student, a function ``step -> source``
  (givens: :func:`q2_givens`), compared with :class:`~priorlab.ecm.Multiplexor` over many
  steps. The student's function is refused if it asks the library's multiplexor, and each call
  runs under a time limit (:func:`_call_with_limit`); whatever it raises is reported.

**Variants** (:mod:`priorlab.exercises.variants`): ``variant=None`` is the published question;
an integer draws the question's own multiplexor (and question 1's steps), redrawn until the
usual slips (another source first, turns one step too long or short, the periods read in the
cycle's order) give other answers.
"""

from __future__ import annotations

import types
from functools import partial
from typing import Any

import numpy as np

from priorlab.ecm.multiplexor import Multiplexor, active_source
from priorlab.exercises.answers import describe, not_yet, say
from priorlab.exercises.data import Probe, Tabulated, TooSlow
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import variant_rng

#: Seconds a single call of the student's schedule may take in question 2 (the checked steps go
#: up to 2**40: a schedule that steps through ``t`` one at a time would never finish).
Q2_SECONDS_PER_CALL = 1.0
#: Seconds all the calls of question 2's check may take together.
Q2_SECONDS_IN_ALL = 10.0


def _is_int(x: Any) -> bool:
    """An integer (Python or NumPy), not a bool and not a float."""
    return isinstance(x, int | np.integer) and not isinstance(x, bool | np.bool_)


def _describe(exc: BaseException) -> str:
    """``Type: message`` of an exception raised by the student's code, whatever its ``str``."""
    try:
        message = str(exc)
    except Exception:  # a student's exception class may break str()
        message = "(no message)"
    return f"{type(exc).__name__}: {message}" if message else type(exc).__name__


# ---------------------------------------------------------------------------------------------
# Question 1: the active source at given steps.


def q1_givens(variant: int | None = None) -> dict[str, Any]:
    """The multiplexor of question 1 and the learning steps asked about.

    Args:
        variant: The question's variant (``None``: the published question).

    Returns:
        ``{"periods": ..., "start": ..., "steps": ...}``. Published: ``periods = (4, 3, 5)``,
        ``start = 1``, ``steps = (2, 3, 8, 12, 59, 1000)``: source 0 (the learner) holds
        control for 4 steps, prior A (source 1) for 3, prior B (source 2) for 5, and prior A
        is in control at step 0. A variant draws periods in ``2..7``, a start and six steps
        (two in the first cycle, two in the next four, one in ``[40, 200)``, one in
        ``[500, 5000)``) until every source is in control at one of them at least and every
        slip (:func:`_slips`) gets at least two of them wrong.
    """
    if variant is None:
        return {"periods": (4, 3, 5), "start": 1, "steps": (2, 3, 8, 12, 59, 1000)}
    rng = variant_rng(variant)
    while True:
        periods = tuple(int(p) for p in rng.integers(2, 8, size=3))
        start, cycle = int(rng.integers(0, 3)), sum(periods)
        steps = {
            *(int(t) for t in rng.integers(0, cycle, size=2)),
            *(int(t) for t in rng.integers(cycle, 5 * cycle, size=2)),
            int(rng.integers(40, 200)),
            int(rng.integers(500, 5000)),
        }
        if len(steps) == 6 and _q1_good(periods, start, tuple(sorted(steps))):
            return {"periods": periods, "start": start, "steps": tuple(sorted(steps))}


def _active(periods: tuple[int, ...], start: int, steps: tuple[int, ...]) -> list[int]:
    """The sources :class:`~priorlab.ecm.Multiplexor` hands control to at ``steps``."""
    mux = Multiplexor(periods=periods, start=start)
    return [mux.active(t) for t in steps]


def _slips(periods: tuple[int, ...], start: int) -> list[tuple[tuple[int, ...], int]]:
    """The multiplexors of the usual slips: ``(periods, start)`` of each.

    Another source first; every turn one step too long, or too short; the periods read in the
    order of the turns (the first turn lasting ``periods[0]``, whoever holds it).
    """
    n = len(periods)
    turns = [(start + k) % n for k in range(n)]
    in_turn_order = [0] * n
    for k, j in enumerate(turns):
        in_turn_order[j] = periods[k]
    slips = [(periods, s) for s in range(n) if s != start]
    slips.append((tuple(p + 1 for p in periods), start))
    if min(periods) > 1:
        slips.append((tuple(p - 1 for p in periods), start))
    if tuple(in_turn_order) != tuple(periods):
        slips.append((tuple(in_turn_order), start))
    return slips


def _q1_good(periods: tuple[int, ...], start: int, steps: tuple[int, ...]) -> bool:
    """Every source answers at least one step; every slip gets at least two steps wrong."""
    truth = _active(periods, start, steps)
    if len(set(truth)) < len(periods):
        return False
    for slip_periods, slip_start in _slips(periods, start):
        slipped = _active(slip_periods, slip_start, steps)
        if sum(a != b for a, b in zip(truth, slipped, strict=True)) < 2:
            return False
    return True


@graded()
def q1(active_at: Any, variant: int | None = None) -> bool:
    """Question 1: the source in control at each step of :func:`q1_givens` (a list of ints).

    Args:
        active_at: One source index per step, in the order of ``q1_givens()["steps"]``: a list
            or tuple of ints, or a 1-D NumPy array of integers.
        variant: The question's variant (:func:`q1_givens`).

    Returns:
        Whether every index is the one :class:`~priorlab.ecm.Multiplexor` gives.
    """
    g = q1_givens(variant)
    steps = g["steps"]
    mux = Multiplexor(periods=g["periods"], start=g["start"])
    truth = [mux.active(t) for t in steps]
    if isinstance(active_at, np.ndarray):
        if active_at.ndim != 1 or active_at.dtype.kind not in "iu":
            return not_yet(
                f"give a list of {len(steps)} source indices (ints); an array must be "
                f"1-D and of integers, not of shape {active_at.shape} and dtype {active_at.dtype}."
            )
        active_at = active_at.tolist()
    if not isinstance(active_at, list | tuple):
        return not_yet(
            f"give a list of {len(steps)} source indices (ints), "
            f"not {describe(active_at, limit=None)}."
        )
    if len(active_at) != len(steps):
        return not_yet(
            f"give one source index per step: {len(steps)} of them (steps {steps}), "
            f"not {len(active_at)}."
        )
    bad = [x for x in active_at if not _is_int(x)]
    if bad:
        return not_yet(
            f"each entry must be a source index 0, 1 or 2 (an int), "
            f"not {describe(bad[0], limit=None)}."
        )
    wrong = sum(int(x) != y for x, y in zip(active_at, truth, strict=True))
    if wrong:
        return not_yet(
            f"{wrong} of {len(steps)} are wrong. Write out one cycle: which source "
            f"starts, how long each holds control, and where each step falls in its cycle "
            f"(step mod the cycle's length)."
        )
    say(f"Correct! The cycle is {mux.cycle} steps long, starting with source {mux.start}: {truth}.")
    return True


# ---------------------------------------------------------------------------------------------
# Question 2: a schedule written by the student.


def q2_givens(variant: int | None = None) -> dict[str, Any]:
    """The multiplexor whose schedule question 2 asks for.

    Args:
        variant: The question's variant (``None``: the published question).

    Returns:
        ``{"periods": ..., "start": ...}``. Published: ``periods = (6, 2, 3)``, ``start = 2``:
        the learner (source 0) 6 steps, prior A (source 1) 2 steps, prior B (source 2) 3 steps;
        prior B is in control at step 0. A variant draws three different periods in ``1..8``
        (so that periods given to the wrong sources give another schedule), a cycle of at
        least 6 steps, and a start.
    """
    if variant is None:
        return {"periods": (6, 2, 3), "start": 2}
    rng = variant_rng(variant)
    while True:
        periods = tuple(int(p) for p in rng.choice(np.arange(1, 9), size=3, replace=False))
        if sum(periods) >= 6:
            return {"periods": periods, "start": int(rng.integers(0, 3))}


def schedule_probe(rng: np.random.Generator, variant: int | None = None) -> Probe:
    """The steps question 2 asks the schedule: fifty whole cycles, and far-away steps.

    The far steps are two cycles after each of three bases drawn from ``rng`` near ``10**6``,
    ``10**9`` and ``2**40`` (the grader draws its own, so no table of known steps passes).

    Args:
        rng: The generator of the far bases.
        variant: The question's variant (its periods set the cycle).

    Returns:
        The probe: the steps, :data:`Q2_SECONDS_PER_CALL` per call, :data:`Q2_SECONDS_IN_ALL`
        in all, and :func:`uses_library` to report whether the function asks the library.
    """
    g = q2_givens(variant)
    cycle = sum(g["periods"])
    near = list(range(50 * cycle + 7))
    bases = [int(b + rng.integers(0, b // 4)) for b in (10**6, 10**9, 2**40)]
    far = [base + k for base in bases for k in range(2 * cycle)]
    return Probe(
        tuple(near + far),
        Q2_SECONDS_PER_CALL,
        Q2_SECONDS_IN_ALL,
        inspect="priorlab.exercises.nb03.schedule:uses_library",
    )


#: Names whose use in the schedule's code means it asks the library instead of computing.
_LIBRARY_NAMES = frozenset({"Multiplexor", "active_source", "_multiplexor", "weights_at"})


def _is_library(obj: Any) -> bool:
    """Whether ``obj`` is the library's multiplexor (class, instance, rule or its methods)."""
    if obj is Multiplexor or obj is active_source or isinstance(obj, Multiplexor):
        return True
    if isinstance(obj, types.MethodType) and isinstance(obj.__self__, Multiplexor):
        return True
    if getattr(obj, "py_func", None) is active_source:  # numba.njit(active_source)
        return True
    if isinstance(obj, types.ModuleType):
        return obj.__name__.startswith("priorlab.ecm")
    return False


def _code_names(code: types.CodeType) -> set[str]:
    """Global and attribute names a code object and the functions nested in it use."""
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _code_names(const)
    return names


def _uses_library(fn: Any, depth: int = 0) -> bool:
    """Whether the schedule ``fn`` calls the library's multiplexor, directly or one level down.

    Looks at ``fn`` itself, a ``functools.partial``'s function and arguments, a bound method's
    object, and for a Python function the names its code uses (``co_names``, nested functions
    included), the objects those names refer to in its globals, its closure and its defaults;
    Python functions it refers to are followed a few levels down.
    """
    if depth > 3:
        return False
    if _is_library(fn):
        return True
    if isinstance(fn, partial):
        parts = [fn.func, *fn.args, *fn.keywords.values()]
        return any(_uses_library(x, depth + 1) for x in parts)
    if isinstance(fn, types.MethodType):
        return _uses_library(fn.__func__, depth + 1) or _is_library(fn.__self__)
    code = getattr(fn, "__code__", None)
    if not isinstance(code, types.CodeType):
        return False
    names = _code_names(code)
    if names & _LIBRARY_NAMES:
        return True
    space = getattr(fn, "__globals__", {})
    referred = [space[n] for n in names if n in space]
    referred += [c.cell_contents for c in (fn.__closure__ or ()) if _has_contents(c)]
    referred += list(fn.__defaults__ or ()) + list((fn.__kwdefaults__ or {}).values())
    for obj in referred:
        if _is_library(obj):
            return True
        if isinstance(obj, types.FunctionType | partial | types.MethodType) and _uses_library(
            obj, depth + 1
        ):
            return True
    return False


def _has_contents(cell: Any) -> bool:
    try:
        cell.cell_contents  # noqa: B018 (an empty cell raises ValueError)
    except ValueError:
        return False
    return True


def uses_library(fn: Any) -> bool:
    """Whether the schedule ``fn`` calls the library's multiplexor (run in the student's kernel).

    The kernel's word only: a student who hides the call gets past it, and the question's
    points still need the right answers on the grader's steps.

    Args:
        fn: The student's schedule.

    Returns:
        What :func:`_uses_library` finds (``False`` for an object too odd to inspect).
    """
    try:
        return bool(_uses_library(fn))
    except Exception:  # an object too odd to inspect: judge it by its answers alone
        return False


@graded(probes={0: schedule_probe})
def q2(schedule: Any, variant: int | None = None) -> bool:
    """Question 2: a function ``schedule(step) -> source index`` for :func:`q2_givens`.

    The function is asked the steps of :func:`schedule_probe` (fifty whole cycles and steps
    far beyond them) where it runs, and compared with :class:`~priorlab.ecm.Multiplexor` on its
    answers. A function that uses the library's multiplexor (``Multiplexor``,
    ``active_source``) is refused (:func:`uses_library`): the question asks for the rule in
    arithmetic on ``t``. Each call may take at most :data:`Q2_SECONDS_PER_CALL`, all of them
    :data:`Q2_SECONDS_IN_ALL`.

    Args:
        schedule: The student's function of one int (it arrives as a
            :class:`~priorlab.exercises.data.Tabulated` of its answers).
        variant: The question's variant (:func:`q2_givens`).

    Returns:
        Whether it agrees with the multiplexor on every step checked.
    """
    g = q2_givens(variant)
    mux = Multiplexor(periods=g["periods"], start=g["start"])
    if not isinstance(schedule, Tabulated):
        return not_yet(
            "give a function of the step, def schedule(t): ..., "
            f"not {describe(schedule, limit=None)}."
        )
    if schedule.inspected is True:
        return not_yet(
            "your schedule uses the library's multiplexor (Multiplexor or "
            "active_source); write the rule yourself, with arithmetic on t: the cycle's length, "
            "t % cycle, and which source holds which positions of the cycle."
        )
    for t in schedule.inputs:
        try:
            got = schedule(t)
        except TooSlow:
            return not_yet(
                f"schedule({t:,}) took too long (each call may take "
                f"{Q2_SECONDS_PER_CALL:g} s, all of them {Q2_SECONDS_IN_ALL:g} s). The steps go "
                f"up to 2**40: do not step through t one at a time; use t % cycle, the position "
                f"of t in the {mux.cycle}-step cycle."
            )
        except KeyError:
            return not_yet(f"schedule({t}) gave no answer.")
        except Exception as exc:  # what the student's function raised, as it travelled
            return not_yet(f"schedule({t}) raised {_describe(exc)}.")
        if not _is_int(got):
            return not_yet(
                f"schedule({t}) returned {describe(got, limit=None)}; "
                "return a source index (an int)."
            )
        if got != mux.active(t):
            return not_yet(
                f"schedule({t}) = {int(got)}, but source {mux.active(t)} is in control "
                f"at step {t}. Which source holds control at step 0, and for how many steps? "
                f"Where does step {t} fall in the {mux.cycle}-step cycle?"
            )
    say(
        f"Correct! Your schedule agrees with Multiplexor(periods={g['periods']}, "
        f"start={g['start']}) on every step checked."
    )
    return True
