"""Checkers for the graded questions of notebook 05 (ablations: each skill alone, Sec. 4.2.1, 6).

* ``q1``: at a state like A (an obstacle ahead, nothing learned yet), the probability that each
  condition drives into the obstacle under the epsilon-greedy rule;
* ``q3``: at a state like B (nothing ahead, the learner has learned to turn), the greedy action
  of ``p_ECM`` for each ``w_OA`` asked;
* ``q4``: at a state like A, the greedy action of the OA+GH mixture per temperature of GH;
* ``q5``: at a state like B under sampling, the probability of leaving the learner's greedy
  action, per condition;
* ``q2``, ``q6``, ``q7``, the predictions, and the states (:func:`state_a`, :func:`state_b`,
  :func:`kind_a_states`, :func:`kind_b_states`: rows of the experiment's own 10x10 skills) live
  in :mod:`priorlab.exercises.nb05_family`, re-exported here; an experiment's cell reveals a
  prediction's verdict with ``check.reveal("qK", config)``.

**Variants** (:mod:`priorlab.exercises.variants`): ``qK_givens(None)`` is the published question
(states A and B); a variant draws another state of the same kind and its own numbers, redrawn
until it is a good question (see each ``qK_givens``). Each checker recomputes the truth from its
own copy of the givens with the library; none reads the notebook's ``config`` (a question is
about the setting it states). A checker prints one verdict, ``Correct! ...`` or ``Not yet: ...``
with a hint, returns ``True`` or ``False``, and never raises, whatever it is handed.
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture, selection_probabilities
from priorlab.envs.gridworld import ACTIONS
from priorlab.exercises import questions
from priorlab.exercises.answers import choice, describe, finite_number, is_real, not_yet, say
from priorlab.exercises.nb05_family import (
    COUNT_TOLERANCE,
    FAMILY,
    FAMILY_SEED,
    RULE_BUDGET,
    kind_a_states,
    kind_b_states,
    q2,
    q6,
    q7,
    state_a,
    state_b,
)
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import bind, variant_rng
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.skills.gridworld import softmax

__all__ = [
    "W_OA",
    "W_GH",
    "TEMPERATURES",
    "RULE_BUDGET",
    "TOLERANCE",
    "KEY_TOLERANCE",
    "COUNT_TOLERANCE",
    "CONDITION_NAMES",
    "CLEAR_GAP",
    "FAMILY",
    "FAMILY_SEED",
    "variant",
    "reveal",
    "state_a",
    "state_b",
    "kind_a_states",
    "kind_b_states",
    "q1_givens",
    "q3_givens",
    "q4_givens",
    "q5_givens",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
    "q6",
    "q7",
]

#: Weights of the heat map (``w_0 = 1``): the weight sweep's grid,
#: :data:`~priorlab.experiments.ablations.WEIGHT_GRID`.
W_OA = ab.WEIGHT_GRID
W_GH = ab.WEIGHT_GRID
#: Temperatures of goal homing in the temperature sweep
#: (:data:`~priorlab.experiments.ablations.TEMPERATURES`).
TEMPERATURES = ab.TEMPERATURES
#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 1e-3
#: Questions 3 and 4: how far a key may be from its weight or temperature (np.float32 keys).
KEY_TOLERANCE = 1e-6
#: The four conditions of section 1, in the notebook's order.
CONDITION_NAMES = tuple(c.name for c in ab.PAPER_CONDITIONS)
#: A variant's least lead of ``p_ECM``'s greedy action over the next (unless tied exactly).
CLEAR_GAP = 0.005

#: What a variant draws from: question 1's epsilons (two decimals), the weights of questions
#: 3-5, the ``w_OA`` question 3 asks and the temperatures question 4 asks.
_EPS = gw.GridConfig().rule_epsilon  # the experiment's, which no variant draws
_EPSILONS = tuple(e / 100 for e in range(10, 81) if abs(e - 100 * _EPS) >= 5)
_WEIGHTS = (0.5, 1.0, 1.5, 2.0, 3.0)
_W_OA_ASKED = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0)
_T_ASKED = (0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0)

#: This notebook's checker bound to a student's own numbers: ``check = check.variant(seed)``.
variant = bind(sys.modules[__name__])
#: ``reveal("q2", config)``: the experiment of a prediction has run, its verdict on the prediction
#: recorded before (:func:`priorlab.exercises.questions.reveal`).
reveal = functools.partial(questions.reveal, sys.modules[__name__])


def _pick(rng: np.random.Generator, states: list[dict[str, Any]]) -> dict[str, Any]:
    return states[int(rng.integers(len(states)))]


def _clear(p: np.ndarray, ties: bool = False) -> bool:
    """``p``'s greedy action leads by :data:`CLEAR_GAP` (or, if ``ties``, is tied exactly)."""
    top = np.sort(p)[::-1]
    return bool(top[0] - top[1] > CLEAR_GAP or (ties and top[0] == top[1]))


