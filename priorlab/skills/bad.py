"""Misleading skills: bad advice for the ablations of Sec. 6 ("the ability to ignore bad advice").

The paper's two skills are "highly related to the target skill" (Sec. 6) and it asks what
happens when they are not. These skills give poor advice on purpose, each in a different way:

* :class:`WallSeeking` -- the mirror image of obstacle avoidance: it drives into the nearest
  obstacle and, facing one, always suggests FWD, the action that strikes it (reward -1);
* :func:`goal_avoiding` -- goal homing with its preferences reversed: the Boltzmann
  distribution of ``-Q`` (it moves *away* from G);
* :func:`misplaced_goal_world` -- the homing world with its goal somewhere else: goal homing
  learned on it by the paper's procedure is good advice for another task (the ablations learn
  it, as the grid-world experiment learns GH).
"""

from __future__ import annotations

import numpy as np

from priorlab.envs.gridworld import GridWorld
from priorlab.skills.base import Skill
from priorlab.skills.gridworld import GoalHoming, ObstacleAvoidance, oa_rule

__all__ = ["WallSeeking", "goal_avoiding", "misplaced_goal_world", "moved_goal_map_text"]


class WallSeeking(Skill):
    """A skill that seeks walls: obstacle avoidance applied to the inverted sensor.

    It reads the same 8-neighbour sensor as :class:`~priorlab.skills.gridworld.ObstacleAvoidance`
    and applies :func:`~priorlab.skills.gridworld.oa_rule` to ``not occupied``: an obstacle
    directly ahead gives FWD with probability 1 (a strike, reward -1, in every such state);
    otherwise it turns toward the *occupied* neighbour nearest to the heading; with no occupied
    neighbour at all it turns CW or CCW with probability 1/2 each (it spins in place).

    Args:
        world: The world whose obstacles the sensor sees.

    Raises:
        ValueError: If ``world`` is not a :class:`~priorlab.envs.gridworld.GridWorld`.
    """

    name = "WALL"

    def __init__(self, world: GridWorld) -> None:
        self._oa = ObstacleAvoidance(world)
        self.world = world
        self.n_actions = 3
        self.n_states = world.n_states

    def probabilities(self, state: int) -> np.ndarray:
        """``p(.|state)`` over (FWD, CW, CCW)."""
        return oa_rule(~self._oa.sensor(state))

    def table(self) -> np.ndarray:
        """The skill tabulated over every state of the world, shape ``(S, 3)``."""
        return np.array([self.probabilities(s) for s in range(self.world.n_states)])


def goal_avoiding(goal_homing: GoalHoming) -> GoalHoming:
    """Goal homing reversed: ``p(a|s) = exp(-Q(s,a)/T) / sum_a' exp(-Q(s,a')/T)``.

    Where GH prefers the action that brings the agent nearer to G, this skill prefers the one
    that keeps it away, with the same (weak, at ``T = 1``) strength.

    Args:
        goal_homing: The GH skill to reverse.

    Returns:
        A :class:`~priorlab.skills.gridworld.GoalHoming` over ``-Q``, named ``"AVOID"``.

    Raises:
        ValueError: If ``goal_homing`` is not a GoalHoming skill.
    """
    if not isinstance(goal_homing, GoalHoming):
        raise ValueError(
            f"goal_homing must be a GoalHoming skill; got {type(goal_homing).__name__}"
        )
    meta = {**goal_homing.metadata, "reversed": True}
    skill = GoalHoming(-np.asarray(goal_homing.q), goal_homing.temperature, meta)
    skill.name = "AVOID"
    return skill


def moved_goal_map_text(map_text: str, goal_cell: tuple[int, int]) -> str:
    """The homing world of ``map_text`` (outer walls only) with G moved to ``goal_cell``.

    Args:
        map_text: A valid map.
        goal_cell: ``(x, y)`` of the new goal: a free cell of the homing world, not S.

    Returns:
        The map text of the homing world with the goal moved.

    Raises:
        ValueError: If ``goal_cell`` is outside the map, on the outer wall, or on S.
    """
    homing = GridWorld(map_text=map_text).homing_world()
    x, y = (int(v) for v in goal_cell)
    if homing.is_blocked(x, y):
        raise ValueError(
            f"goal_cell {goal_cell} is blocked or outside the {homing.width}x{homing.height} "
            "homing world; expected a free cell"
        )
    if (x, y) == homing.start_cell:
        raise ValueError(f"goal_cell {goal_cell} is the start cell S; expected another cell")
    rows = [list(r) for r in homing.render_text().splitlines()]
    gx, gy = homing.goal_cell
    rows[gy][gx] = "."
    rows[y][x] = "G"
    return "\n".join("".join(r) for r in rows) + "\n"


def misplaced_goal_world(world: GridWorld, goal_cell: tuple[int, int]) -> GridWorld:
    """The homing world of ``world`` with G moved to ``goal_cell``: another task's world.

    Goal homing learned on it by the paper's procedure (Sec. 4.2.2, done by
    :func:`priorlab.experiments.gridworld.learn_goal_homing`) is good advice for the wrong goal;
    its states are ``world``'s states.

    Args:
        world: The target world (its size, start and start orientation are used).
        goal_cell: ``(x, y)`` of the wrong goal.

    Returns:
        The homing world with the goal moved.

    Raises:
        ValueError: If ``goal_cell`` is not a valid goal (see :func:`moved_goal_map_text`).
    """
    return GridWorld(
        map_text=moved_goal_map_text(world.map_text, goal_cell),
        start_orientation=world.start_orientation,
        diagonal_past_corners=world.diagonal_past_corners,
    )
