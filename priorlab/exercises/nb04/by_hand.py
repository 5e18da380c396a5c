"""Questions 1-4 of notebook 04, worked by hand: the Boltzmann row, p_ECM, the selection rules.

* :func:`q1`: a goal-homing Boltzmann row ``p(a|s) = exp(Q(s,a)/T) / sum exp(Q(s,a')/T)`` from
  given Q-values and a temperature (Sec. 4.2.2);
* :func:`q2`: the same row far from G at ``T = 1``, its largest probability (why GH is nearly
  flat);
* :func:`q3`: ``p_ECM = w^T p / sum w`` from given source rows and weights (Sec. 4.2.1);
* :func:`q4`: each action's probability under the paper's two selection rules on a state's
  ``p_ECM``.

Each checker takes the question's ``variant`` (its givens, :mod:`priorlab.exercises.nb04.givens`:
``None`` is the published question) and recomputes the truth from its own copy of them with the
library (:class:`~priorlab.skills.gridworld.GoalHoming`, :class:`~priorlab.ecm.mixture.Mixture`,
:func:`~priorlab.ecm.mixture.selection_probabilities`), and so does every hint that names a slip
(the row at ``T = 1``, the plain average, the notebook's epsilon).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture, selection_probabilities
from priorlab.envs.gridworld import ACTIONS
from priorlab.exercises.answers import never_raises, not_yet, say
from priorlab.exercises.nb04.givens import q1_givens, q2_givens, q3_givens, q4_givens
from priorlab.exercises.questions import graded
from priorlab.experiments.gridworld import GridConfig
from priorlab.skills.gridworld import GoalHoming

#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 1e-3
#: Tolerance of question 2, asked "to 4 decimals".
TOLERANCE_Q2 = 1e-4


def _q2_q_values(variant: int | None = None) -> np.ndarray:
    g = q2_givens(variant)
    return g["gamma"] ** (np.array(g["actions_to_goal"], dtype=float) - 1.0)


def _boltzmann(q: Any, temperature: float) -> np.ndarray:
    """The GH row of one state, by the library's goal-homing skill."""
    return GoalHoming(np.array([q], dtype=float), temperature=temperature).probabilities(0)


def _p_ecm(g: dict[str, Any]) -> np.ndarray:
    """``p_ECM`` of the givens ``g`` (question 3's or 4's), by the library's mixture."""
    return Mixture(g["weights"], rule="sample").distribution(np.array(g["p_sources"]))


# --- reading answers -------------------------------------------------------------------------


def _short(answer: Any) -> str:
    """A short description of ``answer`` for a hint, never cut in the middle of a number."""
    text = repr(answer)
    if len(text) <= 60:
        return f"{type(answer).__name__} {text}"
    try:
        n = len(answer)
    except TypeError:
        return f"a {type(answer).__name__}"
    return f"a {type(answer).__name__} of {n} items"


def _number(answer: Any) -> tuple[float | None, str]:
    """A finite number from ``answer``, or ``None`` and the hint to print."""
    if answer is None or answer is Ellipsis:
        return None, "put your answer (a number) in the variable first"
    if isinstance(answer, str | bytes):
        return None, f"give a number, not the string {answer!r}"
    if isinstance(answer, bool | np.bool_):
        return None, f"give a number, not {answer!r}"
    try:
        value = float(np.asarray(answer, dtype=float).reshape(()))
    except (TypeError, ValueError):
        try:
            n = len(answer)
        except TypeError:
            return None, f"give one number, not {_short(answer)}"
        return None, f"give one number, not a {type(answer).__name__} of {n} items"
    if not np.isfinite(value):
        return None, f"give a finite number, not {value}"
    return value, ""


def _vector(answer: Any, n: int = 3) -> tuple[np.ndarray | None, str]:
    """A vector of ``n`` finite numbers from ``answer``, or ``None`` and the hint to print."""
    if answer is None or answer is Ellipsis:
        return None, f"put your answer (a list of {n} numbers) in the variable first"
    if isinstance(answer, str | bytes):
        shown = repr(answer) if len(answer) <= 40 else "a long one"
        return None, f"give a list of {n} numbers, not the string {shown}"
    if isinstance(answer, dict | set):
        return (
            None,
            f"give a list of {n} numbers (FWD, CW, CCW), not a {type(answer).__name__}",
        )
    try:
        items = list(answer)
    except TypeError:
        return None, f"give a list of {n} numbers, not {_short(answer)}"
    if len(items) != n:
        return None, f"give {n} numbers (FWD, CW, CCW); got {len(items)}"
    values = []
    for item in items:
        if isinstance(item, str | bytes | bool | np.bool_) or item is None:
            return None, f"every entry must be a number; got {item!r}"
        try:
            values.append(float(np.asarray(item, dtype=float).reshape(())))
        except (TypeError, ValueError):
            return None, f"every entry must be a number; got {_short(item)}"
    arr = np.array(values)
    if not np.all(np.isfinite(arr)):
        return None, f"every entry must be a finite number; got {arr.tolist()}"
    return arr, ""


