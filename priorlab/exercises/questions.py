"""A graded question: its checker, what its answers are, and the one path both verdicts take.

A checker is written once, as a function of the answer's *value* (``q1(answer)``), and
decorated with :func:`graded`, which says how many of its leading arguments are the answer
and how an answer that is a function is asked (a :class:`~priorlab.exercises.data.Probe`).
The decorated function is what a notebook's check cell calls: it turns the answer into data
and back (:mod:`priorlab.exercises.data`) before the checker sees it, exactly as the grader
does with the data that leaves a submission's kernel (:meth:`Question.grade`). So the hint a
student reads and the grade are one verdict on one value, and a checker never handles an
object a kernel made.

Arguments after the answers (a notebook's ``config``, ``worlds``, ``cliff_seeds``) are the
student's context: the check cell passes them, the grader does not (a question is graded on
the setting it states).
"""

from __future__ import annotations

import functools
import os
import types
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from priorlab.exercises.answers import collected, not_yet, say
from priorlab.exercises.data import Probe, Tabulated, from_data
from priorlab.exercises.predictions import BOOK, nbgrader_running
from priorlab.exercises.sending import to_data

__all__ = ["Question", "graded", "reveal", "HINT_SEED"]

#: Seed of the inputs a check cell asks a function answer (the grader draws its own).
HINT_SEED = 0


@dataclass(frozen=True)
class Question:
    """The rules of one graded question (made by :func:`graded`).

    Attributes:
        name: The checker's name, ``"qK"``.
        check: The checker itself, on answer values (it prints its verdict with
            :func:`~priorlab.exercises.answers.say` and returns whether the answer is right).
        answers: How many leading arguments of the checker are the answer.
        probes: ``argument index -> probe(rng, variant)``: how an answer that is a function is
            asked.
        prediction: For a prediction, whether an answer is a valid one (its form).
    """

    name: str
    check: Callable[..., bool]
    answers: int = 1
    probes: Mapping[int, Callable[[np.random.Generator, int | None], Probe]] = field(
        default_factory=dict
    )
    prediction: Callable[[Any], bool] | None = None

    def probe_data(
        self, rng: np.random.Generator, variant: int | None = None
    ) -> list[dict[str, Any] | None]:
        """The probe of each answer (``None`` where the answer is not a function), as data.

        Args:
            rng: Where the probe draws its inputs.
            variant: The question's variant (its givens may set the inputs).
        """
        return [
            self.probes[i](rng, variant).as_data() if i in self.probes else None
            for i in range(self.answers)
        ]

    def to_data(self, values: tuple[Any, ...], probes: list[dict[str, Any] | None]) -> list[Any]:
        """The answer values as data, functions asked on ``probes`` (:meth:`probe_data`)."""
        return [
            to_data(v, Probe.from_data(p) if p else None)
            for v, p in zip(values, probes, strict=True)
        ]

    def values(self, answers: list[Any], probes: list[dict[str, Any] | None]) -> list[Any]:
        """The answer values of data; a function's ``inputs`` are those the asker's probe drew.

        Raises:
            ValueError: If the data cannot be read, or there are not :attr:`answers` of them.
        """
        if len(answers) != self.answers:
            raise ValueError(f"expected {self.answers} answer(s), got {len(answers)}")
        values = [from_data(a) for a in answers]
        for value, probe in zip(values, probes, strict=True):
            if isinstance(value, Tabulated) and probe is not None:
                value.inputs = tuple(probe["inputs"])
        return values

    def grade(
        self,
        answers: list[Any],
        probes: list[dict[str, Any] | None],
        predictions: str = "recorded",
        **context: Any,
    ) -> tuple[bool, str]:
        """The verdict on answers that came as data: whether right, and the verdict's text.

        Args:
            answers: One datum per answer (:func:`~priorlab.exercises.sending.to_data`'s form).
            probes: The probes the grader asked the answers with (:meth:`probe_data`).
            predictions: For a prediction: ``"recorded"`` (right or wrong) or ``"made"``
                (a valid prediction earns the points; :data:`~priorlab.exercises.predictions.
                MODES`).
            **context: Keyword arguments of the checker (``variant``, when there are variants).

        Returns:
            ``(right, text)``; data that cannot be read is a wrong answer that says why.
        """
        try:
            values = self.values(answers, probes)
        except ValueError as exc:
            return False, f"Not yet: the answer could not be read ({exc})."
        if self.prediction is not None and predictions == "made":
            if self.prediction(values[0]):
                return True, (
                    f"Prediction made: {values[0]!r} (by the course's setting, a prediction "
                    "earns its points for being made)."
                )
        with collected() as lines:
            try:
                right = bool(self.check(*values, **context))
            except Exception as exc:  # a checker never raises; say so if one does
                lines.append(f"Not yet: the checker failed on this answer ({type(exc).__name__}).")
                right = False
        return right, "\n".join(lines)


