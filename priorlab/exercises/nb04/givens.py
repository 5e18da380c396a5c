"""The givens of notebook 04's questions 1-4, one set per variant (issue 22).

``variant=None`` gives the published question, the numbers every edition without a roster
prints; an integer draws the question's own numbers from
:func:`~priorlab.exercises.variants.variant_rng`, redrawing (from the same generator) until the
draw is a good question:

* question 1: goal homing's Q-values ``gamma ** (k_a - 1)`` of one state (the best action, the
  distances ``k_a`` and ``gamma`` drawn) and a temperature below 1; the row at that temperature
  is far from uniform, from one-hot and from the row at ``T = 1``;
* question 2: a state far from G (distances and ``gamma`` drawn) at the paper's ``T = 1``; the
  largest probability lies clearly above 1/3 and apart from the off-by-one slip ``gamma ** k``;
* questions 3 and 4: three sources' rows (the learner's greedy action, OA's advice, a weak GH
  lean) and the ECM weights, and (question 4) an epsilon other than the notebook's; ``p_ECM``
  has one clear greedy action, and the plain average is another row.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture
from priorlab.exercises.variants import variant_rng
from priorlab.experiments.gridworld import GridConfig
from priorlab.skills.gridworld import softmax

__all__ = [
    "GAMMAS",
    "Q1_TEMPERATURES",
    "WEIGHTS",
    "EPSILONS",
    "CLEAR_GAP",
    "q1_givens",
    "q2_givens",
    "q3_givens",
    "q4_givens",
]

#: The discounts a variant's goal homing may have learned with (the notebook's is 0.9).
GAMMAS = (0.85, 0.9, 0.95)
#: Question 1's temperatures (all below the paper's 1: a sharper GH).
Q1_TEMPERATURES = (0.05, 0.08, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5)
#: The ECM weights a variant of questions 3 and 4 draws from.
WEIGHTS = (0.5, 1.0, 1.5, 2.0, 3.0)
#: Question 4's epsilons (never the notebook's ``GridConfig().rule_epsilon``, so the slip shows).
EPSILONS = (0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4)
#: The least lead of ``p_ECM``'s greedy action over the next (questions 3 and 4), and the least
#: gap between a truth and a slip the hints name: twice the 3-decimal tolerance, and more.
CLEAR_GAP = 0.01

#: A variant's rows of OA: the cell ahead free (FWD), or blocked (one turn, or a tie of both).
_OA_ROWS = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.5, 0.5))


def _distances(rng: np.random.Generator, low: int, high: int) -> tuple[int, int, int]:
    """Actions to G after FWD, CW, CCW first: one starts a shortest path, the others 1-3 more."""
    best = int(rng.integers(low, high + 1))
    extra = [int(d) for d in rng.choice([1, 2, 3], size=2, replace=False)]
    k = [0, 0, 0]
    first = int(rng.integers(3))
    k[first] = best
    others = [a for a in range(3) if a != first]
    for a, d in zip(others, extra, strict=True):
        k[a] = best + d
    return k[0], k[1], k[2]


def _q_values(gamma: float, k: tuple[int, int, int]) -> tuple[float, float, float]:
    """``gamma ** (k - 1)`` per action, to 4 decimals (as printed)."""
    q = [round(gamma ** (ka - 1), 4) for ka in k]
    return q[0], q[1], q[2]


def q1_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 1: the GH Q-values of one state of the homing world, and a temperature.

    With ``alpha = 1`` and exact values, ``Q(s, a) = gamma ** (k_a - 1)`` where ``k_a`` is the
    number of actions to G when ``a`` is taken first.

    Args:
        variant: The question's variant (``None``: the published question, ``k = (4, 3, 5)``
            for (FWD, CW, CCW), ``gamma = 0.9``, ``T = 0.1``).

    Returns:
        ``q`` (the Q-values of FWD, CW, CCW, to 4 decimals), ``temperature``, ``gamma`` and
        ``actions_to_goal`` (the ``k_a``). A variant's row at ``temperature`` has every entry
        more than :data:`CLEAR_GAP` from 0, 1 and 1/3, and differs from the row at ``T = 1``.
    """
    if variant is None:
        return {
            "q": (0.729, 0.81, 0.6561),
            "temperature": 0.1,
            "gamma": 0.9,
            "actions_to_goal": (4, 3, 5),
        }
    rng = variant_rng(variant)
    while True:
        gamma = float(rng.choice(GAMMAS))
        k = _distances(rng, 2, 8)
        temperature = float(rng.choice(Q1_TEMPERATURES))
        q = _q_values(gamma, k)
        row = softmax(np.array(q), temperature)
        flat = softmax(np.array(q), 1.0)
        if (
            row.min() > CLEAR_GAP
            and row.max() < 1.0 - CLEAR_GAP
            and np.all(np.abs(row - 1.0 / 3.0) > CLEAR_GAP)
            and np.abs(row - flat).max() > CLEAR_GAP
        ):
            return {"q": q, "temperature": temperature, "gamma": gamma, "actions_to_goal": k}


