"""Running the map-family study: draw the maps, set each up, run both agents, one row per run.

Every map of a size has its own seed stream, ``SeedSequence([seed, size index, map index])``
for the paper's two sizes (index 0 and 1) and ``SeedSequence([seed, 2, width, height, map
index])`` for any other, so that a size's maps do not depend on which other sizes run; it is
split three ways: one child draws the map, one trains goal homing, one is spawned into one
stream per run. Run ``r`` of every agent on a map starts from the same stream (common random
numbers), as in the grid-world experiment; the SBA of axis 1 (``"SBA-T"``) reuses it too.
:func:`run_family_cached` shares one study's rows within a session (a notebook and its checker).
"""

from __future__ import annotations

import os
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from priorlab.checks import check_seed
from priorlab.cluster import active_client, map_units
from priorlab.envs.gridworld import random_map
from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import quiet
from priorlab.memo import Memo
from priorlab.threads import WorkerPool

from .sweep import (
    RELATIVE_TEMPERATURE,
    SIZES,
    TOLERANCE,
    FamilyConfig,
    size_budget,
    size_counts,
    size_key,
)

__all__ = [
    "AGENT_NAMES",
    "map_seed",
    "family_map",
    "map_features",
    "relative_temperature",
    "prepare_map",
    "run_rows",
    "run_family",
    "run_family_cached",
]

#: The agents of the study: the paper's two, and the SBA with GH at the relative temperature.
AGENT_NAMES = ("TRA", "SBA", "SBA-T")

#: :func:`run_family_cached`'s memo: ``(family, config, seed)`` -> ``(runs, maps)``; a few
#: studies (a notebook's and a changed setting or two).
FAMILIES = Memo("mapfamily.run_family", 4, copier=lambda pair: (pair[0].copy(), pair[1].copy()))


def map_seed(seed: int, size: str, index: int) -> np.random.SeedSequence:
    """The seed stream of map ``index`` of ``size`` (see the module docstring).

    Raises:
        ValueError: If ``seed`` or ``index`` is not an integer >= 0, or ``size`` is not a size
            (:func:`~.sweep.size_key`).
    """
    key = size_key(size)
    seed, index = check_seed(seed), check_seed(index, "index")
    if key in SIZES:
        return np.random.SeedSequence([seed, list(SIZES).index(key), index])
    width, height, _ = size_counts(key)
    return np.random.SeedSequence([seed, 2, width, height, index])


def family_map(size: str, stream: np.random.SeedSequence, family: FamilyConfig) -> str:
    """The map text of one member of the family, drawn from the first child of ``stream``."""
    width, height, free = size_counts(size)
    rng = np.random.default_rng(stream.spawn(3)[0])
    return random_map(
        width, height, free, rng, block_sides=family.block_sides, placement=family.placement
    )


def map_features(setup: gw.Setup) -> dict[str, int]:
    """Features of a map that could explain its ratio.

    Returns:
        ``optimal`` (the shortest S-G path, in actions, turns included), ``free_optimal`` (the
        same in the map's homing world, its interior obstacles cleared), ``excess``
        (``optimal - free_optimal``: what the obstacles add) and ``line_obstacles`` (obstacle
        cells crossed by the straight segment from the centre of S's cell to G's, sampled at
        four points per cell of its length).
    """
    world, homing = setup.world, setup.homing
    free_optimal = int(homing.distance_to_goal()[homing.model.start])
    (x0, y0), (x1, y1) = world.start_cell, world.goal_cell
    n = 4 * max(abs(x1 - x0), abs(y1 - y0)) + 1
    cells = {
        (int(round(x0 + (x1 - x0) * k / (n - 1))), int(round(y0 + (y1 - y0) * k / (n - 1))))
        for k in range(n)
    }
    return {
        "optimal": int(setup.optimal),
        "free_optimal": free_optimal,
        "excess": int(setup.optimal) - free_optimal,
        "line_obstacles": sum(world.is_blocked(x, y) for x, y in cells),
    }


