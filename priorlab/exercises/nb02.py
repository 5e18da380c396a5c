"""Checkers for the graded questions of notebook 02 (off-policy divergence and the ECM).

One function per question, ``qK(answer, variant=None) -> bool``: it prints one verdict
(``Correct! ...`` or ``Not yet: ...`` with a hint) and never raises, whatever it is handed. Each
question's givens live here (``qK_givens(variant)``): ``variant=None`` is the published question,
an integer draws the question's own numbers (:mod:`priorlab.exercises.variants`), checked to be
a good question. Question 4 is a prediction, the same for everyone: its check cell records it,
and the ``beta`` sweep's cell reveals its verdict (``check.reveal("q4")``, :func:`reveal`).

**No answer one call away** (issue 22): questions 1, 2 and 5 ask for an inverse that no library
function returns (the feature ``k`` from which the updates diverge at a stated ``gamma``; the
termination probability below which least-squares DP diverges at a stated ``gamma`` and ``k``;
the discount at which a stated ECM weight is exactly the threshold), and their checkers compute
no threshold: an answer is right iff the updates' verdict (diverge or not) differs at
``answer - 0.001`` and ``answer + 0.001``, on the right sides.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from priorlab.envs.baird import BAIRD_ALPHA, BAIRD_GAMMA, baird_counterexample, baird_features
from priorlab.envs.counterexamples import tsitsiklis_van_roy_growth_factor
from priorlab.exercises import questions
from priorlab.exercises.answers import finite_number, finite_numbers, items, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import bind, variant_rng
from priorlab.experiments.divergence import expected_growth_rate, two_state_measured_growth

__all__ = [
    "PREDICTION_BETAS",
    "variant",
    "reveal",
    "fraction_agrees",
    "q1_givens",
    "q1",
    "q2_givens",
    "q2",
    "q3_givens",
    "q3",
    "q4",
    "q5_givens",
    "q5",
]

#: Question 4: the ECM weights on the learner whose fate (bounded or not) is predicted.
PREDICTION_BETAS = (0.7, 0.9)

#: "To 3 decimals" (questions 1, 2, 5 and question 3's fraction): within 0.001, either side.
_TOL_3 = 1e-3
#: "To 5 decimals" (question 3's c): within 0.00001, either side.
_TOL_5 = 1e-5
#: Float slack on top of a tolerance (a value typed by hand may differ in the last bit).
_SLACK = 1e-9
#: The step sizes at which question 1's updates are run: "for any alpha in (0, 1]".
_Q1_ALPHAS = (0.1, 1.0)
#: The features k of question 2's variants (not S&B's 2, whose answer the notebook works).
_Q2_FEATURES = (1.5, 2.5, 3.0, 3.5, 4.0, 5.0)
#: The discounts and step sizes of question 3's variants.
_Q3_GAMMAS = (0.9, 0.92, 0.95, 0.97, 0.98, 0.99)
_Q3_ALPHAS = (0.005, 0.01, 0.02, 0.03)

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(sys.modules[__name__])


def reveal(name: str, *context: Any, variant: int | None = None) -> bool:
    """The experiment of prediction ``name`` has run: its verdict on the recorded prediction.

    See :func:`priorlab.exercises.questions.reveal`; the notebook's sweep cell calls
    ``check.reveal("q4")``.
    """
    return questions.reveal(sys.modules[__name__], name, *context, variant=variant)


# --- Questions 1, 2 and 5: thresholds, verified by the updates -----------------------------


def _straddles(
    value: float,
    diverges: Callable[[float], bool],
    bounds: tuple[float, float],
    above: bool,
    width: float,
) -> bool:
    """Whether the threshold lies within ``width`` of ``value`` (diverging ``above`` it or not)."""
    low, high = max(value - width, bounds[0]), min(value + width, bounds[1])
    return diverges(low) == (not above) and diverges(high) == above


def _check_switch(
    value: float,
    diverges: Callable[[float], bool],
    bounds: tuple[float, float],
    above: bool,
    correct: str,
    calm: str,
    hint: str,
) -> bool:
    """Right iff ``diverges`` changes within 0.001 of ``value``; prints the verdict.

    Args:
        value: The answer (a number inside ``bounds``).
        diverges: Whether the updates diverge (grow) at a value of the asked quantity.
        bounds: Where ``diverges`` may be asked (the ends are clipped to them).
        above: Whether they diverge above the threshold (else below it).
        correct: Printed after "Correct!".
        calm: What happens where they do not diverge (told to a right answer there).
        hint: Printed with a wrong answer, after the direction.

    Returns:
        Whether the answer is right.
    """
    if _straddles(value, diverges, bounds, above, _TOL_3 + _SLACK):
        side = f" At {value:g} itself {calm}: right to 3 decimals, but short of the threshold."
        short = not diverges(value + (1e-7 if above else -1e-7))  # not the exact threshold
        say(f"Correct! {correct}" + (side if short else ""))
        return True
    direction = "lower" if diverges(value) == above else "higher"
    if _straddles(value, diverges, bounds, above, 5 * _TOL_3):
        return not_yet(
            f"close, but not within {_TOL_3:g} of the exact threshold: it is a little "
            f"{direction}. Narrow your search further."
        )
    return not_yet(f"the threshold is {direction}. {hint}")


# --- Question 1: the feature at which w -> k w diverges -------------------------------------


def q1_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 1: the discount of the two-state example.

    Args:
        variant: The question's variant (``None``: the published question, ``gamma = 0.4``,
            the discount at which Sec. 3's w -> 2w updates shrink).

    Returns:
        ``{"gamma": ...}``: for a variant a discount in ``[0.2, 0.8]`` to two decimals, not
        0.5 (whose answer is S&B's feature 2, which the notebook works).
    """
    if variant is None:
        return {"gamma": 0.4}
    rng = variant_rng(variant)
    while True:
        gamma = float(rng.integers(20, 81)) / 100
        if gamma != 0.5:
            return {"gamma": gamma}


