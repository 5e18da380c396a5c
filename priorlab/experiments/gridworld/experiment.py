"""The grid-world experiment's runners: world setup, goal homing learned, every run as rows.

* :func:`prepare` builds a world from its map, learns goal homing on its homing world
  (:func:`learn_goal_homing`, the skill made from :func:`learn_homing_q`'s table) and tabulates
  the skills into a :class:`~priorlab.experiments.gridworld.loop.Setup`; :func:`with_skill` adds
  one more skill;
* :func:`run_experiment` runs every agent on every world, each run by
  :func:`~priorlab.experiments.gridworld.loop.run_fast` (or the readable
  :func:`~priorlab.experiments.gridworld.loop.run_reference`), and returns one tidy row per
  run x evaluation point (:func:`results_frame`).

Running only: no figures, no files.
"""

from __future__ import annotations

import os
from dataclasses import asdict, replace
from typing import Any

import numpy as np
import pandas as pd

from priorlab.cluster import active_client, map_units
from priorlab.envs.gridworld import MAX_MAP_CELLS, GridWorld, homing_map_text
from priorlab.experiments.common import quiet, world_seeds
from priorlab.experiments.gridworld import kernel
from priorlab.experiments.gridworld.loop import Setup, optimal_values, run_fast, run_reference
from priorlab.experiments.gridworld.sweep import AGENTS, AgentSpec, GridConfig, WorldSpec
from priorlab.skills.base import Skill, check_distribution, check_skill_states
from priorlab.skills.gridworld import GoalHoming, ObstacleAvoidance


def learn_homing_q(
    homing: GridWorld,
    rng: np.random.Generator,
    config: GridConfig,
    max_steps: int,
    fast: bool = True,
) -> tuple[np.ndarray, int]:
    """Learn goal homing on the homing world (Fig. 13) with the tabula rasa agent.

    The learner is the tabular :class:`~priorlab.learners.tabular.QLearner` with replay (in the
    compiled form unless ``fast`` is False; both give the same table). Training stops at the
    first evaluation point where the greedy policy from S is certified optimal ("trained until
    the agent converged upon the optimal policy from the start position", Sec. 4.2.2); to make
    that check sound it always uses ``alpha = 1`` and ``q0 <= 0``.

    Args:
        homing: The homing world (Fig. 13).
        rng: The generator of the training run.
        config: Shared settings (its ``p_0``, selection rule, ``gamma`` and evaluations).
        max_steps: Give up (``ValueError``) after this many learning steps.
        fast: Train with the compiled loop (else the readable one; the same table).

    Returns:
        ``(q, steps)``: the Q-table and the learning steps used.

    Raises:
        ValueError: If the greedy policy is not certified optimal within ``max_steps``.
    """
    dist = homing.distance_to_goal()
    v_star = optimal_values(dist, config.gamma)
    setup = Setup(homing, homing, dist, v_star, int(dist[homing.start_state]))
    train = GridConfig(
        **{**asdict(config), "stop": "certified", "alpha": 1.0, "q0": min(config.q0, 0.0)}
    )
    _, _, q, steps = (run_fast if fast else run_reference)(setup, AGENTS[0], train, rng, max_steps)
    if not kernel.greedy_is_optimal(
        q, homing.model.next_state, homing.model.terminal, dist, homing.start_state, v_star, True
    ):
        raise ValueError(
            f"goal homing did not converge on the {homing.width}x{homing.height} homing world "
            f"(S is {int(dist[homing.start_state])} actions from G): its greedy policy from S "
            f"was not yet optimal within {max_steps} learning steps (GridConfig.gh_max_steps), "
            "so the world is too large, or S too far from G, for goal homing to be learned "
            "within that limit. From Python, pass a larger limit, e.g. "
            f"GridConfig(gh_max_steps={2 * max_steps}). The command line has no such option: "
            f"use a smaller map (maps may have up to MAX_MAP_CELLS = {MAX_MAP_CELLS:,} cells, "
            "but with the default limit goal homing converges reliably only while S and G are "
            "within about 100 cells of each other; the paper's maps are 10x10 and 25x25)"
        )
    return q, steps


