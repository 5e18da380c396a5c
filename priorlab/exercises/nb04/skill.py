"""Question 5 of notebook 04: a skill of your own, "face the goal, then go", mixed with OA.

The student writes the skill as a plain function ``fn(state) -> action or distribution``; the
checker tabulates it over the world's free states (a :class:`~priorlab.skills.base.
FunctionSkill`), tests that it aims at the goal and reaches it alone in the open homing world,
and then runs the experiment's own agents with it (:func:`skill_runs`: the grid-world runner,
:func:`~priorlab.experiments.gridworld.run_fast`, on the same seeds as TRA and OA alone).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from functools import lru_cache
from typing import Any

import numpy as np
import pandas as pd

from priorlab.envs.gridworld import ACTIONS, HEADINGS, ORIENTATIONS, GridWorld
from priorlab.exercises.answers import never_raises, not_yet, say
from priorlab.exercises.data import Probe
from priorlab.exercises.questions import graded
from priorlab.experiments import gridworld as gw
from priorlab.sampling import spawn_generators
from priorlab.skills.base import FunctionSkill
from priorlab.stats import censored_steps

#: Runs and learning steps of the skill check (small, so that it takes about a second).
RUNS = 10
BUDGET = 100_000

#: Extra starts of the goal test of ``q5``, as (x, y, orientation) in the 10x10 homing world:
#: from S the goal lies on an exact diagonal (NE), so a skill that ignores the goal ("turn
#: until facing NE, then FWD") would reach it; from these cells the goal lies due East, due
#: North, and off every diagonal. Starts outside the world's free cells, or on G, are skipped.
EXTRA_STARTS = ((1, 1, 4), (8, 8, 6), (4, 6, 4), (5, 4, 7), (2, 1, 0))


#: Seconds one call of the student's skill may take, and all of them together.
SECONDS_PER_CALL = 1.0
SECONDS_IN_ALL = 20.0


def skill_probe(rng: np.random.Generator, variant: int | None = None) -> Probe:
    """The states question 5 asks the skill: every state of the 10x10 world.

    Its homing world has the same states, so one table serves both.

    Args:
        rng: Unused (every state is asked); a probe's signature.
        variant: Unused (the states are the same for every variant).

    Returns:
        The probe.
    """
    n = GridWorld(map_name="gridworld-10x10").n_states
    return Probe(tuple(range(n)), SECONDS_PER_CALL, SECONDS_IN_ALL)


def _acted_in(world: GridWorld) -> np.ndarray:
    """The states a skill is ever acted in: free, and not on G (in any orientation)."""
    acted = world.model.free.copy()
    acted[[world.encode(*world.goal_cell, o) for o in range(8)]] = False
    return acted


def _table(fn: Callable[[int], Any], world: GridWorld) -> tuple[np.ndarray | None, str]:
    """Tabulate the student's skill over ``world``'s free states (uniform on G and walls)."""
    skill = FunctionSkill(fn, 3, getattr(fn, "__name__", "yours"))
    rows = np.zeros((world.n_states, 3))
    acted = _acted_in(world)
    for s in range(world.n_states):
        if not acted[s]:  # never acted in
            rows[s] = 1.0 / 3.0
            continue
        try:
            rows[s] = skill.probabilities(s)
        except Exception as exc:  # the student's code may fail in any way
            x, y, o = world.decode(s)
            where = f"at state {s} (x={x}, y={y}, orientation {o})"
            try:
                returned_none = fn(s) is None
            except Exception:
                returned_none = False
            if returned_none:
                return None, f"{where} it returned None - missing return?"
            return None, f"{where} it failed: {exc}"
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


def _top(row: np.ndarray) -> tuple[int, ...]:
    """The actions tied for the largest probability of ``row``."""
    return tuple(int(a) for a in np.flatnonzero(row >= row.max() - 1e-12))


def _misaims(
    table: np.ndarray, homing: GridWorld
) -> tuple[int, int, int, int, tuple[int, ...]] | None:
    """Find a state where the skill does not turn toward the goal the shorter way.

    Only states from which G lies exactly along one of the eight headings are tested (due
    North, due East, on an exact diagonal, ...), where "toward the goal" cannot be read two
    ways. There the most likely action must be FWD when the agent faces G, CW when G is one
    to three turns clockwise, CCW when one to three turns counter-clockwise, and either turn
    (or a tie of the two) when G is directly behind. A tie with any other action fails.

    Returns:
        ``None`` if every such state passes, else ``(x, y, o, target heading, top actions)``
        of the first that does not.
    """
    gx, gy = homing.goal_cell
    acted = _acted_in(homing)
    for s in range(homing.n_states):
        if not acted[s]:
            continue
        x, y, o = homing.decode(s)
        dx, dy = gx - x, gy - y
        if not (dx == 0 or dy == 0 or abs(dx) == abs(dy)):
            continue
        target = HEADINGS.index((int(np.sign(dx)), int(np.sign(dy))))
        turns = (target - o) % 8
        allowed = {0} if turns == 0 else {1} if turns <= 3 else {2} if turns >= 5 else {1, 2}
        top = _top(table[s])
        if not set(top) <= allowed:
            return x, y, o, target, top
    return None


def _aim_hint(miss: tuple[int, int, int, int, tuple[int, ...]]) -> str:
    x, y, o, target, top = miss
    turns = (target - o) % 8
    where = (
        "straight ahead"
        if turns == 0
        else f"{turns} turn{'s' * (turns > 1)} clockwise"
        if turns <= 4
        else f"{8 - turns} turn{'s' * (8 - turns > 1)} counter-clockwise"
    )
    if len(top) == 3:
        yours = "your skill has no preference there (all three actions equally likely)"
    elif len(top) == 2:
        yours = f"your skill ties {ACTIONS[top[0]]} and {ACTIONS[top[1]]}"
    else:
        yours = f"your skill's most likely action is {ACTIONS[top[0]]}"
    return (
        f"at cell ({x}, {y}) facing {ORIENTATIONS[o]} the goal lies due {ORIENTATIONS[target]}, "
        f"{where}, and {yours}. FWD when you face the goal, otherwise turn toward it the "
        "shorter way (CW when it is on your right, CCW on your left)"
    )


@lru_cache(maxsize=4)
def _base_setup(map_text: str, seed: int) -> gw.Setup:
    """The prepared world of the skill runs (OA, and a GH that these agents do not use)."""
    return gw.prepare(map_text, None, gw.GridConfig(), np.random.default_rng(seed))


def skill_runs(
    fn: Callable[[int], Any],
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0),
    world: GridWorld | None = None,
    seed: int = 0,
) -> dict[str, list[int | None]]:
    """The runs question 5 is graded on: TRA, OA alone and OA + ``fn``, on the same seeds.

    ``fn`` is tabulated over the world's free states (as a
    :class:`~priorlab.skills.base.FunctionSkill`), added to the world's skills under the name
    ``"yours"``, and named in an :class:`~priorlab.experiments.gridworld.AgentSpec` with
    ``weights`` for (learner, OA, yours); the ECM mixes it like any other source. Each agent
    makes :data:`RUNS` runs of at most :data:`BUDGET` learning steps, run ``r`` from the
    ``r``-th child of ``SeedSequence(seed)``, with ``GridConfig()``.

    Args:
        fn: The skill, ``fn(state) -> action or distribution``.
        weights: The ECM weights of the agent with the skill.
        world: The target world (default: the 10x10 world of the experiment).
        seed: Base seed of the runs.

    Returns:
        Agent name (``"TRA"``, ``"OA"``, ``"OA+yours"``) -> convergence step of each run
        (``None`` for a run that did not converge).

    Raises:
        ValueError: If ``fn`` does not give an action or a distribution in some free state.
    """
    world = world or GridWorld(map_name="gridworld-10x10")
    table, problem = _table(fn, world)
    if table is None:
        raise ValueError(f"your skill must give an action (0, 1, 2) or a distribution; {problem}")
    config = gw.GridConfig()
    base = _base_setup(world.map_text, seed)
    setup = replace(base, tables={**base.tables, "yours": np.ascontiguousarray(table)})
    agents = (
        gw.AgentSpec("TRA"),
        gw.AgentSpec("OA", ("OA",), (1.0, 1.0)),
        gw.AgentSpec("OA+yours", ("OA", "yours"), tuple(float(w) for w in weights)),
    )
    steps: dict[str, list[int | None]] = {}
    for agent in agents:
        found = []
        for rng in spawn_generators(seed, RUNS):
            t, ev, _, _ = gw.run_fast(setup, agent, config, rng, BUDGET)
            found.append(gw.convergence_step(t, ev, setup.optimal))
        steps[agent.name] = found
    return steps


def _censored_mean(steps: list[int | None]) -> float:
    """The censored mean (:func:`priorlab.stats.censored_steps`) of runs of :data:`BUDGET` steps.

    Args:
        steps: Each run's convergence step, ``None`` for a run that did not converge (it is
            counted at the :data:`BUDGET` it used: the mean is a floor).

    Returns:
        The mean.
    """
    frame = pd.DataFrame(
        {
            "convergence_step": [np.nan if c is None else float(c) for c in steps],
            "steps_taken": BUDGET,
        }
    )
    return float(censored_steps(frame).mean())


def skill_table(
    fn: Callable[[int], Any],
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0),
    world: GridWorld | None = None,
    seed: int = 0,
) -> pd.DataFrame | None:
    """:func:`skill_runs` as a table: per agent, runs converged, censored mean, median, slowest.

    Args:
        fn: The skill, ``fn(state) -> action or distribution``.
        weights: The ECM weights of the agent with the skill (learner, OA, yours).
        world: The target world (default: the 10x10 world of the experiment).
        seed: Base seed of the runs.

    Returns:
        One row per agent, or ``None`` (with a printed hint) if ``fn`` is not a usable skill.
    """
    try:
        runs = skill_runs(fn, weights, world, seed)
    except Exception as exc:  # the student's code may fail in any way
        say(f"Not run: {exc}")
        return None
    shown = ", ".join(f"{float(w):g}" for w in weights)
    names = {"TRA": "TRA (no skill)", "OA": "OA alone", "OA+yours": f"OA + yours ({shown})"}
    rows = {}
    for name, steps in runs.items():
        done = [c for c in steps if c is not None]
        rows[names[name]] = {
            "converged": f"{len(done)} of {len(steps)}",
            "censored mean": _censored_mean(steps),
            "median (converged)": float(np.median(done)) if done else np.nan,
            "slowest converged": float(max(done)) if done else np.nan,
        }
    return pd.DataFrame.from_dict(rows, orient="index")


@graded(probes={0: skill_probe})
@never_raises("checking your skill failed with {kind}: {error}")
def q5(fn: Any, world: GridWorld | None = None, seed: int = 0) -> bool:
    """Question 5: a "face the goal, then go" skill, and the ECM that mixes it with OA.

    The skill passes when (1) it returns an action or a distribution in every free state;
    (2) in the homing world (no obstacles), wherever G lies exactly along a heading, its most
    likely action is FWD when facing G and otherwise the shorter turn toward G (this refuses a
    skill that always turns the same way, and one blind to the goal); (3) followed alone (its
    most likely action) in the homing world it reaches G within three times the optimal number
    of actions from S and from the other starts of :data:`EXTRA_STARTS`; and (4) the SBA with OA
    and this skill (weights 1, 1, 1) converges in every one of :data:`RUNS` runs, on average
    faster than the tabula rasa agent on the same seeds. The message also reports OA alone on
    the same seeds, for comparison (not required).

    Args:
        fn: The student's function ``fn(state) -> action or distribution``, or ``None``.
        world: The target world (default: the 10x10 world of the experiment).
        seed: Base seed of the runs.

    Returns:
        Whether the skill passes.
    """
    if fn is None or not callable(fn):
        return not_yet("define a function my_skill(state) and hand it to the checker.")
    world = world or GridWorld(map_name="gridworld-10x10")
    table, problem = _table(fn, world)
    homing = world.homing_world()
    homing_table, homing_problem = _table(fn, homing) if table is not None else (None, "")
    if table is None or homing_table is None:
        return not_yet(
            "your skill must give an action (0, 1, 2) or a distribution; "
            f"{problem or homing_problem}"
        )
    miss = _misaims(homing_table, homing)
    if miss is not None:
        return not_yet(f"{_aim_hint(miss)}.")
    missed = _misses_goal(homing_table, homing)
    if missed is not None:
        x, y, o = missed
        return not_yet(
            "followed alone in the open homing world, your skill does not reach G from cell "
            f"({x}, {y}) facing {ORIENTATIONS[o]}. Hint: FWD (0) when the goal lies in the "
            "direction you face, otherwise turn (1 = CW, 2 = CCW) toward it."
        )
    steps = skill_runs(fn, (1.0, 1.0, 1.0), world, seed)
    mine = steps["OA+yours"]
    if any(c is None for c in mine):
        n = sum(c is None for c in mine)
        return not_yet(f"with your skill {n} of {RUNS} runs did not converge in {BUDGET:,} steps.")
    tra, oa, ours = (_censored_mean(steps[name]) for name in ("TRA", "OA", "OA+yours"))
    if ours >= tra:
        return not_yet(
            f"OA + your skill converge in {ours:,.0f} steps on average, TRA in {tra:,.0f}: "
            "no faster."
        )
    one_hot = bool(np.allclose(table[_acted_in(world)].max(axis=1), 1.0))
    kind = (
        "your one-hot skill is as strong a vote as OA's, so it cancels OA"
        if one_hot
        else "your skill's preference pulls against OA's vote"
    )
    versus_oa = (
        f"faster than OA alone ({oa:,.0f} steps on the same seeds)"
        if ours < oa
        else f"but slower than OA alone ({oa:,.0f} steps on the same seeds): with equal "
        f"weights {kind} wherever the two disagree"
    )
    say(
        f"Correct! Your skill aims at G and finds it alone from every test start. Mixed "
        f"with OA (weights 1, 1, 1) every run converges, in {ours:,.0f} learning steps on "
        f"average ({RUNS} runs): {tra / ours:.1f}x faster than the tabula rasa agent (at "
        f"least {tra:,.0f}), {versus_oa}."
    )
    return True