@graded()
def q1(answer: Any, variant: int | None = None) -> bool:
    """Question 1: above which feature ``k`` repeated w -> k w updates diverge at ``gamma``.

    Decided by the learner's own update (:func:`~priorlab.experiments.divergence.
    two_state_measured_growth`) at alpha 0.1 and 1, never by a computed threshold: right if
    the factor per update is at most 1 at ``answer - 0.001`` and above 1 at ``answer + 0.001``.

    Args:
        answer: A number ``k > 0``.
        variant: The question's variant (:func:`q1_givens`).

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number, the feature k.")
    if value <= 0.0:
        return not_yet("the feature k of the second state is a number above 0.")
    gamma = q1_givens(variant)["gamma"]

    def diverges(k: float) -> bool:
        return all(abs(two_state_measured_growth(a, gamma, k)) > 1.0 for a in _Q1_ALPHAS)

    return _check_switch(
        value,
        diverges,
        (1e-6, 1e6),
        True,
        f"At gamma = {gamma:g}, repeated w -> k w updates diverge for every feature k above "
        "a threshold within 0.001 of yours, for any alpha in (0, 1]: the factor "
        "1 + alpha (k gamma - 1) exceeds 1 exactly when k gamma > 1, and alpha only scales "
        "the change per update.",
        "the factor per update is still at most 1 and w does not grow",
        f"Redo Sec. 2's update with the second state valued k w (feature k) at gamma = "
        f"{gamma:g}: for which k is the factor per update above 1? Does alpha matter?",
    )


# --- Question 2: the termination probability below which least-squares DP diverges ---------


def q2_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 2: Tsitsiklis & Van Roy's chain with values ``w`` and ``k w``.

    Args:
        variant: The question's variant (``None``: the published question, ``k = 3`` and
            ``gamma = 0.95``).

    Returns:
        ``{"k": ..., "gamma": ...}``: for a variant ``k`` from ``1.5, 2.5, 3, 3.5, 4, 5`` and
        ``gamma`` in ``[0.80, 0.99]`` to two decimals, redrawn until the threshold lies in
        ``[0.03, 0.6]`` and away from the slips (the 2w chain's threshold at that ``gamma``,
        the probability of staying).
    """
    if variant is None:
        return {"k": 3.0, "gamma": 0.95}
    rng = variant_rng(variant)
    while True:
        k = float(rng.choice(_Q2_FEATURES))
        gamma = float(rng.integers(80, 100)) / 100
        if _q2_good(k, gamma):
            return {"k": k, "gamma": gamma}


