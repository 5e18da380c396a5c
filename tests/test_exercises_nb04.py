"""Notebook 04: the reference skill passes the checker; wrong skills fail, nothing raises."""

import pytest

from priorlab.exercises import nb04


def test_reference_solution_passes(capsys, solutions):
    """The "face the goal, then go" skill of the solutions passes."""
    ns = solutions("04")
    assert nb04.check_goal_skill(ns["my_skill"]) is True
    assert "Correct" in capsys.readouterr().out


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
