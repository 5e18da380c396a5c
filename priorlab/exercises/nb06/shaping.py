"""Question 4 of notebook 06: the task a naive reward bonus sets the learner (Sec. 2.5).

* :func:`q4`: the greedy path of the naive-shaping task's optimal Q (its number of steps from
  S) and the value at S, ``max_a Q(S, a)``, of that task, for the world and the bonus of
  :func:`q4_givens`; recomputed with :func:`~priorlab.experiments.ablations.shaped_optimal_q`
  in the notebook's stated setting.

**Variants** (:mod:`priorlab.exercises.variants`): ``variant=None`` is the ablations'
``SHAPE-NAIVE`` on 25x25 (a bonus ``0.1 p_OA+GH(a|s)``). An integer draws one of
:func:`q4_settings`: a world, the skills whose mixture pays the bonus, and the bonus's scale,
each validated (``tests/test_exercises_nb06.py``): the shaped task's greedy path reaches G, it
is a detour (longer than the task's shortest path), and no action on it is nearly tied.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from typing import Any

import numpy as np

from priorlab.exercises.answers import (
    describe,
    finite_number,
    never_raises,
    not_yet,
    say,
    whole_number,
)
from priorlab.exercises.nb06.adaptive_step import TOLERANCE
from priorlab.exercises.nb06.bad_advice import STATED, note_setting
from priorlab.exercises.questions import graded
from priorlab.exercises.variants import variant_rng
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw

__all__ = ["q4_settings", "q4_givens", "q4_setup", "q4"]

#: The naive bonuses of question 4's variants: ``(world, skills) -> scales`` (the ranges where
#: the shaped optimum is a detour without a near-tie on the way, the ablations' own 0.1 on 25x25
#: among them; 0.095 with OA alone on 10x10 is left out: its value at S lies within 0.001 of
#: that of 0.14 with OA+GH, which also takes 16 steps).
_BONUSES = {
    ("10x10", ("OA", "GH")): (0.13, 0.135, 0.14, 0.145, 0.15, 0.155, 0.16, 0.165, 0.17),
    ("10x10", ("OA",)): (0.085, 0.09, 0.1, 0.105, 0.11),
    ("25x25", ("OA", "GH")): tuple(round(0.06 + 0.005 * k, 3) for k in range(12)),
    ("25x25", ("OA",)): tuple(round(0.04 + 0.005 * k, 3) for k in range(7)),
}
_WORLDS = ("10x10", "25x25")


def q4_settings() -> tuple[tuple[str, tuple[str, ...], float], ...]:
    """Every setting a variant of question 4 may draw: ``(world, skills, scale)``."""
    return tuple(
        (world, skills, scale) for (world, skills), scales in _BONUSES.items() for scale in scales
    )


def _bonus(skills: tuple[str, ...], scale: float) -> str:
    """The bonus in words: ``"a bonus 0.1 p_OA+GH(a|s)"``."""
    return f"a bonus {scale:g} p_{'+'.join(skills)}(a|s)"


def _condition(skills: tuple[str, ...], scale: float) -> ab.Condition:
    """The ablations' ``SHAPE-NAIVE`` with the bonus ``scale p_skills(a|s)`` of ``skills``."""
    naive = {c.name: c for c in ab.CONDITIONS}["SHAPE-NAIVE"]
    if skills == naive.skills and scale == naive.shaping_scale:
        return naive
    return dataclasses.replace(
        naive,
        skills=skills,
        weights=(1.0,) + (0.0,) * len(skills),
        shaping_scale=scale,
        description=_bonus(skills, scale),
    )


def q4_givens(variant: int | None = None) -> dict[str, Any]:
    """The givens of question 4: the world and the naive bonus whose task is asked.

    Args:
        variant: The question's variant (``None``: the ablations' ``SHAPE-NAIVE`` on 25x25).

    Returns:
        ``world`` (the key of the notebook's ``setups``: ``"10x10"`` or ``"25x25"``),
        ``skills`` (whose equal-weight mixture pays the bonus), ``scale``, ``bonus`` (in words)
        and ``condition``
        (the :class:`~priorlab.experiments.ablations.Condition` to hand
        :func:`~priorlab.experiments.ablations.shaped_optimal_q`).
    """
    if variant is None:
        world, skills, scale = "25x25", ("OA", "GH"), 0.1
    else:
        settings = q4_settings()
        world, skills, scale = settings[int(variant_rng(variant).integers(len(settings)))]
    return {
        "world": world,
        "skills": skills,
        "scale": scale,
        "bonus": _bonus(skills, scale),
        "condition": _condition(skills, scale),
    }


