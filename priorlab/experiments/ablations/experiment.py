"""Running the ablations: world setup, the readable loop, its compiled form, tidy runs.

:func:`prepare_world` sets up a world exactly as the grid-world experiment does
(:func:`priorlab.experiments.gridworld.prepare`, its seed streams) and adds the bad skills;
:func:`run_reference` is the readable loop of one run (the grid-world loop with the ECM of a
:class:`~priorlab.experiments.ablations.Condition`), :func:`run_fast` its compiled form (tested
equal for the same seed); :func:`run_conditions` runs every condition on every world and
returns one tidy row per run x evaluation. The ``*_cached`` forms share those runs within a
session.
"""

from __future__ import annotations

import os
from dataclasses import replace
from functools import partial
from typing import Any

import numpy as np
import pandas as pd

from priorlab.checks import check_seed
from priorlab.cluster import map_units
from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import quiet, world_seeds
from priorlab.experiments.gridworld import kernel as gkernel
from priorlab.experiments.gridworld.loop import (
    run_ecm_reference,
    run_settings,
    skill_stack,
)
from priorlab.memo import Memo
from priorlab.sampling import check_rng
from priorlab.skills.bad import WallSeeking, goal_avoiding, misplaced_goal_world

from .learner_options import _learner_arrays
from .sweep import CONDITIONS, ECMS, Condition

__all__ = [
    "wrong_goal_cell",
    "misplaced_goal_homing",
    "prepare_world",
    "prepare_world_cached",
    "with_gh_temperature",
    "run_reference",
    "run_fast",
    "final_weights",
    "run_conditions",
    "run_conditions_cached",
]


def wrong_goal_cell(world: Any) -> tuple[int, int]:
    """The goal of ``GH-WRONG``: G reflected left-right, ``(width - 1 - gx, gy)``.

    Raises:
        ValueError: If that cell is S or G (no wrong goal for this map).
    """
    gx, gy = world.goal_cell
    cell = (world.width - 1 - gx, gy)
    if cell == world.start_cell or cell == world.goal_cell:
        raise ValueError(f"the reflected goal {cell} is S or G; this map has no wrong goal")
    return cell


def misplaced_goal_homing(
    world: Any,
    goal_cell: tuple[int, int],
    rng: np.random.Generator,
    config: gw.GridConfig | None = None,
    temperature: float | None = None,
) -> Any:
    """Goal homing learned for the wrong goal (``GH-WRONG``): good advice, for another task.

    The skill is learned exactly as the paper's GH
    (:func:`priorlab.experiments.gridworld.learn_goal_homing`, Sec. 4.2.2) on the homing world
    of ``world`` with G moved to ``goal_cell``
    (:func:`priorlab.skills.bad.misplaced_goal_world`); its states are ``world``'s states.

    Args:
        world: The target world (its size, start and start orientation are used).
        goal_cell: ``(x, y)`` of the wrong goal.
        rng: Random generator of the learning run.
        config: The grid-world config; default ``GridConfig()``.
        temperature: Temperature of the resulting skill (default ``config.gh_temperature``).

    Returns:
        The skill, named ``"GH-WRONG"``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator`` or ``goal_cell`` is not a valid
            goal.
    """
    check_rng(rng)
    skill = gw.learn_goal_homing(
        misplaced_goal_world(world, goal_cell), rng, config, temperature=temperature
    )
    skill.name = "GH-WRONG"
    return skill


