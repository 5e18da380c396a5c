"""The paper's agent (Fig. 6) on any Gymnasium environment with discrete states and actions.

An off-policy Q-learner (Eq. 1) learns while an Exploration Control Module picks the executed
action from the learner's own distribution (source 0) and any prior-knowledge skills (sources
1..N). This loop speaks only the Gymnasium API (``reset``/``step``), so it runs on priorlab's
environments and on Gymnasium's own (FrozenLake, CliffWalking, Taxi) alike. The grid-world
experiment has its own array-based reference loop and compiled fast form for speed.
The agent calls every ECM's hooks the same way: ``begin_episode`` at each episode's start,
``observe`` (the state, ``Q(s, .)``, the sources) before each ``select``, so an episodic ECM
(pi-reuse, roll-in), the adaptive one (Sec. 6) and one whose weights vary over the states all
run in it. :class:`AdaptiveECMAgent` is the agent with an adaptive ECM
(:class:`~priorlab.ecm.adaptive.AdaptiveMixture`), checked as such.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import gymnasium
import numpy as np
import pandas as pd

from priorlab.checks import check_discrete_space, check_integer, check_real
from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.ecm.base import ECM
from priorlab.ecm.mixture import Mixture
from priorlab.learners.tabular import QLearner
from priorlab.sampling import check_rng
from priorlab.skills.base import Skill, check_distribution, check_skill_states

__all__ = ["ECMAgent", "AdaptiveECMAgent", "run_episodes", "MAX_EPISODE_STEPS"]

#: Default bound of :func:`run_episodes` on the steps of one episode: 500 times Gymnasium's
#: own time limits of its toy-text worlds (100 for FrozenLake, 200 for Taxi and the cliff
#: experiment), and a few seconds of this Python loop, so that an environment without a time
#: limit whose agent never reaches the end is reported instead of running forever.
MAX_EPISODE_STEPS = 100_000


@dataclass
class ECMAgent:
    """A tabular Q-learner whose actions an ECM chooses (Fig. 6).

    Attributes:
        learner: The Q-learner (source 0 of the ECM).
        ecm: The Exploration Control Module; its ``n_sources`` must be ``1 + len(skills)``.
            Default (``None``): equal weights on the learner and every skill,
            ``Mixture([1.0] * (1 + len(skills)))``; with no skills that is plain Q-learning.
        skills: Prior-knowledge sources 1..N; each is asked ``probabilities(observation)``, and
            one made for a world (``skill.n_states`` set) must have the learner's state count.
        epsilon: Exploration rate of the learner's own epsilon-greedy distribution ``p_0``, a
            real number in ``[0, 1]``.
        t: Learning steps taken so far (the ECM's clock), an integer >= 0.

    Raises:
        ValueError: Naming the argument: ``learner`` is not a
            :class:`~priorlab.learners.tabular.QLearner`, ``ecm`` not an
            :class:`~priorlab.ecm.base.ECM` (or ``None``), ``skills`` not a list or tuple of
            :class:`~priorlab.skills.base.Skill` (wrap a plain function in
            :class:`~priorlab.skills.base.FunctionSkill`), ``epsilon`` not a real number in
            ``[0, 1]`` (a bool, a string or ``None`` is refused) or ``t`` not an integer >= 0;
            or the ECM's sources, a skill's states or actions do not match the learner.
    """

    learner: QLearner
    ecm: ECM | None = None
    skills: Sequence[Skill] = ()
    epsilon: float = 0.0
    t: int = field(default=0)

    def __post_init__(self) -> None:
        """Check every argument, then make the default ECM if none is given."""
        if not isinstance(self.learner, QLearner):
            raise ValueError(f"learner must be a QLearner; got {type(self.learner).__name__}")
        if self.ecm is not None and not isinstance(self.ecm, ECM):
            raise ValueError(
                f"ecm must be an ECM (a Mixture, a Multiplexor, ...) or None; got "
                f"{type(self.ecm).__name__}"
            )
        if not isinstance(self.skills, list | tuple):
            raise ValueError(
                f"skills must be a list or tuple of Skill; got {type(self.skills).__name__}"
            )
        for i, skill in enumerate(self.skills):
            if not isinstance(skill, Skill):
                raise ValueError(
                    f"skills[{i}] must be a Skill (wrap a plain function in FunctionSkill); "
                    f"got {type(skill).__name__}"
                )
        self.epsilon = check_real("epsilon", self.epsilon, 0.0, 1.0)
        self.t = check_integer("t", self.t, low=0)
        if self.ecm is None:
            self.ecm = Mixture([1.0] * (1 + len(self.skills)))
        if self.ecm.n_sources != 1 + len(self.skills):
            raise ValueError(
                f"the ECM has {self.ecm.n_sources} sources but the agent has 1 learner and "
                f"{len(self.skills)} skills"
            )
        for skill in self.skills:
            check_skill_states(skill, self.learner.n_states, "the learner")
            if skill.n_actions != self.learner.n_actions:
                raise ValueError(
                    f"skill {skill.name!r} has {skill.n_actions} actions, the learner "
                    f"{self.learner.n_actions}"
                )

    def sources(self, observation: int) -> np.ndarray:
        """The stacked distributions ``[p_0^t(.|s), p_1(.|s), ...]``, shape ``(1 + N, A)``."""
        rows = [self.learner.distribution(observation, self.epsilon)]
        for skill in self.skills:
            rows.append(
                check_distribution(
                    skill.probabilities(observation), self.learner.n_actions, skill.name
                )
            )
        return np.stack(rows)

    def act(self, rng: np.random.Generator, observation: int) -> int:
        """Choose the executed action by the ECM at the current learning step.

        Args:
            rng: Random generator.
            observation: The current state.

        Returns:
            The action.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator`` (checked before the ECM's
                state changes).
        """
        check_rng(rng)
        p = self.sources(observation)
        self.ecm.observe(observation, self.learner.q[int(observation)], p)  # most ECMs: nothing
        return self.ecm.select(rng, p, self.t, check=False)


class AdaptiveECMAgent(ECMAgent):
    """:class:`ECMAgent` with an adaptive ECM, fed the learner's evidence before each action.

    Every :class:`ECMAgent` calls ``ecm.observe(observation, Q(observation, .), p)`` before
    choosing each action; this class only checks that the ECM is the adaptive one (Sec. 6's
    future work), which learns from it, on any discrete Gymnasium environment through
    :func:`run_episodes`.

    Attributes:
        ecm: An :class:`~priorlab.ecm.adaptive.AdaptiveMixture`.

    Raises:
        ValueError: If ``ecm`` is not an :class:`~priorlab.ecm.adaptive.AdaptiveMixture` (and
            as ``ECMAgent``).
    """

    def __post_init__(self) -> None:
        """Check the ECM, then as :class:`ECMAgent`."""
        if not isinstance(self.ecm, AdaptiveMixture):
            raise ValueError(f"ecm must be an AdaptiveMixture; got {type(self.ecm).__name__}")
        super().__post_init__()


def run_episodes(
    env: gymnasium.Env,
    agent: ECMAgent,
    episodes: int,
    rng: np.random.Generator,
    max_steps: int = MAX_EPISODE_STEPS,
) -> pd.DataFrame:
    """Let ``agent`` learn for ``episodes`` episodes in ``env``.

    The environment is seeded once, from ``rng``, on its first reset; the agent's choices are
    drawn from ``rng`` too, so one generator makes the whole run reproducible. Episodes must end
    (by termination or truncation: wrap the environment in a time limit if it has none).

    An episode that has not ended after ``max_steps`` steps is an error, not a truncation:
    cutting it here would change what the learner is told (Gymnasium's own time limit marks a
    truncation; this loop would not) and hide that the environment has no time limit. The
    bound is far above any time limit of the paper's or Gymnasium's worlds, so it never
    changes a run that ends by itself.

    Args:
        env: A Gymnasium environment with ``Discrete`` observation and action spaces.
        agent: The agent; its learner must match the spaces' sizes.
        episodes: Number of episodes, an integer >= 1.
        rng: Random generator.
        max_steps: The most steps one episode may take, an integer >= 1 (default
            :data:`MAX_EPISODE_STEPS`).

    Returns:
        One row per episode: ``episode``, ``return``, ``length``, ``learning_steps``
        (cumulative actions taken).

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, ``env`` not a Gymnasium
            environment, ``agent`` not an :class:`ECMAgent`, ``episodes`` or ``max_steps``
            not an integer >= 1 (a bool, a float, a string or ``None`` is refused), the spaces
            are not ``Discrete`` spaces starting at 0 or do not match the learner; or, during
            the run, if an episode has not ended after ``max_steps`` steps.
    """
    check_rng(rng)
    if not isinstance(env, gymnasium.Env):
        raise ValueError(f"env must be a Gymnasium environment; got {type(env).__name__}")
    if not isinstance(agent, ECMAgent):
        raise ValueError(f"agent must be an ECMAgent; got {type(agent).__name__}")
    episodes = check_integer("episodes", episodes, low=1)
    max_steps = check_integer("max_steps", max_steps, low=1)
    n_obs = check_discrete_space(env.observation_space, "the environment's observation space")
    n_act = check_discrete_space(env.action_space, "the environment's action space")
    if (n_obs, n_act) != (agent.learner.n_states, agent.learner.n_actions):
        raise ValueError(
            f"the learner is for {agent.learner.n_states} states x {agent.learner.n_actions} "
            f"actions; the environment has {n_obs} x {n_act}"
        )
    rows = []
    obs, _ = env.reset(seed=int(rng.integers(2**31)))
    for episode in range(episodes):
        if episode:
            obs, _ = env.reset()
        agent.ecm.begin_episode(agent.t)  # the episodic ECMs (pi-reuse, roll-in) start over
        total, length, done = 0.0, 0, False
        while not done:
            if length == max_steps:
                raise ValueError(
                    f"episode {episode} has not ended after max_steps={max_steps} steps: the "
                    "environment may have no time limit (wrap it in "
                    "gymnasium.wrappers.TimeLimit, or give GridWorld max_episode_steps) or "
                    "the agent never reaches the end; raise max_steps if it is meant to be "
                    "this long"
                )
            a = agent.act(rng, int(obs))
            obs_next, r, terminated, truncated, _ = env.step(a)
            agent.learner.update(int(obs), a, float(r), int(obs_next), bool(terminated))
            agent.t += 1
            total += float(r)
            length += 1
            obs = obs_next
            done = terminated or truncated
        agent.learner.end_episode()
        rows.append(
            {"episode": episode, "return": total, "length": length, "learning_steps": agent.t}
        )
    return pd.DataFrame(rows)