def relative_temperature(setup: gw.Setup) -> float:
    """Axis 1: ``RELATIVE_TEMPERATURE`` x the median spread of GH's Q values in a free state.

    The spread of a state is ``max_a Q(s, a) - min_a Q(s, a)`` of the learned goal-homing
    table, over the states of free cells other than G.

    Returns:
        The temperature (the default, 1, if every spread is 0: a table with nothing to home on).
    """
    world = setup.world
    q = setup.skills["GH"].q
    states = [
        s
        for s in range(world.n_states)
        if world.model.free[s] and world.decode(s)[:2] != world.goal_cell
    ]
    spread = np.median(q[states].max(axis=1) - q[states].min(axis=1))
    return float(RELATIVE_TEMPERATURE * spread) if spread > 0 else 1.0


def prepare_map(
    size: str, index: int, family: FamilyConfig, config: gw.GridConfig, seed: int
) -> tuple[dict[str, Any], dict[str, gw.Setup], list[np.random.SeedSequence]]:
    """Draw map ``index`` of ``size``, learn its goal homing, and set up both GH temperatures.

    Returns:
        ``(row, setups, run_seeds)``: the map's row (``size, map``, :func:`map_features`, GH's
        learning steps, both temperatures, the map text), the setups by agent name, and one
        seed stream per run.
    """
    stream = map_seed(seed, size, index)
    _, gh_seed, runs_seed = stream.spawn(3)
    text = family_map(size, stream, family)
    setup = gw.prepare(text, None, config, np.random.default_rng(gh_seed))
    temperature = relative_temperature(setup)
    gh = setup.skills["GH"].with_temperature(temperature)  # the same Q table, another T
    scaled = replace(
        setup,
        skills={**setup.skills, "GH": gh},
        tables={**setup.tables, "GH": np.ascontiguousarray(gh.table())},
    )
    row = {
        "size": size,
        "map": index,
        **map_features(setup),
        "gh_learning_steps": setup.gh_steps,
        "gh_temperature": float(config.gh_temperature),
        "gh_temperature_relative": temperature,
        "map_text": text,
    }
    setups = {"TRA": setup, "SBA": setup, "SBA-T": scaled}
    return row, setups, runs_seed.spawn(family.runs)


def run_rows(
    size: str,
    index: int,
    agent: str,
    run: int,
    setup: gw.Setup,
    config: gw.GridConfig,
    rng: np.random.Generator,
) -> dict[str, Any]:
    """One run of one agent on one map, reduced to its convergence under both criteria.

    Returns:
        ``size, map, agent, run``, ``converged``/``convergence_step`` (exact),
        ``converged_tol``/``convergence_step_tol`` (within :data:`TOLERANCE`), and
        ``steps_taken`` (the learning step of the last evaluation; the budget when the run did
        not stop at the certificate).
    """
    spec = gw.AGENTS[0] if agent == "TRA" else gw.AGENTS[1]
    eval_t, eval_steps, _, _ = gw.run_fast(setup, spec, config, rng, size_budget(size))
    exact = gw.convergence_step(eval_t, eval_steps, setup.optimal)
    within = gw.convergence_step(eval_t, eval_steps, setup.optimal, TOLERANCE)
    return {
        "size": size,
        "map": index,
        "agent": agent,
        "run": run,
        "converged": exact is not None,
        "convergence_step": np.nan if exact is None else float(exact),
        "converged_tol": within is not None,
        "convergence_step_tol": np.nan if within is None else float(within),
        "steps_taken": int(eval_t[-1]),
    }