def _q2_good(k: float, gamma: float) -> bool:
    """A good question 2: the threshold inside ``[0.03, 0.6]``, apart from the usual slips.

    The threshold is where ``k (1 + k (1 - epsilon)) gamma = 1 + k^2`` (the growth factor is
    1); the slips are the 2w chain's ``(6 - 5 / gamma) / 4`` and ``1 - epsilon``.
    """
    epsilon = 1.0 - ((1.0 + k * k) / (k * gamma) - 1.0) / k
    slips = ((6.0 - 5.0 / gamma) / 4.0, 1.0 - epsilon)
    return 0.03 <= epsilon <= 0.6 and all(abs(s - epsilon) > 5 * _TOL_3 for s in slips)


@graded()
def q2(answer: Any, variant: int | None = None) -> bool:
    """Question 2: below which ``epsilon`` least-squares DP diverges on T&VR's chain.

    Features ``x = 1`` and ``x = k``, discount ``gamma`` (:func:`q2_givens`). Decided by the
    growth factor of one least-squares DP step, never by a computed threshold: right if it is
    above 1 at ``answer - 0.001`` and at most 1 at ``answer + 0.001``.

    Args:
        answer: A number in ``(0, 1]``.
        variant: The question's variant (:func:`q2_givens`).

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number, a termination probability.")
    if not 0.0 < value <= 1.0:
        return not_yet("a termination probability epsilon lies in (0, 1].")
    g = q2_givens(variant)
    k, gamma = g["k"], g["gamma"]

    def diverges(epsilon: float) -> bool:
        return tsitsiklis_van_roy_growth_factor(epsilon, gamma, k) > 1.0

    if abs(value - (6.0 - 5.0 / gamma) / 4.0) <= _TOL_3 + _SLACK:
        return not_yet(
            f"that is the 2w chain's threshold at gamma = {gamma:g}; with values w and {k:g}w "
            "the fit, and so the threshold, changes. Redo the least-squares step."
        )
    if value < 1.0 and _straddles(1.0 - value, diverges, (1e-9, 1.0), False, _TOL_3):
        return not_yet(
            "you gave 1 - epsilon, the probability that the second state stays; the question "
            "asks for the termination probability epsilon."
        )
    return _check_switch(
        value,
        diverges,
        (1e-9, 1.0),
        False,
        f"With values w and {k:g}w at gamma = {gamma:g}, least-squares DP diverges for every "
        "termination probability below a threshold within 0.001 of yours: the less often the "
        "chain ends, the more each fit leans on the bootstrapped (and growing) target.",
        "w_{k+1} / w_k is still at most 1",
        f"Minimise (w - {k:g} gamma w_k)^2 + ({k:g} w - {k:g} (1 - epsilon) gamma w_k)^2 over "
        "w (set the derivative to zero), then ask for which epsilon w_{k+1} / w_k exceeds 1.",
    )


# --- Question 3: the on-policy approach, by hand --------------------------------------------


def q3_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 3: the discount, step size and updates of the on-policy run.

    Args:
        variant: The question's variant (``None``: S&B's ``gamma = 0.99``, ``alpha = 0.01``
            and 1,000 updates of Fig. 11.2).

    Returns:
        ``{"gamma": ..., "alpha": ..., "updates": ...}``: for a variant ``gamma`` from 0.9 to
        0.99, ``alpha`` from 0.005 to 0.03 and 100 to 5,000 updates (in hundreds), redrawn
        until the fraction left lies in ``[0.1, 0.9]`` and the usual slips (``||x(7)||`` or
        nothing for ``||x(7)||^2``, ``alpha`` left out) give other numbers.
    """
    if variant is None:
        return {"gamma": BAIRD_GAMMA, "alpha": BAIRD_ALPHA, "updates": 1000}
    rng = variant_rng(variant)
    while True:
        g = {
            "gamma": float(rng.choice(_Q3_GAMMAS)),
            "alpha": float(rng.choice(_Q3_ALPHAS)),
            "updates": 100 * int(rng.integers(1, 51)),
        }
        if _q3_good(g):
            return g


