"""Checkers for the exercises of notebook 02 (off-policy divergence and the ECM).

Each checker computes the right answer with the library, compares, and prints a verdict with a
hint; it never raises, whatever the student hands in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.envs.baird import baird_counterexample
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_gamma_threshold,
    two_state_gamma_threshold,
)

__all__ = [
    "EXERCISE_EPSILON",
    "EXERCISE_GAMMA",
    "check_two_state_threshold",
    "check_tvr_threshold",
    "check_baird_beta_threshold",
]

#: The termination probability of exercise 2 (Tsitsiklis & Van Roy's chain).
EXERCISE_EPSILON = 0.1
#: The discount of exercise 3 (Baird's problem).
EXERCISE_GAMMA = 0.95


def _as_number(answer: Any) -> float | None:
    try:
        value = float(np.asarray(answer, dtype=float).reshape(()))
    except (TypeError, ValueError):
        return None
    return value if np.isfinite(value) else None


def _check(answer: Any, truth: float, tol: float, what: str, hint: str) -> bool:
    value = _as_number(answer)
    if value is None:
        print("Not yet: give one number.")
        return False
    if abs(value - truth) <= tol:
        print(f"Correct! {what} = {truth:.4f}.")
        return True
    direction = "lower" if value > truth else "higher"
    print(f"Not quite: the answer is {direction}. {hint}")
    return False


def check_two_state_threshold(answer: Any) -> bool:
    """Exercise 1: the smallest ``gamma`` above which repeated w -> 2w updates diverge.

    Args:
        answer: A number; within 1e-3 of the threshold counts as right.

    Returns:
        Whether the answer is right.
    """
    return _check(
        answer,
        two_state_gamma_threshold(),
        1e-3,
        "Repeated w -> 2w updates diverge for every gamma above",
        "Solve 1 + alpha (2 gamma - 1) = 1 for gamma; note that alpha drops out.",
    )


def check_tvr_threshold(answer: Any) -> bool:
    """Exercise 2: the ``gamma`` above which least-squares DP diverges on T&VR's chain.

    Args:
        answer: A number, for ``epsilon = EXERCISE_EPSILON``; within 1e-3 counts as right.

    Returns:
        Whether the answer is right.
    """
    return _check(
        answer,
        tsitsiklis_van_roy_gamma_threshold(EXERCISE_EPSILON),
        1e-3,
        f"With epsilon = {EXERCISE_EPSILON}, least-squares DP diverges above gamma",
        "Minimise (w - 2 gamma w_k)^2 + (2 w - 2 (1 - epsilon) gamma w_k)^2 over w, then ask "
        "when the factor w_{k+1} / w_k exceeds 1.",
    )


def check_baird_beta_threshold(answer: Any) -> bool:
    """Exercise 3: the smallest ECM weight ``beta`` that keeps expected TD(0) bounded.

    On Baird's problem with ``gamma = EXERCISE_GAMMA`` (the expected update, continuous-time
    criterion: every eigenvalue of ``A(beta)`` with real part ``<= 0``).

    Args:
        answer: A number in ``[0, 1]``; within 0.005 counts as right.

    Returns:
        Whether the answer is right.
    """
    from priorlab.experiments.divergence import beta_threshold_from_eigenvalues

    truth = beta_threshold_from_eigenvalues(baird_counterexample(EXERCISE_GAMMA))
    return _check(
        answer,
        truth,
        0.005,
        f"At gamma = {EXERCISE_GAMMA}, the expected update is bounded from beta",
        "Bisect on beta with expected_growth_rate(baird_counterexample(0.95), beta) > 0.",
    )
