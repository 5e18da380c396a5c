"""The paper's agent (Fig. 6) on any Gymnasium environment with discrete states and actions.

An off-policy Q-learner (Eq. 1) learns while an Exploration Control Module picks the executed
action from the learner's own distribution (source 0) and any prior-knowledge skills (sources
1..N). This loop speaks only the Gymnasium API (``reset``/``step``), so it runs on priorlab's
environments and on Gymnasium's own (FrozenLake, CliffWalking, Taxi) alike. The grid-world
experiment has its own array-based reference loop and compiled fast form for speed.
:class:`AdaptiveECMAgent` is the agent whose ECM adapts its weights from the learner's ``Q``
(:class:`~priorlab.ecm.adaptive.AdaptiveMixture`, the paper's future work of Sec. 6).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import gymnasium
import numpy as np
import pandas as pd

from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.ecm.base import ECM
from priorlab.ecm.mixture import Mixture
from priorlab.learners.tabular import QLearner
from priorlab.sampling import check_rng
from priorlab.skills.base import Skill, check_distribution, check_skill_states

__all__ = ["ECMAgent", "AdaptiveECMAgent", "run_episodes"]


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
        epsilon: Exploration rate of the learner's own epsilon-greedy distribution ``p_0``.
        t: Learning steps taken so far (the ECM's clock).
    """

    learner: QLearner
    ecm: ECM | None = None
    skills: Sequence[Skill] = ()
    epsilon: float = 0.0
    t: int = field(default=0)

    def __post_init__(self) -> None:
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
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must lie in [0, 1]; got {self.epsilon}")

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
            ValueError: If ``rng`` is not a ``np.random.Generator``.
        """
        return self.ecm.select(check_rng(rng), self.sources(observation), self.t, check=False)


class AdaptiveECMAgent(ECMAgent):
    """:class:`ECMAgent` with an adaptive ECM, fed the learner's evidence before each action.

    Before choosing each action it calls ``ecm.observe(observation, Q(observation, .), p)``, so
    the adaptive ECM (Sec. 6's future work) works on any discrete Gymnasium environment through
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

    def act(self, rng: np.random.Generator, observation: int) -> int:
        """Update the ECM's weights from the learner's Q in ``observation``, then choose.

        Args:
            rng: Random generator.
            observation: The current state.

        Returns:
            The action.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator`` (checked before the ECM's
                weights change).
        """
        check_rng(rng)
        p = self.sources(observation)
        self.ecm.observe(observation, self.learner.q[int(observation)], p)
        return self.ecm.select(rng, p, self.t, check=False)


def _discrete_size(space: gymnasium.Space, what: str) -> int:
    if not isinstance(space, gymnasium.spaces.Discrete):
        raise ValueError(f"the environment's {what} space must be Discrete; got {space}")
    return int(space.n)


def run_episodes(
    env: gymnasium.Env,
    agent: ECMAgent,
    episodes: int,
    rng: np.random.Generator,
) -> pd.DataFrame:
    """Let ``agent`` learn for ``episodes`` episodes in ``env``.

    The environment is seeded once, from ``rng``, on its first reset; the agent's choices are
    drawn from ``rng`` too, so one generator makes the whole run reproducible. Episodes must end
    (by termination or truncation: wrap the environment in a time limit if it has none).

    Args:
        env: A Gymnasium environment with ``Discrete`` observation and action spaces.
        agent: The agent; its learner must match the spaces' sizes.
        episodes: Number of episodes (>= 1).
        rng: Random generator.

    Returns:
        One row per episode: ``episode``, ``return``, ``length``, ``learning_steps``
        (cumulative actions taken).

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, the spaces are not discrete
            or do not match the learner, or ``episodes < 1``.
    """
    check_rng(rng)
    n_obs = _discrete_size(env.observation_space, "observation")
    n_act = _discrete_size(env.action_space, "action")
    if (n_obs, n_act) != (agent.learner.n_states, agent.learner.n_actions):
        raise ValueError(
            f"the learner is for {agent.learner.n_states} states x {agent.learner.n_actions} "
            f"actions; the environment has {n_obs} x {n_act}"
        )
    if int(episodes) < 1:
        raise ValueError(f"episodes must be >= 1; got {episodes}")
    rows = []
    obs, _ = env.reset(seed=int(rng.integers(2**31)))
    for episode in range(int(episodes)):
        if episode:
            obs, _ = env.reset()
        total, length, done = 0.0, 0, False
        while not done:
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