def prepare_world(
    spec: gw.WorldSpec, config: gw.GridConfig, seed: int, world_index: int
) -> tuple[gw.Setup, list[np.random.SeedSequence]]:
    """The grid-world experiment's setup of one world, plus the bad skills, and its run seeds.

    The seeds are exactly :func:`priorlab.experiments.gridworld.run_experiment`'s
    (:func:`priorlab.experiments.common.world_seeds`): goal homing's stream and the runs'
    parent (spawned into one stream per run). ``GH-WRONG`` is learned from the separate stream
    ``SeedSequence([seed, world_index, 1])``.

    Args:
        spec: The world.
        config: Shared settings.
        seed: Base seed.
        world_index: Index of the world (0 for 10x10, 1 for 25x25 in the paper's order).

    Returns:
        ``(setup, run_seeds)``; ``setup.skills`` / ``setup.tables`` hold OA, GH, WALL, AVOID and
        GH-WRONG.

    Raises:
        ValueError: If ``seed`` or ``world_index`` is not an integer >= 0.
    """
    seed, world_index = check_seed(seed), check_seed(world_index, "world_index")
    gh_seed, runs_seed = world_seeds(seed, world_index)
    setup = gw.prepare(spec.map_text, spec.homing_text, config, np.random.default_rng(gh_seed))
    world = setup.world
    wrong_rng = np.random.default_rng(np.random.SeedSequence([seed, world_index, 1]))
    bad = {
        "WALL": WallSeeking(world),
        "AVOID": goal_avoiding(setup.skills["GH"]),
        "GH-WRONG": misplaced_goal_homing(world, wrong_goal_cell(world), wrong_rng, config),
    }
    for name, skill in bad.items():
        setup.skills[name] = skill
        setup.tables[name] = np.ascontiguousarray(skill.table(), dtype=float)
    return setup, runs_seed.spawn(spec.runs)


def with_gh_temperature(setup: gw.Setup, temperature: float) -> gw.Setup:
    """A copy of ``setup`` with goal homing and the skills made from it at ``temperature``.

    GH, AVOID and GH-WRONG are Boltzmann distributions over learned Q-tables that do not depend
    on the temperature (goal homing is trained by the tabula rasa agent), so this gives exactly
    the setup :func:`prepare_world` learns with ``gh_temperature = temperature``, without
    learning again.

    Args:
        setup: A setup of :func:`prepare_world`.
        temperature: The new temperature ``T > 0`` (Sec. 4.2.2).

    Returns:
        The new setup (``setup`` itself is unchanged).
    """
    gh = setup.skills["GH"].with_temperature(temperature)
    wrong = setup.skills["GH-WRONG"].with_temperature(temperature)
    wrong.name = "GH-WRONG"
    skills = {"GH": gh, "AVOID": goal_avoiding(gh), "GH-WRONG": wrong}
    tables = {name: np.ascontiguousarray(k.table(), dtype=float) for name, k in skills.items()}
    return replace(setup, skills={**setup.skills, **skills}, tables={**setup.tables, **tables})


#: Memo of :func:`prepare_world_cached`: a learned setup per world, settings and seed.
SETUPS = Memo("ablations.prepare_world", 16)
#: Memo of :func:`run_conditions_cached`: one frame of runs per world x condition x settings.
RUNS = Memo("ablations.run_conditions", 512, copier=pd.DataFrame.copy)


def prepare_world_cached(
    spec: gw.WorldSpec, config: gw.GridConfig, seed: int, world_index: int
) -> tuple[gw.Setup, list[np.random.SeedSequence]]:
    """:func:`prepare_world`, learned once per ``(spec, config, seed, world_index)``.

    Learning goal homing (for the goal and for the wrong goal) takes under a second on 25x25; a
    notebook, the sweeps and the checkers that recompute its outcomes share one learned setup
    this way.
    Every call returns a deep copy, so changing what it returns changes neither the memo nor
    another caller's copy.

    Returns:
        ``(setup, run_seeds)``, as :func:`prepare_world`.

    Raises:
        ValueError: If ``seed`` or ``world_index`` is not an integer >= 0.
    """
    key = (spec, config, check_seed(seed), check_seed(world_index, "world_index"))
    return SETUPS.get(key, lambda: prepare_world(spec, config, key[2], key[3]))


def _ecm(condition: Condition, config: gw.GridConfig, setup: gw.Setup) -> Any:
    """The ECM object of a condition (:data:`~.sweep.ECMS`)."""
    return ECMS[condition.method](condition, config, setup)


def _stops(condition: Condition, config: gw.GridConfig, q_init: np.ndarray) -> bool:
    return config.stops_early and condition.stops_early and bool(np.all(q_init <= 0.0))


