"""Checkers for the graded questions of notebook 04 (skill mixing in the grid world, Sec. 4.2).

* ``q1``: a goal-homing Boltzmann row ``p(a|s) = exp(Q(s,a)/T) / sum exp(Q(s,a')/T)`` from given
  Q-values and a temperature (Sec. 4.2.2);
* ``q2``: the same row far from G at ``T = 1``, its largest probability (why GH is nearly flat);
* ``q3``: ``p_ECM = w^T p / sum w`` from given source rows and weights (Sec. 4.2.1);
* ``q4``: each action's probability under the paper's two selection rules on a state's
  ``p_ECM``;
* ``q5``: a skill of your own, "face the goal, then go", as a plain function, mixed with OA.

The notebook reads ``from priorlab.exercises import nb04 as check`` (and, in a student's own
edition, ``check = check.variant(seed)``); the checkers live in three files:

* ``givens.py``: the givens of questions 1-4 (``q1_givens(variant)``, ...), which the notebook
  prints: ``variant=None`` is the published question, an integer a student's own numbers, each
  draw checked to be a good question (:mod:`priorlab.exercises.variants`);
* ``by_hand.py``: the checkers of questions 1-4; each recomputes the truth from its own copy of
  the givens with the library (:class:`~priorlab.skills.gridworld.GoalHoming`,
  :class:`~priorlab.ecm.mixture.Mixture`, :func:`~priorlab.ecm.mixture.selection_probabilities`);
* ``skill.py``: question 5 (the same for everyone), and the runs it is graded on
  (:func:`skill_runs`, :func:`skill_table`: the grid-world runner on the same seeds as TRA and OA
  alone).

A checker prints one verdict, ``Correct! ...`` or ``Not yet: ...`` with a hint, returns ``True``
or ``False``, and never raises, whatever it is handed.
"""

from __future__ import annotations

import sys

from priorlab.exercises.nb04.by_hand import TOLERANCE, TOLERANCE_Q2, q1, q2, q3, q4
from priorlab.exercises.nb04.givens import q1_givens, q2_givens, q3_givens, q4_givens
from priorlab.exercises.nb04.skill import BUDGET, EXTRA_STARTS, RUNS, q5, skill_runs, skill_table
from priorlab.exercises.variants import bind

__all__ = [
    "variant",
    "q1_givens",
    "q2_givens",
    "q3_givens",
    "q4_givens",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
    "skill_runs",
    "skill_table",
    "TOLERANCE",
    "TOLERANCE_Q2",
    "RUNS",
    "BUDGET",
    "EXTRA_STARTS",
]

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(sys.modules[__name__])
