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
