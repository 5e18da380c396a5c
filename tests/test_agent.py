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


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"epsilon": None}, "epsilon must be a real number; got None"),
        ({"epsilon": "0.5"}, "epsilon must be a real number; got '0.5'"),
        ({"epsilon": True}, "epsilon must be a real number; got True"),
        ({"epsilon": 1.0000001}, r"epsilon must lie in \[0, 1\]"),
        ({"epsilon": -1e-9}, r"epsilon must lie in \[0, 1\]"),
        ({"ecm": [1.0]}, "ecm must be an ECM .* got list"),
        ({"skills": None}, "skills must be a list or tuple of Skill; got NoneType"),
        ({"skills": [lambda s: 0]}, r"skills\[0\] must be a Skill .*FunctionSkill"),
        ({"t": -1}, "t must be an integer >= 0"),
        ({"t": 1.5}, "t must be an integer >= 0"),
    ],
)
def test_ecm_agent_refuses_bad_arguments_at_the_door(kwargs, match):
    """P8: a bad epsilon, ECM, skill list or clock is a ValueError naming it, at construction."""
    with pytest.raises(ValueError, match=match):
        ECMAgent(QLearner(16, 4), **kwargs)


def test_ecm_agent_refuses_a_learner_that_is_not_a_q_learner():
    """P8: ``ECMAgent(None)`` is refused, not accepted to fail at the first step."""
    with pytest.raises(ValueError, match="learner must be a QLearner; got NoneType"):
        ECMAgent(None)


def test_ecm_agent_accepts_the_edges_of_its_ranges():
    """Near misses: epsilon 0 and 1, numpy's epsilon and clock, a tuple of skills pass."""
    assert ECMAgent(QLearner(16, 4), epsilon=1).epsilon == 1.0
    agent = ECMAgent(QLearner(16, 4), None, (UniformSkill(4),), np.float32(0.0), np.int64(3))
    assert (type(agent.epsilon), type(agent.t), agent.t) == (float, int, 3)


@pytest.mark.parametrize("episodes", [2.5, "2", True, None, float("inf"), float("nan"), 0])
def test_run_episodes_refuses_an_episode_count_that_is_not_a_positive_integer(episodes):
    """P11: a float, a string, a bool, None, inf, nan or 0 episodes is a named ValueError."""
    env = gymnasium.make("FrozenLake-v1")
    with pytest.raises(ValueError, match="episodes must be an integer >= 1"):
        run_episodes(env, ECMAgent(QLearner(16, 4)), episodes, np.random.default_rng(0))


def test_run_episodes_refuses_what_is_not_an_environment_or_an_agent():
    """P11: the environment and the agent are checked before anything is read from them."""
    env = gymnasium.make("FrozenLake-v1")
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="env must be a Gymnasium environment"):
        run_episodes(None, ECMAgent(QLearner(16, 4)), 1, rng)
    with pytest.raises(ValueError, match="agent must be an ECMAgent"):
        run_episodes(env, QLearner(16, 4), 1, rng)


def _turning_agent(env):
    """An agent whose only skill turns left for ever (weight 0 on the learner)."""
    turn = FunctionSkill(lambda s: 1, 3, "turn")
    return ECMAgent(QLearner(env.n_states, 3), Mixture([0.0, 1.0]), [turn])


def test_run_episodes_reports_an_episode_that_never_ends():
    """P12: a GridWorld without a time limit and an agent that only turns: a ValueError."""
    from priorlab.envs import GridWorld

    env = GridWorld()
    with pytest.raises(ValueError, match="episode 0 has not ended after max_steps=50 steps"):
        run_episodes(env, _turning_agent(env), 1, np.random.default_rng(0), max_steps=50)


def test_run_episodes_max_steps_is_a_bound_not_a_truncation():
    """P12 near miss: an episode of exactly ``max_steps`` steps runs; one step fewer refuses."""
    env = gymnasium.make("FrozenLake-v1", is_slippery=False, max_episode_steps=7)
    agent = ECMAgent(QLearner(16, 4), Mixture([0.0, 1.0]), [FunctionSkill(lambda s: 0, 4)])
    frame = run_episodes(env, agent, 1, np.random.default_rng(0), max_steps=7)  # LEFT at 0: stays
    assert frame["length"].tolist() == [7]
    agent = ECMAgent(QLearner(16, 4), Mixture([0.0, 1.0]), [FunctionSkill(lambda s: 0, 4)])
    with pytest.raises(ValueError, match="max_steps=6"):
        run_episodes(env, agent, 1, np.random.default_rng(0), max_steps=6)


@pytest.mark.parametrize("max_steps", [0, 2.5, True, None, "10"])
def test_run_episodes_refuses_a_bad_max_steps(max_steps):
    """P12: ``max_steps`` is an integer >= 1."""
    env = gymnasium.make("FrozenLake-v1")
    with pytest.raises(ValueError, match="max_steps must be an integer >= 1"):
        run_episodes(env, ECMAgent(QLearner(16, 4)), 1, np.random.default_rng(0), max_steps)


def test_an_environment_whose_states_do_not_start_at_zero_is_refused():
    """Discrete(n, start=1) would shift every state of the learner's table by one."""

    class Shifted(gymnasium.Env):
        observation_space = gymnasium.spaces.Discrete(4, start=1)
        action_space = gymnasium.spaces.Discrete(2)

    agent = ECMAgent(QLearner(4, 2))
    with pytest.raises(ValueError, match="observation space must be a Discrete space starting"):
        run_episodes(Shifted(), agent, 1, np.random.default_rng(0))


def test_an_episodic_ecm_starts_over_every_episode():
    """pi-reuse in the agent: psi_h is back to psi at each episode's start (the begin hook)."""
    import gymnasium

    from priorlab.ecm.rivals import PolicyReuse
    from priorlab.learners.tabular import QLearner
    from priorlab.skills.base import UniformSkill

    env = gymnasium.make("FrozenLake-v1", is_slippery=False)
    ecm = PolicyReuse([1.0], psi=1.0, upsilon=0.5)
    starts = []
    original = ecm.begin_episode

    def begin(t):
        original(t)
        starts.append((t, ecm.psi_h, ecm.h))

    ecm.begin_episode = begin
    learner = QLearner(16, 4, replay=True)
    agent = ECMAgent(learner, ecm, [UniformSkill(4)])
    frame = run_episodes(env, agent, 5, np.random.default_rng(0))
    assert [t for t, _, _ in starts] == [0, *frame["learning_steps"][:-1]]
    assert all(psi == 1.0 and h == 0 for _, psi, h in starts)
