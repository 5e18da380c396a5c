"""Checkers for the exercises of notebook 02 (off-policy divergence and the ECM).

Each checker computes the right answer with the library, compares, and prints a verdict with a
hint; it never raises, whatever the student hands in.

Every exercise asks for a *threshold*: the smallest ``gamma`` above which the updates diverge,
or the smallest ``beta`` from which the weights stay bounded. A number just below the threshold
is on the wrong side of it (there the updates still shrink, or the weights still grow), so the
checkers accept only ``[threshold, threshold + tol]``: a rounded answer must round *up*.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.envs.baird import BAIRD_GAMMA, baird_counterexample
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_gamma_threshold,
    two_state_gamma_threshold,
)

__all__ = [
    "EXERCISE_K",
    "EXERCISE_EPSILON",
    "EXERCISE_GAMMA",
    "check_two_state_threshold",
    "check_tvr_threshold",
    "check_baird_beta_threshold",
]

#: The second state's feature in exercises 1 and 2 (it is valued ``3 w``; the notebook works
#: S&B's ``2 w``).
EXERCISE_K = 3.0
#: The termination probability of exercise 2 (Tsitsiklis & Van Roy's chain).
EXERCISE_EPSILON = 0.1
#: The discount of exercise 3 (Baird's problem).
EXERCISE_GAMMA = 0.95

#: Float slack below a threshold (an exact fraction typed by hand may differ in the last bit).
_SLACK = 1e-9


def _as_number(answer: Any) -> float | None:
    try:
        value = float(np.asarray(answer, dtype=float).reshape(()))
    except (TypeError, ValueError):
        return None
    return value if np.isfinite(value) else None


def _check_threshold(
    answer: Any, truth: float, tol: float, correct: str, below: str, hint: str
) -> bool:
    """Right iff ``truth <= answer <= truth + tol``; prints the verdict, never raises.

    Args:
        answer: The student's answer (anything).
        truth: The threshold.
        tol: How far above the threshold still counts as right.
        correct: Printed after "Correct!".
        below: Why a value just below the threshold is wrong.
        hint: Printed with a wrong answer.

    Returns:
        Whether the answer is right.
    """
    value = _as_number(answer)
    if value is None:
        print("Not yet: give one number.")
        return False
    if truth - _SLACK <= value <= truth + tol:
        print(f"Correct! {correct}")
        return True
    if truth - tol <= value < truth:
        print(f"Almost, but just below the threshold: {below} Round up, or give more digits.")
    elif value < truth:
        print(f"Not quite: the answer is higher. {hint}")
    else:
        print(f"Not quite: the answer is lower. {hint}")
    return False


def check_two_state_threshold(answer: Any) -> bool:
    """Exercise 1: above which ``gamma`` repeated w -> 3w updates diverge.

    The two-state example with features ``x = 1`` and ``x = EXERCISE_K``.

    Args:
        answer: A number; right in ``[threshold, threshold + 1e-3]``.

    Returns:
        Whether the answer is right.
    """
    k = EXERCISE_K
    truth = two_state_gamma_threshold(k)
    return _check_threshold(
        answer,
        truth,
        1e-3,
        f"Repeated w -> {k:g}w updates diverge for every gamma above {truth:.4f}, whatever "
        "alpha: alpha scales the change per update, not its sign.",
        "there the factor per update is still below 1 and w shrinks.",
        f"Redo Sec. 2's update with the second state valued {k:g}w (feature {k:g}); for which "
        "gamma is the factor per update above 1? Does alpha matter?",
    )


def check_tvr_threshold(answer: Any) -> bool:
    """Exercise 2: above which ``gamma`` least-squares DP diverges on T&VR's chain.

    Features ``x = 1`` and ``x = EXERCISE_K``, termination probability ``EXERCISE_EPSILON``.

    Args:
        answer: A number; right in ``[threshold, threshold + 1e-3]``.

    Returns:
        Whether the answer is right.
    """
    k, eps = EXERCISE_K, EXERCISE_EPSILON
    truth = tsitsiklis_van_roy_gamma_threshold(eps, k)
    return _check_threshold(
        answer,
        truth,
        1e-3,
        f"With values w and {k:g}w and epsilon = {eps:g}, least-squares DP diverges above "
        f"gamma = {truth:.4f}.",
        "there w_{k+1} / w_k is still below 1.",
        f"Minimise (w - {k:g} gamma w_k)^2 + ({k:g} w - {k:g} (1 - epsilon) gamma w_k)^2 over "
        "w (set the derivative to zero), then ask when w_{k+1} / w_k exceeds 1.",
    )


def check_baird_beta_threshold(answer: Any) -> bool:
    """Exercise 3: the smallest ECM weight ``beta`` that keeps expected TD(0) bounded.

    On Baird's problem with ``gamma = EXERCISE_GAMMA`` (the expected update, continuous-time
    criterion: every eigenvalue of ``A(beta)`` with real part ``<= 0``). A right answer is
    followed by the comparison with S&B's ``gamma = 0.99`` and why it goes that way.

    Args:
        answer: A number in ``[0, 1]``; right in ``[threshold, threshold + 0.005]``.

    Returns:
        Whether the answer is right.
    """
    from priorlab.experiments.divergence import beta_threshold_from_eigenvalues

    truth = beta_threshold_from_eigenvalues(baird_counterexample(EXERCISE_GAMMA))
    reference = beta_threshold_from_eigenvalues(baird_counterexample(BAIRD_GAMMA))
    return _check_threshold(
        answer,
        truth,
        0.005,
        f"At gamma = {EXERCISE_GAMMA}, the expected update is bounded from beta = {truth:.4f}: "
        f"smaller than {reference:.4f} at gamma = {BAIRD_GAMMA}.\n"
        "Why: it is bounded when the behaviour takes solid with probability "
        "p = beta + (1 - beta) / 7 above p* = (6 gamma - 5) / (10 - 9 gamma), and p* falls as "
        "gamma falls (its derivative is 15 / (10 - 9 gamma)^2 > 0). A smaller gamma makes "
        "every target lean less on the bootstrapped (and growing) estimate gamma v(7), so "
        "less of the learner's own distribution is needed to hold it; for gamma <= 45/51, "
        "p* <= 1/7 and even the plain off-policy controller (beta = 0) is stable.",
        "there the largest real part is still positive and the weights grow.",
        f"Bisect on beta with expected_growth_rate(baird_counterexample({EXERCISE_GAMMA}), "
        "beta) > 0 meaning 'still growing'.",
    )
