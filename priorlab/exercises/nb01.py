"""Checkers for the graded questions of notebook 01 (MDP basics).

One function per question, ``qK(answer, variant=None) -> bool``: it recomputes the right answer
with the library, prints one verdict (``Correct! ...`` or ``Not yet: ...`` with a hint) and never
raises, whatever it is handed. The givens of each question live here (``qK_givens(variant)``);
the notebook prints them and the checkers use their own copy.

**Variants** (:mod:`priorlab.exercises.variants`): ``variant=None`` is the published question
(the numbers every edition without a roster prints); an integer draws the question's own
numbers: question 1's discount, question 2's MDP, question 3's Q-hat, transition, alpha and
gamma, question 4's row of Q-hat, epsilon and third weighting. Each draw is checked to be a good
question (distinct slips, no ties, the switch point of question 2 inside ``[0.1, 0.9]``).

**No answer one call away** (issue 22): question 2's switch point is never computed as a number
here. A checker verifies an answer by the policy it gives: the switch lies within 0.001 of the
answer iff the optimal action at home differs at ``answer - 0.001`` and ``answer + 0.001``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture
from priorlab.exercises.answers import finite_number, finite_numbers, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import bind, variant_rng
from priorlab.learners.tabular import (
    epsilon_greedy_distribution,
    q_learning_target,
    q_learning_update,
)
from priorlab.mdp import evaluate_policy, three_state_mdp, value_iteration

__all__ = [
    "DECIMALS_3",
    "Q1_GAMMA",
    "variant",
    "q1_givens",
    "q1",
    "q2_givens",
    "q2",
    "q3_givens",
    "q3",
    "q4_givens",
    "q4",
]

#: The discount of question 1 in the published question (the notebook works the lazy policy by
#: hand at 0.9).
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

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(__import__(__name__, fromlist=["_"]))


# --- Question 1: V^pi by hand --------------------------------------------------------------


def q1_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 1: the discount at which to evaluate the lazy policy by hand.

    Args:
        variant: The question's variant (``None``: the published question, ``gamma = 0.5``).

    Returns:
        ``{"gamma": ...}``: a discount in ``[0.2, 0.8]`` to two decimals for a variant.
    """
    if variant is None:
        return {"gamma": Q1_GAMMA}
    return {"gamma": float(variant_rng(variant).integers(20, 81)) / 100}


@graded()
def q1(answer: Any, variant: int | None = None) -> bool:
    """Question 1: ``V^pi`` of the lazy policy "always action 0" at the given ``gamma``, by hand.

    Args:
        answer: ``[V(home), V(road), V(summit)]``; right if each is within 0.001 (3 decimals),
            either side.
        variant: The question's variant (:func:`q1_givens`).

    Returns:
        Whether the answer is right.
    """
    values, why = finite_numbers(answer, 3, "a list [V(home), V(road), V(summit)]")
    if values is None:
        return not_yet(why + ".")
    gamma = q1_givens(variant)["gamma"]
    truth = evaluate_policy(three_state_mdp(gamma), _LAZY, method="exact")
    if np.all(np.abs(values - truth) <= _TOL):
        worth = np.round(truth, 3).tolist()
        say(f"Correct! At gamma = {gamma} the lazy policy is worth {worth}.")
        return True
    at_09 = evaluate_policy(three_state_mdp(0.9), _LAZY, method="exact")
    if np.allclose(values, at_09, atol=_TOL):
        return not_yet(
            f"those are the values at gamma = 0.9, worked above; redo them at gamma = {gamma}."
        )
    names = ("home", "road", "summit")
    wrong = [names[i] for i in range(3) if abs(values[i] - truth[i]) > _TOL]
    return not_yet(
        f"check V({wrong[0]}). Hint: home and summit loop on themselves with reward 1, so "
        "V = 1 + gamma V there; the road mixes the two outcomes of 'push on' (0.8: summit, "
        "reward 0; 0.2: home, reward -1), each followed by gamma times the value where it lands."
    )


# --- Question 2: the discount at which travelling becomes optimal --------------------------


