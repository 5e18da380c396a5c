"""Notebook 05 from the experiment's runs: its predictions (questions 2, 6, 7) and its states.

* ``q2``: which single skill, OA or GH, has the lower censored mean on 10x10;
* ``q6``: how many of the 30 TRA runs converge on 10x10 under the sampling rule;
* ``q7``: is the median TRA/SBA ratio over the family's 25x25 maps ``"larger"`` or
  ``"smaller"`` than over its 10x10 maps (the paper's "greater as the state space size was
  increased")? The family is the notebook's: :data:`FAMILY` (a few maps per size and a few runs,
  so that the whole notebook runs in well under a minute), base seed :data:`FAMILY_SEED`;
* the states the by-hand questions ask about (:func:`state_a`, :func:`state_b`, and the states
  of their kinds a variant draws from, :func:`kind_a_states`, :func:`kind_b_states`): rows of
  the experiment's own 10x10 skills. :mod:`priorlab.exercises.nb05` re-exports all of these.

Each question here is a prediction (:mod:`priorlab.exercises.predictions`): its check cell, run
before the experiment, records the prediction and says nothing of right or wrong; the
experiment's cell ends with ``check.reveal("qK", config)``, which prints the verdict on the
recorded prediction.

**The stated setting.** Each question is about the notebook's stated setting, ``GridConfig()``
and base seed 0 (:data:`STATED`), whatever ``config`` a student has changed: the truth comes from
the library's runs of that setting, through its memos
(:func:`~priorlab.experiments.ablations.run_conditions_cached`,
:func:`~priorlab.experiments.ablations.rule_comparison_cached`,
:func:`~priorlab.experiments.mapfamily.run_family_cached`), so the notebook's own runs serve the
check when its ``config`` is the stated one. A ``config`` that differs only adds one line saying
so. The predictions are the same for every student (their ``variant`` is accepted and unused).
Like every checker of the course, each prints one verdict, ``Correct! ...`` or ``Not yet: ...``,
returns ``True`` or ``False``, and never raises.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache
from typing import Any

import numpy as np

from priorlab.envs.gridworld import ACTIONS, HEADINGS, ORIENTATIONS
from priorlab.exercises.answers import choice, describe, not_yet, say, whole_number
from priorlab.exercises.questions import graded
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf
from priorlab.skills.gridworld import softmax

__all__ = [
    "FAMILY",
    "FAMILY_SEED",
    "RULE_BUDGET",
    "COUNT_TOLERANCE",
    "STATED",
    "state_a",
    "state_b",
    "kind_a_states",
    "kind_b_states",
    "q2",
    "q6",
    "q7",
]

#: The notebook's family: 10 random maps per size (the paper's counts), 3 runs per agent per
#: map. The full study (``priorlab reproduce mapfamily``) has 30 maps and 10 runs; this one
#: runs in a few seconds on two cores.
FAMILY = mf.FamilyConfig(maps=10, runs=3)
#: Base seed of the notebook's family (the ``seed=0`` of every library call of the notebook).
FAMILY_SEED = 0
#: Learning-step budget of the selection-rule comparison on the 10x10 world.
RULE_BUDGET = 100_000
#: Question 6: how far (in runs) a predicted count may be from the outcome.
COUNT_TOLERANCE = 3
#: The setting every question is about, in words (the verdicts name it).
STATED = "the stated setting, GridConfig() and base seed 0"

_SIZES = ("larger", "smaller")


def _world10() -> gw.WorldSpec:
    """The 10x10 world of the experiment (notebook 04's runs and budget)."""
    return ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0]


# --- the states: rows of the experiment's own 10x10 skills ---------------------------------------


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


# --- the states a variant may ask about ---------------------------------------------------------


def _rows(setup: gw.Setup, s: int, p0: tuple[float, ...]) -> dict[str, Any]:
    """A state's givens from the experiment's skills, as :func:`state_a` gives them."""
    x, y, o = setup.world.decode(s)
    q_gh = tuple(round(float(v), 6) for v in setup.skills["GH"].q[s])
    return {
        "state": int(s),
        "cell": (int(x), int(y)),
        "heading": ORIENTATIONS[o],
        "p0": p0,
        "OA": tuple(float(v) for v in setup.tables["OA"][s]),
        "GH": tuple(float(v) for v in softmax(np.array(q_gh), 1.0)),
        "q_GH": q_gh,
    }


