"""Checkers for the graded questions of notebook 06 (bad advice, adaptive weights, rivals, Sec. 6).

* ``q1``: predict, then run: which bad skill, mixed 1:1 with fixed weights, costs the most on
  the 25x25 world (graded against the library's run with the notebook's ``config``);
* ``q2``: one step of the adaptive ECM by hand: the weights ``w_j = g_j l_j(s)`` after it
  charges each source its losses at the state of :func:`adaptive_step_givens`;
* ``q3``: the probability of driving into the obstacle there, ``p_ECM(FWD|s)``, with the
  fixed weights and with the adaptive weights of ``q2``;
* ``q4``: the length of the greedy path of the naive-shaping task's optimal Q on 25x25
  (recomputed with :func:`~priorlab.experiments.ablations.shaped_optimal_q`);
* ``q5``: a plain-function CliffWalking skill that takes the 13-step path along the cliff
  (run in Gymnasium's own environment);
* ``q6``: predict, then run: which skill, mixed 1:1 with fixed weights, gives the better first
  10 CliffWalking episodes: the safe 17-step path or the 13-step edge path (recomputed with
  :func:`~priorlab.experiments.ablations.cliff_walking_comparison` and the checker's own copies
  of the two skills).

:func:`edge_path_note` prints a note where the student's ``edge_path`` is not yet the edge path,
so that the notebook's runs labelled "edge" are not mistaken for the reference's.

The notebook reads ``from priorlab.exercises import nb06 as check``; the checkers live in two
files: ``bad_advice.py`` (questions 1-4, in the grid world) and ``cliff_walking.py`` (questions
5 and 6, and the note). Givens of the by-hand questions live in ``bad_advice.py``
(``tests/test_claims_nb06.py`` checks that its skill rows are the 10x10 experiment's own); each
checker recomputes the truth from its own copy with the library. A checker prints one verdict,
``Correct! ...`` or ``Not yet: ...`` with a hint, returns ``True`` or ``False``, and never
raises, whatever it is handed.
"""

from __future__ import annotations

from priorlab.exercises.nb06.bad_advice import (
    BAD_SKILLS,
    TOLERANCE,
    adaptive_step_givens,
    q1,
    q2,
    q3,
    q4,
)
from priorlab.exercises.nb06.cliff_walking import (
    CLIFF_SKILLS,
    edge_path_note,
    q5,
    q6,
)

__all__ = [
    "BAD_SKILLS",
    "TOLERANCE",
    "adaptive_step_givens",
    "q1",
    "q2",
    "q3",
    "q4",
    "CLIFF_SKILLS",
    "edge_path_note",
    "q5",
    "q6",
]
