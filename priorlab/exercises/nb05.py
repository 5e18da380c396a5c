"""Checkers for the graded questions of notebook 05 (ablations: each skill alone, Sec. 4.2.1, 6).

* ``q1``: at state A (an obstacle ahead, nothing learned yet), the probability that each of the
  four conditions drives into the obstacle under the epsilon-greedy rule;
* ``q2``: predict, then run: which single skill, OA or GH, has the lower censored mean on 10x10;
* ``q3``: at state B (the learner has learned to turn, nothing ahead), the greedy action of
  ``p_ECM`` for each weight ``w_OA`` of the heat map;
* ``q4``: at state A, the greedy action of the OA+GH mixture for each temperature of GH;
* ``q5``: at state B under the sampling rule, the probability of leaving the learner's greedy
  action, per condition;
* ``q6``: predict, then run: how many of the 30 TRA runs converge under the sampling rule;
* ``q7``: predict, then run: is the median TRA/SBA ratio over a family of random 25x25 maps
  larger or smaller than over its 10x10 maps? Its checker and the family it runs
  (:data:`FAMILY`) live in :mod:`priorlab.exercises.nb05_family`, re-exported here.

The givens of the by-hand questions live here (:func:`state_a`, :func:`state_b`: the rows of the
experiment's own 10x10 skills at two states, ``tests/test_claims_nb05.py`` checks them); the
notebook displays them and each checker recomputes the truth from its own copy with the library
(:class:`~priorlab.ecm.mixture.Mixture`, :func:`~priorlab.ecm.mixture.selection_probabilities`,
:func:`~priorlab.skills.gridworld.softmax`). The predictions are graded against the library's
run of the same conditions with the notebook's ``config``, through the library's memos
(:func:`~priorlab.experiments.ablations.run_conditions_cached`,
:func:`~priorlab.experiments.ablations.rule_comparison_cached`), so the notebook and its checks
run each condition once. A checker prints
one verdict, ``Correct! ...`` or ``Not yet: ...`` with a hint, returns ``True`` or ``False``, and
never raises, whatever it is handed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from priorlab.ecm.mixture import Mixture, selection_probabilities
from priorlab.envs.gridworld import ACTIONS
from priorlab.exercises.answers import (
    choice,
    describe,
    finite_number,
    is_real,
    not_yet,
    say,
    whole_number,
)
from priorlab.exercises.nb05_family import FAMILY, q7
from priorlab.exercises.questions import graded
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
    "FAMILY",
    "state_a",
    "state_b",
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
#: Learning-step budget of the selection-rule comparison on the 10x10 world.
RULE_BUDGET = 100_000
#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 1e-3
#: Questions 3 and 4: how far a key may be from its weight or temperature (np.float32 keys).
KEY_TOLERANCE = 1e-6
#: Question 6: how far (in runs) a predicted count may be from the recomputed one.
COUNT_TOLERANCE = 3
#: The four conditions of section 1, in the notebook's order.
CONDITION_NAMES = tuple(c.name for c in ab.PAPER_CONDITIONS)


def state_a() -> dict[str, Any]:
    """Givens of state A: 10x10 cell (5, 4) facing NE, an obstacle ahead, nothing learned yet.

    Returns:
        ``state`` (its index), ``cell``, ``heading``, the source rows ``p0`` (the learner's own
        distribution: all Q-values 0, so uniform), ``OA`` and ``GH`` (at ``T = 1``) over (FWD,
        CW, CCW), and ``q_GH``, goal homing's Q-values there (learned in the homing world, where
        FWD reaches G in 3 steps: ``0.9 ** 2``).
    """
    q_gh = (0.81, 0.531441, 0.6561)
    return {
        "state": 361,
        "cell": (5, 4),
        "heading": "NE",
        "p0": (1 / 3, 1 / 3, 1 / 3),
        "OA": (0.0, 0.5, 0.5),
        "GH": tuple(float(v) for v in softmax(np.array(q_gh), 1.0)),
        "q_GH": q_gh,
    }


def state_b() -> dict[str, Any]:
    """Givens of state B: 10x10 cell (3, 8) facing N, nothing ahead, the shortest path turns CW.

    Returns:
        ``state``, ``cell``, ``heading``, ``greedy`` (the learner's greedy action, ``"CW"``: it
        has learned the shortest path, which turns here), the rows ``p0`` (one-hot on CW),
        ``OA`` (nothing ahead: FWD) and ``GH`` (at ``T = 1``), and ``q_GH``.
    """
    q_gh = (0.254187, 0.313811, 0.254187)
    return {
        "state": 664,
        "cell": (3, 8),
        "heading": "N",
        "greedy": "CW",
        "p0": (0.0, 1.0, 0.0),
        "OA": (1.0, 0.0, 0.0),
        "GH": tuple(float(v) for v in softmax(np.array(q_gh), 1.0)),
        "q_GH": q_gh,
    }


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


# --- the truth, from the library ---------------------------------------------------------------


def _sources(given: dict[str, Any], skills: tuple[str, ...]) -> np.ndarray:
    return np.array([given["p0"], *(given[k] for k in skills)], dtype=float)


def _epsilon(config: Any) -> float | None:
    return float(config.epsilon) if isinstance(config, gw.GridConfig) else None


def _config(config: Any) -> gw.GridConfig | None:
    if config is None:
        return gw.GridConfig()
    return config if isinstance(config, gw.GridConfig) else None


def _single_skill_means(config: gw.GridConfig) -> dict[str, float]:
    """Censored mean convergence step of OA and GH alone on 10x10 (notebook 04's runs and seeds).

    The library's memo: the notebook's own run of the same conditions serves this check.
    """
    spec = ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0]
    results, _ = ab.run_conditions_cached([spec], ab.PAPER_CONDITIONS[1:3], config)
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    return dict(zip(stats["condition"], stats["censored_mean"], strict=True))


def _tra_sample_converged(config: gw.GridConfig) -> tuple[int, int]:
    """Converged and total TRA runs on 10x10 under the sampling rule, budget RULE_BUDGET.

    The sampling half of :func:`~priorlab.experiments.ablations.rule_comparison` (the agents'
    rule changed, goal homing learned with ``config`` itself), through the library's memo
    :func:`~priorlab.experiments.ablations.rule_comparison_cached`, which the notebook's own
    comparison fills.
    """
    spec = replace(ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0], budget=RULE_BUDGET)
    conv = ab.rule_comparison_cached(spec, ab.PAPER_CONDITIONS[:1], config, rules=("sample",))
    return int(conv["converged"].sum()), int(len(conv))


# --- the questions ------------------------------------------------------------------------------

#: The hint when the second argument is not the notebook's config.
_NO_CONFIG = "pass the notebook's `config` (a GridConfig) as the second argument."


@graded()
def q1(answer: Any, config: Any = None) -> bool:
    """Question 1: at state A, P(the executed action is FWD) per condition, epsilon-greedy rule.

    Args:
        answer: ``{condition name: probability}`` for the four conditions (to 3 decimals).
        config: The notebook's ``GridConfig`` (its ``epsilon``); default ``GridConfig()``.

    Returns:
        Whether every entry is within :data:`TOLERANCE`.
    """
    config = _config(config)
    if config is None:
        return not_yet(_NO_CONFIG)
    values, hint = _probabilities(answer, "probabilities of FWD")
    if hint:
        return not_yet(hint)
    given, eps = state_a(), _epsilon(config)
    wrong = []
    for cond in ab.PAPER_CONDITIONS:
        p_ecm = Mixture(cond.weights).distribution(_sources(given, cond.skills))
        truth = selection_probabilities(p_ecm, "epsilon_greedy", eps)[0]
        if abs(values[cond.name] - truth) > TOLERANCE:
            wrong.append((cond.name, abs(values[cond.name] - p_ecm[0]) <= TOLERANCE))
    if not wrong:
        say(
            "Correct! Where nothing is learned yet, the condition's skills alone decide what the "
            "greedy part of the rule does at the obstacle."
        )
        return True
    names = ", ".join(name for name, _ in wrong)
    if any(is_p_ecm for _, is_p_ecm in wrong):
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
def q2(answer: Any, config: Any = None) -> bool:
    """Question 2 (predict, then run): the single skill with the lower censored mean on 10x10.

    The truth is the library's run of OA and GH alone with ``config`` (notebook 04's 30 runs,
    budget and seeds), cached per config.

    Args:
        answer: ``"OA"`` or ``"GH"``.
        config: The notebook's ``GridConfig``; default ``GridConfig()``.

    Returns:
        Whether the prediction is right.
    """
    config = _config(config)
    if config is None:
        return not_yet(_NO_CONFIG)
    text = choice(answer, ("OA", "GH"))
    if text is None:
        return not_yet(f'predict "OA" or "GH", not {_describe(answer)}.')
    try:
        means = _single_skill_means(config)
    except Exception as err:  # a config the runner refuses: say so, never raise
        return not_yet(f"the library could not run the two conditions with this config ({err}).")
    best = [k for k in ("OA", "GH") if means[k] == min(means.values())]
    if text in best:
        say(
            f"Correct! On 10x10 {text} alone has a censored mean of {means[text]:,.0f} learning "
            f"steps, the other skill alone {max(means.values()):,.0f}."
        )
        return True
    return not_yet(
        f"{text} alone is not the one with the lower censored mean on 10x10. Run the experiment "
        "below and compare the two rows; then look again at what each skill does at state A, "
        "and at the median beside the mean."
    )


@graded()
def q3(answer: Any) -> bool:
    """Question 3: at state B, the greedy action of ``p_ECM`` for each ``w_OA`` (w_0 = w_GH = 1).

    Args:
        answer: ``{w_OA: "FWD" | "CW" | "CCW"}`` for every ``w_OA`` in :data:`W_OA`.

    Returns:
        Whether every entry is right.
    """
    actions, hint = _actions(answer, W_OA, "w_OA")
    if hint:
        return not_yet(hint)
    rows = _sources(state_b(), ("OA", "GH"))
    wrong = _not_greedy(actions, lambda w: Mixture([1.0, w, 1.0]).distribution(rows))
    if not wrong:
        say(
            "Correct! Below w_0 the learner's learned turn wins; above it OA's FWD does, "
            "whatever the learner has learned; at equal weights GH breaks the tie."
        )
        return True
    return not_yet(
        f"{len(wrong)} of the {len(W_OA)} weights are not right. Compare "
        "w_0 p_0 + w_OA p_OA + w_GH p_GH action by action (the sum of the weights divides "
        "every entry alike, so it cannot change the order)."
    )


@graded()
def q4(answer: Any) -> bool:
    """Question 4: at state A, the greedy action of OA+GH's ``p_ECM`` for each temperature of GH.

    Args:
        answer: ``{T: "FWD" | "CW" | "CCW"}`` for every ``T`` in :data:`TEMPERATURES`.

    Returns:
        Whether every entry is right.
    """
    actions, hint = _actions(answer, TEMPERATURES, "temperature")
    if hint:
        return not_yet(hint)
    given = state_a()

    def p_ecm(t: float) -> np.ndarray:
        p_gh = softmax(np.array(given["q_GH"]), t)
        return Mixture([1.0, 1.0, 1.0]).distribution(np.array([given["p0"], given["OA"], p_gh]))

    wrong = _not_greedy(actions, p_ecm)
    if not wrong:
        say(
            "Correct! A sharp GH becomes as strong as a one-hot skill: at a low enough "
            "temperature it outvotes OA's split advice."
        )
        return True
    return not_yet(
        f"{len(wrong)} of the {len(TEMPERATURES)} temperatures are not right. "
        "Recompute p_GH = softmax(Q_GH / T) at each temperature "
        "(priorlab.skills.gridworld.softmax) before mixing it with p_0 and OA."
    )


@graded()
def q5(answer: Any) -> bool:
    """Question 5: at state B under the sampling rule, P(not the learner's greedy action).

    Args:
        answer: ``{condition name: probability}`` for the four conditions (to 3 decimals).

    Returns:
        Whether every entry is within :data:`TOLERANCE`.
    """
    values, hint = _probabilities(answer, "probabilities")
    if hint:
        return not_yet(hint)
    given = state_b()
    g = ACTIONS.index(given["greedy"])
    wrong = []
    for cond in ab.PAPER_CONDITIONS:
        p_ecm = Mixture(cond.weights, rule="sample").distribution(_sources(given, cond.skills))
        truth = 1.0 - selection_probabilities(p_ecm, "sample", 0.0)[g]
        if abs(values[cond.name] - truth) > TOLERANCE:
            wrong.append(cond.name)
    if not wrong:
        say(
            "Correct! Under sampling, an agent leaves its learned action only where a skill "
            "disagrees with it, and only as often as that skill's share of p_ECM."
        )
        return True
    say(
        f"Not yet ({', '.join(wrong)}): sampling executes a ~ p_ECM, so the answer is "
        f"1 - p_ECM({given['greedy']}) under each condition's weights."
    )
    return False


@graded()
def q6(answer: Any, config: Any = None) -> bool:
    """Question 6 (predict, then run): TRA runs that converge on 10x10 under the sampling rule.

    The truth is the library's rule comparison with ``config`` (budget :data:`RULE_BUDGET`);
    a prediction within :data:`COUNT_TOLERANCE` runs counts.

    Args:
        answer: A whole number of runs.
        config: The notebook's ``GridConfig``; default ``GridConfig()``.

    Returns:
        Whether the prediction is close enough.
    """
    config = _config(config)
    if config is None:
        return not_yet(_NO_CONFIG)
    value = whole_number(answer)
    if value is None:
        return not_yet(f"predict a whole number of runs, not {_describe(answer)}.")
    try:
        truth, runs = _tra_sample_converged(config)
    except Exception as err:  # a config the runner refuses: say so, never raise
        return not_yet(f"the library could not run the comparison with this config ({err}).")
    if not 0 <= value <= runs:
        return not_yet(f"a number of runs lies between 0 and {runs}.")
    if abs(value - truth) <= COUNT_TOLERANCE:
        say(f"Correct! {truth} of the {runs} TRA runs converge under sampling.")
        return True
    direction = "fewer" if value > truth else "more"
    return not_yet(
        f"{direction} than that (by more than {COUNT_TOLERANCE} runs). Think of question 5: how "
        "often does the TRA leave its greedy action under sampling?"
    )
