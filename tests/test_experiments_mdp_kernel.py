"""Tests of priorlab.experiments.mdp.kernel: the compiled pieces on hand-computed cases."""

import numpy as np
import pytest

from priorlab.experiments.mdp import kernel
from priorlab.learners.tabular import QLearner


@pytest.mark.parametrize(
    ("alpha", "alpha_decay", "visits", "expected"),
    [
        (0.5, 0.0, 7, 0.5),  # the paper's constant step
        (1.0, 0.5, 3, 0.5),  # 1 / 4 ** 0.5
        (0.8, 1.0, 1, 0.4),  # 0.8 / 2
    ],
)
def test_step_size_twin_is_the_learners_step_size(alpha, alpha_decay, visits, expected):
    """``QLearner.step_size`` compiled reads the same fields and gives the same number."""
    learner = QLearner(1, 1, alpha=alpha, alpha_decay=alpha_decay)
    learner.visits[0, 0] = visits
    fields = kernel._StepSizeFields(alpha, alpha_decay, learner.visits)
    assert kernel._step_size(fields, 0, 0) == learner.step_size(0, 0)
    assert kernel._step_size(fields, 0, 0) == pytest.approx(expected)


def _learn_one_state(steps, every, alpha_decay=0.0, episode_steps=100):
    """One state, one action, reward 1, gamma 0.5: ``Q <- (1 - a) Q + a (1 + Q / 2)``."""
    q = np.zeros((1, 1))
    visits = np.zeros((1, 1), dtype=np.int64)
    records = np.full((steps // every + 1, 1, 1), np.nan)
    kernel.learn(
        np.random.default_rng(0),
        np.ones((1, 1, 1)),
        np.ones((1, 1, 1)),
        np.zeros(1, dtype=bool),
        0,
        episode_steps,
        np.array([[0.0], [1.0]]),
        np.array([1.0, 0.0]),
        "sample",
        0.1,
        0.2,
        1.0,
        alpha_decay,
        0.5,
        q,
        visits,
        steps,
        every,
        records,
    )
    return q, visits, records


def test_learn_on_a_one_state_chain_by_hand():
    """alpha = 1: Q = 1, 1.5, 1.75, 1.875; recorded at steps 0, 2, 4."""
    q, visits, records = _learn_one_state(steps=4, every=2)
    assert records.ravel().tolist() == [0.0, 1.5, 1.875]
    assert q[0, 0] == 1.875 and visits[0, 0] == 4


def test_learn_decaying_step_and_a_last_partial_record():
    """alpha_n = 1 / n, an episode of one step: Q = 1, (1 + 1.5) / 2, (2 * 1.25 + 1.625) / 3."""
    q, visits, records = _learn_one_state(steps=3, every=2, alpha_decay=1.0, episode_steps=1)
    assert records.ravel().tolist() == [0.0, 1.25]  # step 3 is no multiple of 2: not recorded
    assert q[0, 0] == pytest.approx(1.375) and visits[0, 0] == 3
