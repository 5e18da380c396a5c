"""Tests of priorlab.learners.tabular: Eq. (1), distributions, replay order."""

import numpy as np
import pytest

from priorlab.jit import compiled
from priorlab.learners.tabular import (
    QLearner,
    epsilon_greedy_distribution,
    greedy_distribution,
    q_learning_target,
    q_learning_update,
)

# Each formula on both forms: the readable function and its compiled twin (priorlab.jit).
_TARGET = compiled(q_learning_target)
_UPDATE = compiled(q_learning_update, q_learning_target=_TARGET)
_GREEDY = compiled(greedy_distribution)
_EPSILON_GREEDY = compiled(epsilon_greedy_distribution, greedy_distribution=_GREEDY)
FORMS = {"ids": ["readable", "compiled"]}
TARGET = pytest.mark.parametrize("target", [q_learning_target, _TARGET], **FORMS)
UPDATE = pytest.mark.parametrize("update", [q_learning_update, _UPDATE], **FORMS)
GREEDY = pytest.mark.parametrize("greedy", [greedy_distribution, _GREEDY], **FORMS)
EPSILON_GREEDY = pytest.mark.parametrize(
    "epsilon_greedy", [epsilon_greedy_distribution, _EPSILON_GREEDY], **FORMS
)


@TARGET
def test_eq1_target_by_hand(target):
    """rho + gamma max Q(s~, .) = 1 + 0.9 * 4 = 4.6; on a terminal step the reward alone."""
    assert target(1.0, 4.0, False, 0.9) == pytest.approx(4.6)
    assert target(1.0, 4.0, True, 0.9) == 1.0


@UPDATE
def test_eq1_by_hand(update):
    """Q = (1 - 0.5) * 2 + 0.5 * (1 + 0.9 * max(3, 4)) = 1 + 0.5 * 4.6 = 3.3."""
    q = np.array([[2.0, 0.0], [3.0, 4.0]])
    assert update(q, 0, 0, 1.0, 1, False, 0.5, 0.9) == pytest.approx(3.3)
    assert q[0, 0] == pytest.approx(3.3)
    np.testing.assert_array_equal(q[1], [3.0, 4.0])  # only Q(s, a) moves


@UPDATE
def test_eq1_terminal_has_no_future(update):
    """On a terminal transition the target is the reward alone: 0.5 * 2 + 0.5 * 1 = 1.5."""
    q = np.array([[2.0, 0.0], [3.0, 4.0]])
    update(q, 0, 0, 1.0, 1, True, 0.5, 0.9)
    assert q[0, 0] == pytest.approx(1.5)


@GREEDY
def test_greedy_distribution_by_hand(greedy):
    """Uniform over the tied best actions; with ``out`` written in place, nothing returned."""
    np.testing.assert_array_equal(greedy(np.array([1.0, 3.0, 3.0])), [0.0, 0.5, 0.5])
    out = np.full(3, np.nan)
    assert greedy(np.array([2.0, 1.0, 0.0]), out) is None
    np.testing.assert_array_equal(out, [1.0, 0.0, 0.0])


@EPSILON_GREEDY
def test_epsilon_greedy_distribution_by_hand(epsilon_greedy):
    """(1 - eps) greedy + eps / A: eps = 0.3 on (1, 3, 2) gives (0.1, 0.8, 0.1)."""
    np.testing.assert_allclose(epsilon_greedy(np.array([1.0, 3.0, 2.0]), 0.3), [0.1, 0.8, 0.1])
    np.testing.assert_allclose(epsilon_greedy(np.array([5.0, 5.0]), 0.5), [0.5, 0.5])


@EPSILON_GREEDY
def test_epsilon_greedy_distribution_writes_into_out(epsilon_greedy):
    """With ``out`` the row is written in place and nothing returned: the same numbers."""
    out = np.full(3, np.nan)
    assert epsilon_greedy(np.array([1.0, 3.0, 2.0]), 0.3, out) is None
    np.testing.assert_allclose(out, [0.1, 0.8, 0.1])


def test_both_forms_give_the_same_bits():
    """The readable and the compiled form agree exactly on random rows (the kernels rely on it)."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = rng.integers(-2, 3, (3, 4)) * rng.random()
        q_fast = q.copy()
        args = (int(rng.integers(3)), int(rng.integers(4)), rng.random(), int(rng.integers(3)))
        assert q_learning_update(q, *args, False, 0.7, 0.9) == _UPDATE(
            q_fast, *args, False, 0.7, 0.9
        )
        np.testing.assert_array_equal(q, q_fast)
        eps = rng.random()
        np.testing.assert_array_equal(
            epsilon_greedy_distribution(q[0], eps), _EPSILON_GREEDY(q[0], eps)
        )


def test_replay_goes_in_reverse_and_carries_the_reward_back():
    """A 3-step corridor 0 -> 1 -> 2 -> goal: one reverse replay propagates the reward to s=0.

    alpha = 1, gamma = 0.5. Online: only Q(2, 0) = 1 (others saw zeros ahead of them).
    Reverse replay: Q(2,0) = 1, then Q(1,0) = 0.5 * 1, then Q(0,0) = 0.5 * 0.5.
    A forward replay would give Q(0,0) = 0 -- so the order is tested.
    """
    learner = QLearner(4, 1, alpha=1.0, gamma=0.5, replay=True)
    for s, r, terminal in ((0, 0.0, False), (1, 0.0, False), (2, 1.0, True)):
        learner.update(s, 0, r, s + 1, terminal)
    np.testing.assert_allclose(learner.q[:3, 0], [0.0, 0.0, 1.0])
    learner.end_episode()
    np.testing.assert_allclose(learner.q[:3, 0], [0.25, 0.5, 1.0])


def test_no_replay_without_the_option():
    """Without replay, end_episode changes nothing."""
    learner = QLearner(4, 1, alpha=1.0, gamma=0.5)
    learner.update(2, 0, 1.0, 3, True)
    before = learner.q.copy()
    learner.end_episode()
    np.testing.assert_array_equal(learner.q, before)


def test_alpha_decay_step_sizes():
    """With alpha_decay = 1 the n-th update uses alpha / n: a running average of the rewards."""
    learner = QLearner(2, 1, alpha=1.0, gamma=0.9, alpha_decay=1.0)
    for r in (1.0, 2.0, 6.0):
        learner.update(0, 0, r, 1, True)
    assert learner.q[0, 0] == pytest.approx(3.0)


def test_act_is_seeded():
    """Same seed, same actions."""
    learner = QLearner(1, 3)
    a = [learner.act(np.random.default_rng(7), 0, 0.5) for _ in range(5)]
    b = [learner.act(np.random.default_rng(7), 0, 0.5) for _ in range(5)]
    assert a == b


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"alpha": 0.0}, "alpha"),
        ({"alpha": 1.5}, "alpha"),
        ({"gamma": 0.0}, "gamma"),
        ({"q0": float("nan")}, "q0"),
        ({"alpha_decay": 2.0}, "alpha_decay"),
        ({"n_states": 0}, "n_states"),
    ],
)
def test_bad_learner_arguments(kwargs, message):
    """Bad hyper-parameters raise ValueError naming them."""
    args = {"n_states": 2, "n_actions": 2} | kwargs
    with pytest.raises(ValueError, match=message):
        QLearner(**args)
