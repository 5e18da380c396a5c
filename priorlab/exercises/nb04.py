"""Checker for the exercise of notebook 04 (skill mixing in the grid world, Sec. 4.2).

The exercise: write a new skill as a plain Python function of the state index, "face the goal,
then go", wrap it as a :class:`~priorlab.skills.base.FunctionSkill` and mix it into the ECM in
place of goal homing. The checker never raises, whatever the student hands in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from priorlab.envs.gridworld import ORIENTATIONS, GridWorld
from priorlab.experiments import gridworld as gw
from priorlab.skills.base import FunctionSkill

__all__ = ["check_goal_skill", "RUNS", "BUDGET", "EXTRA_STARTS"]

#: Runs and learning steps of the check (small, so that it takes about a second).
RUNS = 10
BUDGET = 100_000


#: Extra starts of the goal test, as (x, y, orientation) in the 10x10 homing world: from S the
#: goal lies on an exact diagonal (NE), so a skill that ignores the goal ("turn until facing NE,
#: then FWD") would reach it; from these cells the goal lies due East, due North, and off every
#: diagonal. Starts outside the given world's free cells, or on G, are skipped.
EXTRA_STARTS = ((1, 1, 4), (8, 8, 6), (4, 6, 4))


def _table(fn: Callable[[int], Any], world: GridWorld) -> tuple[np.ndarray | None, str]:
    """Tabulate the student's skill over ``world``'s free states (uniform on G and walls)."""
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


def _goal_starts(homing: GridWorld) -> list[int]:
    """The start states of the goal test: S (facing its start heading) and :data:`EXTRA_STARTS`."""
    starts = [homing.model.start]
    for x, y, o in EXTRA_STARTS:
        if x < homing.width and y < homing.height and not homing.is_blocked(x, y):
            if (x, y) != homing.goal_cell:
                starts.append(homing.encode(x, y, o))
    return starts


def _misses_goal(table: np.ndarray, homing: GridWorld) -> tuple[int, int, int] | None:
    """Follow the skill's most likely action from each start of :func:`_goal_starts`.

    Args:
        table: The skill tabulated over the homing world's states.
        homing: The homing world (no obstacles, same S and G, same state indices).

    Returns:
        ``None`` if G is reached from every start within three times the optimal number of
        actions, else the first start ``(x, y, orientation)`` from which it is not.
    """
    m = homing.model
    dist = homing.distance_to_goal()
    for start in _goal_starts(homing):
        s = start
        reached = False
        for _ in range(3 * max(int(dist[start]), 1)):
            a = int(np.argmax(table[s]))
            if m.terminal[s, a]:
                reached = True
                break
            s = int(m.next_state[s, a])
        if not reached:
            return homing.decode(start)
    return None


def check_goal_skill(fn: Any, world: GridWorld | None = None, seed: int = 0) -> bool:
    """Check a "face the goal, then go" skill and the ECM that mixes it with OA.

    The skill passes when (1) it returns an action or a distribution in every free state,
    (2) followed alone (its most likely action) in the homing world (no obstacles) it reaches
    G within three times the optimal number of actions from S *and* from the other starts of
    :data:`EXTRA_STARTS` (from S alone the goal lies on an exact diagonal, so a skill blind to
    the goal could pass), and (3) the SBA with OA and this skill (weights 1, 1, 1) converges in
    every one of :data:`RUNS` runs, on average faster than the tabula rasa agent on the same
    seeds. The message also reports OA alone on the same seeds, for comparison (not required).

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
        homing = world.homing_world()
        homing_table, homing_problem = _table(fn, homing) if table is not None else (None, "")
        if table is None or homing_table is None:
            print(
                "Not yet: your skill must give an action (0, 1, 2) or a distribution; "
                f"{problem or homing_problem}"
            )
            return False
        missed = _misses_goal(homing_table, homing)
        if missed is not None:
            x, y, o = missed
            print(
                "Not yet: followed alone in the open homing world, your skill does not reach G "
                f"from cell ({x}, {y}) facing {ORIENTATIONS[o]}. Hint: FWD (0) when the goal "
                "lies in the direction you face, otherwise turn (1 = CW, 2 = CCW) toward it."
            )
            return False
        config = gw.GridConfig()
        setup = gw.prepare(world.map_text, None, config, np.random.default_rng(seed))
        setup.tables["yours"] = np.ascontiguousarray(table)
        agents = (
            gw.AgentSpec("TRA"),
            gw.AgentSpec("OA", ("OA",), (1.0, 1.0)),
            gw.AgentSpec("OA+yours", ("OA", "yours"), (1.0, 1.0, 1.0)),
        )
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
        tra = float(np.mean([c if c is not None else BUDGET for c in steps["TRA"]]))
        oa = float(np.mean([c if c is not None else BUDGET for c in steps["OA"]]))
        ours = float(np.mean(mine))
        if ours >= tra:
            print(
                f"Not quite: OA + your skill converge in {ours:,.0f} steps on average, TRA in "
                f"{tra:,.0f}: no faster."
            )
            return False
        versus_oa = (
            f"faster than OA alone ({oa:,.0f} steps on the same seeds)"
            if ours < oa
            else f"but slower than OA alone ({oa:,.0f} steps on the same seeds): with equal "
            "weights your one-hot skill cancels OA's vote wherever the two disagree"
        )
        print(
            f"Correct! Your skill finds G alone from every test start. Mixed with OA (weights "
            f"1, 1, 1) every run converges, in {ours:,.0f} learning steps on average ({RUNS} "
            f"runs): {tra / ours:.1f}x faster than the tabula rasa agent (at least {tra:,.0f}), "
            f"{versus_oa}."
        )
        return True
    except Exception as exc:  # never raise in a notebook check cell
        print(f"Not yet: checking your skill failed with {type(exc).__name__}: {exc}")
        return False
