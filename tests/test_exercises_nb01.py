"""Notebook 01: the reference solutions pass the checkers; wrong answers fail, nothing raises."""

import pytest

from priorlab.exercises import nb01


def test_reference_solutions_pass(capsys, solutions):
    """Both reference answers are accepted."""
    ns = solutions("01")
    assert nb01.check_policy_values(ns["answer_1"])
    assert nb01.check_gamma_threshold(ns["answer_2"])
    assert "Correct" in capsys.readouterr().out


@pytest.mark.parametrize("answer", [None, "ten", [10.0, 8.8, 10.0], [1, 2], [float("nan")] * 3])
def test_wrong_policy_values_are_refused_without_raising(answer):
    """The gamma = 0.9 values, wrong shapes and garbage are all 'not yet'."""
    assert nb01.check_policy_values(answer) is False


@pytest.mark.parametrize("answer", [None, 0.9, 0.3, 0.483, 0.4848, "x", [0.1, 0.2]])
def test_wrong_thresholds_are_refused_without_raising(answer):
    """Thresholds far off, just below (resting still optimal), or not numbers, are refused."""
    assert nb01.check_gamma_threshold(answer) is False


def test_threshold_is_where_the_policy_switches():
    """Just below the threshold home rests, just above it travels."""
    from priorlab.mdp import three_state_mdp, value_iteration

    g = nb01.gamma_threshold()
    assert value_iteration(three_state_mdp(g - 1e-3)).policy[0] == 0
    assert value_iteration(three_state_mdp(g + 1e-3)).policy[0] == 1
