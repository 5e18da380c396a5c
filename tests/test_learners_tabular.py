"""Tests of priorlab.learners.tabular: Eq. (1), distributions, replay order."""

import math
from collections import namedtuple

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
#: The fields ``QLearner.step_size`` reads, as the mdp kernel hands them to its compiled twin.
_StepSizeFields = namedtuple("_StepSizeFields", ["alpha", "alpha_decay", "visits"])
_STEP_SIZE = compiled(QLearner.step_size)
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


def test_decayed_step_size_is_the_c_librarys_pow_in_both_forms():
    """``alpha / n ** omega`` is the same bits in the readable and the compiled form, on any CPU.

    The compiled form calls the C library's scalar ``pow``, and so must the readable one
    (``math.pow``, giving a Python ``float``). numpy's ``**`` on the ``np.int64`` count goes
    through the ``np.power`` ufunc instead, which on a CPU with AVX-512 runs numpy's own SIMD
    code (SVML) and rounds the last bit differently: the mdp kernel drifted 3.6e-15 from its
    reference there (issue 27). On a CPU without AVX-512 the bits agree either way, so the type
    of the result is what tells the two paths apart on every machine; the bits are checked too.
    """
    rng = np.random.default_rng(0)
    decays = [0.5, 0.51, 0.6, 0.75, 0.8, 0.999, 1.0, *rng.uniform(0.01, 1.0, 5)]
    counts = [*range(600), 10**6 - 1, 2**40]
    for decay in decays:
        learner = QLearner(1, 1, alpha=0.7, alpha_decay=float(decay))
        fields = _StepSizeFields(learner.alpha, learner.alpha_decay, learner.visits)
        for n in counts:
            learner.visits[0, 0] = n
            readable = learner.step_size(0, 0)
            assert type(readable) is float, "the readable step size must not go through numpy"
            assert readable == 0.7 / math.pow(n + 1, float(decay))
            assert readable == _STEP_SIZE(fields, 0, 0), (decay, n)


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


def test_replay_updates_count_and_use_the_decayed_step():
    """alpha 1, decay 1: the n-th update of Q(s, a) steps 1/n, replayed updates included.

    Three states, one action, gamma 0.5; the episode is (0 -> 1), (0 -> 1), (1 -> end, r = 1).
    Online: Q(0) = 0 (step 1), Q(0) = 0 (step 1/2), Q(1) = 1 (step 1).
    Reverse replay: Q(1) = 1 (step 1/2); Q(0) = (2/3) 0 + (1/3)(0.5 * 1) = 1/6 (step 1/3, the
    third update of Q(0, 0)); Q(0) = (3/4)(1/6) + (1/4)(0.5) = 1/4 (step 1/4). A replay with
    the constant alpha = 1 would leave Q(0) = 1/2.
    """
    learner = QLearner(3, 1, alpha=1.0, gamma=0.5, alpha_decay=1.0, replay=True)
    for s, r, s_next, terminal in ((0, 0.0, 1, False), (0, 0.0, 1, False), (1, 1.0, 2, True)):
        learner.update(s, 0, r, s_next, terminal)
    assert learner.q[0, 0] == 0.0 and learner.q[1, 0] == 1.0
    assert learner.step_size(0, 0) == pytest.approx(1 / 3)
    learner.end_episode()
    assert learner.q[1, 0] == 1.0
    assert learner.q[0, 0] == pytest.approx(0.25)
    np.testing.assert_array_equal(learner.visits[:, 0], [4, 2, 0])
    assert learner.step_size(0, 0) == pytest.approx(1 / 5)


def test_step_sizes_by_hand_online_and_replayed():
    """alpha 0.8, decay 1: online steps 0.8, 0.4, 0.8 / 3; the replay makes updates 4 to 6.

    So after the episode the next update is the seventh, with step 0.8 / 7.
    """
    learner = QLearner(2, 1, alpha=0.8, gamma=0.9, alpha_decay=1.0, replay=True)
    steps = []
    for _ in range(3):
        steps.append(learner.step_size(0, 0))
        learner.update(0, 0, 1.0, 1, True)
    learner.end_episode()
    steps.append(learner.step_size(0, 0))
    assert steps == pytest.approx([0.8, 0.4, 0.8 / 3, 0.8 / 7])
    assert learner.visits[0, 0] == 6


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.7, 1.0])
def test_no_decay_replays_with_exactly_alpha(alpha):
    """alpha_decay 0: every step is alpha itself, so replay computes today's bits exactly."""
    learner = QLearner(3, 2, alpha=alpha, gamma=0.9, replay=True)
    q = learner.q.copy()
    episode = ((0, 1, 0.3, 1, False), (1, 0, -0.7, 2, False), (2, 1, 1.0, 0, True))
    for transition in episode:
        learner.update(*transition)
        q_learning_update(q, *transition, alpha, 0.9)
    assert learner.step_size(0, 1) == alpha and type(learner.step_size(0, 1)) is float
    learner.end_episode()
    for transition in reversed(episode):
        q_learning_update(q, *transition, alpha, 0.9)
    np.testing.assert_array_equal(learner.q, q)