@cache
def _kinds() -> tuple[tuple[dict[str, Any], ...], tuple[dict[str, Any], ...]]:
    """The states of kinds A and B of the experiment's 10x10 world (see the two functions)."""
    setup, _ = ab.prepare_world_cached(_world10(), gw.GridConfig(), 0, 0)
    world, homing, m = setup.world, setup.homing, setup.world.model
    kind_a, kind_b = [], []
    for s in range(world.n_states):
        x, y, o = world.decode(s)
        if not m.free[s] or (x, y) == world.goal_cell:
            continue
        ahead = (x + HEADINGS[o][0], y + HEADINGS[o][1])
        gaps = np.diff(np.sort(np.round(setup.skills["GH"].q[s], 6)))
        if world.is_blocked(*ahead) and not homing.is_blocked(*ahead) and gaps.min() > 0.01:
            kind_a.append(_rows(setup, s, (1 / 3, 1 / 3, 1 / 3)))
        shorter = [
            a
            for a in range(3)
            if not m.terminal[s, a] and setup.dist[m.next_state[s, a]] == setup.dist[s] - 1
        ]
        if setup.tables["OA"][s, 0] == 1.0 and len(shorter) == 1 and shorter[0] != 0:
            b = _rows(setup, s, tuple(float(a == shorter[0]) for a in range(3)))
            kind_b.append({**b, "greedy": ACTIONS[shorter[0]]})
    return tuple(kind_a), tuple(kind_b)


def kind_a_states() -> list[dict[str, Any]]:
    """States like A: an interior obstacle ahead (absent from the homing world), nothing learned.

    Goal homing's Q-values there (rounded to 6 decimals, as given) differ by more than 0.01, so
    its row has no tie. Computed from the experiment's own 10x10 setup (``GridConfig()``, base
    seed 0).

    Returns:
        Each state's givens, as :func:`state_a` gives them (state A is one of them).
    """
    return [dict(g) for g in _kinds()[0]]


def kind_b_states() -> list[dict[str, Any]]:
    """States like B: nothing ahead (OA says FWD), the one shortest action a turn, learned.

    Returns:
        Each state's givens, as :func:`state_b` gives them (state B is one of them).
    """
    return [dict(g) for g in _kinds()[1]]


# --- the predictions ------------------------------------------------------------------------------


def _describe(value: Any) -> str:
    return "None (replace the None in the answer cell)" if value is None else describe(value)


def _note(config: Any, seed: Any = None) -> None:
    """One line when the notebook's ``config`` or ``seed`` is not the stated one.

    The verdict, and every number it prints, are of the stated setting, not of the student's run.
    """
    changed = []
    if config is not None and config != gw.GridConfig():
        changed.append("`config` is not the stated GridConfig()")
    if seed is not None and seed != FAMILY_SEED:
        changed.append(f"`seed` is not the stated base seed {FAMILY_SEED}")
    if changed:
        say(
            f"(Your {' and your '.join(changed)}; this question is about the stated setting, and "
            "so is its verdict: its numbers are the stated setting's, not your run's.)"
        )


def _is_skill(answer: Any) -> bool:
    """A valid prediction of question 2: ``"OA"`` or ``"GH"`` (case and spaces ignored)."""
    return choice(answer, ("OA", "GH")) is not None


def _is_count(answer: Any) -> bool:
    """A valid prediction of question 6: a whole number of runs, 0 to the world's runs."""
    value = whole_number(answer)
    return value is not None and 0 <= value <= _world10().runs


def _is_size(answer: Any) -> bool:
    """A valid prediction of question 7: ``"larger"`` or ``"smaller"``."""
    return choice(answer, _SIZES) is not None


def _single_skill_means() -> dict[str, float]:
    """Censored mean convergence step of OA and GH alone on 10x10, in the stated setting."""
    results, _ = ab.run_conditions_cached([_world10()], ab.PAPER_CONDITIONS[1:3], gw.GridConfig())
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    return dict(zip(stats["condition"], stats["censored_mean"], strict=True))


def _tra_sample_converged() -> tuple[int, int]:
    """Converged and total TRA runs on 10x10 under sampling, budget :data:`RULE_BUDGET`.

    The sampling half of :func:`~priorlab.experiments.ablations.rule_comparison` in the stated
    setting, through its memo, which the notebook's own comparison fills.
    """
    spec = replace(_world10(), budget=RULE_BUDGET)
    conv = ab.rule_comparison_cached(
        spec, ab.PAPER_CONDITIONS[:1], gw.GridConfig(), rules=("sample",)
    )
    return int(conv["converged"].sum()), int(len(conv))


def _family_medians() -> dict[str, float]:
    """The median over maps of the per-map TRA/SBA ratio, per size, of the stated family."""
    runs, _ = mf.run_family_cached(FAMILY, gw.GridConfig(), FAMILY_SEED)
    medians = mf.per_map(runs).groupby("size", sort=False)["ratio"].median()
    return {size: float(medians[size]) for size in FAMILY.sizes}


