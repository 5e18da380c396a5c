"""Checkers for the graded questions of notebook 02 (off-policy divergence and the ECM).

One function per question, ``qK(answer) -> bool``: it recomputes the right answer with the
library, prints one verdict (``Correct! ...`` or ``Not yet: ...`` with a hint) and never raises,
whatever it is handed.

Precision follows one rule in notebooks 01 and 02: an answer asked "to d decimals" is right
within ``10 ** -d`` of the exact value, on either side. Questions 1, 2 and 5 ask for a
*threshold*; a right answer just below it lies on the wrong side of it (there the updates still
shrink, or the weights still grow), and the verdict says so and gives the exact value.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.envs.baird import BAIRD_GAMMA, baird_counterexample
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_gamma_threshold,
    two_state_gamma_threshold,
)
from priorlab.exercises.answers import finite_number, finite_numbers, items, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.experiments.divergence import beta_threshold_from_eigenvalues, expected_growth_rate

__all__ = [
    "EXERCISE_K",
    "EXERCISE_EPSILON",
    "EXERCISE_GAMMA",
    "ON_POLICY_UPDATES",
    "PREDICTION_BETAS",
    "fraction_agrees",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
]

#: The second state's feature in questions 1 and 2 (it is valued ``3 w``; the notebook works
#: S&B's ``2 w``).
EXERCISE_K = 3.0
#: The termination probability of question 2 (Tsitsiklis & Van Roy's chain).
EXERCISE_EPSILON = 0.1
#: Question 3: the on-policy updates after which the fraction of ``v(7)`` left is asked (S&B's
#: 1,000 steps of Fig. 11.2).
ON_POLICY_UPDATES = 1000
#: Question 4: the ECM weights on the learner whose fate (bounded or not) is predicted.
PREDICTION_BETAS = (0.7, 0.9)
#: The discount of question 5 (Baird's problem).
EXERCISE_GAMMA = 0.95

#: "To 3 decimals" (questions 1, 2, 5 and question 3's fraction): within 0.001, either side.
_TOL_3 = 1e-3
#: "To 5 decimals" (question 3's c): within 0.00001, either side.
_TOL_5 = 1e-5
#: Float slack on top of a tolerance (a value typed by hand may differ in the last bit).
_SLACK = 1e-9


# --- Questions 1, 2 and 5: thresholds -------------------------------------------------------


def _check_threshold(
    answer: Any, truth: float, correct: str, below: str, hint: str, tol: float = _TOL_3
) -> bool:
    """Right iff ``|answer - truth| <= tol``; prints the verdict, never raises.

    Args:
        answer: The student's answer (anything).
        truth: The threshold.
        correct: Printed after "Correct!" (it gives the exact threshold).
        below: What happens just below the threshold, told to a right answer that lies there.
        hint: Printed with a wrong answer.
        tol: The precision the question states, on either side.

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number.")
    if abs(value - truth) <= tol + _SLACK:
        side = ""
        if value < truth - _SLACK:
            side = (
                f" Your {value:g} lies just below it, where {below}: right to 3 decimals, but "
                "the exact threshold is where it changes."
            )
        say(f"Correct! {correct}{side}")
        return True
    direction = "higher" if value < truth else "lower"
    if abs(value - truth) <= 5 * tol:
        return not_yet(
            f"close, but not within {tol:g} of the exact threshold: it is a little {direction}."
        )
    return not_yet(f"the threshold is {direction}. {hint}")


@graded()
def q1(answer: Any) -> bool:
    """Question 1: above which ``gamma`` repeated w -> 3w updates diverge, for alpha in (0, 1].

    The two-state example with features ``x = 1`` and ``x = EXERCISE_K``.

    Args:
        answer: A number; right within 0.001 of the threshold, either side.

    Returns:
        Whether the answer is right.
    """
    k = EXERCISE_K
    truth = two_state_gamma_threshold(k)
    return _check_threshold(
        answer,
        truth,
        f"Repeated w -> {k:g}w updates diverge for every gamma above 1/{k:g} = {truth:.5f}, for "
        f"any alpha in (0, 1]: the factor 1 + alpha ({k:g} gamma - 1) exceeds 1 exactly when "
        f"{k:g} gamma > 1, and alpha only scales the change per update (a factor below -1 would "
        f"need alpha (1 - {k:g} gamma) > 2).",
        "the factor per update is still below 1 and w shrinks",
        f"Redo Sec. 2's update with the second state valued {k:g}w (feature {k:g}); for which "
        "gamma is the factor per update above 1? Does alpha matter?",
    )


