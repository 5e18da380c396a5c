"""Tests of the ECM interface and the mixture's door checks and selection rules (Sec. 4.2.1)."""

import gymnasium
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from priorlab.agent import AdaptiveECMAgent, ECMAgent, run_episodes
from priorlab.ecm import AdaptiveMixture, Multiplexor
from priorlab.ecm.base import MAX_STEP, check_source_distributions, check_step, mixture_distribution
from priorlab.ecm.mixture import Mixture, check_weights
from priorlab.jit import compiled
from priorlab.learners import QLearner
from priorlab.skills import UniformSkill

# p_ECM on both forms: the readable function and its compiled twin (priorlab.jit).
_MIXTURE = compiled(mixture_distribution)
MIXTURE = pytest.mark.parametrize(
    "mix", [mixture_distribution, _MIXTURE], ids=["readable", "compiled"]
)


@MIXTURE
def test_p_ecm_by_hand(mix):
    """p_ECM = w^T p / sum w: w = (1, 3) on (1, 0), (0.5, 0.5) gives (0.625, 0.375)."""
    p = np.array([[1.0, 0.0], [0.5, 0.5]])
    np.testing.assert_allclose(mix(np.array([1.0, 3.0]), p), [0.625, 0.375])
    three = np.array([[1 / 3, 1 / 3, 1 / 3], [1.0, 0.0, 0.0], [0.2, 0.3, 0.5]])
    np.testing.assert_allclose(
        mix(np.array([1.0, 1.0, 2.0]), three),
        [(1 / 3 + 1 + 0.4) / 4, (1 / 3 + 0.6) / 4, (1 / 3 + 1.0) / 4],
    )
    out = np.full(2, np.nan)
    assert mix(np.array([0.0, 1.0]), p, out) is None  # one-hot weights: the source itself
    np.testing.assert_array_equal(out, p[1])


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 6).flatmap(lambda n: arrays(float, (n, 4), elements=st.floats(0.0, 1.0))))
def test_p_ecm_forms_agree_bit_for_bit(raw):
    """The compiled twin sums in the same order as the readable form: the same bits."""
    p = (raw + 1e-3) / (raw + 1e-3).sum(axis=1, keepdims=True)
    w = raw[:, 0] + 0.5
    np.testing.assert_array_equal(mixture_distribution(w, p), _MIXTURE(w, p))


def test_mixture_formula_by_hand():
    """w = (1, 3): p_ECM = (1 * (1, 0) + 3 * (0.5, 0.5)) / 4 = (0.625, 0.375)."""
    p = np.array([[1.0, 0.0], [0.5, 0.5]])
    np.testing.assert_allclose(Mixture([1, 3]).distribution(p), [0.625, 0.375])


def test_epsilon_greedy_rule_probability_of_the_greedy_action():
    """The greedy action of p_ECM is chosen w.p. (N - eps (N - 1)) / N (Sec. 4.2.1)."""
    eps, n = 0.3, 3
    mix = Mixture([1.0], rule="epsilon_greedy", epsilon=eps)
    p = np.array([[0.2, 0.5, 0.3]])
    rng = np.random.default_rng(0)
    picks = np.array([mix.select(rng, p) for _ in range(10_000)])
    assert abs((picks == 1).mean() - (n - eps * (n - 1)) / n) < 0.02
    assert abs((picks == 0).mean() - eps / n) < 0.02


def test_sample_rule_frequencies():
    """The sampling rule draws actions with the frequencies of p_ECM."""
    mix = Mixture([1.0, 1.0])
    p = np.array([[1.0, 0.0], [0.0, 1.0]])
    rng = np.random.default_rng(2)
    picks = np.array([mix.select(rng, p) for _ in range(4_000)])
    assert abs(picks.mean() - 0.5) < 0.03