def _fmt(p: np.ndarray, decimals: int = 3) -> str:
    return "(" + ", ".join(f"{x:.{decimals}f}" for x in p) + ")"


# --- questions 1-4 ---------------------------------------------------------------------------

#: The verdict of a check that failed on an error it did not expect (it never raises).
_FAILED = "checking failed with {kind}: {error}"


@graded()
@never_raises(_FAILED)
def q1(answer: Any, variant: int | None = None) -> bool:
    """Question 1: GH's Boltzmann row ``p(.|s)`` for :func:`q1_givens`, to 3 decimals.

    Args:
        answer: GH's probabilities of FWD, CW and CCW at the temperature given.
        variant: The question's variant (:func:`q1_givens`).

    Returns:
        Whether every entry is within :data:`TOLERANCE` of the library's row.
    """
    p, hint = _vector(answer)
    if p is None:
        return not_yet(f"{hint}.")
    g = q1_givens(variant)
    truth = _boltzmann(g["q"], g["temperature"])
    if np.all(np.abs(p - truth) <= TOLERANCE):
        top = np.sort(np.array(g["q"]))
        gap = top[-1] - top[-2]
        say(
            f"Correct! p = {_fmt(truth)}: at T = {g['temperature']:g} the gap of {gap:.4f} "
            f"between the two best actions is {gap / g['temperature']:.2f} in the exponent, a "
            "clear preference."
        )
        return True
    if abs(p.sum() - 1.0) > 2 * TOLERANCE:
        return not_yet(
            f"your entries sum to {p.sum():.3f}; divide each exp(Q/T) by the sum of all three."
        )
    if np.all(np.abs(p - _boltzmann(g["q"], 1.0)) <= TOLERANCE):
        return not_yet(
            f"that is the row at T = 1; divide the Q-values by T = {g['temperature']:g}."
        )
    return not_yet("compute exp(Q(s,a)/T) for each action, then divide by their sum.")


@graded()
@never_raises(_FAILED)
def q2(answer: Any, variant: int | None = None) -> bool:
    """Question 2: the largest GH probability at ``T = 1`` far from G (:func:`q2_givens`).

    Args:
        answer: One number, to 4 decimals.
        variant: The question's variant (:func:`q2_givens`).

    Returns:
        Whether it is within :data:`TOLERANCE_Q2` of the truth.
    """
    value, hint = _number(answer)
    if value is None:
        return not_yet(f"{hint}.")
    g = q2_givens(variant)
    q = _q2_q_values(variant)
    truth = float(_boltzmann(q, g["temperature"]).max())
    if abs(value - truth) <= TOLERANCE_Q2:
        gaps = np.diff(np.sort(q))[::-1]
        say(
            f"Correct! {truth:.4f}, barely above 1/3: the Q-values differ by "
            f"{gaps[0]:.4f} and {gaps[1]:.4f}, so exp(Q) hardly tells them apart. "
            "Each extra action multiplies a value by gamma, so the gaps shrink like "
            "gamma^(k-1) (1 - gamma) the farther the state is from G."
        )
        return True
    off_by_one = float(_boltzmann(g["gamma"] ** np.array(g["actions_to_goal"]), 1.0).max())
    if abs(value - off_by_one) <= TOLERANCE_Q2:
        return not_yet("Q(s,a) = gamma^(k - 1) for k actions to G (the last one earns the +1).")
    if abs(value - 1.0 / 3.0) <= TOLERANCE_Q2:
        return not_yet("nearly, but not exactly, uniform; compute it to 4 decimals.")
    if not 1.0 / 3.0 <= value <= 1.0:
        return not_yet("the largest of three probabilities lies between 1/3 and 1.")
    return not_yet(
        "Q = gamma^(k - 1) for each action, then exp(Q/T) / sum; report the largest entry to "
        "4 decimals."
    )


