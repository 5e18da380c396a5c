"""Tests of priorlab.agent: learners, skills and ECMs on Gymnasium's own environments."""

import gymnasium
import numpy as np
import pytest

from priorlab.agent import AdaptiveECMAgent, ECMAgent, run_episodes
from priorlab.ecm import AdaptiveMixture, Mixture, Multiplexor
from priorlab.learners import QLearner
from priorlab.skills import FunctionSkill, GoalHoming, TabularSkill, UniformSkill

UP, RIGHT, DOWN, LEFT = range(4)


def safe_path(obs):
    """CliffWalking skill as a plain function: climb to the top row, walk right, come down."""
    row, col = divmod(int(obs), 12)
    if col == 11:
        return DOWN
    if row > 0:
        return UP
    return RIGHT


def _cliff_returns(weights, seed, episodes=60):
    env = gymnasium.make("CliffWalking-v1", max_episode_steps=200)
    skills = [FunctionSkill(safe_path, 4)] if len(weights) > 1 else []
    agent = ECMAgent(
        QLearner(48, 4, alpha=0.5, gamma=0.95, replay=True), Mixture(weights), skills, epsilon=0.05
    )
    return run_episodes(env, agent, episodes, np.random.default_rng(seed))


def test_a_plain_function_skill_mixed_by_the_ecm_speeds_up_cliffwalking():
    """The safe-path skill, mixed 1:1 with the learner, earns more over the first 5 episodes."""
    guided = [_cliff_returns([1.0, 1.0], seed, 5)["return"].sum() for seed in range(4)]
    alone = [_cliff_returns([1.0], seed, 5)["return"].sum() for seed in range(4)]
    assert np.mean(guided) > 0.5 * np.mean(alone)  # negative returns: guided loses < half


def test_runs_are_reproducible():
    """Same seed, same episodes, on Gymnasium's environment."""
    assert _cliff_returns([1.0, 1.0], 4, 10).equals(_cliff_returns([1.0, 1.0], 4, 10))


@pytest.mark.parametrize("env_id", ["FrozenLake-v1", "Taxi-v4"])
def test_learner_and_ecm_run_on_other_gymnasium_envs(env_id):
    """The same agent runs on FrozenLake and Taxi."""
    env = gymnasium.make(env_id, max_episode_steps=100)
    n_s, n_a = env.observation_space.n, env.action_space.n
    agent = ECMAgent(QLearner(n_s, n_a), Mixture([1.0]), epsilon=0.2)
    frame = run_episodes(env, agent, 5, np.random.default_rng(0))
    assert list(frame.columns) == ["episode", "return", "length", "learning_steps"]
    assert frame["learning_steps"].iloc[-1] == frame["length"].sum()


def test_mismatches_are_value_errors():
    """Wrong source counts, action counts and spaces are refused at the door."""
    learner = QLearner(48, 4)
    with pytest.raises(ValueError, match="sources"):
        ECMAgent(learner, Mixture([1.0, 1.0]))
    with pytest.raises(ValueError, match="actions"):
        ECMAgent(learner, Mixture([1.0, 1.0]), [FunctionSkill(lambda s: 0, 3)])
    env = gymnasium.make("Taxi-v4")
    with pytest.raises(ValueError, match="environment has"):
        run_episodes(env, ECMAgent(learner, Mixture([1.0])), 1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="Discrete"):
        run_episodes(
            gymnasium.make("CartPole-v1"),
            ECMAgent(learner, Mixture([1.0])),
            1,
            np.random.default_rng(0),
        )


def test_adaptive_agent_runs_on_gymnasium_and_down_weights_a_cliff_diver():
    """On CliffWalking, a skill that always steps DOWN (into the cliff) loses its weight."""
    env = gymnasium.make("CliffWalking-v1", max_episode_steps=100)
    ecm = AdaptiveMixture([1.0, 1.0], n_states=48)
    agent = AdaptiveECMAgent(
        QLearner(48, 4, alpha=0.5, gamma=0.95), ecm, [FunctionSkill(lambda obs: DOWN, 4, "down")]
    )
    frame = run_episodes(env, agent, 5, np.random.default_rng(0))
    assert len(frame) == 5
    assert ecm.quality[1] < 0.5 * ecm.quality[0]
    with pytest.raises(ValueError, match="AdaptiveMixture"):
        AdaptiveECMAgent(QLearner(48, 4), object(), [])


def test_every_ecm_works_in_the_agent_the_multiplexor_too():
    """ECMAgent with a Multiplexor acts and learns (its select takes check like the others)."""
    env = gymnasium.make("FrozenLake-v1")
    agent = ECMAgent(QLearner(16, 4), Multiplexor(5), [UniformSkill(4)])
    rows = run_episodes(env, agent, 3, np.random.default_rng(0))
    assert len(rows) == 3 and agent.t == rows["learning_steps"].iloc[-1] > 0


def test_plain_q_learning_needs_no_hand_built_mixture():
    """Without an ECM the agent mixes the learner and its skills with equal weights."""
    alone = ECMAgent(QLearner(16, 4))
    assert alone.ecm.n_sources == 1 and alone.ecm.weights.tolist() == [1.0]
    both = ECMAgent(QLearner(16, 4), skills=[UniformSkill(4)])
    assert both.ecm.weights.tolist() == [1.0, 1.0]
    rows = run_episodes(gymnasium.make("FrozenLake-v1"), alone, 2, np.random.default_rng(1))
    assert len(rows) == 2


def test_a_skill_made_for_another_world_is_refused():
    """A 25x25 goal-homing table on a 10x10 learner is refused by name, before any step."""
    small, large = 10 * 10 * 8, 25 * 25 * 8
    skill = GoalHoming(np.zeros((large, 3)))
    with pytest.raises(
        ValueError, match=r"skill 'GH' is defined over 5000 states but the learner has 800"
    ):
        ECMAgent(QLearner(small, 3), Mixture([1.0, 1.0]), [skill])
    table = TabularSkill(np.full((small + 1, 3), 1 / 3))
    with pytest.raises(ValueError, match="defined over 801 states"):
        ECMAgent(QLearner(small, 3), Mixture([1.0, 1.0]), [table])
    ECMAgent(QLearner(large, 3), Mixture([1.0, 1.0]), [skill])  # the right size is accepted
