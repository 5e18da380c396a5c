"""Notebook 02: the reference solutions pass the checkers; wrong answers fail, nothing raises."""

import pytest

from priorlab.envs.baird import baird_counterexample
from priorlab.exercises import nb02
from priorlab.experiments.divergence import beta_threshold_from_eigenvalues


def test_reference_solutions_pass(capsys, solutions):
    """All three reference answers are accepted; exercise 3's verdict says why."""
    ns = solutions("02")
    assert nb02.check_two_state_threshold(ns["answer_1"])
    assert nb02.check_tvr_threshold(ns["answer_2"])
    assert nb02.check_baird_beta_threshold(ns["answer_3"])
    out = capsys.readouterr().out
    assert out.count("Correct") == 3
    assert "smaller than 0.8394" in out and "Why" in out


def test_exercise_values_are_not_the_notebook_examples():
    """The exercises ask w -> 3w (threshold 1/3) and T&VR with 3w, not S&B's printed 2w cases."""
    assert nb02.EXERCISE_K == 3.0
    assert nb02.check_two_state_threshold(1 / 3)
    assert not nb02.check_two_state_threshold(0.5)  # S&B's w -> 2w threshold
    assert nb02.check_tvr_threshold(10 / 11.1)  # (1 + 9) / (3 (1 + 3 * 0.9))
    assert not nb02.check_tvr_threshold(5 / 5.6)  # S&B's 2w chain at epsilon 0.1


@pytest.mark.parametrize(
    ("check", "truth", "tol"),
    [
        (nb02.check_two_state_threshold, 1 / 3, 1e-3),
        (nb02.check_tvr_threshold, 10 / 11.1, 1e-3),
        (
            nb02.check_baird_beta_threshold,
            beta_threshold_from_eigenvalues(baird_counterexample(0.95)),
            0.005,
        ),
    ],
)
def test_one_sided_tolerance(check, truth, tol, capsys):
    """Accepted from the threshold up to tol above it; just below is 'almost', not right."""
    assert check(truth)
    assert check(truth + 0.5 * tol)
    assert check(truth + 0.99 * tol)
    assert not check(truth + 2 * tol)
    assert not check(truth - 0.2 * tol)
    assert "just below the threshold" in capsys.readouterr().out.splitlines()[-1]
    assert not check(truth - 2 * tol)


def test_exercise_3_refuses_a_beta_where_the_weights_still_grow():
    """0.392 lies below beta* = 0.39655 (the weights grow there); 0.3966 rounds up and passes."""
    assert not nb02.check_baird_beta_threshold(0.392)
    assert not nb02.check_baird_beta_threshold(0.3965)
    assert nb02.check_baird_beta_threshold(0.3966)


@pytest.mark.parametrize("answer", [None, "half", [0.5, 0.6], float("nan"), 0.99, 0.0, 0.333])
def test_wrong_two_state_answers_are_refused_without_raising(answer):
    """Wrong numbers, a value rounded down below 1/3 and garbage are 'not yet', never raise."""
    assert nb02.check_two_state_threshold(answer) is False


@pytest.mark.parametrize("answer", [None, 0.5, 1.0, 5 / 6, 0.9009, {}])
def test_wrong_tvr_answers_are_refused(answer):
    """5/6 (S&B's epsilon = 0 threshold), 0.9009 (rounded down) and others are refused."""
    assert nb02.check_tvr_threshold(answer) is False


@pytest.mark.parametrize("answer", [None, 0.0, 0.8394, 1.0, "x"])
def test_wrong_beta_answers_are_refused(answer):
    """The gamma = 0.99 threshold (0.8394) is not the gamma = 0.95 one."""
    assert nb02.check_baird_beta_threshold(answer) is False