@graded()
def q2(answer: Any) -> bool:
    """Question 2: above which ``gamma`` least-squares DP diverges on T&VR's chain.

    Features ``x = 1`` and ``x = EXERCISE_K``, termination probability ``EXERCISE_EPSILON``.

    Args:
        answer: A number; right within 0.001 of the threshold, either side.

    Returns:
        Whether the answer is right.
    """
    k, eps = EXERCISE_K, EXERCISE_EPSILON
    truth = tsitsiklis_van_roy_gamma_threshold(eps, k)
    return _check_threshold(
        answer,
        truth,
        f"With values w and {k:g}w and epsilon = {eps:g}, least-squares DP diverges above "
        f"gamma = {truth:.5f}.",
        "w_{k+1} / w_k is still below 1",
        f"Minimise (w - {k:g} gamma w_k)^2 + ({k:g} w - {k:g} (1 - epsilon) gamma w_k)^2 over "
        "w (set the derivative to zero), then ask when w_{k+1} / w_k exceeds 1.",
    )


@graded()
def q5(answer: Any) -> bool:
    """Question 5: the smallest ECM weight ``beta`` that keeps expected TD(0) bounded.

    On Baird's problem with ``gamma = EXERCISE_GAMMA`` (the expected update, continuous-time
    criterion: every eigenvalue of ``A(beta)`` with real part ``<= 0``). A right answer is
    followed by the comparison with S&B's ``gamma = 0.99`` and why it goes that way.

    Args:
        answer: A number in ``[0, 1]``; right within 0.001 of the threshold, either side.

    Returns:
        Whether the answer is right.
    """
    truth = beta_threshold_from_eigenvalues(baird_counterexample(EXERCISE_GAMMA))
    reference = beta_threshold_from_eigenvalues(baird_counterexample(BAIRD_GAMMA))
    return _check_threshold(
        answer,
        truth,
        f"At gamma = {EXERCISE_GAMMA}, the expected update is bounded from beta = {truth:.5f} "
        f"on: smaller than {reference:.4f} at gamma = {BAIRD_GAMMA}.\n"
        "Why: it is bounded when the behaviour takes solid with probability "
        "p = beta + (1 - beta) / 7 above p* = (6 gamma - 5) / (10 - 9 gamma), and p* falls as "
        "gamma falls (its derivative is 15 / (10 - 9 gamma)^2 > 0). A smaller gamma makes "
        "every target lean less on the bootstrapped (and growing) estimate gamma v(7), so "
        "less of the learner's own distribution is needed to hold it; for gamma <= 45/51, "
        "p* <= 1/7 and even the plain off-policy controller (beta = 0) is stable.",
        "the largest real part is still positive and the weights grow",
        f"Bisect on beta with expected_growth_rate(baird_counterexample({EXERCISE_GAMMA}), "
        "beta) > 0 meaning 'still growing'.",
    )


# --- Question 3: the on-policy approach, by hand --------------------------------------------


def _on_policy_factor(gamma: float = BAIRD_GAMMA) -> float:
    """The factor ``c`` by which each on-policy update ``7 -> 7`` multiplies ``v(7)``.

    ``v(7) <- v(7) + alpha (gamma - 1) v(7) ||x(7)||^2``, so
    ``c = 1 - alpha (1 - gamma) ||x(7)||^2`` (S&B's Baird set-up).

    Args:
        gamma: Discount factor of Baird's problem.

    Returns:
        ``c``.
    """
    problem = baird_counterexample(gamma)
    x7 = problem.features[6]
    return float(1.0 - problem.alpha * (1.0 - problem.gamma) * (x7 @ x7))