def q2_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 2: the MDP whose switch point is asked.

    Args:
        variant: The question's variant (``None``: the notebook's own MDP).

    Returns:
        ``{"mdp": {"travel_success": ..., "push_success": ...}}``, the keyword arguments of
        :func:`~priorlab.mdp.three_state_mdp` besides ``gamma``. A variant's probabilities are
        drawn to two decimals until home's optimal action switches, once, from rest to travel
        at a discount between 0.1 and 0.9.
    """
    if variant is None:
        return {"mdp": {"travel_success": 0.9, "push_success": 0.8}}
    rng = variant_rng(variant)
    while True:
        mdp = {
            "travel_success": float(rng.integers(50, 101)) / 100,
            "push_success": float(rng.integers(50, 96)) / 100,
        }
        if _switches_once(mdp):
            return {"mdp": mdp}


def _travels(gamma: float, mdp: dict[str, float]) -> bool:
    """Whether travelling from home is optimal at ``gamma`` in the MDP ``mdp``."""
    return bool(value_iteration(three_state_mdp(gamma, **mdp)).policy[0] == 1)


def _switches_once(mdp: dict[str, float]) -> bool:
    """Home rests below some discount in ``(0.1, 0.9)`` and travels above it (a good question)."""
    grid = np.linspace(0.05, 0.95, 19)
    travels = [_travels(float(g), mdp) for g in grid]
    changes = sum(a != b for a, b in zip(travels, travels[1:], strict=False))
    return changes == 1 and not travels[0] and travels[-1] and not travels[1] and travels[-2]


@graded()
def q2(answer: Any, variant: int | None = None) -> bool:
    """Question 2: the smallest ``gamma`` at which travelling from home is optimal.

    Decided by the policy, never by a computed threshold: the answer is right if home's optimal
    action differs at ``answer - 0.001`` and ``answer + 0.001`` (the switch lies within
    :data:`DECIMALS_3` of it, on either side; the question asks for 3 decimals). A right
    answer at which home still rests is told that resting is still optimal there.

    Args:
        answer: A number.
        variant: The question's variant (:func:`q2_givens`).

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number between 0 and 1.")
    if not 0.0 < value < 1.0:
        return not_yet("a discount lies between 0 and 1.")
    mdp = q2_givens(variant)["mdp"]
    low, high = max(value - _TOL, 1e-6), min(value + _TOL, 1.0)
    if not _travels(low, mdp) and _travels(high, mdp):
        side = (
            f" At {value:g} itself resting is still (barely) optimal: right to 3 decimals, but "
            "the trip pays only from the exact switch on."
            if not _travels(value, mdp)
            else ""
        )
        say(
            "Correct! At home the optimal action switches from rest to travel within 0.001 of "
            f"gamma = {value:g}.{side}"
        )
        return True
    direction = "higher" if not _travels(value, mdp) else "lower"
    near = max(value - 5 * DECIMALS_3, 1e-6), min(value + 5 * DECIMALS_3, 1.0)
    if not _travels(near[0], mdp) and _travels(near[1], mdp):
        return not_yet(
            "close, but not within 0.001 of the exact switch: it is a little "
            f"{direction}. Narrow your search further."
        )
    return not_yet(
        f"the switch happens at a {direction} gamma. Bisect: keep the interval whose ends rest "
        "(policy[0] == 0) and travel (policy[0] == 1) at home, and halve it until it is narrow."
    )


# --- Question 3: Eq. (1) by hand -------------------------------------------------------------


