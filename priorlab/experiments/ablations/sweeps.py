"""Sweeps of one setting at a time: the mixture weights, goal homing's temperature, the rule.

Each point of a sweep runs its conditions with the grid-world experiment's seeds for that world,
so that a point that repeats a condition of ``priorlab reproduce`` (e.g. ``w = (1, 1, 1)``,
``T = 1``, the epsilon-greedy rule) repeats its runs. Goal homing is learned once per world
(:func:`~priorlab.experiments.ablations.prepare_world_cached`); the temperature sweep
re-tabulates it at each ``T`` (:func:`~priorlab.experiments.ablations.with_gh_temperature`).
The grids are :data:`~priorlab.experiments.ablations.WEIGHT_GRID`,
:data:`~priorlab.experiments.ablations.TEMPERATURES` and
:data:`~priorlab.experiments.ablations.RULES`.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import pandas as pd

from priorlab.experiments import gridworld as gw
from priorlab.memo import Memo

from .analysis import _run_summary, convergence
from .experiment import _runs_of_world, prepare_world_cached, run_conditions, with_gh_temperature
from .sweep import _OAGH, PAPER_CONDITIONS, RULES, TEMPERATURES, WEIGHT_GRID, Condition

__all__ = ["weight_sweep", "temperature_sweep", "rule_comparison", "rule_comparison_cached"]


def _index_of(spec: gw.WorldSpec) -> int:
    """The world's index in the seed streams: its place among the paper's worlds (else 0)."""
    keys = [size for size, _, _ in gw.PAPER_WORLDS]
    return keys.index(spec.key) if spec.key in keys else 0


def _setting_sweep(
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...],
    points: tuple[tuple[Any, gw.GridConfig], ...],
    column: str,
    seed: int,
    skill_config: gw.GridConfig | None = None,
    temperatures_of: gw.GridConfig | None = None,
) -> pd.DataFrame:
    """The convergence table of ``conditions`` at each point ``(value, config)`` of a sweep.

    Goal homing is learned with each point's config, or with ``skill_config`` if one is given;
    with ``temperatures_of`` it is learned once with that config and re-tabulated at each
    point's ``gh_temperature`` (:func:`~priorlab.experiments.ablations.with_gh_temperature`, the
    same tables). The value of each row is in the column ``column``; the rows are
    :func:`~priorlab.experiments.ablations.run_conditions`' at each point.
    """
    index = _index_of(spec)
    frames = []
    for value, cfg in points:
        if temperatures_of is not None:
            setup, seeds = prepare_world_cached(spec, temperatures_of, seed, index)
            setup = with_gh_temperature(setup, cfg.gh_temperature)
        else:
            setup, seeds = prepare_world_cached(spec, skill_config or cfg, seed, index)
        results = pd.concat(_runs_of_world(setup, seeds, spec, conditions, cfg), ignore_index=True)
        frames.append(convergence(results).assign(**{column: value}))
    return pd.concat(frames, ignore_index=True)


def weight_sweep(
    spec: gw.WorldSpec,
    w_oa: tuple[float, ...] = WEIGHT_GRID,
    w_gh: tuple[float, ...] = WEIGHT_GRID,
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence over a grid of fixed mixture weights ``(w_0 = 1, w_OA, w_GH)`` (Sec. 6).

    Each cell is a fixed-weight agent run by the grid-world experiment's fast form with its
    seeds; ``(0, 0)`` is the tabula rasa agent.

    Args:
        spec: The world.
        w_oa: The weights of obstacle avoidance.
        w_gh: The weights of goal homing.
        config: Shared settings (default ``GridConfig()``).
        seed: Base seed.

    Returns:
        Columns ``w_oa, w_gh, runs, converged_runs, mean, median, censored_mean``.
    """
    conds = tuple(
        Condition(f"{a:g}|{b:g}", _OAGH, (1.0, float(a), float(b))) for a in w_oa for b in w_gh
    )
    results, _ = run_conditions([spec], conds, config, seed, world_indices=(_index_of(spec),))
    rows = []
    for cond, runs in convergence(results).groupby("condition", sort=False):
        a, b = (float(v) for v in cond.split("|"))
        rows.append({"w_oa": a, "w_gh": b, **_run_summary(runs)})
    return pd.DataFrame(rows)


def temperature_sweep(
    spec: gw.WorldSpec,
    temperatures: tuple[float, ...] = TEMPERATURES,
    conditions: tuple[Condition, ...] = (PAPER_CONDITIONS[2], PAPER_CONDITIONS[3]),
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence as goal homing's temperature ``T`` of Sec. 4.2.2 varies (``gh_temperature``).

    Args:
        spec: The world.
        temperatures: The temperatures ``T``.
        conditions: The conditions (default GH and OA+GH).
        config: Shared settings (default ``GridConfig()``).
        seed: Base seed.

    Returns:
        The convergence table (``world, condition, run, converged, convergence_step, ...``)
        with a ``temperature`` column.
    """
    config = gw.GridConfig() if config is None else config
    values = tuple(float(temp) for temp in temperatures)
    points = tuple((v, replace(config, gh_temperature=v)) for v in values)
    return _setting_sweep(spec, conditions, points, "temperature", seed, temperatures_of=config)


def rule_comparison(
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...] = PAPER_CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
) -> pd.DataFrame:
    """Convergence of fixed-weight conditions under both selection rules (Sec. 4.2.1).

    Goal homing is learned with ``config`` (its own rule) in both cases; only the agents'
    rule changes.

    Args:
        spec: The world.
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``); goal homing is learned with it.
        seed: Base seed.

    Returns:
        The convergence table with a ``rule`` column (``"sample"``, ``"epsilon_greedy"``).
    """
    config = gw.GridConfig() if config is None else config
    points = tuple((rule, replace(config, rule=rule)) for rule in RULES)
    return _setting_sweep(spec, conditions, points, "rule", seed, skill_config=config)


#: Memo of :func:`rule_comparison_cached`: one convergence table per world x condition x rule.
RULE_TABLES = Memo("ablations.rule_comparison", 256, copier=pd.DataFrame.copy)


def rule_comparison_cached(
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...] = PAPER_CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    rules: tuple[str, ...] = RULES,
) -> pd.DataFrame:
    """:func:`rule_comparison`, the same rows, each condition x rule computed once per session.

    Run ``r`` depends only on the world, the condition, the agents' rule, ``config`` (goal
    homing is learned with it) and the seed, so a notebook and the checker that recomputes one
    of its outcomes (e.g. the TRA under sampling alone, ``rules=("sample",)``) share the runs.

    Args:
        spec: The world.
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``); goal homing is learned with it.
        seed: Base seed.
        rules: The agents' rules, in the order of the returned rows.

    Returns:
        The convergence table with a ``rule`` column, as :func:`rule_comparison` (a new frame).
    """
    config = gw.GridConfig() if config is None else config
    index = _index_of(spec)
    frames = []
    for rule in rules:
        for cond in conditions:
            key = (spec, index, cond, replace(config, rule=rule), config, int(seed))
            frames.append(
                RULE_TABLES.get(
                    key,
                    lambda cond=cond, rule=rule: _setting_sweep(
                        spec,
                        (cond,),
                        ((rule, replace(config, rule=rule)),),
                        "rule",
                        seed,
                        skill_config=config,
                    ),
                )
            )
    return pd.concat(frames, ignore_index=True)