def q2_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 2: a state far from G, given as actions to G after each first action.

    Args:
        variant: The question's variant (``None``: the published question, ``gamma = 0.9``,
            20, 21 and 23 actions after FWD, CW and CCW).

    Returns:
        ``gamma``, ``actions_to_goal`` (after FWD, CW, CCW first) and ``temperature`` (the
        paper's 1). A variant's largest probability lies between ``1/3 + 0.0005`` and 0.345,
        and more than 0.00025 (2.5 times the tolerance) from the row of ``gamma ** k``.
    """
    if variant is None:
        return {"gamma": 0.9, "actions_to_goal": (20, 21, 23), "temperature": 1.0}
    rng = variant_rng(variant)
    while True:
        gamma = float(rng.choice(GAMMAS))
        k = _distances(rng, 12, 30)
        exponents = np.array(k, dtype=float)
        truth = softmax(gamma ** (exponents - 1.0), 1.0).max()
        slip = softmax(gamma**exponents, 1.0).max()
        if 1.0 / 3.0 + 5e-4 < truth < 0.345 and abs(truth - slip) > 2.5e-4:
            return {"gamma": gamma, "actions_to_goal": k, "temperature": 1.0}


def _mixture_is_clear(p_sources: np.ndarray, weights: np.ndarray) -> bool:
    """``p_ECM`` has one greedy action ahead by :data:`CLEAR_GAP`; the plain average differs."""
    p = Mixture(weights).distribution(p_sources)
    top = np.sort(p)
    plain = p_sources.mean(axis=0)
    return bool(top[-1] - top[-2] > CLEAR_GAP and np.abs(p - plain).max() > CLEAR_GAP)


def _draw_sources(rng: np.random.Generator) -> dict[str, Any]:
    """A state in the middle of learning: the learner's greedy action, OA's row, a weak GH lean."""
    while True:
        learner = np.zeros(3)
        learner[int(rng.integers(3))] = 1.0
        oa = _OA_ROWS[int(rng.integers(len(_OA_ROWS)))]
        a, b = (int(x) for x in rng.integers(25, 46, size=2))
        gh = (a / 100, b / 100, (100 - a - b) / 100)
        weights = tuple(float(w) for w in rng.choice(WEIGHTS, size=3))
        rows = np.array([learner, oa, gh])
        if 0.25 <= gh[2] <= 0.45 and len(set(gh)) == 3 and len(set(weights)) > 1:
            if _mixture_is_clear(rows, np.array(weights)):
                return {
                    "sources": ("p_0 (learner)", "OA", "GH"),
                    "p_sources": tuple(tuple(float(x) for x in r) for r in rows),
                    "weights": weights,
                }


def q3_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 3: the three sources' rows ``p_j(.|s)`` over (FWD, CW, CCW) and the weights.

    Args:
        variant: The question's variant (``None``: the published question: the learner's
            greedy CCW, OA's CW, GH's lean ``(0.30, 0.31, 0.39)``, weights ``(1, 1, 2)``).

    Returns:
        ``sources`` (their names), ``p_sources`` (one row per source) and ``weights``. A
        variant's learner is one-hot, OA's row one of its four kinds, GH's a two-decimal row of
        distinct entries in ``[0.25, 0.45]``, the weights in :data:`WEIGHTS`, not all equal.
    """
    if variant is None:
        return {
            "sources": ("p_0 (learner)", "OA", "GH"),
            "p_sources": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.30, 0.31, 0.39)),
            "weights": (1.0, 1.0, 2.0),
        }
    return _draw_sources(variant_rng(variant))


def q4_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 4: a state's sources and weights, and the epsilon of the epsilon-greedy rule.

    Args:
        variant: The question's variant (``None``: the published question: question 3's state
            and ``epsilon = 0.2``).

    Returns:
        ``sources``, ``p_sources`` and ``weights`` (drawn as :func:`q3_givens` draws them), and
        ``epsilon`` (in :data:`EPSILONS`, never ``GridConfig().rule_epsilon``).
    """
    if variant is None:
        return {**q3_givens(), "epsilon": 0.2}
    rng = variant_rng(variant)
    sources = _draw_sources(rng)
    choices = [e for e in EPSILONS if e != GridConfig().rule_epsilon]
    return {**sources, "epsilon": float(rng.choice(choices))}
