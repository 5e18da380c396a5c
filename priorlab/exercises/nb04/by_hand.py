"""Questions 1-4 of notebook 04, worked by hand: the Boltzmann row, p_ECM, the selection rules.

* :func:`q1`: a goal-homing Boltzmann row ``p(a|s) = exp(Q(s,a)/T) / sum exp(Q(s,a')/T)`` from
  given Q-values and a temperature (Sec. 4.2.2);
* :func:`q2`: the same row far from G at ``T = 1``, its largest probability (why GH is nearly
  flat);
* :func:`q3`: ``p_ECM = w^T p / sum w`` from given source rows and weights (Sec. 4.2.1);
* :func:`q4`: each action's probability under the paper's two selection rules on that
  ``p_ECM``.

The givens live here (:func:`q1_givens`, ...); every checker recomputes the truth from its own
copy with the library (:class:`~priorlab.skills.gridworld.GoalHoming`,
:class:`~priorlab.ecm.mixture.Mixture`, :func:`~priorlab.ecm.mixture.selection_probabilities`),
and so does every hint that names a slip (the row at ``T = 1``, the plain average).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture, selection_probabilities
from priorlab.envs.gridworld import ACTIONS
from priorlab.exercises.answers import never_raises, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.skills.gridworld import GoalHoming

#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 1e-3
#: Tolerance of question 2, asked "to 4 decimals".
TOLERANCE_Q2 = 1e-4


# --- the givens ------------------------------------------------------------------------------


def q1_givens() -> dict[str, Any]:
    """Question 1: the GH Q-values of one state and a temperature.

    With ``alpha = 1`` and exact values, ``Q(s, a) = gamma ** (k_a - 1)`` where ``k_a`` is the
    number of actions to G when ``a`` is taken first: here 4 (FWD), 3 (CW) and 5 (CCW).

    Returns:
        ``q`` (the Q-values of FWD, CW, CCW) and ``temperature``.
    """
    return {"q": (0.729, 0.81, 0.6561), "temperature": 0.1}


def q2_givens() -> dict[str, Any]:
    """Question 2: a state far from G, given as actions to G after each first action.

    Returns:
        ``gamma``, ``actions_to_goal`` (after FWD, CW, CCW first) and ``temperature``.
    """
    return {"gamma": 0.9, "actions_to_goal": (20, 21, 23), "temperature": 1.0}


def q3_givens() -> dict[str, Any]:
    """Question 3: the three sources' rows ``p_j(.|s)`` over (FWD, CW, CCW) and the weights.

    Returns:
        ``sources`` (their names), ``p_sources`` (one row per source) and ``weights``.
    """
    return {
        "sources": ("p_0 (learner)", "OA", "GH"),
        "p_sources": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.30, 0.31, 0.39)),
        "weights": (1.0, 1.0, 2.0),
    }


def q4_givens() -> dict[str, Any]:
    """Question 4: the epsilon of the epsilon-greedy rule (applied to question 3's ``p_ECM``).

    Returns:
        ``epsilon``.
    """
    return {"epsilon": 0.2}


def _q2_q_values() -> np.ndarray:
    g = q2_givens()
    return g["gamma"] ** (np.array(g["actions_to_goal"], dtype=float) - 1.0)


def _boltzmann(q: Any, temperature: float) -> np.ndarray:
    """The GH row of one state, by the library's goal-homing skill."""
    return GoalHoming(np.array([q], dtype=float), temperature=temperature).probabilities(0)


def _p_ecm() -> np.ndarray:
    g = q3_givens()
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
def q1(answer: Any) -> bool:
    """Question 1: GH's Boltzmann row ``p(.|s)`` for :func:`q1_givens`, to 3 decimals.

    Args:
        answer: GH's probabilities of FWD, CW and CCW at the temperature given.

    Returns:
        Whether every entry is within :data:`TOLERANCE` of the library's row.
    """
    p, hint = _vector(answer)
    if p is None:
        return not_yet(f"{hint}.")
    g = q1_givens()
    truth = _boltzmann(g["q"], g["temperature"])
    if np.all(np.abs(p - truth) <= TOLERANCE):
        gap = g["q"][1] - g["q"][0]
        say(
            f"Correct! p = {_fmt(truth)}: at T = {g['temperature']} the gap of {gap:.3f} "
            f"between CW and FWD is {gap / g['temperature']:.2f} in the exponent, a clear "
            "preference."
        )
        return True
    if abs(p.sum() - 1.0) > 2 * TOLERANCE:
        return not_yet(
            f"your entries sum to {p.sum():.3f}; divide each exp(Q/T) by the sum of all three."
        )
    if np.all(np.abs(p - _boltzmann(g["q"], 1.0)) <= TOLERANCE):
        return not_yet(f"that is the row at T = 1; divide the Q-values by T = {g['temperature']}.")
    return not_yet("compute exp(Q(s,a)/T) for each action, then divide by their sum.")


@graded()
@never_raises(_FAILED)
def q2(answer: Any) -> bool:
    """Question 2: the largest GH probability at ``T = 1`` far from G (:func:`q2_givens`).

    Args:
        answer: One number, to 4 decimals.

    Returns:
        Whether it is within :data:`TOLERANCE_Q2` of the truth.
    """
    value, hint = _number(answer)
    if value is None:
        return not_yet(f"{hint}.")
    g = q2_givens()
    q = _q2_q_values()
    truth = float(_boltzmann(q, g["temperature"]).max())
    if abs(value - truth) <= TOLERANCE_Q2:
        say(
            f"Correct! {truth:.4f}, barely above 1/3: the Q-values differ by "
            f"{q[0] - q[1]:.4f} and {q[1] - q[2]:.4f}, so exp(Q) hardly tells them apart. "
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
def q3(answer: Any) -> bool:
    """Question 3: ``p_ECM(.|s)`` for :func:`q3_givens`, to 3 decimals.

    The slips the hints name are the library's mixture too: ``w^T p`` undivided is ``p_ECM``
    times ``sum w``, the plain average is the mixture with equal weights.

    Args:
        answer: The mixture's probabilities of FWD, CW and CCW.

    Returns:
        Whether every entry is within :data:`TOLERANCE` of :class:`~priorlab.ecm.Mixture`'s.
    """
    p, hint = _vector(answer)
    if p is None:
        return not_yet(f"{hint}.")
    truth = _p_ecm()
    g = q3_givens()
    w, rows = np.array(g["weights"]), np.array(g["p_sources"])
    if np.all(np.abs(p - truth) <= TOLERANCE):
        say(
            f"Correct! p_ECM = {_fmt(truth)}. The learner (CCW) and OA (CW) cancel out; GH's "
            "weak lean, weighted 2, decides which action is greedy."
        )
        return True
    if np.all(np.abs(p - truth * w.sum()) <= TOLERANCE):
        return not_yet(f"w^T p sums to {w.sum():g}; divide by the sum of the weights.")
    if np.all(np.abs(p - Mixture(np.ones(w.size)).distribution(rows)) <= TOLERANCE):
        return not_yet("that is the plain average; weight each source's row by its w_j.")
    return not_yet("multiply each source's row by its weight, add the rows, divide by sum w.")


@graded(answers=2)
@never_raises(_FAILED)
def q4(p_sample: Any, p_eps_greedy: Any) -> bool:
    """Question 4: each action's probability under both selection rules, on question 3's p_ECM.

    Args:
        p_sample: Three probabilities when the action is sampled from ``p_ECM``.
        p_eps_greedy: Three probabilities under the epsilon-greedy rule (:func:`q4_givens`).

    Returns:
        Whether both are within :data:`TOLERANCE` of the truth, entry by entry.
    """
    a, hint_a = _vector(p_sample)
    b, hint_b = _vector(p_eps_greedy)
    if a is None or b is None:
        which = "p_sample" if a is None else "p_eps_greedy"
        say(f"Not yet ({which}): {hint_a or hint_b}.")
        return False
    p = _p_ecm()
    eps = q4_givens()["epsilon"]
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
    if np.all(np.abs(b - naive) <= TOLERANCE):
        hint = (
            "the paper's greedy share is (N - eps (N - 1)) / N, not 1 - eps: the random pick "
            "may also land on the greedy action."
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
