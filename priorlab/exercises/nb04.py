"""Checker for the exercise of notebook 04 (skill mixing in the grid world, Sec. 4.2).

The exercise: write a new skill as a plain Python function of the state index, "face the goal,
then go", wrap it as a :class:`~priorlab.skills.base.FunctionSkill` and mix it into the ECM in
place of goal homing. The checker never raises, whatever the student hands in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from priorlab.envs.gridworld import GridWorld
from priorlab.experiments import gridworld as gw
from priorlab.skills.base import FunctionSkill

__all__ = ["check_goal_skill", "RUNS", "BUDGET"]

#: Runs and learning steps of the check (small, so that it takes about a second).
RUNS = 10
BUDGET = 100_000


def _table(fn: Callable[[int], Any], world: GridWorld) -> tuple[np.ndarray | None, str]:
    skill = FunctionSkill(fn, 3, getattr(fn, "__name__", "yours"))
    rows = np.zeros((world.n_states, 3))
    for s in range(world.n_states):
        if not world.model.free[s] or world.decode(s)[:2] == world.goal_cell:  # never acted in
            rows[s] = 1.0 / 3.0
            continue
        try:
            rows[s] = skill.probabilities(s)
        except Exception as exc:  # the student's code may fail in any way
            x, y, o = world.decode(s)
            return None, f"at state {s} (x={x}, y={y}, orientation {o}) it failed: {exc}"
    return rows, ""


def _reaches_goal_alone(table: np.ndarray, world: GridWorld) -> bool:
    homing = world.homing_world()
    m = homing.model
    s = m.start
    for _ in range(3 * homing.optimal_path_length()):
        a = int(np.argmax(table[s]))
        if m.terminal[s, a]:
            return True
        s = int(m.next_state[s, a])
    return False


def check_goal_skill(fn: Any, world: GridWorld | None = None, seed: int = 0) -> bool:
    """Check a "face the goal, then go" skill and the ECM that mixes it with OA.

    The skill passes when (1) it returns an action or a distribution in every free state,
    (2) followed alone in the homing world (no obstacles) it reaches G from S within three
    times the optimal number of steps, and (3) the SBA with OA and this skill (weights 1, 1, 1)
    converges in every one of :data:`RUNS` runs, on average faster than the tabula rasa
    agent on the same seeds.

    Args:
        fn: The student's function ``fn(state) -> action or distribution``, or ``None``.
        world: The target world (default: the 10x10 world of the experiment).
        seed: Base seed of the runs.

    Returns:
        Whether the skill passes.
    """
    if fn is None or not callable(fn):
        print("Not yet: define a function my_skill(state) and hand it to the checker.")
        return False
    try:
        world = world or GridWorld(map_name="gridworld-10x10")
        table, problem = _table(fn, world)
        if table is None:
            print(f"Not yet: your skill must give an action (0, 1, 2) or a distribution; {problem}")
            return False
        if not _reaches_goal_alone(table, world):
            print(
                "Not yet: followed alone in the open homing world, your skill does not reach G. "
                "Hint: FWD (0) when the goal lies in the direction you face, otherwise turn "
                "(1 = CW, 2 = CCW) toward it."
            )
            return False
        config = gw.GridConfig()
        setup = gw.prepare(world.map_text, None, config, np.random.default_rng(seed))
        setup.tables["yours"] = np.ascontiguousarray(table)
        agents = (gw.AgentSpec("TRA"), gw.AgentSpec("OA+yours", ("OA", "yours"), (1.0, 1.0, 1.0)))
        steps = {}
        for agent in agents:
            found = []
            for ss in np.random.SeedSequence(seed).spawn(RUNS):
                t, ev, _, _ = gw.run_fast(setup, agent, config, np.random.default_rng(ss), BUDGET)
                found.append(gw.convergence_step(t, ev, setup.optimal))
            steps[agent.name] = found
        mine = steps["OA+yours"]
        if any(c is None for c in mine):
            n = sum(c is None for c in mine)
            print(
                f"Not quite: with your skill {n} of {RUNS} runs did not converge "
                f"in {BUDGET:,} steps."
            )
            return False
        tra = np.mean([c if c is not None else BUDGET for c in steps["TRA"]])
        ours = float(np.mean(mine))
        if ours >= tra:
            print(
                f"Not quite: OA + your skill converge in {ours:,.0f} steps on average, TRA in "
                f"{tra:,.0f}: no faster."
            )
            return False
        print(
            f"Correct! OA + your skill converge in {ours:,.0f} learning steps on average "
            f"({RUNS} runs), the tabula rasa agent in at least {tra:,.0f}: "
            f"{tra / ours:.1f}x faster."
        )
        return True
    except Exception as exc:  # never raise in a notebook check cell
        print(f"Not yet: checking your skill failed with {type(exc).__name__}: {exc}")
        return False
