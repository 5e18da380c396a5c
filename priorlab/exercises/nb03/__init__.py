"""Checkers for the graded questions of notebook 03 (the multiplexor curriculum, Sec. 3.2, 4.1).

* :func:`q1`: which source a multiplexor hands control to at given learning steps (givens:
  :func:`q1_givens`), recomputed with :class:`priorlab.ecm.Multiplexor`;
* :func:`q2`: a multiplexor schedule written by the student, a function ``step -> source``
  (givens: :func:`q2_givens`), compared with :class:`~priorlab.ecm.Multiplexor` over many steps;
* :func:`q3`: a decomposition of the 4,000 games and a prediction of how it compares with tabula
  rasa, a "predict, then run" question: the check cell records it, :func:`q3_run` runs the
  notebook's own experiment with it (:func:`priorlab.experiments.tag.compare_curriculum`: the
  10 reported seeds, 2,500 evaluation games) and the cell then reveals the verdict
  (``check.reveal("q3")``, :func:`reveal`): the prediction is graded against the 95% t interval
  over seeds of the paired difference: ``"better"`` (above zero), ``"worse"`` (below zero) or
  ``"unclear"`` (it includes zero). Degenerate curricula (a throwaway increment, a restart of the
  same game, no easier sub-task), a near copy of the paper's own curriculum and a curriculum that
  plays a game setting twice are refused with the reason.

**Variants** (:mod:`priorlab.exercises.variants`): questions 1 and 2 (3 of the 6 points) draw
their multiplexor from the student's variant (``variant=None``: the published question);
question 3's truth is a measurement of the student's own design, the same question for all.

The notebook reads ``from priorlab.exercises import nb03 as check``; the checkers live in two
files: ``schedule.py`` (questions 1 and 2, the multiplexor's schedule, with the time limit and
the library check the student's function runs under) and ``curriculum.py`` (question 3 and its
measurement :func:`q3_measure`, which counts as the experiment having run).

Each checker prints one verdict (``Correct! ...`` or ``Not yet: ...`` with a hint), returns
``True`` or ``False`` and never raises, whatever it is handed.
"""

from __future__ import annotations

import sys
from typing import Any

from priorlab.exercises import questions
from priorlab.exercises.nb03.curriculum import (
    CHECK_SEEDS,
    MIN_INCREMENT_GAMES,
    NEAR_PAPER,
    PREDICTIONS,
    q3,
    q3_measure,
    q3_run,
)
from priorlab.exercises.nb03.schedule import (
    Q2_SECONDS_IN_ALL,
    Q2_SECONDS_PER_CALL,
    q1,
    q1_givens,
    q2,
    q2_givens,
)
from priorlab.exercises.variants import bind

__all__ = [
    "variant",
    "reveal",
    "q1_givens",
    "q2_givens",
    "q1",
    "q2",
    "q3",
    "q3_run",
    "q3_measure",
    "PREDICTIONS",
    "CHECK_SEEDS",
    "MIN_INCREMENT_GAMES",
    "NEAR_PAPER",
    "Q2_SECONDS_PER_CALL",
    "Q2_SECONDS_IN_ALL",
]

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(sys.modules[__name__])


def reveal(name: str, *context: Any, variant: int | None = None) -> bool:
    """The experiment of prediction ``name`` has run: its verdict on the recorded prediction.

    See :func:`priorlab.exercises.questions.reveal`; the notebook's run of question 3's
    curriculum ends with ``check.reveal("q3")``.
    """
    return questions.reveal(sys.modules[__name__], name, *context, variant=variant)