@graded(prediction=_is_skill)
def q2(answer: Any, config: Any = None, seed: Any = None, variant: int | None = None) -> bool:
    """Question 2 (predict, then run): the single skill with the lower censored mean on 10x10.

    The truth is the library's run of OA and GH alone in the stated setting (notebook 04's 30
    runs, budget and seeds).

    Args:
        answer: ``"OA"`` or ``"GH"``.
        config: The notebook's ``config`` (only to say when it is not the stated one).
        seed: The notebook's ``seed`` (likewise).
        variant: The question's variant (the same question for everyone).

    Returns:
        Whether the prediction is right.
    """
    text = choice(answer, ("OA", "GH"))
    if text is None:
        return not_yet(f'predict "OA" or "GH", not {_describe(answer)}.')
    _note(config, seed)
    means = _single_skill_means()
    best = [k for k in ("OA", "GH") if means[k] == min(means.values())]
    if text in best:
        say(
            f"Correct! In {STATED}, {text} alone has a censored mean of {means[text]:,.0f} "
            f"learning steps on 10x10, the other skill alone {max(means.values()):,.0f}."
        )
        return True
    return not_yet(
        f"in {STATED}, {text} alone is not the one with the lower censored mean on 10x10. "
        "Compare the two rows of the table below; then look again at what each skill does at "
        "state A, and at the median beside the mean."
    )


@graded(prediction=_is_count)
def q6(answer: Any, config: Any = None, seed: Any = None, variant: int | None = None) -> bool:
    """Question 6 (predict, then run): TRA runs that converge on 10x10 under the sampling rule.

    The truth is the library's rule comparison in the stated setting (budget
    :data:`RULE_BUDGET`); a prediction within :data:`COUNT_TOLERANCE` runs counts.

    Args:
        answer: A whole number of runs.
        config: The notebook's ``config`` (only to say when it is not the stated one).
        seed: The notebook's ``seed`` (likewise).
        variant: The question's variant (the same question for everyone).

    Returns:
        Whether the prediction is close enough.
    """
    value, runs = whole_number(answer), _world10().runs
    if value is None:
        return not_yet(f"predict a whole number of runs, not {_describe(answer)}.")
    if not 0 <= value <= runs:
        return not_yet(f"a number of runs lies between 0 and {runs}.")
    _note(config, seed)
    truth, runs = _tra_sample_converged()
    if abs(value - truth) <= COUNT_TOLERANCE:
        say(f"Correct! In {STATED}, {truth} of the {runs} TRA runs converge under sampling.")
        return True
    direction = "fewer" if value > truth else "more"
    return not_yet(
        f"in {STATED}, {direction} than that (by more than {COUNT_TOLERANCE} runs). Think of "
        "question 5: how often does the TRA leave its greedy action under sampling?"
    )


@graded(prediction=_is_size)
def q7(answer: Any, config: Any = None, seed: Any = None, variant: int | None = None) -> bool:
    """Question 7 (predict, then run): the family's 25x25 median ratio against its 10x10 one.

    The truth is ``"larger"`` if the median ratio over the 25x25 maps of the stated family
    (:data:`FAMILY`, base seed :data:`FAMILY_SEED`, ``GridConfig()``) exceeds the one over the
    10x10 maps, else ``"smaller"`` (a tie would not be the paper's "greater").

    Args:
        answer: ``"larger"`` or ``"smaller"`` (case and surrounding spaces ignored).
        config: The notebook's ``config`` (only to say when it is not the stated one).
        seed: The notebook's ``seed`` (likewise).
        variant: The question's variant (the same question for everyone).

    Returns:
        Whether the prediction is right.
    """
    text = choice(answer, _SIZES)
    if text is None:
        return not_yet(f'predict "larger" or "smaller", not {_describe(answer)}.')
    _note(config, seed)
    medians = _family_medians()
    small, large = medians["10x10"], medians["25x25"]
    truth = "larger" if large > small else "smaller"
    if text == truth:
        say(
            f"Correct! Over the family's {FAMILY.maps} maps per size ({FAMILY.runs} runs per "
            f"agent per map) in {STATED}, the median TRA/SBA ratio is {large:.1f} at 25x25 "
            f"against {small:.1f} at 10x10: {truth}."
        )
        return True
    return not_yet(
        f"in {STATED}, the family's 25x25 median ratio is not {text} than its 10x10 one. "
        "Compare the two medians below; then ask whether one hand-drawn map per size "
        "(notebook 04) says what a typical map does."
    )
