"""Notebook 02: the reference solutions pass the checkers; wrong answers fail, nothing raises."""

import pytest

from priorlab.exercises import nb02


def test_reference_solutions_pass(capsys, solutions):
    """All three reference answers are accepted."""
    ns = solutions("02")
    assert nb02.check_two_state_threshold(ns["answer_1"])
    assert nb02.check_tvr_threshold(ns["answer_2"])
    assert nb02.check_baird_beta_threshold(ns["answer_3"])
    assert capsys.readouterr().out.count("Correct") == 3


@pytest.mark.parametrize("answer", [None, "half", [0.5, 0.6], float("nan"), 0.99, 0.0])
def test_wrong_two_state_answers_are_refused_without_raising(answer):
    """Wrong numbers and garbage are 'not yet', never an exception."""
    assert nb02.check_two_state_threshold(answer) is False


@pytest.mark.parametrize("answer", [None, 0.5, 1.0, 5 / 6, {}])
def test_wrong_tvr_answers_are_refused(answer):
    """5/6 (the epsilon = 0 threshold) and others are refused."""
    assert nb02.check_tvr_threshold(answer) is False


@pytest.mark.parametrize("answer", [None, 0.0, 0.8394, 1.0, "x"])
def test_wrong_beta_answers_are_refused(answer):
    """The gamma = 0.99 threshold (0.8394) is not the gamma = 0.95 one."""
    assert nb02.check_baird_beta_threshold(answer) is False
