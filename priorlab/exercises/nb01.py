"""Checkers for the exercises of notebook 01 (MDP basics).

Each checker computes the right answer with the library, compares, and prints a verdict with a
hint; it never raises, whatever the student hands in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.mdp import evaluate_policy, three_state_mdp, value_iteration

__all__ = ["check_policy_values", "check_gamma_threshold", "gamma_threshold"]


def _as_floats(answer: Any, n: int) -> np.ndarray | None:
    try:
        arr = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None
    return arr if arr.shape == (n,) and np.all(np.isfinite(arr)) else None


def check_policy_values(answer: Any) -> bool:
    """Exercise 1: ``V^pi`` of "always action 0" at ``gamma = 0.5``, worked by hand.

    Args:
        answer: Three numbers ``[V(0), V(1), V(2)]``.

    Returns:
        Whether the answer is right (to 1e-3).
    """
    values = _as_floats(answer, 3)
    if values is None:
        print("Not yet: give three numbers [V(home), V(road), V(summit)].")
        return False
    truth = evaluate_policy(three_state_mdp(0.5), np.zeros(3, dtype=int))
    if np.allclose(values, truth, atol=1e-3):
        print("Correct! V^pi =", np.round(truth, 4).tolist())
        return True
    wrong = [i for i in range(3) if abs(values[i] - truth[i]) > 1e-3]
    print(
        f"Not quite: check V({wrong[0]}). Hint: home and summit loop on themselves with reward 1, "
        "so V = 1 + gamma V there; then road mixes the two outcomes of 'push on'."
    )
    return False


def gamma_threshold(tol: float = 1e-9) -> float:
    """The discount at which "travel" replaces "rest" as the optimal action at home (bisection).

    Args:
        tol: Width of the final bracket.

    Returns:
        The threshold ``gamma``.
    """
    low, high = 0.01, 0.99
    while high - low > tol:
        mid = (low + high) / 2
        if value_iteration(three_state_mdp(mid)).policy[0] == 0:
            low = mid
        else:
            high = mid
    return (low + high) / 2


def check_gamma_threshold(answer: Any) -> bool:
    """Exercise 2: the smallest ``gamma`` for which travelling from home is optimal.

    Args:
        answer: A number; right if travelling is optimal at it and it is less than 0.005 above
            the threshold (an answer below the threshold, where resting is still optimal, is
            wrong however close).

    Returns:
        Whether the answer is right.
    """
    value = _as_floats([answer] if np.ndim(answer) == 0 else answer, 1)
    if value is None:
        print("Not yet: give one number between 0 and 1.")
        return False
    truth = gamma_threshold()
    if truth <= value[0] <= truth + 0.005:
        print(f"Correct! The optimal policy at home switches at gamma = {truth:.4f}.")
        return True
    direction = "lower" if value[0] > truth else "higher"
    print(
        f"Not quite: the switch happens at a {direction} gamma. Try bisection with value_iteration."
    )
    return False