def test_numpy_integers_and_floats_are_accepted():
    """States and actions may be numpy integers, the reward a numpy float, terminal np.bool_."""
    learner = QLearner(np.int64(3), np.int64(2), alpha=np.float64(0.5), gamma=np.float32(0.5))
    learner.update(np.int64(0), np.int32(1), np.float64(2.0), np.int64(2), np.bool_(True))
    assert learner.q[0, 1] == 1.0
    np.testing.assert_array_equal(learner.distribution(np.int64(0), np.float64(0.0)), [0, 1])
    assert learner.act(np.random.default_rng(0), np.uint8(0)) == 1


@pytest.mark.parametrize("epsilon", [0, 0.0, 1, 1.0, np.float64(0.5)])
def test_epsilon_at_the_ends_of_its_interval_passes(epsilon):
    """epsilon exactly 0 and 1 (int or float) are allowed: greedy and uniform."""
    p = QLearner(1, 4).distribution(0, epsilon)
    assert np.all(p >= 0) and p.sum() == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("epsilon", "message"),
    [
        (2.0, r"epsilon must lie in \[0, 1\]"),
        (1 + 1e-12, r"epsilon must lie in \[0, 1\]"),
        (-1e-12, r"epsilon must lie in \[0, 1\]"),
        (float("nan"), "epsilon must be a finite"),
        (None, "epsilon must be a real number"),
        ("0.1", "epsilon must be a real number"),
        (True, "epsilon must be a real number"),
    ],
)
def test_bad_epsilon_is_refused(epsilon, message):
    """An epsilon outside [0, 1] (which gave negative probabilities) or not a number."""
    learner = QLearner(2, 3)
    with pytest.raises(ValueError, match=message):
        learner.distribution(0, epsilon)
    with pytest.raises(ValueError, match=message):
        learner.act(np.random.default_rng(0), 0, epsilon)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((-1, 0, 0.0, 0, False), "s must be an integer >= 0"),
        ((3, 0, 0.0, 0, False), "s must be an integer >= 0 and < 3"),
        ((0, 0, 0.0, -1, False), "s_next must be"),
        ((0, 0, 0.0, 3, False), "s_next must be"),
        ((0, 2, 0.0, 0, False), "a must be an integer >= 0 and < 2"),
        ((0, -1, 0.0, 0, False), "a must be"),
        ((True, 0, 0.0, 0, False), "s must be an integer"),
        ((0.0, 0, 0.0, 0, False), "s must be an integer"),
        ((0, 1.0, 0.0, 0, False), "a must be an integer"),
        ((0, None, 0.0, 0, False), "a must be an integer"),
        ((0, 0, float("nan"), 0, False), "r must be a finite"),
        ((0, 0, float("inf"), 0, False), "r must be a finite"),
        ((0, 0, None, 0, False), "r must be a real number"),
        ((0, 0, "1", 0, False), "r must be a real number"),
        ((0, 0, 0.0, 0, "no"), "terminal must be a bool"),
        ((0, 0, 0.0, 0, 2), "terminal must be a bool"),
    ],
)
def test_bad_transitions_are_refused_and_change_nothing(args, message):
    """A state -1 no longer means the last one; a NaN reward never reaches Q."""
    learner = QLearner(3, 2, replay=True)
    with pytest.raises(ValueError, match=message):
        learner.update(*args)
    np.testing.assert_array_equal(learner.q, np.zeros((3, 2)))
    assert learner.visits.sum() == 0
    learner.end_episode()
    np.testing.assert_array_equal(learner.q, np.zeros((3, 2)))


@pytest.mark.parametrize("s", [-1, 2, 1.0, True, None, "0"])
def test_bad_state_for_the_distribution_is_refused(s):
    """distribution and act check the state like update does."""
    learner = QLearner(2, 2)
    with pytest.raises(ValueError, match="s must be an integer"):
        learner.distribution(s)
    with pytest.raises(ValueError, match="s must be an integer"):
        learner.act(np.random.default_rng(0), s)


@pytest.mark.parametrize("rng", [0, None, np.random.PCG64(0), np.random.RandomState(0)])
def test_act_needs_a_generator(rng):
    """act refuses a seed, None or a bit generator, with check_rng's message."""
    with pytest.raises(ValueError, match="rng must be a np.random.Generator"):
        QLearner(1, 2).act(rng, 0)


