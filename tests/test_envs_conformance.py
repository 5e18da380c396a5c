"""One conformance check over every registered priorlab environment (Gymnasium's check_env)."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import priorlab  # noqa: F401  (registers the environments)
from priorlab.envs import ENV_IDS


@pytest.mark.parametrize("env_id", sorted(ENV_IDS))
def test_registered_and_passes_check_env(env_id):
    """Each id makes an environment through gymnasium.make that passes check_env."""
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def _flatten(obs):
    return np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in np.atleast_1d(obs)])


@pytest.mark.parametrize("env_id", sorted(ENV_IDS))
def test_seeded_rollouts_are_deterministic(env_id):
    """Same seed: same trajectory, rewards, and generator state afterwards."""

    def rollout():
        env = gymnasium.make(env_id)
        obs, _ = env.reset(seed=123)
        env.action_space.seed(7)
        trace = [_flatten(obs)]
        for _ in range(40):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            trace.append(np.append(_flatten(obs), reward))
            if terminated or truncated:
                obs, _ = env.reset()
                trace.append(_flatten(obs))
        state = env.unwrapped.np_random.bit_generator.state
        env.close()
        return trace, state

    (a, state_a), (b, state_b) = rollout(), rollout()
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert state_a == state_b