def _sources(given: dict[str, Any], skills: tuple[str, ...]) -> np.ndarray:
    return np.array([given["p0"], *(given[k] for k in skills)], dtype=float)


def _greedy_names(keys: tuple[float, ...], p_ecm: Callable[[float], np.ndarray]) -> list[str]:
    return [ACTIONS[int(np.argmax(p_ecm(k)))] for k in keys]


def _listed(keys: tuple[float, ...], names: list[str]) -> str:
    """``"0: CW, 0.5: CW, 2: FWD"``: the greedy action of each key."""
    return ", ".join(f"{k:g}: {n}" for k, n in zip(keys, names, strict=True))


# --- the givens ---------------------------------------------------------------------------------


def _q1_p_ecm(g: dict[str, Any]) -> dict[str, np.ndarray]:
    """Each condition's ``p_ECM`` at ``g``'s state."""
    return {
        c.name: Mixture(c.weights).distribution(_sources(g, c.skills)) for c in ab.PAPER_CONDITIONS
    }


def _q1_truth(g: dict[str, Any], eps: float) -> dict[str, float]:
    """P(FWD) per condition at ``g``'s state under the epsilon-greedy rule with ``eps``."""
    return {
        k: float(selection_probabilities(p, "epsilon_greedy", eps)[0])
        for k, p in _q1_p_ecm(g).items()
    }


def _apart(a: dict[str, float], b: dict[str, float]) -> bool:
    """Whether two answers differ by more than twice the tolerance in some condition."""
    return any(abs(a[k] - b[k]) > 2 * TOLERANCE for k in a)


def q1_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 1: a state like A (:func:`kind_a_states`) and the epsilon of the rule.

    Args:
        variant: The question's variant (``None``: the published question, state A at the
            experiment's ``GridConfig().rule_epsilon``).

    Returns:
        The state's givens (as :func:`state_a`) and ``epsilon``. A variant's epsilon has two
        decimals in ``[0.1, 0.8]``, at least 0.05 from the experiment's; every condition's
        ``p_ECM`` has a clear greedy action or an exact tie; the truth differs from
        ``p_ECM(FWD)`` itself and from the answer at the experiment's epsilon.
    """
    if variant is None:
        return {**state_a(), "epsilon": _EPS}
    rng, states = variant_rng(variant), kind_a_states()
    while True:
        g = {**_pick(rng, states), "epsilon": float(rng.choice(_EPSILONS))}
        p_ecm, truth = _q1_p_ecm(g), _q1_truth(g, g["epsilon"])
        if (
            all(_clear(p, ties=True) for p in p_ecm.values())
            and _apart(truth, {k: float(p[0]) for k, p in p_ecm.items()})
            and _apart(truth, _q1_truth(g, _EPS))
        ):
            return g


def q3_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 3: a state like B (:func:`kind_b_states`), ``w_0``, ``w_GH`` and the ``w_OA`` asked.

    Args:
        variant: The question's variant (``None``: the published question, state B, ``w_0 =
            w_GH = 1`` and the heat map's :data:`W_OA`).

    Returns:
        The state's givens (as :func:`state_b`), ``w_0``, ``w_GH`` and ``w_oa`` (the weights
        asked, increasing). A variant's ``w_0`` is one of 0.5-2, ``w_GH`` one of 0.5-3, five
        ``w_OA`` in ``[0, 5]``; at each, ``p_ECM``'s greedy action is clear, and the answer
        has at least two different actions.
    """
    if variant is None:
        return {**state_b(), "w_0": 1.0, "w_GH": 1.0, "w_oa": W_OA}
    rng, states = variant_rng(variant), kind_b_states()
    while True:
        g = {
            **_pick(rng, states),
            "w_0": float(rng.choice([0.5, 1.0, 1.5, 2.0])),
            "w_GH": float(rng.choice([0.5, 1.0, 2.0, 3.0])),
            "w_oa": tuple(float(w) for w in np.sort(rng.choice(_W_OA_ASKED, 5, replace=False))),
        }
        p_ecm = _q3_mixture(g)
        if all(_clear(p_ecm(w)) for w in g["w_oa"]):
            if len(set(_greedy_names(g["w_oa"], p_ecm))) > 1:
                return g