def run_family(
    family: FamilyConfig | None = None,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    progress: Any = quiet,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run the study: every map of every size, every agent, every run (compiled form).

    The runs go to worker threads (the compiled loop releases the GIL) while the calling thread
    draws and prepares the next map, so preparing the maps costs little extra time. The
    results do not depend on the order the threads finish in.

    Args:
        family: The study (default :class:`FamilyConfig`: 30 maps per size, 10 runs).
        config: The grid-world settings, the same for every agent and map (default
            ``GridConfig()``, the grid-world experiment's).
        seed: Base seed.
        progress: Called with a line per size and after every fifth map's runs.

    Returns:
        ``(runs, maps)``: one row per run (:func:`run_rows`) and one per map
        (:func:`prepare_map`'s row), sizes in order, then maps, agents and runs.

    Raises:
        ValueError: If ``seed`` is not an integer >= 0.
    """
    family = FamilyConfig() if family is None else family
    config = gw.GridConfig() if config is None else config
    seed = check_seed(seed)
    if active_client() is not None:
        return _run_family_on_cluster(family, config, seed, progress)
    workers = config.workers or min(os.cpu_count() or 2, 8)
    rows: list[dict[str, Any]] = []
    maps: list[dict[str, Any]] = []
    with WorkerPool(int(workers)) as pool:
        for size in family.sizes:
            progress(
                f"{size}: {family.maps} maps x {len(AGENT_NAMES)} agents x {family.runs} "
                f"runs, up to {size_budget(size):,} steps each"
            )
            futures = []
            for i in range(family.maps):
                row, setups, run_seeds = prepare_map(size, i, family, config, seed)
                maps.append(row)
                futures.append(
                    [
                        pool.submit(
                            run_rows,
                            size,
                            i,
                            agent,
                            r,
                            setups[agent],
                            config,
                            np.random.default_rng(run_seeds[r]),
                        )
                        for agent in AGENT_NAMES
                        for r in range(family.runs)
                    ]
                )
            for i, jobs in enumerate(futures):
                rows.extend(job.result() for job in jobs)
                if (i + 1) % 5 == 0 or i + 1 == family.maps:
                    progress(f"{size}: {i + 1} of {family.maps} maps done")
    return pd.DataFrame(rows), pd.DataFrame(maps)


def one_map(
    size: str, index: int, family: FamilyConfig, config: gw.GridConfig, seed: int
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """One map of the study, whole: drawn, prepared, every agent's every run (one task).

    The unit a cluster runs (:func:`run_family` inside :func:`priorlab.cluster.using_scheduler`):
    its rows are those :func:`run_family` computes in threads, in the same order.

    Returns:
        The map's row and its run rows (agents in order, then runs).
    """
    row, setups, run_seeds = prepare_map(size, index, family, config, seed)
    rows = [
        run_rows(size, index, agent, r, setups[agent], config, np.random.default_rng(run_seeds[r]))
        for agent in AGENT_NAMES
        for r in range(family.runs)
    ]
    return row, rows


def _run_family_on_cluster(
    family: FamilyConfig, config: gw.GridConfig, seed: int, progress: Any
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`run_family` with one task per map on the active Dask cluster."""
    rows: list[dict[str, Any]] = []
    maps: list[dict[str, Any]] = []
    for size in family.sizes:
        progress(
            f"{size}: {family.maps} maps x {len(AGENT_NAMES)} agents x {family.runs} "
            f"runs, up to {size_budget(size):,} steps each, one task per map"
        )
        done = map_units(
            lambda i, size=size: one_map(size, i, family, config, seed),
            range(family.maps),
            1,
            progress=progress,
        )
        for row, map_rows in done:
            maps.append(row)
            rows.extend(map_rows)
    return pd.DataFrame(rows), pd.DataFrame(maps)


def run_family_cached(
    family: FamilyConfig | None = None, config: gw.GridConfig | None = None, seed: int = 0
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`run_family`, the same rows, each study computed once per session.

    The rows depend only on the study, the grid-world settings and the seed (both configs are
    frozen dataclasses, so the three are the memo's key): a notebook and the checker that
    grades a prediction against its outcome run the family once.

    Args:
        family: The study (default :class:`FamilyConfig`).
        config: The grid-world settings (default ``GridConfig()``).
        seed: Base seed.

    Returns:
        ``(runs, maps)`` as :func:`run_family`: copies, so changing them leaves the memo as it
        was.

    Raises:
        ValueError: If ``seed`` is not an integer >= 0.
    """
    family = FamilyConfig() if family is None else family
    config = gw.GridConfig() if config is None else config
    key = (family, config, check_seed(seed))
    return FAMILIES.get(key, lambda: run_family(family, config, key[2]))