def _q3_factor(gamma: float, alpha: float, norm2: float) -> float:
    """``c = 1 - alpha (1 - gamma) ||x(7)||^2`` (with ``norm2`` in place of ``||x(7)||^2``)."""
    return 1.0 - alpha * (1.0 - gamma) * norm2


def _q3_good(g: dict[str, Any]) -> bool:
    """A good question 3: a fraction in ``[0.1, 0.9]``, slips apart from the truth."""
    norm2 = float(baird_features()[6] @ baird_features()[6])
    c = _q3_factor(g["gamma"], g["alpha"], norm2)
    left = c ** g["updates"]
    slips = (
        _q3_factor(g["gamma"], g["alpha"], norm2**0.5),
        _q3_factor(g["gamma"], g["alpha"], 1.0),
        _q3_factor(g["gamma"], 1.0, norm2),
    )
    return 0.1 <= left <= 0.9 and all(
        abs(s - c) > 2 * _TOL_5 and abs(max(s, 0.0) ** g["updates"] - left) > 2 * _TOL_3
        for s in slips
    )


@graded()
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: ``[c, c ** updates]`` for on-policy updates on Baird's problem.

    Args:
        answer: ``[c, fraction]``; right if ``c`` is within 1e-5 and the fraction of ``v(7)``
            left after the given number of updates within 1e-3, either side.
        variant: The question's variant (:func:`q3_givens`).

    Returns:
        Whether the answer is right.
    """
    pair, why = finite_numbers(answer, 2, "a list [c, fraction]")
    if pair is None:
        return not_yet(why + ".")
    c, fraction = pair
    g = q3_givens(variant)
    n = g["updates"]
    truth = _q3_factor(g["gamma"], g["alpha"], float(baird_features()[6] @ baird_features()[6]))
    left = truth**n
    c_ok = abs(c - truth) <= _TOL_5 + _SLACK
    if c_ok and abs(fraction - left) <= _TOL_3 + _SLACK:
        say(
            f"Correct! c = {truth:.5f}: each update removes {1 - truth:.1e} of v(7), so after "
            f"{n:,} updates {left:.1%} of it is still there."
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
    return not_yet(f"c is right; the fraction left after {n:,} updates is c to the power {n:,}.")


def fraction_agrees(answer: Any, measured: Any) -> bool:
    """Whether question 3's fraction agrees with a measured one, to 3 decimals; says which.

    Prints neither number, so the notebook can compare the answer with its run (the expected
    update at question 3's givens) without showing the answer. Never raises.

    Args:
        answer: The student's ``[c, fraction]`` (anything).
        measured: The fraction of ``v(7)`` the run leaves after question 3's updates.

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
        "The run's v(7) after Question 3's expected updates, as a fraction of its start, "
        f"{verdict} with your answer to Question 3 (to 3 decimals)."
    )
    return agrees


# --- Question 4: predict whether the ECM keeps the weights bounded --------------------------

_Q4_WHAT = "a pair of booleans (bounded at beta 0.7?, bounded at beta 0.9?)"


def _is_prediction(answer: Any) -> bool:
    """Whether ``answer`` is a prediction of question 4 by its form: two booleans."""
    entries, _ = items(answer, 2, _Q4_WHAT)
    return entries is not None and all(isinstance(e, bool | np.bool_) for e in entries)