def test_schedule_weights():
    """A weight schedule is a function of the learning step t."""
    mix = Mixture(lambda t: [t, 10 - t], n_sources=2)
    p = np.array([[1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_allclose(mix.distribution(p, t=2), [0.2, 0.8])
    with pytest.raises(ValueError, match=">= 0"):
        mix.weights_at(11)


@pytest.mark.parametrize(
    ("weights", "n", "message"),
    [
        ([1.0, -1.0], None, ">= 0"),
        ([0.0, 0.0], None, "all be zero"),
        ([1.0, 1.0], 3, "expected 3 weights"),
        ([np.nan, 1.0], None, "finite"),
        ([], None, "1-D"),
    ],
)
def test_bad_weights(weights, n, message):
    """Negative, all-zero, non-finite or wrong-length weights raise ValueError."""
    with pytest.raises(ValueError, match=message):
        check_weights(weights, n)
    with pytest.raises(ValueError, match=message):
        Mixture(weights, n_sources=n)


def test_bad_rule_epsilon_and_sources():
    """Unknown rules, epsilon outside [0, 1] and malformed source stacks are refused."""
    with pytest.raises(ValueError, match="rule"):
        Mixture([1.0], rule="greedy")
    with pytest.raises(ValueError, match="epsilon"):
        Mixture([1.0], epsilon=1.5)
    with pytest.raises(ValueError, match="schedule needs"):
        Mixture(lambda t: [1.0])
    with pytest.raises(ValueError, match="shape"):
        Mixture([1.0, 1.0]).distribution(np.ones((3, 2)) / 2)
    with pytest.raises(ValueError, match="sums to"):
        check_source_distributions(np.array([[0.5, 0.6]]), 1)


@pytest.mark.parametrize("t", [0, 1, np.int64(7), np.uint32(3), MAX_STEP - 1])
def test_check_step_accepts_integers_below_the_cap(t):
    """Python and numpy integers in [0, 2**62) are learning steps, returned as int."""
    assert check_step(t) == int(t) and type(check_step(t)) is int


@pytest.mark.parametrize(
    ("t", "message"),
    [
        (-1, ">= 0"),
        (MAX_STEP, "below MAX_STEP"),
        (2**70, "below MAX_STEP"),
        (2.0, "non-negative integer"),
        (np.float64(2.0), "non-negative integer"),
        (True, "non-negative integer"),
        (np.bool_(False), "non-negative integer"),
        (None, "non-negative integer"),
        ("2", "non-negative integer"),
    ],
)
def test_check_step_refuses_everything_else(t, message):
    """A negative, too large, float, bool, None or string step is a ValueError."""
    with pytest.raises(ValueError, match=message):
        check_step(t)


def _ecms():
    """One of each of this package's ECMs for a learner and one uniform skill (two sources)."""
    return {
        "mixture": Mixture([1.0, 1.0]),
        "mixture-epsilon-greedy": Mixture([2.0, 1.0], rule="epsilon_greedy", epsilon=0.2),
        "schedule": Mixture(lambda t: [1.0, 1.0 / (1 + t)], n_sources=2),
        "multiplexor": Multiplexor(periods=(3, 2)),
        "multiplexor-numpy": Multiplexor(periods=np.array([1, 4]), start=np.int64(0)),
    }


@pytest.mark.parametrize("name", list(_ecms()))
def test_every_ecm_runs_inside_the_agent(name):
    """Each ECM picks the actions of an ECMAgent on FrozenLake, reproducibly, step by step."""

    def run(seed):
        env = gymnasium.make("FrozenLake-v1", is_slippery=False, max_episode_steps=30)
        agent = ECMAgent(
            QLearner(16, 4, alpha=0.5, gamma=0.9, replay=True),
            _ecms()[name],
            [UniformSkill(4)],
            epsilon=0.1,
        )
        return run_episodes(env, agent, 8, np.random.default_rng(seed)), agent

    frame, agent = run(3)
    again, _ = run(3)
    assert frame.equals(again)
    assert agent.t == frame["length"].sum() > 0
    assert np.all(np.isfinite(agent.learner.q))
    assert agent.learner.visits.sum() == 2 * agent.t  # every step learned, then replayed


def test_the_adaptive_ecm_runs_inside_its_agent():
    """The adaptive mixture, whose prior weights pass check_weights, runs in its agent."""
    env = gymnasium.make("FrozenLake-v1", is_slippery=False, max_episode_steps=30)
    ecm = AdaptiveMixture([1.0, 1.0], n_states=16)
    agent = AdaptiveECMAgent(QLearner(16, 4), ecm, [UniformSkill(4)], epsilon=0.1)
    frame = run_episodes(env, agent, 5, np.random.default_rng(0))
    assert agent.t == frame["length"].sum() > 0
    with pytest.raises(ValueError, match="sum overflows"):
        AdaptiveMixture([1e308, 1e308], n_states=16)