@graded()
def q3(answer: Any) -> bool:
    """Question 3: ``[c, c ** 1000]`` for on-policy updates on Baird's problem.

    Args:
        answer: ``[c, fraction]``; right if ``c`` is within 1e-5 and the fraction of ``v(7)``
            left after :data:`ON_POLICY_UPDATES` updates within 1e-3, either side.

    Returns:
        Whether the answer is right.
    """
    pair, why = finite_numbers(answer, 2, "a list [c, fraction]")
    if pair is None:
        return not_yet(why + ".")
    c, fraction = pair
    truth = _on_policy_factor()
    left = truth**ON_POLICY_UPDATES
    c_ok = abs(c - truth) <= _TOL_5 + _SLACK
    if c_ok and abs(fraction - left) <= _TOL_3 + _SLACK:
        say(
            f"Correct! c = {truth:.5f}: each update removes {1 - truth:.1e} of v(7), so after "
            f"{ON_POLICY_UPDATES:,} updates {left:.1%} of it is still there."
        )
        return True
    if not c_ok:
        if not 0.0 < c < 1.0:
            return not_yet("the update shrinks v(7) toward 0, so c lies between 0 and 1.")
        return not_yet(
            "check c. The update changes w by alpha delta x(7), so v(7) = x(7)^T w changes by "
            "alpha delta ||x(7)||^2, with delta = (gamma - 1) v(7) and x(7) = (0, ..., 0, 1, 2)."
        )
    if abs(fraction - 100.0 * left) <= 100.0 * _TOL_3 + _SLACK:
        return not_yet(
            "c is right, and so is your number, but as a percentage: give the fraction "
            "(0.5 for 50%), not a percentage."
        )
    return not_yet(
        f"c is right; the fraction left after {ON_POLICY_UPDATES:,} updates is c to the power "
        f"{ON_POLICY_UPDATES:,}."
    )


def fraction_agrees(answer: Any, measured: Any) -> bool:
    """Whether question 3's fraction agrees with a measured one, to 3 decimals; says which.

    Prints neither number, so the notebook can compare the student's answer with its run right
    after the question without showing the answer. Never raises.

    Args:
        answer: The student's ``[c, fraction]`` (anything).
        measured: The fraction of ``v(7)`` the notebook's run leaves after
            :data:`ON_POLICY_UPDATES` expected updates.

    Returns:
        Whether both are numbers and agree within 0.001.
    """
    pair, _ = finite_numbers(answer, 2, "a list [c, fraction]")
    value, _ = finite_number(measured)
    if pair is None or value is None:
        say("(No fraction in Question 3's answer yet: nothing to compare with the run.)")
        return False
    agrees = abs(pair[1] - value) <= _TOL_3 + _SLACK
    verdict = "agrees" if agrees else "does NOT agree"
    say(
        f"The run's v(7) after {ON_POLICY_UPDATES:,} expected updates, as a fraction of its "
        f"start, {verdict} with your answer to Question 3 (to 3 decimals)."
    )
    return agrees


# --- Question 4: predict whether the ECM keeps the weights bounded --------------------------


@graded()
def q4(answer: Any) -> bool:
    """Question 4: the prediction, for each beta of :data:`PREDICTION_BETAS`, of boundedness.

    The truth is the expected update's (continuous-time) criterion on S&B's Baird problem:
    bounded iff every eigenvalue of ``A(beta)`` has real part ``<= 0``.

    Args:
        answer: Two booleans ``(bounded at 0.7, bounded at 0.9)``.

    Returns:
        Whether both predictions are right.
    """
    what = "a pair of booleans (bounded at beta 0.7?, bounded at beta 0.9?)"
    entries, why = items(answer, 2, what)
    if entries is None:
        return not_yet(why + ".")
    for item in entries:
        if not isinstance(item, bool | np.bool_):
            kind = f"the string {item!r}" if isinstance(item, str) else repr(item)
            return not_yet(f"give True (bounded) or False (grows), not {kind}.")
    problem = baird_counterexample(BAIRD_GAMMA)
    rates = [expected_growth_rate(problem, beta) for beta in PREDICTION_BETAS]
    truth = [rate <= 0.0 for rate in rates]
    if [bool(item) for item in entries] == truth:
        verdicts = ", ".join(
            f"beta = {beta}: {'bounded' if ok else 'grows'} (growth rate {rate:+.4f})"
            for beta, ok, rate in zip(PREDICTION_BETAS, truth, rates, strict=True)
        )
        say(f"Correct! {verdicts}. So the threshold at gamma = {BAIRD_GAMMA} lies between them.")
        return True
    return not_yet(
        "at least one prediction is wrong. Section 6's growth rate of A(beta) decides: "
        "dv.expected_growth_rate(problem, beta) <= 0 means bounded. Compute it at both betas."
    )