@pytest.mark.parametrize("name", ["alpha", "gamma", "q0", "alpha_decay", "n_states", "n_actions"])
@pytest.mark.parametrize("value", [None, "1", True, [1.0]])
def test_non_numbers_are_refused_by_name(name, value):
    """None, a string, a bool or a list for a number: ValueError naming it, not a TypeError."""
    args = {"n_states": 2, "n_actions": 2} | {name: value}
    with pytest.raises(ValueError, match=name):
        QLearner(**args)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_states": 2.0}, "n_states must be an integer"),
        ({"n_actions": 0}, "n_actions must be an integer >= 1"),
        ({"alpha": float("nan")}, "alpha must be a finite"),
        ({"gamma": 1 + 1e-12}, "gamma must lie in"),
        ({"q0": float("inf")}, "q0 must be a finite"),
        ({"alpha_decay": -1e-12}, "alpha_decay must lie in"),
        ({"replay": "yes"}, "replay must be a bool"),
    ],
)
def test_more_bad_learner_arguments(kwargs, message):
    """Near misses of the ranges, non-finite values and non-integer sizes are refused."""
    with pytest.raises(ValueError, match=message):
        QLearner(**({"n_states": 2, "n_actions": 2} | kwargs))


def test_range_ends_pass():
    """alpha and gamma exactly 1, alpha_decay exactly 0 and 1, a negative q0: all allowed."""
    learner = QLearner(1, 1, alpha=1, gamma=1, q0=-2, alpha_decay=1)
    assert (learner.alpha, learner.gamma, learner.q0, learner.alpha_decay) == (1.0, 1.0, -2.0, 1.0)
    assert QLearner(1, 1, alpha=1e-300, alpha_decay=0).alpha == 1e-300


def test_an_update_that_would_make_q_infinite_is_refused_and_undone():
    """P20: finite rewards near the float maximum must not turn Q into inf or NaN."""
    learner = QLearner(2, 2, alpha=1.0, gamma=1.0)
    learner.update(0, 0, 1.7e308, 0, False)  # Q(0, 0) = 1.7e308: still finite
    with (
        pytest.warns(RuntimeWarning),
        pytest.raises(ValueError, match=r"update of Q\(s=0, a=0\) .* not a finite number"),
    ):
        learner.update(0, 0, 1.7e308, 0, False)
    assert learner.q.tolist() == [[1.7e308, 0.0], [0.0, 0.0]]
    assert learner.visits.tolist() == [[1, 0], [0, 0]]
    assert np.all(np.isfinite(learner.q))


def test_the_largest_finite_update_is_accepted():
    """P20 near miss: a target of exactly the float maximum is finite and kept."""
    biggest = np.finfo(float).max
    learner = QLearner(1, 1, alpha=1.0, gamma=1.0)
    learner.update(0, 0, biggest, 0, True)
    assert learner.q[0, 0] == biggest


def test_a_replayed_update_that_would_overflow_is_refused_and_the_episode_forgotten():
    """P20: replay checks each update too, and forgets the episode even when it refuses."""
    learner = QLearner(2, 1, alpha=1.0, gamma=1.0, replay=True)
    learner.update(0, 0, 1e308, 1, False)  # online: 1e308 + Q(1, 0) = 1e308 + 0 ...
    learner.update(1, 0, 1e308, 1, True)
    with (
        pytest.warns(RuntimeWarning),
        pytest.raises(ValueError, match=r"Q\(s=0, a=0\)"),
    ):
        learner.end_episode()  # ... replayed: 1e308 + 1e308 overflows
    assert np.all(np.isfinite(learner.q))
    learner.end_episode()  # nothing left to replay


def test_a_table_too_large_is_refused_at_the_door():
    """QLearner(n_states=10**12) is a ValueError naming the cap, before any allocation."""
    from priorlab.learners.tabular import MAX_TABLE_ENTRIES

    with pytest.raises(ValueError, match="MAX_TABLE_ENTRIES"):
        QLearner(n_states=10**12, n_actions=3)
    with pytest.raises(ValueError, match="MAX_TABLE_ENTRIES"):
        QLearner(n_states=MAX_TABLE_ENTRIES // 3 + 1, n_actions=3)
    assert QLearner(n_states=MAX_TABLE_ENTRIES // 3, n_actions=3).q.size <= MAX_TABLE_ENTRIES


def test_updates_that_overflow_leave_q_finite_and_say_so():
    """alpha = gamma = 1 and r = 1e308 twice: the second update is refused, Q stays finite."""
    learner = QLearner(n_states=2, n_actions=1, alpha=1.0, gamma=1.0)
    learner.update(0, 0, 1e308, 0, False)
    with pytest.raises(ValueError, match="not a finite number"):
        learner.update(0, 0, 1e308, 0, False)
    assert np.isfinite(learner.q).all() and learner.q[0, 0] == 1e308
    assert learner.visits[0, 0] == 1