@graded(prediction=_is_prediction)
def q4(answer: Any, variant: int | None = None) -> bool:
    """Question 4: the prediction, for each beta of :data:`PREDICTION_BETAS`, of boundedness.

    A "predict, then run" question: the check cell records the prediction, the sweep's cell
    reveals the verdict (:func:`reveal`). The truth is the expected update's (continuous-time)
    criterion on S&B's Baird problem: bounded iff every eigenvalue of ``A(beta)`` has real part
    ``<= 0``.

    Args:
        answer: Two booleans ``(bounded at 0.7, bounded at 0.9)``.
        variant: The question's variant (the prediction is the same for every variant; the
            keyword keeps a bound checker's record and reveal of it in step).

    Returns:
        Whether both predictions are right.
    """
    entries, why = items(answer, 2, _Q4_WHAT)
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


# --- Question 5: the discount at which a stated beta is exactly the threshold ---------------


def q5_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 5: the ECM weight ``beta`` on the learner.

    Args:
        variant: The question's variant (``None``: the published question, ``beta = 0.5``,
            Sec. 6's example, which still grows at S&B's ``gamma = 0.99``).

    Returns:
        ``{"beta": ...}``: for a variant a weight in ``[0.10, 0.60]`` to two decimals (below
        question 4's 0.7, so that this question does not answer that prediction).
    """
    if variant is None:
        return {"beta": 0.5}
    return {"beta": float(variant_rng(variant).integers(10, 61)) / 100}


@graded()
def q5(answer: Any, variant: int | None = None) -> bool:
    """Question 5: the discount at which the ECM weight ``beta`` is exactly the threshold.

    On Baird's problem, the expected update, continuous-time criterion (every eigenvalue of
    ``A(beta)`` with real part ``<= 0``). Decided by the growth rate, never by a computed
    threshold: right if ``beta`` keeps the update bounded at ``answer - 0.001`` and it grows at
    ``answer + 0.001``. A right answer is followed by the comparison with S&B's
    ``gamma = 0.99`` and why it goes that way.

    Args:
        answer: A discount in ``(0, 1)``.
        variant: The question's variant (:func:`q5_givens`).

    Returns:
        Whether the answer is right.
    """
    value, why = finite_number(answer)
    if value is None:
        return not_yet(why + ": one number, a discount.")
    if not 0.0 < value < 1.0:
        return not_yet("a discount of Baird's continuing task lies strictly between 0 and 1.")
    beta = q5_givens(variant)["beta"]

    def grows(gamma: float) -> bool:
        return expected_growth_rate(baird_counterexample(gamma), beta) > 0.0

    if abs(value - (5.0 + 10.0 * beta) / (6.0 + 9.0 * beta)) <= _TOL_3 + _SLACK:
        return not_yet(
            f"you took the behaviour's probability of solid to be beta = {beta:g}; the static "
            "controller's share 1 - beta takes solid too, with probability 1/7."
        )
    return _check_switch(
        value,
        grows,
        (1e-6, 1.0 - 1e-9),
        True,
        f"With beta = {beta:g} the expected update is bounded up to a discount within 0.001 "
        f"of yours and grows beyond it, so at S&B's gamma = {BAIRD_GAMMA} this beta is not "
        "enough.\n"
        "Why: it is bounded when the behaviour takes solid with probability "
        "p = beta + (1 - beta) / 7 above p* = (6 gamma - 5) / (10 - 9 gamma), and p* rises as "
        "gamma rises (its derivative is 15 / (10 - 9 gamma)^2 > 0). A larger gamma makes "
        "every target lean more on the bootstrapped (and growing) estimate gamma v(7), so more "
        "of the learner's own distribution is needed to hold it; for gamma <= 45/51, "
        "p* <= 1/7 and even the plain off-policy controller (beta = 0) is stable.",
        "the expected update is still bounded",
        f"Bisect on gamma with expected_growth_rate(baird_counterexample(gamma), {beta:g}) > 0 "
        "meaning 'still growing', or solve p* = beta + (1 - beta) / 7 for gamma by hand.",
    )
