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


@pytest.mark.parametrize("env_id", sorted(ENV_IDS))
def test_one_action_rule_for_every_environment(env_id):
    """Every env takes a sampled action as int, numpy integer or 0-d array; none takes a bool."""
    env = gymnasium.make(env_id).unwrapped
    env.reset(seed=0)
    sample = env.action_space.sample()
    if isinstance(env.action_space, gymnasium.spaces.Discrete):
        good = [int(sample), np.int64(sample), np.array(sample)]
        bad = [True, np.bool_(False), float(sample), str(sample), None, np.array([sample])]
    else:  # one action per Runner (the tag game)
        good = [sample, [int(a) for a in sample], tuple(np.int64(a) for a in sample)]
        bad = [[True] * len(sample), [float(a) for a in sample], sample.astype(float), None]
    for action in good:
        env.reset(seed=0)
        env.step(action)
    for action in bad:
        env.reset(seed=0)
        with pytest.raises(ValueError, match="action"):
            env.step(action)
    env.close()
