"""Tests of the misleading skills: wall seeking, goal avoiding, goal homing for the wrong goal."""

import numpy as np
import pytest

from priorlab.envs.gridworld import CCW, CW, FWD, GridWorld
from priorlab.skills.bad import (
    WallSeeking,
    goal_avoiding,
    misplaced_goal_world,
    moved_goal_map_text,
)
from priorlab.skills.gridworld import GoalHoming

TINY = """
#####
#S..#
#.#.#
#..G#
#####
"""


@pytest.fixture(scope="module")
def world():
    """A 5x5 world with one interior obstacle."""
    return GridWorld(map_text=TINY)


def test_wall_seeking_strikes_whenever_it_faces_a_wall(world):
    """Facing a wall it says FWD with probability 1: the strike (reward -1) in every such state."""
    skill = WallSeeking(world)
    m = world.model
    facing_wall = m.free & (m.reward[:, FWD] < 0)
    open_ahead = m.free & (m.reward[:, FWD] == 0) & ~m.terminal[:, FWD]
    table = skill.table()
    np.testing.assert_array_equal(table[facing_wall, FWD], 1.0)
    assert np.all(table[open_ahead, FWD] == 0.0)


def test_wall_seeking_turns_toward_the_nearest_obstacle(world):
    """At (1, 2) facing S: free ahead, wall ahead-right (SW), free ahead-left: it turns CW."""
    s = world.encode(1, 2, 4)
    p = WallSeeking(world).probabilities(s)
    assert p[CW] == 1.0 and p[CCW] == 0.0
    tie = WallSeeking(world).probabilities(world.encode(1, 1, 2))  # NE wall and SE obstacle
    np.testing.assert_allclose(tie, [0.0, 0.5, 0.5])


def test_goal_avoiding_reverses_the_preference():
    """softmax(-Q): the action GH likes most becomes the least likely."""
    gh = GoalHoming(np.array([[0.5, 0.1, 0.2]]))
    avoid = goal_avoiding(gh)
    p, r = gh.probabilities(0), avoid.probabilities(0)
    assert np.argmax(p) == np.argmin(r) == FWD
    np.testing.assert_allclose(r, np.exp(-gh.q[0]) / np.exp(-gh.q[0]).sum())
    with pytest.raises(ValueError, match="GoalHoming"):
        goal_avoiding("GH")


def test_moved_goal_map_and_its_checks(world):
    """The homing world with G moved; S, walls and outside cells are refused."""
    text = moved_goal_map_text(world.map_text, (1, 3))
    moved = GridWorld(map_text=text)
    assert moved.goal_cell == (1, 3) and moved.start_cell == world.start_cell
    assert not moved.blocked[2, 2]  # interior obstacle cleared (homing world)
    for bad in ((0, 0), (1, 1), (9, 9)):
        with pytest.raises(ValueError, match="goal_cell"):
            moved_goal_map_text(world.map_text, bad)


def test_misplaced_goal_world_moves_only_the_goal(world):
    """The homing world of the target, G at the given cell, S and orientation kept."""
    homing = misplaced_goal_world(world, (1, 3))
    assert homing.goal_cell == (1, 3)
    assert homing.start_cell == world.start_cell
    assert homing.start_orientation == world.start_orientation
    assert homing.map_text == moved_goal_map_text(world.map_text, (1, 3))
