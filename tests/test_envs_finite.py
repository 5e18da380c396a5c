"""Tests of priorlab.envs.finite: the FiniteMDP stepped as a Gymnasium environment."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import priorlab  # noqa: F401  (registers the environments)
from priorlab.envs.finite import FiniteMDPEnv
from priorlab.mdp import three_state_mdp


def test_check_env_through_gymnasium_make():
    """The registered environment passes Gymnasium's checker."""
    env = gymnasium.make("priorlab/FiniteMDP-v0", max_episode_steps=20)
    check_env(env.unwrapped, skip_render_check=True)


def test_transition_frequencies_match_the_model():
    """From road, 'push on' reaches the summit with probability 0.8."""
    env = FiniteMDPEnv(start_state=1)
    env.reset(seed=0)
    hits = 0
    for _ in range(5_000):
        env.reset()
        s_next, r, *_ = env.step(0)
        hits += s_next == 2
        assert r == (0.0 if s_next == 2 else -1.0)
    assert abs(hits / 5_000 - 0.8) < 0.02


def test_seeded_rollouts_are_identical():
    """Same seed, same trajectory."""

    def rollout(seed):
        env = FiniteMDPEnv(max_episode_steps=30)
        s, _ = env.reset(seed=seed)
        out = [s]
        for a in [1, 0, 1, 0, 1] * 6:
            s, *_ = env.step(a)
            out.append(s)
        return out

    assert rollout(3) == rollout(3)


def test_truncation_and_terminal():
    """A continuing MDP truncates; render shows the state."""
    env = FiniteMDPEnv(three_state_mdp(), max_episode_steps=2, render_mode="ansi")
    env.reset(seed=0)
    assert env.step(0)[3] is False
    assert env.step(0)[3] is True
    assert "home" in env.render()


def test_bad_arguments():
    """Out-of-range start states, actions and step limits raise ValueError."""
    with pytest.raises(ValueError, match="start_state"):
        FiniteMDPEnv(start_state=5)
    with pytest.raises(ValueError, match="max_episode_steps"):
        FiniteMDPEnv(max_episode_steps=0)
    env = FiniteMDPEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.int64(7))


VALID_ACTIONS = [1, np.int64(1), np.int32(1), np.uint16(1), np.array(1), np.array(1, np.int8)]
INVALID_ACTIONS = [True, False, np.bool_(True), 1.0, np.float32(1.0), "1", None, np.array([1]),
                   np.array(1.0), np.array(True), -1, 2, np.int64(2), np.array(2)]  # fmt: skip


@pytest.mark.parametrize("action", VALID_ACTIONS)
def test_every_valid_action_type_samples_like_an_int(action):
    """An int, a numpy integer scalar and a 0-d integer array give what int 1 gives, same seed."""
    env = FiniteMDPEnv()
    env.reset(seed=5)
    expected = [env.step(1) for _ in range(5)]
    env.reset(seed=5)
    assert [env.step(action) for _ in range(5)] == expected


@pytest.mark.parametrize("action", INVALID_ACTIONS)
def test_invalid_actions_are_refused_naming_value_and_range(action):
    """Bools, floats, strings, None, shaped arrays and out-of-range values raise ValueError."""
    env = FiniteMDPEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be an integer in 0\.\.1; got") as info:
        env.step(action)
    assert repr(action) in str(info.value)