def graded(
    answers: int = 1,
    probes: Mapping[int, Callable[[np.random.Generator, int | None], Probe]] | None = None,
    prediction: Callable[[Any], bool] | None = None,
) -> Callable[[Callable[..., bool]], Callable[..., bool]]:
    """Make ``check`` a graded question's checker (see the module docstring).

    Args:
        answers: How many leading arguments are the answer.
        probes: ``argument index -> probe(rng, variant)`` for answers that are functions.
        prediction: For a "predict, then run" question: whether an answer is a valid
            prediction (its form, not whether it is right). The check cell then records it and
            waits for the experiment (:mod:`priorlab.exercises.predictions`).

    Returns:
        A decorator. The decorated checker takes the same arguments, passes its answers
        through data and back (functions asked on the probe drawn with :data:`HINT_SEED`),
        and has the attribute ``question``, the :class:`Question`. Under ``nbgrader validate``
        a wrong answer raises ``AssertionError`` after its hint, so that validation fails.
    """

    def decorate(check: Callable[..., bool]) -> Callable[..., bool]:
        question = Question(check.__name__, check, answers, dict(probes or {}), prediction)

        @functools.wraps(check)
        def checker(*args: Any, **kwargs: Any) -> bool:
            head, rest = args[:answers], args[answers:]
            if len(head) < answers:  # an answer given by keyword: read it from there
                return check(*args, **kwargs)
            probes = question.probe_data(np.random.default_rng(HINT_SEED), kwargs.get("variant"))
            try:
                values = question.values(question.to_data(tuple(head), probes), probes)
            except ValueError as exc:
                return not_yet(f"the answer could not be read ({exc}).")
            if prediction is not None and not nbgrader_running():
                return _predicted(question, check.__module__, values, rest, kwargs)
            right = bool(check(*values, *rest, **kwargs))
            if not right and os.environ.get("NBGRADER_EXECUTION") == "validate":
                raise AssertionError(f"{check.__name__}: not right yet (see the hint above)")
            return right

        checker.question = question  # type: ignore[attr-defined]
        return checker

    return decorate


def _predicted(
    question: Question, module: str, values: list[Any], rest: tuple, kwargs: dict
) -> bool:
    """A prediction's check cell: record it before its experiment, judge it after."""
    key = (module, question.name, kwargs.get("variant"))
    if key not in BOOK.ran:
        if not question.prediction(values[0]):  # type: ignore[misc]
            return bool(question.check(*values, *rest, **kwargs))  # its hint on the form
        BOOK.record(key, values[0])
        say(
            f"Prediction recorded: {values[0]!r}. Its verdict comes with the experiment's "
            "result, below."
        )
        return False
    if key not in BOOK.recorded:
        say(
            "(No prediction was recorded before the experiment ran in this kernel; this one "
            "comes after its result.)"
        )
        return bool(question.check(*values, *rest, **kwargs))
    recorded = BOOK.recorded[key]
    if recorded != values[0]:
        say(f"(Judged on your prediction as recorded before the experiment: {recorded!r}.)")
    return bool(question.check(recorded, *rest, **kwargs))


def reveal(module: types.ModuleType, name: str, *context: Any, variant: Any = None) -> bool:
    """The experiment of prediction ``name`` has run: its verdict on the recorded prediction.

    The notebook's experiment cell calls it (as ``check.reveal("q7", config)``).

    Args:
        module: The checker module.
        name: The question (``"q7"``).
        *context: The checker's context arguments (the notebook's ``config``, ...).
        variant: The question's variant (a :class:`~priorlab.exercises.variants.Checker`
            passes the student's).

    Returns:
        Whether the recorded prediction is right (``False`` if none was recorded).
    """
    checker = getattr(module, name)
    key = (checker.question.check.__module__, name, variant)
    BOOK.mark_ran(key)
    if key not in BOOK.recorded:
        say(
            f"(Question {name[1:]}: no prediction was recorded before this run; run its check "
            "cell first next time.)"
        )
        return False
    extra = {} if variant is None else {"variant": variant}
    return bool(checker.question.check(BOOK.recorded[key], *context, **extra))
