"""Questions 1-4 of notebook 06: bad advice in the grid world, and the adaptive ECM (Sec. 6).

* :func:`q1`: predict, then run: which bad skill, mixed 1:1 with fixed weights, costs the most
  on the 25x25 world (graded against the library's run with the notebook's ``config``);
* :func:`q2`: one step of the adaptive ECM by hand: the weights ``w_j = g_j l_j(s)`` after it
  charges each source its losses at the state of :func:`adaptive_step_givens`;
* :func:`q3`: the probability of driving into the obstacle there, ``p_ECM(FWD|s)``, with the
  fixed weights and with the adaptive weights of ``q2``;
* :func:`q4`: the length of the greedy path of the naive-shaping task's optimal Q on 25x25
  (recomputed with :func:`~priorlab.experiments.ablations.shaped_optimal_q`).

The truths, and the slips the hints name (the weights before the step, ...), are the library's:
:class:`~priorlab.ecm.adaptive.AdaptiveMixture` before and after it observes the state, and the
ablations' runs through their memos.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm.adaptive import AdaptiveMixture, adaptive_weights
from priorlab.ecm.mixture import Mixture
from priorlab.exercises.answers import (
    choice,
    describe,
    finite_number,
    never_raises,
    not_yet,
    say,
    verdict,
    whole_number,
)
from priorlab.exercises.questions import graded
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.learners.tabular import greedy_distribution
from priorlab.skills.gridworld import softmax

#: The bad-advice conditions of question 1.
BAD_SKILLS = ("WALL", "AVOID", "GH-WRONG")
#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 6e-4


def adaptive_step_givens() -> dict[str, Any]:
    """Givens of questions 2 and 3: one step of an adaptive ECM at 10x10 state A.

    State A is cell (5, 4) facing NE with an obstacle straight ahead (state 361 of the
    experiment's 10x10 world; notebook 05's state A). The sources are the learner, goal homing
    (learned in the homing world, where FWD is best: it does not see the obstacle) and the
    wall-seeking skill (obstacle ahead: FWD). The learner has struck the obstacle once
    (``Q(s, FWD) = -1``), has not tried CW, and has found G 7 steps away through CCW
    (``0.9 ** 6``).

    Returns:
        ``state``, ``cell``, ``heading``, ``actions``, ``sources`` (names), ``q_row`` (the
        learner's ``Q(s, .)``), ``p`` (the rows ``p_j(.|s)``: the learner's greedy ``p_0``,
        GH's softmax of ``q_GH`` at ``T = 1``, WALL's), ``q_GH``, the weights before the step
        ``l`` (this state's row ``l_j(s)``) and ``g`` (the quality factors), ``eta``,
        ``eta_quality``, ``loss_scale`` (the library's defaults) and ``fixed_weights``.
    """
    q_row = (-1.0, 0.0, 0.9**6)
    q_gh = (0.81, 0.531441, 0.6561)
    p0 = greedy_distribution(np.array(q_row))
    gh = softmax(np.array(q_gh), 1.0)
    return {
        "state": 361,
        "cell": (5, 4),
        "heading": "NE",
        "actions": ("FWD", "CW", "CCW"),
        "sources": ("learner", "GH", "WALL"),
        "q_row": q_row,
        "p": tuple(tuple(float(v) for v in row) for row in (p0, gh, (1.0, 0.0, 0.0))),
        "q_GH": q_gh,
        "l": (1.0, 0.9, 0.8),
        "g": (1.0, 0.95, 0.9),
        "eta": 0.2,
        "eta_quality": 0.3,
        "loss_scale": 1.0,
        "fixed_weights": (1.0, 1.0, 1.0),
    }


# --- the truths, recomputed with the library --------------------------------------------------


def _adaptive_before_step(givens: dict[str, Any]) -> AdaptiveMixture:
    """An AdaptiveMixture holding the givens' weights ``l_j(s)`` and ``g_j``, before the step."""
    ecm = AdaptiveMixture(
        givens["fixed_weights"],
        eta=givens["eta"],
        eta_quality=givens["eta_quality"],
        loss_scale=givens["loss_scale"],
        per_state=True,
        n_states=1,
    )
    ecm.table[0] = givens["l"]
    ecm.quality[:] = givens["g"]
    return ecm


def _adaptive_after_step(givens: dict[str, Any]) -> AdaptiveMixture:
    """An AdaptiveMixture holding the givens' weights, after it has observed the state once."""
    ecm = _adaptive_before_step(givens)
    ecm.observe(0, np.array(givens["q_row"]), np.array(givens["p"]))
    return ecm


def _weights_truth() -> np.ndarray:
    return _adaptive_after_step(adaptive_step_givens()).weights_at(0)


def _strike_truth() -> tuple[float, float]:
    givens = adaptive_step_givens()
    p = np.array(givens["p"])
    fixed = Mixture(givens["fixed_weights"]).distribution(p)[0]
    adaptive = _adaptive_after_step(givens).distribution(p)[0]
    return float(fixed), float(adaptive)


def _setting(config: Any, worlds: Any) -> tuple[gw.GridConfig, gw.WorldSpec] | str:
    """The notebook's config and 25x25 world (defaults for None), or a hint saying what is wrong.

    The checker recomputes the outcome with them, so it must not silently replace a bad
    argument by the defaults: the verdict would then be about another experiment.
    """
    if config is None:
        config = gw.GridConfig()
    if not isinstance(config, gw.GridConfig):
        return (
            "pass the notebook's GridConfig as the second argument (the variable `config`), "
            f"not {describe(config)}."
        )
    if worlds is None:
        return config, ab.paper_worlds()[1]
    if isinstance(worlds, list | tuple):
        for spec in worlds:
            if isinstance(spec, gw.WorldSpec) and spec.key == "25x25":
                return config, spec
    return (
        "pass the notebook's worlds as the third argument (the variable `worlds`, which holds "
        f"the 25x25 world), not {describe(worlds)}."
    )


def _bad_advice_stats(config: gw.GridConfig, spec: gw.WorldSpec) -> dict[str, tuple[float, int]]:
    """``{bad skill: (censored mean, converged runs)}`` on 25x25 (cached by the library)."""
    by_name = {c.name: c for c in ab.CONDITIONS}
    conds = [by_name[n] for n in BAD_SKILLS]
    results, _ = ab.run_conditions_cached([spec], conds, config, world_indices=(1,))
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    return {
        row.condition: (float(row.censored_mean), int(row.converged_runs))
        for row in stats.itertuples()
    }


def _shaped_length(config: gw.GridConfig, spec: gw.WorldSpec) -> tuple[int, int, bool]:
    """``(greedy path length, optimal length, reached)`` of the naive-shaping task on 25x25."""
    setup, _ = ab.prepare_world_cached(spec, config, 0, 1)
    naive = {c.name: c for c in ab.CONDITIONS}["SHAPE-NAIVE"]
    q = ab.shaped_optimal_q(setup, naive, config)
    path, reached = gw.greedy_path(q, setup.world, np.random.default_rng(0), cap=1000)
    return len(path), int(setup.optimal), bool(reached)


# --- reading answers ---------------------------------------------------------------------------


def _numbers(answer: Any, n: int, what: str) -> tuple[np.ndarray | None, str | None]:
    """The answer as ``n`` finite numbers, or a hint."""
    if isinstance(answer, set | frozenset):
        return None, (
            f"give {what} as a list or tuple, in that order: a set has no order (and drops "
            "repeated values)."
        )
    if isinstance(answer, np.ndarray) and answer.ndim == 0:
        return None, f"give {what}: a list of {n} numbers, not the single number {answer!r}."
    if isinstance(answer, str | bytes | dict) or not hasattr(answer, "__len__"):
        return None, f"give {what}: a list of {n} numbers, not {describe(answer)}."
    items = list(answer)
    if len(items) != n:
        return None, f"give {what}: a list of {n} numbers; got {len(items)} entries."
    values = [finite_number(v)[0] for v in items]
    for item, value in zip(items, values, strict=True):
        if value is None:
            return None, f"every entry must be a number, not {describe(item)}."
    return np.array(values), None


def _close(a: np.ndarray, b: Any) -> bool:
    return bool(np.all(np.abs(a - np.asarray(b, dtype=float)) <= TOLERANCE))


# --- the questions -----------------------------------------------------------------------------


@graded()
@never_raises()
def q1(answer: Any, config: Any = None, worlds: Any = None) -> bool:
    """Question 1 (predict, then run): the bad skill that costs the fixed 1:1 mixture the most.

    Graded against the library's run of the three bad-advice conditions on 25x25 with the
    notebook's ``config`` and worlds: the highest censored mean (fewest converged runs on a tie).

    Args:
        answer: ``"WALL"``, ``"AVOID"`` or ``"GH-WRONG"``.
        config: The notebook's ``GridConfig`` (None: the experiment's; anything else that is
            not a ``GridConfig`` gets a hint and False).
        worlds: The notebook's worlds (its 25x25 world is used; None: the ablations'; a
            sequence without a 25x25 world gets a hint and False).

    Returns:
        Whether the prediction is right.
    """
    text = choice(answer, BAD_SKILLS)
    if text is None:
        return not_yet(f"answer one of {BAD_SKILLS}, not {describe(answer)}.")
    setting = _setting(config, worlds)
    if isinstance(setting, str):
        return not_yet(setting)
    config, spec = setting
    stats = _bad_advice_stats(config, spec)
    worst = max(BAD_SKILLS, key=lambda k: (stats[k][0], -stats[k][1]))
    counts = ", ".join(f"{k} {stats[k][1]}" for k in BAD_SKILLS)
    return verdict(
        text == worst,
        f"{worst}: censored mean >= {stats[worst][0]:,.0f} steps; converged runs of "
        f"{spec.runs}: {counts}.",
        f"{text} is not the costliest on 25x25. Compare the converged runs and censored means "
        "of WALL, AVOID and GH-WRONG in the 25x25 rows of the table.",
    )


@graded()
@never_raises()
def q2(answer: Any) -> bool:
    """Question 2: the weights ``w_j = g_j l_j(s)`` after one adaptive step at state A.

    Args:
        answer: Three numbers, learner, GH, WALL (to 3 decimals).

    Returns:
        Whether the weights are right.
    """
    values, hint = _numbers(answer, 3, "the weights (learner, GH, WALL)")
    if hint:
        return not_yet(hint)
    givens = adaptive_step_givens()
    truth = _weights_truth()
    if _close(values, truth):
        say(f"Correct! w = {np.round(truth, 3).tolist()} (learner, GH, WALL).")
        return True
    before = _adaptive_before_step(givens).weights_at(0)
    ecm = _adaptive_after_step(givens)
    local_only = adaptive_weights(ecm.table[0], np.array(givens["g"]))
    quality_only = adaptive_weights(np.array(givens["l"]), ecm.quality)
    if _close(values, before):
        hint = "these are the weights before the step: charge each source its losses first."
    elif _close(values, givens["fixed_weights"]):
        hint = "these are the fixed mixture's weights; the adaptive ECM changes them."
    elif _close(values, local_only):
        hint = "l_j(s) is right, but g_j changes too: g_j <- g_j (1 - eta_quality worse_j)."
    elif _close(values, quality_only):
        hint = "g_j is right, but l_j(s) changes too: l_j(s) <- l_j(s) (1 - eta regret_j)."
    else:
        hint = (
            "with E_j = sum_a p_j(a|s) Q(s,a): regret_j = min(1, max(0, max_a Q - E_j)), "
            "worse_j = min(1, max(0, mean_a Q - E_j)); then l_j(s) <- l_j(s) (1 - eta regret_j), "
            "g_j <- g_j (1 - eta_quality worse_j), and w_j = g_j l_j(s)."
        )
    return not_yet(hint)


@graded()
@never_raises()
def q3(answer: Any) -> bool:
    """Question 3: ``p_ECM(FWD|s)`` at state A, fixed weights and after the adaptive step.

    Args:
        answer: ``[fixed, adaptive]`` (to 3 decimals).

    Returns:
        Whether both probabilities are right.
    """
    values, hint = _numbers(answer, 2, "[p_fixed, p_adaptive] of FWD")
    if hint:
        return not_yet(hint)
    fixed, adaptive = _strike_truth()
    ok = np.abs(values - np.array([fixed, adaptive])) <= TOLERANCE
    if ok.all():
        say(
            f"Correct! p(FWD) = {fixed:.3f} with fixed weights, {adaptive:.3f} after one "
            "adaptive step: the strike is less likely, not yet unlikely."
        )
        return True
    givens = adaptive_step_givens()
    p_before = float(_adaptive_before_step(givens).distribution(np.array(givens["p"]))[0])
    if np.allclose(values, [adaptive, fixed], atol=TOLERANCE):
        hint = "the two are swapped: fixed first, then adaptive."
    elif not ok[0]:
        hint = "fixed weights 1:1:1: p_ECM(FWD) = (sum_j p_j(FWD|s)) / 3."
    elif abs(values[1] - p_before) <= TOLERANCE:
        hint = "that uses the weights before the step; use those of question 2."
    else:
        hint = "p_ECM(FWD) = sum_j w_j p_j(FWD|s) / sum_j w_j with question 2's weights."
    return not_yet(hint)


@graded()
@never_raises()
def q4(answer: Any, config: Any = None, worlds: Any = None) -> bool:
    """Question 4: the greedy path length of the naive-shaping task's optimal Q on 25x25.

    Args:
        answer: A whole number of steps (the path from S to G).
        config: The notebook's ``GridConfig``, as for :func:`q1`.
        worlds: The notebook's worlds, as for :func:`q1`.

    Returns:
        Whether the length is right.
    """
    value = whole_number(answer)
    if value is None:
        return not_yet(f"give a whole number of steps, not {describe(answer)}.")
    setting = _setting(config, worlds)
    if isinstance(setting, str):
        return not_yet(setting)
    length, optimal, reached = _shaped_length(*setting)
    if value == length and reached:
        say(
            f"Correct! {length} steps, {length - optimal} more than the task's shortest path "
            f"({optimal}): the shaped task's optimum is a detour."
        )
        return True
    if value == optimal:
        hint = "that is the task's own shortest path; the shaped task has another optimum."
    else:
        hint = (
            "compute ab.shaped_optimal_q(setup, by_name['SHAPE-NAIVE'], config) for the 25x25 "
            "setup and count the actions of gw.greedy_path(q, setup.world, rng) from S."
        )
    return not_yet(hint)
