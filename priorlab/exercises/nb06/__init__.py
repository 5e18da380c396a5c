"""Checkers for the graded questions of notebook 06 (bad advice, adaptive weights, rivals, Sec. 6).

* ``q1``: predict, then run: which bad skill, mixed 1:1 with fixed weights, costs the most on
  the 25x25 world;
* ``q2``: one step of the adaptive ECM by hand: the weights ``w_j = g_j l_j(s)`` after it
  charges each source its losses at the state of ``q2_givens``;
* ``q3``: the probability of driving into the obstacle, ``p_ECM(FWD|s)``, with the fixed
  weights and after the adaptive step, at the state of ``q3_givens``;
* ``q4``: the greedy path length and the value at S of the optimal Q of the naive-shaping task
  of ``q4_givens`` (recomputed with :func:`~priorlab.experiments.ablations.shaped_optimal_q`);
* ``q5``: a plain-function CliffWalking skill that takes the 13-step path along the cliff
  (run in Gymnasium's own environment);
* ``q6``: predict, then run: which skill, mixed 1:1 with fixed weights, gives the better first
  10 CliffWalking episodes: the safe 17-step path or the 13-step edge path.

The notebook reads ``from priorlab.exercises import nb06 as check`` (and, in a student's own
edition, ``check = check.variant(seed)``: questions 2, 3 and 4 then draw the student's own
numbers, :mod:`priorlab.exercises.variants`; the others are the same for everyone).

**Predictions** (questions 1 and 6, :mod:`priorlab.exercises.predictions`): the check cell, run
before the experiment, records the prediction and says nothing of right or wrong; the
experiment's cell ends with ``check.reveal("q1", config, worlds, seed)`` (``check.reveal("q6",
cliff_seeds, seed)``), which prints the verdict on the prediction as recorded.

**The stated setting** (issue 23): questions 1, 4 and 6 are about the setting the notebook
states (``gw.GridConfig()``, ``ab.paper_worlds()``, seed 0, 4 CliffWalking runs per agent), and
are checked there whatever the notebook's ``config``, ``worlds``, ``seed`` or ``cliff_seeds``
have become; a check cell that passes changed ones prints a note saying so, and the numbers a
check prints name the setting they are of. Question 4 is asked on :func:`q4_setup`, the stated
setting's world.

The checkers live in four files: ``bad_advice.py`` (question 1), ``adaptive_step.py``
(questions 2 and 3), ``shaping.py`` (question 4) and ``cliff_walking.py`` (questions 5 and 6,
and :func:`edge_path_note`, which prints a note where the student's ``edge_path`` is not yet
the edge path, so that the notebook's runs labelled "edge" are not mistaken for the
reference's). Each checker recomputes the truth from its own copy of the givens with the
library, prints one verdict, ``Correct! ...`` or ``Not yet: ...`` with a hint, returns ``True``
or ``False``, and never raises, whatever it is handed.
"""

from __future__ import annotations

import sys
from typing import Any

from priorlab.exercises import questions
from priorlab.exercises.nb06.adaptive_step import TOLERANCE, q2, q2_givens, q3, q3_givens
from priorlab.exercises.nb06.bad_advice import BAD_SKILLS, q1
from priorlab.exercises.nb06.cliff_walking import CLIFF_SEEDS, CLIFF_SKILLS, edge_path_note, q5, q6
from priorlab.exercises.nb06.shaping import q4, q4_givens, q4_setup
from priorlab.exercises.variants import bind

__all__ = [
    "variant",
    "reveal",
    "BAD_SKILLS",
    "TOLERANCE",
    "q1",
    "q2_givens",
    "q2",
    "q3_givens",
    "q3",
    "q4_givens",
    "q4_setup",
    "q4",
    "CLIFF_SEEDS",
    "CLIFF_SKILLS",
    "edge_path_note",
    "q5",
    "q6",
]

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(sys.modules[__name__])


def reveal(name: str, *context: Any, variant: int | None = None) -> bool:
    """The experiment of prediction ``name`` has run: its verdict on the recorded prediction.

    See :func:`priorlab.exercises.questions.reveal`; the notebook's experiment cells call
    ``check.reveal("q1", config, worlds, seed)`` and ``check.reveal("q6", cliff_seeds, seed)``.
    """
    return questions.reveal(sys.modules[__name__], name, *context, variant=variant)
