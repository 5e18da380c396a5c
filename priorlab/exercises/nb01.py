"""Checkers for the graded questions of notebook 01 (MDP basics).

One function per question, ``qK(answer) -> bool``: it recomputes the right answer with the
library, prints one verdict (``Correct! ...`` or ``Not yet: ...`` with a hint) and never raises,
whatever it is handed. The givens of the by-hand questions live here (``q3_givens``,
``q4_givens``); the notebook displays them and the checkers use their own copy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture
from priorlab.exercises.answers import finite_number, finite_numbers, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.learners.tabular import (
    epsilon_greedy_distribution,
    q_learning_target,
    q_learning_update,
)
from priorlab.mdp import evaluate_policy, three_state_mdp, value_iteration

__all__ = [
    "DECIMALS_3",
    "Q1_GAMMA",
    "q1",
    "q2",
    "q3_givens",
    "q3",
    "q4_givens",
    "q4",
]

#: The discount of question 1 (the notebook works the lazy policy by hand at 0.9).
Q1_GAMMA = 0.5
#: "To 3 decimals" in every question of notebooks 01 and 02: within 0.001 of the exact value,
#: on either side (the questions say so).
DECIMALS_3 = 1e-3
#: Float slack on top of the tolerance (a value typed by hand may differ in the last bit).
_TOL = DECIMALS_3 + 1e-9
#: The lazy policy "always action 0" of question 1.
_LAZY = np.zeros(3, dtype=int)
#: The ECM weights (learner, static controller) of question 4: on-policy, off-policy, a mix.
_Q4_WEIGHTS = ((1.0, 0.0), (0.0, 1.0), (1.0, 3.0))


# --- Question 1: V^pi by hand --------------------------------------------------------------


@graded()
def q1(answer: Any) -> bool:
    """Question 1: ``V^pi`` of the lazy policy "always action 0" at ``gamma = 0.5``, by hand.

    Args:
        answer: ``[V(home), V(road), V(summit)]``; right if each is within 0.001 (3 decimals),
            either side.

    Returns:
        Whether the answer is right.
    """
    values, why = finite_numbers(answer, 3, "a list [V(home), V(road), V(summit)]")
    if values is None:
        return not_yet(why + ".")
    truth = evaluate_policy(three_state_mdp(Q1_GAMMA), _LAZY, method="exact")
    if np.all(np.abs(values - truth) <= _TOL):
        worth = np.round(truth, 3).tolist()
        say(f"Correct! At gamma = {Q1_GAMMA} the lazy policy is worth {worth}.")
        return True
    at_09 = evaluate_policy(three_state_mdp(0.9), _LAZY, method="exact")
    if np.allclose(values, at_09, atol=_TOL):
        return not_yet(
            f"those are the values at gamma = 0.9, worked above; redo them at gamma = {Q1_GAMMA}."
        )
    names = ("home", "road", "summit")
    wrong = [names[i] for i in range(3) if abs(values[i] - truth[i]) > _TOL]
    return not_yet(
        f"check V({wrong[0]}). Hint: home and summit loop on themselves with reward 1, so "
        "V = 1 + gamma V there; the road mixes the two outcomes of 'push on' (0.8: summit, "
        "reward 0; 0.2: home, reward -1), each followed by gamma times the value where it lands."
    )


# --- Question 2: the discount at which travelling becomes optimal --------------------------


def _switch_gamma(tol: float = 1e-9) -> float:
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


@graded()
def q2(answer: Any) -> bool:
    """Question 2: the smallest ``gamma`` at which travelling from home is optimal.

    Args:
        answer: A number; right if within :data:`DECIMALS_3` of the threshold, on either side
            (the question asks for 3 decimals). A right answer just below the threshold is
            told that resting is still optimal there.

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number between 0 and 1.")
    truth = _switch_gamma()
    if abs(value - truth) <= _TOL:
        side = (
            f" Your {value:g} lies just below it, where resting is still (barely) optimal: "
            "right to 3 decimals, but the trip pays only from the exact switch on."
            if value < truth
            else ""
        )
        say(
            "Correct! At home the optimal action switches from rest to travel; the exact switch "
            f"is at gamma = {truth:.5f}.{side}"
        )
        return True
    if not 0.0 < value < 1.0:
        return not_yet("a discount lies between 0 and 1.")
    direction = "lower" if value > truth else "higher"
    if abs(value - truth) <= 5 * DECIMALS_3:
        return not_yet(
            "close, but not within 0.001 of the exact switch: it is a little "
            f"{direction}. Narrow your search further."
        )
    return not_yet(
        f"the switch happens at a {direction} gamma. Bisect: keep the interval whose ends rest "
        "(policy[0] == 0) and travel (policy[0] == 1) at home, and halve it until it is narrow."
    )


# --- Question 3: Eq. (1) by hand -------------------------------------------------------------


def q3_givens() -> dict[str, Any]:
    """The givens of question 3: a learner's ``Q-hat`` and one transition it sees.

    On the road (state 1) it pushed on (action 0), slipped and landed home (state 0) with
    reward -1, a transition of :func:`~priorlab.mdp.three_state_mdp` (probability 0.2).

    Returns:
        ``q`` (a fresh ``(3, 2)`` array: rows home, road, summit), ``s``, ``a``, ``r``,
        ``s_next``, ``alpha``, ``gamma``.
    """
    return {
        "q": np.array([[4.0, 5.5], [6.0, 3.0], [8.0, 9.5]]),
        "s": 1,
        "a": 0,
        "r": -1.0,
        "s_next": 0,
        "alpha": 0.25,
        "gamma": 0.9,
    }


