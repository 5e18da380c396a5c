"""Checkers for the graded questions of notebook 03 (the multiplexor curriculum, Sec. 3.2, 4.1).

* :func:`q1`: which source a multiplexor hands control to at given learning steps (givens:
  :func:`q1_givens`), recomputed with :class:`priorlab.ecm.Multiplexor`;
* :func:`q2`: a multiplexor schedule written by the student, a function ``step -> source``
  (givens: :func:`q2_givens`), compared with :class:`~priorlab.ecm.Multiplexor` over many steps;
* :func:`q3`: a decomposition of the 4,000 games and a prediction of how it compares with tabula
  rasa. The checker runs the notebook's own experiment (:func:`priorlab.experiments.tag.
  compare_curriculum`: the 10 reported seeds, 2,500 evaluation games) and grades the prediction
  against the 95% t interval over seeds of the paired difference: ``"better"`` (above zero),
  ``"worse"`` (below zero) or ``"unclear"`` (it includes zero). Degenerate curricula (a
  throwaway increment, a restart of the same game, no easier sub-task) are refused with the
  reason. A near copy of the paper's own curriculum and a curriculum that plays a game setting
  twice are refused too. :func:`q3_run` shows the measurement after the prediction is graded.

The notebook reads ``from priorlab.exercises import nb03 as check``; the checkers live in two
files: ``schedule.py`` (questions 1 and 2, the multiplexor's schedule, with the time limit and
the library check the student's function runs under) and ``curriculum.py`` (question 3, its
measurement :func:`measure_curriculum` and :func:`outcome`).

Each checker prints one verdict (``Correct! ...`` or ``Not yet: ...`` with a hint), returns
``True`` or ``False`` and never raises, whatever it is handed.
"""

from __future__ import annotations

from priorlab.exercises.nb03.curriculum import (
    CHECK_SEEDS,
    MIN_INCREMENT_GAMES,
    NEAR_PAPER,
    PREDICTIONS,
    measure_curriculum,
    outcome,
    q3,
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

__all__ = [
    "q1_givens",
    "q2_givens",
    "q1",
    "q2",
    "q3",
    "q3_run",
    "measure_curriculum",
    "outcome",
    "PREDICTIONS",
    "CHECK_SEEDS",
    "MIN_INCREMENT_GAMES",
    "NEAR_PAPER",
    "Q2_SECONDS_PER_CALL",
    "Q2_SECONDS_IN_ALL",
]
