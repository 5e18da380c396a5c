"""Notebook 04: the reference skill passes the checker; wrong skills fail, nothing raises."""

import pytest

from priorlab.envs.gridworld import GridWorld
from priorlab.exercises import nb04

WORLD = GridWorld(map_name="gridworld-10x10")


def fixed_ne(state: int) -> int:
    """A goal-blind skill: turn CW until facing NE, then FWD (S->G is an exact NE diagonal)."""
    return 0 if WORLD.decode(state)[2] == 1 else 1


def test_reference_solution_passes(capsys, solutions):
    """The "face the goal, then go" skill of the solutions passes."""
    ns = solutions("04")
    assert nb04.check_goal_skill(ns["my_skill"]) is True
    out = capsys.readouterr().out
    assert "Correct" in out and "OA alone" in out  # the message compares with OA alone too


def test_goal_blind_skill_is_refused(capsys):
    """A skill that ignores the goal reaches G from S (a diagonal) but not from the other starts."""
    assert nb04.check_goal_skill(fixed_ne) is False
    out = capsys.readouterr().out
    assert "Not yet" in out and "does not reach G from cell" in out


@pytest.mark.parametrize(
    "answer",
    [
        None,
        "not a function",
        lambda s: 0,  # always FWD: never reaches G alone
        lambda s: 7,  # not an action
        lambda s: 1 / 0,  # raises
        lambda s: [0.5, 0.5, 0.5],  # not a distribution
        lambda s: 1,  # turns forever
    ],
)
def test_wrong_skills_are_refused_without_raising(answer, capsys):
    """Wrong or broken skills are 'not yet', with a message, and never raise."""
    assert nb04.check_goal_skill(answer) is False
    assert "Not" in capsys.readouterr().out
