"""Questions 2 and 3 of notebook 06: one step of the adaptive ECM, by hand (Sec. 6).

* :func:`q2`: the weights ``w_j = g_j l_j(s)`` after the adaptive ECM charges each source its
  losses at the state of :func:`q2_givens`;
* :func:`q3`: the probability of driving into the obstacle there, ``p_ECM(FWD|s)``, with the
  fixed weights and after the adaptive step, at the state of :func:`q3_givens`.

**Variants** (:mod:`priorlab.exercises.variants`): ``variant=None`` is the published question,
state A of the 10x10 world (notebook 05's), for both questions. An integer draws a state of the
10x10 world with an obstacle straight ahead (so that the wall-seeking skill says FWD), with the
experiment's own rows of goal homing and of the wall-seeking skill there, the learner's ``Q(s, .)``
(struck once, one turn untried, G found through the other), the weights before the step and the
learning rates, redrawing until it is a good question (:func:`_good`). Question 3 draws its own
state: it is question 2's in the published question only.

The truths, and the slips the hints name (the weights before the step, ...), are the library's:
:class:`~priorlab.ecm.adaptive.AdaptiveMixture` before and after it observes the state.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from priorlab.ecm.adaptive import AdaptiveMixture, adaptive_weights
from priorlab.ecm.mixture import Mixture
from priorlab.envs.gridworld import ORIENTATIONS
from priorlab.exercises.answers import describe, finite_number, never_raises, not_yet, say
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import variant_rng
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.learners.tabular import greedy_distribution

__all__ = ["TOLERANCE", "CLEAR_GAP", "q2_givens", "q3_givens", "q2", "q3"]

#: Tolerance of the answers asked "to 3 decimals" (each entry).
TOLERANCE = 6e-4
#: The least gap between a variant's truth and a slip the hints name (a good question).
CLEAR_GAP = 0.005
#: The actions, and the published question's state A (notebook 05's).
_ACTIONS = ("FWD", "CW", "CCW")
_STATE_A = 361
#: What a variant draws: the weights before the step (GH's and WALL's; the learner's are 1),
#: the learning rates, and the steps to G of the turn the learner found it through.
_PRIOR = tuple(round(0.5 + 0.05 * k, 2) for k in range(10))
_ETAS = (0.1, 0.15, 0.2, 0.25, 0.3)
_ETA_QUALITIES = (0.1, 0.2, 0.3, 0.4, 0.5)
_STEPS_TO_G = tuple(range(3, 13))


@lru_cache(maxsize=1)
def _obstacle_states() -> dict[int, tuple[tuple[int, int], str, tuple, tuple, tuple]]:
    """The 10x10 experiment's states with an obstacle straight ahead, and its rows there.

    ``state -> (cell, heading, q_GH, p_GH, p_WALL)`` for every free cell and heading where FWD
    is blocked, the wall-seeking skill says FWD and goal homing has learned every action's
    value (the setup of :func:`~priorlab.experiments.ablations.prepare_world_cached`, with the
    notebook's stated config).
    """
    setup, _ = ab.prepare_world_cached(ab.paper_worlds()[0], gw.GridConfig(), 0, 0)
    world, m = setup.world, setup.world.model
    q_gh = np.asarray(setup.skills["GH"].q)
    out = {}
    for s in range(m.next_state.shape[0]):
        x, y, o = world.decode(s)
        wall = tuple(float(v) for v in setup.tables["WALL"][s])
        if world.is_blocked(x, y) or m.next_state[s, 0] != s or wall != (1.0, 0.0, 0.0):
            continue
        if np.all(q_gh[s] > 0):
            gh = tuple(float(v) for v in setup.tables["GH"][s])
            out[s] = ((x, y), ORIENTATIONS[o], tuple(float(v) for v in q_gh[s]), gh, wall)
    return out


def _step_givens(
    state: int, found: int, steps: int, prior: tuple[float, float, float, float], etas: tuple
) -> dict[str, Any]:
    """The givens of one adaptive step (see :func:`q2_givens` for the keys)."""
    cell, heading, q_gh, p_gh, p_wall = _obstacle_states()[state]
    q_row = [-1.0, 0.0, 0.0]
    q_row[found] = gw.GridConfig().gamma ** (steps - 1)
    p0 = greedy_distribution(np.array(q_row))
    return {
        "state": state,
        "cell": cell,
        "heading": heading,
        "actions": _ACTIONS,
        "sources": ("learner", "GH", "WALL"),
        "q_row": tuple(q_row),
        "p": (tuple(float(v) for v in p0), p_gh, p_wall),
        "q_GH": q_gh,
        "l": (1.0, prior[0], prior[1]),
        "g": (1.0, prior[2], prior[3]),
        "eta": etas[0],
        "eta_quality": etas[1],
        "loss_scale": 1.0,
        "fixed_weights": (1.0, 1.0, 1.0),
    }


def _draw(variant: int) -> dict[str, Any]:
    """A variant's givens: drawn from its own generator until they make a good question."""
    rng = variant_rng(variant)
    states = sorted(_obstacle_states())
    while True:
        givens = _step_givens(
            states[int(rng.integers(len(states)))],
            int(rng.integers(1, 3)),
            int(rng.choice(_STEPS_TO_G)),
            tuple(float(v) for v in rng.choice(_PRIOR, size=4)),
            (float(rng.choice(_ETAS)), float(rng.choice(_ETA_QUALITIES))),
        )
        if _good(givens):
            return givens


def q2_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 2: one step of an adaptive ECM at a 10x10 state, obstacle ahead.

    Published (``variant=None``): state A, cell (5, 4) facing NE with an obstacle straight
    ahead (state 361 of the experiment's 10x10 world; notebook 05's state A). The sources are
    the learner, goal homing (learned in the homing world, where FWD is best: it does not see
    the obstacle) and the wall-seeking skill (obstacle ahead: FWD). The learner has struck the
    obstacle once (``Q(s, FWD) = -1``), has not tried CW, and has found G 7 steps away through
    CCW (``0.9 ** 6``). A variant draws another such state, which turn was found (3-12 steps
    to G) and which is untried, the weights before the step and the learning rates (see the
    module docstring).

    Args:
        variant: The question's variant (``None``: the published question).

    Returns:
        ``state``, ``cell``, ``heading``, ``actions``, ``sources`` (names), ``q_row`` (the
        learner's ``Q(s, .)``), ``p`` (the rows ``p_j(.|s)``: the learner's greedy ``p_0``,
        GH's softmax of ``q_GH`` at ``T = 1``, WALL's), ``q_GH``, the weights before the step
        ``l`` (this state's row ``l_j(s)``) and ``g`` (the quality factors), ``eta``,
        ``eta_quality``, ``loss_scale`` (the library's default) and ``fixed_weights``.
    """
    if variant is None:
        return _step_givens(_STATE_A, 2, 7, (0.9, 0.8, 0.95, 0.9), (0.2, 0.3))
    return _draw(variant)


def q3_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 3: as :func:`q2_givens`, a state and the weights before a step.

    Args:
        variant: The question's variant (``None``: the published question, question 2's
            published state A, so that its answer builds on question 2's).

    Returns:
        The keys of :func:`q2_givens`.
    """
    return q2_givens() if variant is None else _draw(variant)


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


def _slips(givens: dict[str, Any]) -> dict[str, np.ndarray]:
    """The weights of the usual slips of question 2, by the hint that names them."""
    ecm = _adaptive_after_step(givens)
    l_before, g_before = np.array(givens["l"]), np.array(givens["g"])
    q_row, p = np.array(givens["q_row"]), np.array(givens["p"])
    unclipped = np.maximum(0.0, q_row.max() - p @ q_row) / givens["loss_scale"]
    l_unclipped = l_before * (1.0 - givens["eta"] * unclipped)
    return {
        "these are the weights before the step: charge each source its losses first.": (
            _adaptive_before_step(givens).weights_at(0)
        ),
        "these are the fixed mixture's weights; the adaptive ECM changes them.": np.array(
            givens["fixed_weights"], dtype=float
        ),
        "l_j(s) is right, but g_j changes too: g_j <- g_j (1 - eta_quality worse_j).": (
            adaptive_weights(ecm.table[0], g_before)
        ),
        "g_j is right, but l_j(s) changes too: l_j(s) <- l_j(s) (1 - eta regret_j).": (
            adaptive_weights(l_before, ecm.quality)
        ),
        "a loss is clipped to [0, 1]: regret_j = min(1, max(0, max_a Q - E_j)).": (
            adaptive_weights(l_unclipped / l_unclipped.max(), ecm.quality)
        ),
    }


def _strike(givens: dict[str, Any]) -> tuple[float, float, float]:
    """``p_ECM(FWD|s)``: fixed weights, after the adaptive step, and before it (a slip)."""
    p = np.array(givens["p"])
    fixed = Mixture(givens["fixed_weights"]).distribution(p)[0]
    adaptive = _adaptive_after_step(givens).distribution(p)[0]
    before = _adaptive_before_step(givens).distribution(p)[0]
    return float(fixed), float(adaptive), float(before)


def _good(givens: dict[str, Any]) -> bool:
    """Whether a draw is a good question for questions 2 and 3.

    Every slip of question 2 lies more than :data:`CLEAR_GAP` from the truth in some entry; the
    learner's regret and loss are 0 (its weights stay 1 and the largest, as the notebook says);
    and the step makes the strike clearly less likely: ``p_ECM(FWD|s)`` after it lies more than
    ``CLEAR_GAP`` below the fixed mixture's and apart from the one before the step.
    """
    truth = _adaptive_after_step(givens).weights_at(0)
    if truth[0] != 1.0 or np.any(truth[1:] >= 1.0):
        return False
    if any(np.max(np.abs(s - truth)) <= CLEAR_GAP for s in _slips(givens).values()):
        return False
    fixed, adaptive, before = _strike(givens)
    return fixed - adaptive > CLEAR_GAP and abs(before - adaptive) > CLEAR_GAP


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
def q2(answer: Any, variant: int | None = None) -> bool:
    """Question 2: the weights ``w_j = g_j l_j(s)`` after one adaptive step at the given state.

    Args:
        answer: Three numbers, learner, GH, WALL (to 3 decimals).
        variant: The question's variant (:func:`q2_givens`).

    Returns:
        Whether the weights are right.
    """
    values, hint = _numbers(answer, 3, "the weights (learner, GH, WALL)")
    if hint:
        return not_yet(hint)
    givens = q2_givens(variant)
    truth = _adaptive_after_step(givens).weights_at(0)
    if _close(values, truth):
        say(f"Correct! w = {np.round(truth, 3).tolist()} (learner, GH, WALL).")
        return True
    for slip, weights in _slips(givens).items():
        if _close(values, weights):
            return not_yet(slip)
    return not_yet(
        "with E_j = sum_a p_j(a|s) Q(s,a): regret_j = min(1, max(0, max_a Q - E_j)), "
        "worse_j = min(1, max(0, mean_a Q - E_j)); then l_j(s) <- l_j(s) (1 - eta regret_j), "
        "g_j <- g_j (1 - eta_quality worse_j), and w_j = g_j l_j(s)."
    )


@graded()
@never_raises()
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: ``p_ECM(FWD|s)`` at the given state, fixed weights and after the adaptive step.

    Args:
        answer: ``[fixed, adaptive]`` (to 3 decimals).
        variant: The question's variant (:func:`q3_givens`).

    Returns:
        Whether both probabilities are right.
    """
    values, hint = _numbers(answer, 2, "[p_fixed, p_adaptive] of FWD")
    if hint:
        return not_yet(hint)
    fixed, adaptive, before = _strike(q3_givens(variant))
    ok = np.abs(values - np.array([fixed, adaptive])) <= TOLERANCE
    if ok.all():
        say(
            f"Correct! p(FWD) = {fixed:.3f} with fixed weights, {adaptive:.3f} after one "
            "adaptive step: one step makes the strike less likely."
        )
        return True
    if np.allclose(values, [adaptive, fixed], atol=TOLERANCE):
        hint = "the two are swapped: fixed first, then adaptive."
    elif not ok[0]:
        hint = "fixed weights 1:1:1: p_ECM(FWD) = (sum_j p_j(FWD|s)) / 3."
    elif abs(values[1] - before) <= TOLERANCE:
        hint = "that uses the weights before the step; use those after it (question 2's rule)."
    else:
        hint = (
            "p_ECM(FWD) = sum_j w_j p_j(FWD|s) / sum_j w_j with the weights after the step "
            "(question 2's rule, at this question's state)."
        )
    return not_yet(hint)