def run_reference(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run of a condition, readable form (the loop of ``gridworld.run_reference``).

    Args:
        setup: The prepared world (see :func:`prepare_world`).
        condition: The condition.
        config: Shared settings.
        rng: The run's generator.
        budget: Learning steps.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    q_init, reward = _learner_arrays(setup, condition, config)
    ecm = _ecm(condition, config, setup)
    stops = _stops(condition, config, q_init)
    return run_ecm_reference(
        setup, ecm, condition.skills, config, rng, budget, q_init, reward, stops
    )


def run_fast(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One run of a condition, compiled form: exactly :func:`run_reference`.

    The paper's fixed-weight conditions go to the grid-world experiment's own fast form
    (:func:`priorlab.experiments.gridworld.run_fast`); the others to
    :func:`priorlab.experiments.gridworld.kernel.kernel_for` with the condition's ECM class.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    check_rng(rng)
    if condition.is_paper_mixture:
        agent = gw.AgentSpec(condition.name, condition.skills, condition.weights)
        return gw.run_fast(setup, agent, config, rng, budget)
    eval_t, eval_steps, q, _, _, steps = _run_rule(setup, condition, config, rng, budget)
    return eval_t, eval_steps, q, steps


def _run_rule(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """One compiled run of a condition's ECM; also the ECM's final ``(params, table)``."""
    m = setup.world.model
    q_init, reward = _learner_arrays(setup, condition, config)
    ecm = _ecm(condition, config, setup)
    params, table = ecm.kernel_arrays(m.next_state.shape[1])
    eval_t, eval_steps, q, steps = gkernel.kernel_for(type(ecm))(
        rng,
        m.next_state,
        reward,
        m.terminal,
        m.start,
        setup.dist,
        setup.v_star,
        skill_stack(setup, condition.skills),
        q_init,
        run_settings(config, budget, _stops(condition, config, q_init)),
        params,
        table,
    )
    return eval_t, eval_steps, q, params, table, steps


def final_weights(
    setup: gw.Setup,
    condition: Condition,
    config: gw.GridConfig,
    rng: np.random.Generator,
    budget: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The adaptive weights at the end of one run (fast form), for inspection.

    Returns:
        ``(local, quality)``: the per-state table ``l_j(s)``, shape ``(S, 1 + N)`` (``(1, 1 + N)``
        without ``per_state``), and the quality factors ``g_j``, shape ``(1 + N,)``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator`` or the condition not adaptive.
    """
    check_rng(rng)
    if condition.method != "adaptive":
        raise ValueError(f"condition {condition.name!r} is not adaptive")
    table = _run_rule(setup, condition, config, rng, budget)[4]
    rows = table.shape[0] - 4  # the weight table, then g (see priorlab.ecm.adaptive_observe)
    return table[:rows].copy(), table[rows].copy()


def _one_run(
    setup: gw.Setup,
    config: gw.GridConfig,
    spec: gw.WorldSpec,
    seeds: list[np.random.SeedSequence],
    job: tuple[Condition, int],
) -> pd.DataFrame:
    """Run ``r`` of a condition, ``job = (condition, r)``, on its own stream ``seeds[r]``."""
    cond, r = job
    run = run_fast(setup, cond, config, np.random.default_rng(seeds[r]), spec.budget)
    frame = gw.results_frame(spec.key, cond.name, r, run, setup.optimal, spec.budget)
    return frame.rename(columns={"agent": "condition"})


def _runs_of_world(
    setup: gw.Setup,
    seeds: list[np.random.SeedSequence],
    spec: gw.WorldSpec,
    conditions: tuple[Condition, ...] | list[Condition],
    config: gw.GridConfig,
) -> list[pd.DataFrame]:
    """Every run of every condition in one world, condition by condition, a frame per run.

    One pool for all runs of the world: no idle tail per condition.
    """
    workers = config.workers or min(os.cpu_count() or 2, 8)
    jobs = [(cond, r) for cond in conditions for r in range(spec.runs)]
    return map_units(partial(_one_run, setup, config, spec, seeds), jobs, workers)


def run_conditions(
    worlds: tuple[gw.WorldSpec, ...] | list[gw.WorldSpec],
    conditions: tuple[Condition, ...] | list[Condition] = CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    progress: Any = quiet,
    world_indices: tuple[int, ...] | None = None,
    skill_config: gw.GridConfig | None = None,
) -> tuple[pd.DataFrame, dict[str, gw.Setup]]:
    """Run every condition on every world (fast form); one tidy row per run x evaluation.

    Each world's setup is learned once per session (:func:`prepare_world_cached`), so the
    points of a sweep share it.

    Args:
        worlds: The worlds (e.g. from :func:`~priorlab.experiments.ablations.paper_worlds`).
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``, the grid-world experiment's).
        seed: Base seed (the grid-world experiment's streams; see :func:`prepare_world`).
        progress: Called with one message per world.
        world_indices: Index of each world in the seed streams (default ``0, 1, ...``; the
            paper's 25x25 world alone is index 1).
        skill_config: Settings goal homing is learned with (default ``config``); e.g. the
            default config when ``config`` changes only the agents' selection rule.

    Returns:
        ``(results, setups)``: columns ``world, condition, run, t, steps, optimal, certified``,
        and a copy of each world's setup.

    Raises:
        ValueError: If ``seed`` is not an integer >= 0.
    """
    seed = check_seed(seed)
    config = gw.GridConfig() if config is None else config
    frames: list[pd.DataFrame] = []
    setups: dict[str, gw.Setup] = {}
    for spec, index in zip(worlds, world_indices or range(len(worlds)), strict=True):
        setup, seeds = prepare_world_cached(spec, skill_config or config, seed, index)
        setups[spec.key] = setup
        progress(
            f"{spec.key}: {len(conditions)} conditions x {spec.runs} runs, "
            f"up to {spec.budget:,} steps each"
        )
        frames.extend(_runs_of_world(setup, seeds, spec, conditions, config))
    return pd.concat(frames, ignore_index=True), setups


def run_conditions_cached(
    worlds: tuple[gw.WorldSpec, ...] | list[gw.WorldSpec],
    conditions: tuple[Condition, ...] | list[Condition] = CONDITIONS,
    config: gw.GridConfig | None = None,
    seed: int = 0,
    world_indices: tuple[int, ...] | None = None,
) -> tuple[pd.DataFrame, dict[str, gw.Setup]]:
    """:func:`run_conditions`, the same rows, each world x condition computed once per session.

    Run ``r`` of a condition depends only on its world, the condition, the config and the seed
    (its own stream, see :func:`prepare_world`), so the rows of a condition serve every later
    call that asks for it in the same world, whatever other conditions it asks for: a notebook
    and the checker that recomputes an outcome of its experiment run each condition once.

    Args:
        worlds: The worlds (e.g. from :func:`~priorlab.experiments.ablations.paper_worlds`).
        conditions: The conditions.
        config: Shared settings (default ``GridConfig()``).
        seed: Base seed.
        world_indices: Index of each world in the seed streams (default ``0, 1, ...``).

    Returns:
        ``(results, setups)`` as :func:`run_conditions`: new frames and copies of the setups,
        so changing them leaves the memo as it was.

    Raises:
        ValueError: If ``seed`` is not an integer >= 0.
    """
    seed = check_seed(seed)
    config = gw.GridConfig() if config is None else config
    frames: list[pd.DataFrame] = []
    setups: dict[str, gw.Setup] = {}
    for spec, index in zip(worlds, world_indices or range(len(worlds)), strict=True):
        setup, seeds = prepare_world_cached(spec, config, seed, index)
        setups[spec.key] = setup
        keys = [(spec, int(index), cond, config, int(seed)) for cond in conditions]
        held = {c: RUNS.get(k, None) for c, k in zip(conditions, keys, strict=True) if k in RUNS}
        missing = [c for c in dict.fromkeys(conditions) if c not in held]
        rows = _runs_of_world(setup, seeds, spec, missing, config)
        for i, cond in enumerate(missing):
            held[cond] = pd.concat(rows[i * spec.runs : (i + 1) * spec.runs])
            RUNS.put((spec, int(index), cond, config, int(seed)), held[cond])
        frames.extend(held[cond] for cond in conditions)
    return pd.concat(frames, ignore_index=True), setups