@graded()
@never_raises(_FAILED)
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: ``p_ECM(.|s)`` for :func:`q3_givens`, to 3 decimals.

    The slips the hints name are the library's mixture too: ``w^T p`` undivided is ``p_ECM``
    times ``sum w``, the plain average is the mixture with equal weights.

    Args:
        answer: The mixture's probabilities of FWD, CW and CCW.
        variant: The question's variant (:func:`q3_givens`).

    Returns:
        Whether every entry is within :data:`TOLERANCE` of :class:`~priorlab.ecm.Mixture`'s.
    """
    p, hint = _vector(answer)
    if p is None:
        return not_yet(f"{hint}.")
    g = q3_givens(variant)
    truth = _p_ecm(g)
    w, rows = np.array(g["weights"]), np.array(g["p_sources"])
    if np.all(np.abs(p - truth) <= TOLERANCE):
        best = ACTIONS[int(np.argmax(truth))]
        say(
            f"Correct! p_ECM = {_fmt(truth)}: {best} is its greedy action. Each source counts "
            "in proportion to its weight, so a weak lean can decide where strong sources cancel."
        )
        return True
    if np.all(np.abs(p - truth * w.sum()) <= TOLERANCE):
        return not_yet(f"w^T p sums to {w.sum():g}; divide by the sum of the weights.")
    if np.all(np.abs(p - Mixture(np.ones(w.size)).distribution(rows)) <= TOLERANCE):
        return not_yet("that is the plain average; weight each source's row by its w_j.")
    return not_yet("multiply each source's row by its weight, add the rows, divide by sum w.")


@graded(answers=2)
@never_raises(_FAILED)
def q4(p_sample: Any, p_eps_greedy: Any, variant: int | None = None) -> bool:
    """Question 4: each action's probability under both selection rules, for :func:`q4_givens`.

    Args:
        p_sample: Three probabilities when the action is sampled from ``p_ECM``.
        p_eps_greedy: Three probabilities under the epsilon-greedy rule.
        variant: The question's variant (:func:`q4_givens`).

    Returns:
        Whether both are within :data:`TOLERANCE` of the truth, entry by entry.
    """
    a, hint_a = _vector(p_sample)
    b, hint_b = _vector(p_eps_greedy)
    if a is None or b is None:
        which = "p_sample" if a is None else "p_eps_greedy"
        say(f"Not yet ({which}): {hint_a or hint_b}.")
        return False
    g = q4_givens(variant)
    p, eps = _p_ecm(g), g["epsilon"]
    sample = selection_probabilities(p, "sample", eps)
    greedy = selection_probabilities(p, "epsilon_greedy", eps)
    ok_a = bool(np.all(np.abs(a - sample) <= TOLERANCE))
    ok_b = bool(np.all(np.abs(b - greedy) <= TOLERANCE))
    if ok_a and ok_b:
        best = ACTIONS[int(np.argmax(p))]
        say(
            f"Correct! Sampling plays {best} with probability {sample.max():.3f}; "
            f"epsilon-greedy with {greedy.max():.3f}: the rule, not only the mixture, "
            "decides how strongly the skills steer."
        )
        return True
    if not ok_a:
        hint = "sampling from p_ECM plays each action with its probability under p_ECM."
        say(f"Not yet (p_sample): {hint}")
        return False
    naive = np.where(p == p.max(), 1.0 - eps, eps / (p.size - 1))  # the slip: 1 - eps greedy
    notebook_eps = GridConfig().rule_epsilon
    if np.all(np.abs(b - naive) <= TOLERANCE):
        hint = (
            "the paper's greedy share is (N - eps (N - 1)) / N, not 1 - eps: the random pick "
            "may also land on the greedy action."
        )
    elif notebook_eps != eps and np.all(
        np.abs(b - selection_probabilities(p, "epsilon_greedy", notebook_eps)) <= TOLERANCE
    ):
        hint = (
            f"that is the rule at the experiment's epsilon ({notebook_eps:g}); this question's "
            f"is {eps:g}."
        )
    elif abs(b.sum() - 1.0) > 2 * TOLERANCE:
        hint = f"your entries sum to {b.sum():.3f}, not 1."
    else:
        hint = (
            "the greedy action of p_ECM gets (N - eps (N - 1)) / N, each other action eps / N, "
            "with N = 3 actions."
        )
    say(f"Not yet (p_eps_greedy): {hint}")
    return False