def q4_setup(world: str) -> Any:
    """The setup of question 4's world in the stated setting (``gw.GridConfig()``, seed 0).

    The notebook's own ``setups[world]`` where its settings are the stated ones; the question
    is about the stated setting, so it is asked on this one whatever the notebook's seed.

    Args:
        world: ``"10x10"`` or ``"25x25"`` (``q4_givens()["world"]``).

    Returns:
        The :class:`~priorlab.experiments.gridworld.Setup` (a copy: changing it changes no
        check).

    Raises:
        ValueError: If ``world`` is not one of the two.
    """
    if world not in _WORLDS:
        raise ValueError(f"world must be one of {_WORLDS}, got {world!r}")
    index = _WORLDS.index(world)
    return ab.prepare_world_cached(ab.paper_worlds()[index], gw.GridConfig(), 0, index)[0]


@lru_cache(maxsize=64)
def _truth(world: str, skills: tuple[str, ...], scale: float) -> dict[str, Any]:
    """The shaped task's greedy path and value at S, and the numbers the hints name.

    In the stated setting: ``gw.GridConfig()`` and the world of ``ab.paper_worlds()``, prepared
    by :func:`~priorlab.experiments.ablations.prepare_world_cached` as the notebook's runs are.
    """
    index = _WORLDS.index(world)
    config = gw.GridConfig()
    setup, _ = ab.prepare_world_cached(ab.paper_worlds()[index], config, 0, index)
    q = ab.shaped_optimal_q(setup, _condition(skills, scale), config)
    path, reached = gw.greedy_path(q, setup.world, np.random.default_rng(0), cap=1000)
    top = np.sort(q[path], axis=1)
    return {
        "length": len(path),
        "reached": bool(reached),
        "value": float(q[setup.world.model.start].max()),
        "optimal": int(setup.optimal),
        "task_value": float(config.gamma ** (setup.optimal - 1)),
        "least_lead": float(np.min(top[:, -1] - top[:, -2])),
    }


@graded(answers=2)
@never_raises()
def q4(
    length: Any,
    value: Any,
    config: Any = None,
    worlds: Any = None,
    seed: Any = None,
    variant: int | None = None,
) -> bool:
    """Question 4: the naive-shaping task's greedy path length and value at S.

    Args:
        length: A whole number of steps (the greedy path of the shaped task's optimal Q, S to
            G).
        value: ``max_a Q(S, a)`` of that optimal Q (to 3 decimals).
        config: The notebook's ``GridConfig`` (only for
            :func:`~priorlab.exercises.nb06.bad_advice.note_setting`: the question is about
            the stated one).
        worlds: The notebook's worlds (likewise).
        seed: The notebook's seed (likewise; the stated one is 0).
        variant: The question's variant (:func:`q4_givens`).

    Returns:
        Whether both are right.
    """
    steps = whole_number(length)
    if steps is None:
        return not_yet(
            f"give the path's length as a whole number of steps, not {describe(length)}."
        )
    v, why = finite_number(value)
    if v is None:
        return not_yet(f"give the value at S as a number: {why}.")
    note_setting(config, worlds, 4, seed)
    g = q4_givens(variant)
    truth = _truth(g["world"], g["skills"], g["scale"])
    length_ok = steps == truth["length"] and truth["reached"]
    value_ok = abs(v - truth["value"]) <= TOLERANCE
    if length_ok and value_ok:
        say(
            f"Correct! In the stated setting ({STATED}): {steps} steps, "
            f"{steps - truth['optimal']} more than the task's shortest path"
            f" ({truth['optimal']}): the shaped task's optimum is a detour. Its value at S, "
            f"{truth['value']:.3f}, is nearly all bonus: the +1 at G is worth "
            f"{truth['task_value']:.3f} from S on the shortest path."
        )
        return True
    published = _truth("25x25", ("OA", "GH"), 0.1)
    if abs(v - truth["task_value"]) <= TOLERANCE:
        return not_yet("that is the value at S of the task itself, without the bonus.")
    if variant is not None and not value_ok and abs(v - published["value"]) <= TOLERANCE:
        return not_yet(
            "that value at S is the ablations' own bonus's (0.1 p_OA+GH on 25x25, printed after "
            "this question), not that of the setting printed for you."
        )
    if not length_ok:
        if steps == truth["optimal"]:
            return not_yet(
                "that is the task's own shortest path; the shaped task has another optimum."
            )
        if abs(steps - truth["length"]) == 1:
            return not_yet(
                "off by one: greedy_path returns the states in which an action was taken, so "
                "the path takes len(path) steps."
            )
        return not_yet(
            f"compute ab.shaped_optimal_q(setups[{g['world']!r}], condition, config) with the "
            "condition printed above, and count the actions of gw.greedy_path(q, "
            "setup.world, np.random.default_rng(0)) from S."
        )
    return not_yet(
        "the length is right; the value at S is max_a Q(S, a) of the shaped task's optimal Q, "
        "with S = setup.world.model.start."
    )