@graded()
def q3(answer: Any) -> bool:
    """Question 3: the target and the new ``Q-hat(s, a)`` of Eq. (1) for :func:`q3_givens`.

    Args:
        answer: ``[target, new_q]``; right if each is within 0.001 (3 decimals), either side.

    Returns:
        Whether both numbers are right.
    """
    values, why = finite_numbers(answer, 2, "a list [target, new_q]")
    if values is None:
        return not_yet(why + ".")
    g = q3_givens()
    q = g["q"]
    target = q_learning_target(g["r"], q[g["s_next"]].max(), False, g["gamma"])
    new_q = q_learning_update(
        q.copy(), g["s"], g["a"], g["r"], g["s_next"], False, g["alpha"], g["gamma"]
    )
    ok = np.abs(values - [target, new_q]) <= _TOL
    if ok.all():
        say(
            f"Correct! target = {target:.3f}, and Eq. (1) moves Q-hat(road, push on) from "
            f"{q[g['s'], g['a']]:g} a quarter of the way to it: {new_q:.4f}."
        )
        return True
    if not ok[0]:
        slips = (  # Eq. (1)'s target with a slip in its arguments: what, rho, bootstrapped value
            (
                "used Q-hat(s~, a), the action taken, instead of the max over the actions in s~",
                g["r"],
                q[g["s_next"], g["a"]],
            ),
            (
                "took the max over the row of s (the road), not of s~ (home)",
                g["r"],
                q[g["s"]].max(),
            ),
            ("left out the reward rho", 0.0, q[g["s_next"]].max()),
        )
        for mistake, rho, bootstrap in slips:
            if abs(values[0] - q_learning_target(rho, bootstrap, False, g["gamma"])) <= _TOL:
                return not_yet(f"the target is off: you {mistake}.")
        return not_yet("the target is off. It is rho + gamma * max over a~ of Q-hat(s~, a~).")
    swapped = g["alpha"] * q[g["s"], g["a"]] + (1.0 - g["alpha"]) * target
    if abs(values[1] - swapped) <= _TOL:
        return not_yet(
            "the target is right, but alpha and 1 - alpha are swapped: the old value keeps "
            "the weight 1 - alpha."
        )
    if abs(values[1] - target) <= _TOL:
        return not_yet("the target is right; the new value is a step of size alpha toward it.")
    return not_yet(
        "the target is right; the new value is (1 - alpha) Q-hat(s, a) + alpha * target."
    )


# --- Question 4: the controllers as ECM weights ---------------------------------------------


def q4_givens() -> dict[str, Any]:
    """The givens of question 4: the learner's ``Q-hat`` at home, its epsilon, the ECM weights.

    Returns:
        ``q_home`` (home's row of :func:`q3_givens`), ``epsilon`` (0.2, as in the notebook's
        ``QLearningConfig``), ``static`` (the uniform static controller) and ``weights`` (the
        three ECM weightings (learner, static): on-policy, off-policy, (1, 3)).
    """
    return {
        "q_home": q3_givens()["q"][0],
        "epsilon": 0.2,
        "static": np.array([0.5, 0.5]),
        "weights": _Q4_WEIGHTS,
    }


@graded()
def q4(answer: Any) -> bool:
    """Question 4: ``p_ECM(travel | home)`` under the three ECM weightings of :func:`q4_givens`.

    Args:
        answer: Three probabilities ``[on-policy, off-policy, weights (1, 3)]``; right if each
            is within 0.001 (3 decimals), either side.

    Returns:
        Whether all three probabilities are right.
    """
    values, why = finite_numbers(answer, 3, "a list of 3 probabilities")
    if values is None:
        return not_yet(why + ".")
    g = q4_givens()
    learner = epsilon_greedy_distribution(g["q_home"], g["epsilon"])
    sources = np.stack([learner, g["static"]])
    truth = np.array([Mixture(w).distribution(sources)[1] for w in g["weights"]])
    ok = np.abs(values - truth) <= _TOL
    if ok.all():
        say(
            "Correct! The on-policy ECM executes the learner's own distribution, the "
            "off-policy one the static controller's, and any other weights a blend of the two."
        )
        return True
    if np.any((values < 0) | (values > 1)):
        return not_yet("probabilities lie between 0 and 1: divide by the sum of the weights.")
    if np.all(np.abs(values - (1.0 - truth)) <= _TOL):
        return not_yet(
            "you gave the probability of rest (action 0); the question asks for travel (action 1)."
        )
    if not ok[1]:
        return not_yet("under the off-policy weights (0, 1) only the static controller acts.")
    if not ok[0]:
        rest = (
            " (you gave its probability of rest)" if abs(values[0] - (1 - truth[0])) <= _TOL else ""
        )
        return not_yet(
            f"under the on-policy weights (1, 0) only the learner acts{rest}: which action is "
            "greedy at home, and how much of epsilon does the greedy action get back?"
        )
    return not_yet("p_ECM = (w_0 p_learner + w_1 p_static) / (w_0 + w_1).")