def q3_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 3: a learner's ``Q-hat`` and one transition it sees.

    Published: on the road (state 1) it pushed on (action 0), slipped and landed home (state 0)
    with reward -1, a transition of :func:`~priorlab.mdp.three_state_mdp` (probability 0.2). A
    variant draws another transition of the MDP (one with a reward other than 0), a ``Q-hat``
    of halves in ``[0, 10]``, ``alpha`` and ``gamma``, until the usual slips give numbers of
    their own (the action taken is not the best in ``s~``, and the rows of ``s`` and ``s~`` have
    different maxima).

    Args:
        variant: The question's variant (``None``: the published question).

    Returns:
        ``q`` (a fresh ``(3, 2)`` array: rows home, road, summit), ``s``, ``a``, ``r``,
        ``s_next``, ``alpha``, ``gamma``.
    """
    if variant is None:
        return {
            "q": np.array([[4.0, 5.5], [6.0, 3.0], [8.0, 9.5]]),
            "s": 1,
            "a": 0,
            "r": -1.0,
            "s_next": 0,
            "alpha": 0.25,
            "gamma": 0.9,
        }
    rng = variant_rng(variant)
    mdp = three_state_mdp(0.9)
    transitions = [
        (s, a, t)
        for s in range(3)
        for a in range(2)
        for t in range(3)
        if mdp.P[s, a, t] > 0 and mdp.R[s, a, t] != 0 and s != t
    ]
    while True:
        s, a, s_next = transitions[int(rng.integers(len(transitions)))]
        q = rng.integers(0, 21, size=(3, 2)) / 2.0
        if q[s_next, a] == q[s_next].max() or q[s].max() == q[s_next].max():
            continue
        return {
            "q": q,
            "s": int(s),
            "a": int(a),
            "r": float(mdp.R[s, a, s_next]),
            "s_next": int(s_next),
            "alpha": float(rng.choice([0.1, 0.2, 0.25, 0.3, 0.4, 0.5])),
            "gamma": float(rng.choice([0.8, 0.85, 0.9, 0.95])),
        }


@graded()
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: the target and the new ``Q-hat(s, a)`` of Eq. (1) for :func:`q3_givens`.

    Args:
        answer: ``[target, new_q]``; right if each is within 0.001 (3 decimals), either side.
        variant: The question's variant (:func:`q3_givens`).

    Returns:
        Whether both numbers are right.
    """
    values, why = finite_numbers(answer, 2, "a list [target, new_q]")
    if values is None:
        return not_yet(why + ".")
    g = q3_givens(variant)
    q = g["q"]
    target = q_learning_target(g["r"], q[g["s_next"]].max(), False, g["gamma"])
    new_q = q_learning_update(
        q.copy(), g["s"], g["a"], g["r"], g["s_next"], False, g["alpha"], g["gamma"]
    )
    ok = np.abs(values - [target, new_q]) <= _TOL
    if ok.all():
        say(
            f"Correct! target = {target:.3f}, and Eq. (1) moves Q-hat(s, a) from "
            f"{q[g['s'], g['a']]:g} a fraction alpha = {g['alpha']:g} of the way to it: "
            f"{new_q:.4f}."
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
                "took the max over the row of s, not of s~",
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


def q4_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 4: the learner's ``Q-hat`` at home, its epsilon, the ECM weights.

    Args:
        variant: The question's variant (``None``: home's row of question 3's published
            ``Q-hat``, epsilon 0.2, weights (1, 3)).

    Returns:
        ``q_home`` (``Q-hat(home, .)``, no tie), ``epsilon`` (the learner's), ``static`` (the
        uniform static controller) and ``weights`` (the three ECM weightings (learner,
        static): on-policy, off-policy, a mix ``(w_0, w_1)`` with ``w_0 != w_1`` in ``1..5``).
    """
    if variant is None:
        return {
            "q_home": q3_givens()["q"][0],
            "epsilon": 0.2,
            "static": np.array([0.5, 0.5]),
            "weights": _Q4_WEIGHTS,
        }
    rng = variant_rng(variant)
    q_home = rng.choice(np.arange(0, 21) / 2.0, size=2, replace=False)
    w0, w1 = (float(w) for w in rng.choice(np.arange(1, 6), size=2, replace=False))
    return {
        "q_home": q_home,
        "epsilon": float(rng.choice([0.1, 0.2, 0.3, 0.4])),
        "static": np.array([0.5, 0.5]),
        "weights": ((1.0, 0.0), (0.0, 1.0), (w0, w1)),
    }


@graded()
def q4(answer: Any, variant: int | None = None) -> bool:
    """Question 4: ``p_ECM(travel | home)`` under the three ECM weightings of :func:`q4_givens`.

    Args:
        answer: Three probabilities ``[on-policy, off-policy, the third weighting]``; right if
            each is within 0.001 (3 decimals), either side.
        variant: The question's variant (:func:`q4_givens`).

    Returns:
        Whether all three probabilities are right.
    """
    values, why = finite_numbers(answer, 3, "a list of 3 probabilities")
    if values is None:
        return not_yet(why + ".")
    g = q4_givens(variant)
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