def _q3_mixture(g: dict[str, Any]) -> Callable[[float], np.ndarray]:
    rows = _sources(g, ("OA", "GH"))
    return lambda w: Mixture([g["w_0"], w, g["w_GH"]]).distribution(rows)


def q4_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 4: a state like A, the OA+GH weights and the temperatures of GH asked.

    Args:
        variant: The question's variant (``None``: the published question, state A, weights
            ``(1, 1, 1)`` and the sweep's :data:`TEMPERATURES`).

    Returns:
        The state's givens (as :func:`state_a`), ``weights`` ``(w_0, w_OA, w_GH)`` and
        ``temperatures`` (increasing). A variant's ``w_0`` is 1, ``w_OA`` one of 0.5-2, ``w_GH``
        one of 0.5-4, four temperatures in ``[0.02, 2]``; at each, ``p_ECM``'s greedy action is
        clear, and the answer has at least two different actions.
    """
    if variant is None:
        return {**state_a(), "weights": (1.0, 1.0, 1.0), "temperatures": TEMPERATURES}
    rng, states = variant_rng(variant), kind_a_states()
    while True:
        g = {
            **_pick(rng, states),
            "weights": (
                1.0,
                float(rng.choice([0.5, 1.0, 2.0])),
                float(rng.choice([0.5, 1.0, 2.0, 3.0, 4.0])),
            ),
            "temperatures": tuple(float(t) for t in np.sort(rng.choice(_T_ASKED, 4, False))),
        }
        p_ecm = _q4_mixture(g)
        if all(_clear(p_ecm(t)) for t in g["temperatures"]):
            if len(set(_greedy_names(g["temperatures"], p_ecm))) > 1:
                return g


def _q4_mixture(g: dict[str, Any]) -> Callable[[float], np.ndarray]:
    def p_ecm(t: float) -> np.ndarray:
        rows = np.array([g["p0"], g["OA"], softmax(np.array(g["q_GH"]), t)])
        return Mixture(g["weights"]).distribution(rows)

    return p_ecm


def q5_givens(variant: int | None = None) -> dict[str, Any]:
    """Question 5: a state like B and each condition's weights (p_0 first, then its skills).

    Args:
        variant: The question's variant (``None``: the published question, state B and the
            conditions' own weights).

    Returns:
        The state's givens (as :func:`state_b`) and ``weights``, ``{condition name: weights}``.
        A variant draws ``w_0``, ``w_OA``, ``w_GH`` from 0.5-3 (each condition takes its
        sources' weights); the four answers differ pairwise by more than twice the tolerance.
    """
    if variant is None:
        return {**state_b(), "weights": {c.name: c.weights for c in ab.PAPER_CONDITIONS}}
    rng, states = variant_rng(variant), kind_b_states()
    while True:
        w = dict(zip(("p0", "OA", "GH"), (float(x) for x in rng.choice(_WEIGHTS, 3)), strict=True))
        weights = {c.name: tuple(w[k] for k in ("p0", *c.skills)) for c in ab.PAPER_CONDITIONS}
        g = {**_pick(rng, states), "weights": weights}
        values = sorted(_q5_truth(g).values())
        if all(b - a > 2 * TOLERANCE for a, b in zip(values, values[1:], strict=False)):
            return g


def _q5_truth(g: dict[str, Any]) -> dict[str, float]:
    """P(not the learner's greedy action) per condition under sampling, at ``g``'s state."""
    a = ACTIONS.index(g["greedy"])
    out = {}
    for cond in ab.PAPER_CONDITIONS:
        p_ecm = Mixture(g["weights"][cond.name], rule="sample").distribution(
            _sources(g, cond.skills)
        )
        out[cond.name] = float(1.0 - selection_probabilities(p_ecm, "sample", 0.0)[a])
    return out


# --- reading answers -------------------------------------------------------------------------


def _describe(value: Any) -> str:
    """:func:`describe`, with the hint to replace a ``None`` left in an answer cell."""
    return "None (replace the None in the answer cell)" if value is None else describe(value)


def _probabilities(answer: Any, what: str) -> tuple[dict[str, float] | None, str | None]:
    """The answer as ``{condition name: probability}``, or a hint.

    Keys are read without spaces and case; each value must be a finite number (the hint names
    the first condition whose value is not).
    """
    example = "{'TRA': ..., 'OA': ..., 'GH': ..., 'OA+GH': ...}"
    if not isinstance(answer, dict):
        return None, f"give a dict {example} of {what}, not {_describe(answer)}."
    out = {}
    for key, value in answer.items():
        if isinstance(key, str):
            out[key.replace(" ", "").upper()] = value
    missing = [n for n in CONDITION_NAMES if n not in out]
    if missing:
        return None, f"the dict needs one entry per condition {CONDITION_NAMES}; missing {missing}."
    numbers = {}
    for name in CONDITION_NAMES:
        numbers[name], _ = finite_number(out[name])
        if numbers[name] is None:
            return None, f"{name}: give one probability, a number, not {_describe(out[name])}."
    return numbers, None


def _by_number(
    answer: Any, keys: tuple[float, ...], name: str
) -> tuple[dict[float, Any] | None, str | None]:
    """The answer as ``{number: value}`` over ``keys``, or a hint."""
    example = "{" + ", ".join(f"{k:g}: ..." for k in keys[:2]) + ", ...}"
    if not isinstance(answer, dict):
        return None, f"give a dict {example}, one entry per {name}, not {_describe(answer)}."
    out: dict[float, Any] = {}
    for key, value in answer.items():
        if not is_real(key) or not np.isfinite(float(key)):
            return None, f"the keys are the numbers {keys} themselves, not {_describe(key)}."
        # match within KEY_TOLERANCE: np.float32(0.1) is 0.10000000149..., still the key 0.1
        near = [k for k in keys if abs(float(key) - k) <= KEY_TOLERANCE]
        if not near:
            return None, f"the keys are the {name}s {keys}; {float(key):g} is not one of them."
        if near[0] in out:
            return None, f"the dict has two entries for the {name} {near[0]:g}."
        out[near[0]] = value
    missing = [k for k in keys if k not in out]
    if missing:
        return None, f"the dict needs one entry per {name} in {keys}; missing {missing}."
    return {k: out[k] for k in keys}, None


def _actions(
    answer: Any, keys: tuple[float, ...], name: str
) -> tuple[dict[float, str] | None, str | None]:
    """The answer as ``{number: action name}`` over ``keys`` (see :func:`_by_number`), or a hint."""
    values, hint = _by_number(answer, keys, name)
    if hint:
        return None, hint
    out = {}
    for key, value in values.items():
        action = choice(value, ACTIONS)
        if action is None:
            extra = " (the action's name, not its index)" if is_real(value) else ""
            return None, f"name each action 'FWD', 'CW' or 'CCW'{extra}; got {_describe(value)}."
        out[key] = action
    return out, None


def _not_greedy(actions: dict[float, str], p_ecm: Callable[[float], np.ndarray]) -> list[float]:
    """The keys whose action is not the greedy action of ``p_ecm(key)`` (the first, on a tie)."""
    return [k for k, action in actions.items() if action != ACTIONS[int(np.argmax(p_ecm(k)))]]


# --- the questions ------------------------------------------------------------------------------


@graded()
def q1(answer: Any, variant: int | None = None) -> bool:
    """Question 1: at :func:`q1_givens`' state, P(the executed action is FWD) per condition.

    Under the epsilon-greedy rule with the question's epsilon (not the notebook's ``config``).

    Args:
        answer: ``{condition name: probability}`` for the four conditions (to 3 decimals).
        variant: The question's variant (:func:`q1_givens`).

    Returns:
        Whether every entry is within :data:`TOLERANCE`.
    """
    values, hint = _probabilities(answer, "probabilities of FWD")
    if hint:
        return not_yet(hint)
    g = q1_givens(variant)
    eps, truth = g["epsilon"], _q1_truth(g, g["epsilon"])
    p_ecm = {k: float(p[0]) for k, p in _q1_p_ecm(g).items()}
    wrong = [k for k in CONDITION_NAMES if abs(values[k] - truth[k]) > TOLERANCE]
    if not wrong:
        say(
            "Correct! Where nothing is learned yet, the condition's skills alone decide what the "
            "greedy part of the rule does at the obstacle."
        )
        return True
    names = ", ".join(wrong)
    notebook = gw.GridConfig().rule_epsilon
    at_notebook = _q1_truth(g, notebook)
    if eps != notebook and all(abs(values[k] - at_notebook[k]) <= TOLERANCE for k in truth):
        say(
            f"Not yet ({names}): that is the rule at config.rule_epsilon = {notebook:g}; this "
            f"question's epsilon is {eps:g}, printed with its state."
        )
    elif any(abs(values[k] - p_ecm[k]) <= TOLERANCE for k in wrong):
        say(
            f"Not yet ({names}): that is p_ECM(FWD) itself; the rule takes the greedy action of "
            f"p_ECM with probability 1 - epsilon (ties shared) and a uniform one with epsilon = "
            f"{eps:g}."
        )
    else:
        say(
            f"Not yet ({names}): stack p_0 and the condition's skills in order, mix them with "
            "Mixture(condition.weights), then apply the epsilon-greedy rule to p_ECM."
        )
    return False


@graded()
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: at :func:`q3_givens`' state, the greedy action of ``p_ECM`` for each ``w_OA``.

    Args:
        answer: ``{w_OA: "FWD" | "CW" | "CCW"}`` for every ``w_OA`` asked.
        variant: The question's variant (:func:`q3_givens`).

    Returns:
        Whether every entry is right.
    """
    g = q3_givens(variant)
    keys = g["w_oa"]
    actions, hint = _actions(answer, keys, "w_OA")
    if hint:
        return not_yet(hint)
    p_ecm = _q3_mixture(g)
    wrong = _not_greedy(actions, p_ecm)
    if not wrong:
        say(
            f"Correct! p_ECM ranks first, by w_OA, {_listed(keys, _greedy_names(keys, p_ecm))}: "
            "the weights decide which source wins where the sources disagree, whatever the "
            "learner has learned."
        )
        return True
    return not_yet(
        f"{len(wrong)} of the {len(keys)} weights are not right. Compare "
        "w_0 p_0 + w_OA p_OA + w_GH p_GH action by action (the sum of the weights divides "
        "every entry alike, so it cannot change the order)."
    )


@graded()
def q4(answer: Any, variant: int | None = None) -> bool:
    """Question 4: at :func:`q4_givens`' state, OA+GH's greedy action per temperature of GH.

    Args:
        answer: ``{T: "FWD" | "CW" | "CCW"}`` for every temperature asked.
        variant: The question's variant (:func:`q4_givens`).

    Returns:
        Whether every entry is right.
    """
    g = q4_givens(variant)
    keys = g["temperatures"]
    actions, hint = _actions(answer, keys, "temperature")
    if hint:
        return not_yet(hint)
    p_ecm = _q4_mixture(g)
    wrong = _not_greedy(actions, p_ecm)
    if not wrong:
        say(
            f"Correct! OA+GH ranks first, by T, {_listed(keys, _greedy_names(keys, p_ecm))}: a "
            "sharp GH votes like a one-hot skill, so its temperature decides whether it "
            "outvotes OA."
        )
        return True
    return not_yet(
        f"{len(wrong)} of the {len(keys)} temperatures are not right. "
        "Recompute p_GH = softmax(Q_GH / T) at each temperature "
        "(priorlab.skills.gridworld.softmax) before mixing it with p_0 and OA."
    )


@graded()
def q5(answer: Any, variant: int | None = None) -> bool:
    """Question 5: at :func:`q5_givens`' state under sampling, P(not the learner's greedy action).

    Args:
        answer: ``{condition name: probability}`` for the four conditions (to 3 decimals).
        variant: The question's variant (:func:`q5_givens`).

    Returns:
        Whether every entry is within :data:`TOLERANCE`.
    """
    values, hint = _probabilities(answer, "probabilities")
    if hint:
        return not_yet(hint)
    g = q5_givens(variant)
    truth = _q5_truth(g)
    wrong = [k for k in CONDITION_NAMES if abs(values[k] - truth[k]) > TOLERANCE]
    if not wrong:
        say(
            "Correct! Under sampling, an agent leaves its learned action only where a skill "
            "disagrees with it, and only as often as that skill's share of p_ECM."
        )
        return True
    say(
        f"Not yet ({', '.join(wrong)}): sampling executes a ~ p_ECM, so the answer is "
        f"1 - p_ECM({g['greedy']}) under each condition's weights, as printed."
    )
    return False