def learn_goal_homing(
    homing_world: GridWorld,
    rng: np.random.Generator,
    config: GridConfig | None = None,
    max_steps: int | None = None,
    temperature: float | None = None,
) -> GoalHoming:
    """Learn the GH skill on ``homing_world`` until the greedy policy is optimal from S.

    The learner is the tabula rasa agent of the experiment: the tabular Q-learner with the
    paper's replay, choosing actions by the config's ``p_0`` and selection rule (see
    :class:`GridConfig`; training always uses ``alpha = 1`` and ``q0 <= 0``, which make the
    stopping check sound). It stops at the first evaluation point where every greedy path from
    S (every way of breaking ties) is a shortest path with exact values (:func:`learn_homing_q`).
    The skill itself is made from the learned Q table
    (:class:`~priorlab.skills.gridworld.GoalHoming`); learning it is this experiment's job.

    Args:
        homing_world: The homing world (Fig. 13).
        rng: Random generator.
        config: A ``GridConfig``; default ``GridConfig()``.
        max_steps: Give up (``ValueError``) after this many learning steps (default
            ``config.gh_max_steps``).
        temperature: Temperature of the resulting skill (default ``config.gh_temperature``).

    Returns:
        The learned skill; ``metadata`` records the world, the training settings (``alpha = 1``
        and ``q0 = min(config.q0, 0)``, as trained) and the steps used.

    Raises:
        ValueError: If the greedy policy is not optimal from S within ``max_steps``; the
            message says so in terms of ``GridConfig(gh_max_steps=...)`` and the map cap.
    """
    config = GridConfig() if config is None else config
    max_steps = config.gh_max_steps if max_steps is None else max_steps
    temperature = config.gh_temperature if temperature is None else temperature
    q, steps = learn_homing_q(homing_world, rng, config, max_steps)
    meta = {
        "skill": "GoalHoming",
        "homing_map": homing_world.map_text,
        "start_orientation": homing_world.start_orientation,
        "learning_steps": int(steps),
        "alpha": 1.0,
        "gamma": config.gamma,
        "q0": min(config.q0, 0.0),
    }
    return GoalHoming(q, temperature=temperature, metadata=meta)


def prepare(
    map_text: str,
    homing_text: str | None,
    config: GridConfig,
    rng: np.random.Generator,
    extra_skills: dict[str, Skill] | None = None,
) -> Setup:
    """Build the world, learn goal homing on its homing world, tabulate the skills.

    Args:
        map_text: The target world.
        homing_text: Its homing world; ``None`` derives it (interior obstacles cleared).
        config: Shared settings (GH is trained with them).
        rng: Generator for goal-homing training.
        extra_skills: More skills by name (any :class:`~priorlab.skills.base.Skill` over the
            world's state index), usable in an :class:`AgentSpec`.

    Returns:
        The setup.

    Raises:
        ValueError: If a map is bad, or the homing world differs in size, S or G.
    """
    world = GridWorld.from_text(map_text)
    homing = GridWorld.from_text(
        homing_text if homing_text is not None else homing_map_text(map_text)
    )
    if (homing.width, homing.height) != (world.width, world.height):
        raise ValueError(
            f"the homing world is {homing.width}x{homing.height}, the target world "
            f"{world.width}x{world.height}; they must have the same size"
        )
    if (homing.start_cell, homing.goal_cell) != (world.start_cell, world.goal_cell):
        raise ValueError("the homing world must have the same S and G as the target world")
    dist = world.distance_to_goal()
    v_star = optimal_values(dist, config.gamma)
    setup = Setup(world, homing, dist, v_star, int(dist[world.start_state]))
    gh = learn_goal_homing(homing, rng, config)
    oa = ObstacleAvoidance(world)
    setup.skills = {"OA": oa, "GH": gh}
    setup.tables = {"OA": np.ascontiguousarray(oa.table()), "GH": np.ascontiguousarray(gh.table())}
    for name, skill in (extra_skills or {}).items():
        setup = with_skill(setup, name, skill)
    setup.gh_steps = int(gh.metadata["learning_steps"])
    return setup


def with_skill(setup: Setup, name: str, skill: Skill) -> Setup:
    """A copy of ``setup`` with one more skill, tabulated over the world's states.

    Args:
        setup: A prepared world.
        name: The skill's name, for an :class:`AgentSpec`.
        skill: Any skill over the world's state index (e.g. a
            :class:`~priorlab.skills.base.FunctionSkill`).

    Returns:
        The new setup (``setup`` itself is unchanged).

    Raises:
        ValueError: If the skill was made for a world of another size, or does not give a
            distribution over 3 actions in a free state (the goal's states, never acted in,
            are skipped).
    """
    world = setup.world
    check_skill_states(skill, world.n_states, f"the {world.width}x{world.height} world")
    table = np.full((world.n_states, 3), 1.0 / 3.0)
    for s in range(world.n_states):
        if world.model.free[s] and world.decode(s)[:2] != world.goal_cell:
            table[s] = check_distribution(skill(s), 3, f"skill {name!r} at state {s}")
    return replace(
        setup,
        skills={**setup.skills, name: skill},
        tables={**setup.tables, name: np.ascontiguousarray(table)},
    )


def run_experiment(
    worlds: tuple[WorldSpec, ...] | list[WorldSpec],
    config: GridConfig | None = None,
    agents: tuple[AgentSpec, ...] = AGENTS,
    seed: int = 0,
    fast: bool = True,
    progress: Any = quiet,
    extra_skills: dict[str, Skill] | None = None,
) -> tuple[pd.DataFrame, dict[str, Setup]]:
    """Run every agent on every world; one tidy row per run x evaluation point.

    Each world gets its own seed stream from ``SeedSequence([seed, world index])``: one child
    trains goal homing, the other is spawned into one stream per run; run ``r`` of every agent
    starts from the same stream (common random numbers).

    Args:
        worlds: The worlds.
        config: Shared settings (default ``GridConfig()``).
        agents: The agents (default TRA and SBA).
        seed: Base seed.
        fast: Use the compiled kernel (else the reference loop; identical numbers, slower).
        progress: Called with a message per world and agent.
        extra_skills: More skills by name for the agents to use.

    Returns:
        ``(results, setups)``: columns ``world, agent, run, t, steps, optimal, certified``
        (``certified`` marks a run stopped by the certificate) and the setup of each world.
    """
    config = GridConfig() if config is None else config
    frames = []
    setups: dict[str, Setup] = {}
    workers = config.workers or min(os.cpu_count() or 2, 8)
    runner = run_fast if fast else run_reference
    for index, spec in enumerate(worlds):
        gh_seed, runs_seed = world_seeds(seed, index)
        setup = prepare(
            spec.map_text, spec.homing_text, config, np.random.default_rng(gh_seed), extra_skills
        )
        setups[spec.key] = setup
        run_seeds = runs_seed.spawn(spec.runs)
        for agent in agents:
            progress(f"{spec.key} {agent.name}: {spec.runs} runs, up to {spec.budget:,} steps each")

            def one(
                r: int,
                agent: AgentSpec = agent,
                spec: WorldSpec = spec,
                run_seeds: list[np.random.SeedSequence] = run_seeds,
            ) -> pd.DataFrame:
                rng = np.random.default_rng(run_seeds[r])
                setup = setups[spec.key]
                run = runner(setup, agent, config, rng, spec.budget)
                return results_frame(spec.key, agent.name, r, run, setup.optimal, spec.budget)

            if fast and (workers > 1 or active_client() is not None):
                frames.extend(map_units(one, range(spec.runs), workers, progress=progress))
            else:
                frames.extend(one(r) for r in range(spec.runs))
    return pd.concat(frames, ignore_index=True), setups


def results_frame(
    world: str,
    agent: str,
    run: int,
    result: tuple[np.ndarray, np.ndarray, np.ndarray, int],
    optimal: int,
    budget: int,
) -> pd.DataFrame:
    """The tidy rows of one run: one per evaluation point.

    Args:
        world: The world's key.
        agent: The agent's name.
        run: The run's index.
        result: What :func:`run_fast` or :func:`run_reference` returned.
        optimal: The optimal path length from S.
        budget: The run's learning steps; a run that took fewer stopped at the certificate.

    Returns:
        Columns ``world, agent, run, t, steps, optimal, certified``.
    """
    eval_t, eval_steps, _, steps = result
    return pd.DataFrame(
        {
            "world": world,
            "agent": agent,
            "run": run,
            "t": eval_t.astype(np.int64),
            "steps": eval_steps.astype(np.int64),
            "optimal": optimal,
            "certified": bool(steps < budget),
        }
    )
