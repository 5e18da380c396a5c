"""Beyond the grid worlds: the ECM on Gymnasium's CliffWalking-v1 with a plain-function skill.

Sec. 6 asks whether the agent can learn to ignore bad advice; :func:`cliff_walking_comparison`
puts the learner alone, the paper's fixed 1:1 mixture and the adaptive mixture side by side on
a task the paper did not use, with a skill that is any Python function of the observation.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import pandas as pd

from priorlab.agent import AdaptiveECMAgent, ECMAgent, run_episodes
from priorlab.checks import check_seed
from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.learners.tabular import QLearner
from priorlab.skills.base import FunctionSkill

from .sweep import CLIFF_AGENTS

__all__ = ["cliff_walking_comparison"]


def cliff_walking_comparison(
    skill_fn: Any,
    episodes: int = 120,
    seeds: int = 6,
    alpha: float = 0.5,
    gamma: float = 0.95,
    epsilon: float = 0.0,
    max_episode_steps: int = 200,
    agents: tuple[str, ...] = CLIFF_AGENTS,
    seed: int = 0,
) -> pd.DataFrame:
    """The ECM on Gymnasium's CliffWalking-v1 with a skill given as a plain function.

    Three agents, each a :class:`~priorlab.learners.tabular.QLearner` with replay: the learner
    alone (``Mixture([1])``), the learner mixed 1:1 with the skill (``Mixture([1, 1])``, the
    paper's fixed weights; both are :class:`~priorlab.agent.ECMAgent`'s default, equal-weight
    ECM), and the same with :class:`~priorlab.ecm.adaptive.AdaptiveMixture`
    (:class:`~priorlab.agent.AdaptiveECMAgent`). Run ``k`` of every agent uses
    ``default_rng(seed + k)``; episodes are truncated at ``max_episode_steps``.

    Args:
        skill_fn: Observation -> action (a deterministic controller), wrapped in
            :class:`~priorlab.skills.base.FunctionSkill`.
        episodes: Episodes per run.
        seeds: Runs per agent.
        alpha: Step size of Eq. (1).
        gamma: Discount factor.
        epsilon: Exploration rate of the learner's own epsilon-greedy ``p_0`` (default 0: with
            ``q0 = 0`` and rewards that are all negative, the greedy learner already explores,
            optimistically).
        max_episode_steps: Truncation of an episode.
        agents: Which of :data:`~priorlab.experiments.ablations.CLIFF_AGENTS` to run (default
            all; an agent's runs do not depend on the others').
        seed: Base seed (an integer >= 0): the runs use ``seed, ..., seed + seeds - 1``.

    Returns:
        Columns ``agent, seed, episode, return, length`` (``seed``: the run's own).

    Raises:
        ValueError: For ``episodes`` or ``seeds`` below 1, a ``seed`` that is not an integer
            >= 0, or an unknown agent.
    """
    seed = check_seed(seed)
    if int(episodes) < 1 or int(seeds) < 1:
        raise ValueError(f"episodes and seeds must be >= 1; got {episodes}, {seeds}")
    unknown = [a for a in agents if a not in CLIFF_AGENTS]
    if unknown or not agents:
        raise ValueError(f"agents must be some of {CLIFF_AGENTS}; got {agents!r}")
    frames = []
    for name in (a for a in CLIFF_AGENTS if a in agents):
        for run_seed in range(seed, seed + int(seeds)):
            env = gymnasium.make("CliffWalking-v1", max_episode_steps=max_episode_steps)
            n_s, n_a = env.observation_space.n, env.action_space.n
            learner = QLearner(n_s, n_a, alpha=alpha, gamma=gamma, replay=True)
            skill = [FunctionSkill(skill_fn, n_a, "skill")]
            if name == "learner alone":  # the default ECM: equal weights, Mixture([1])
                agent = ECMAgent(learner, skills=[], epsilon=epsilon)
            elif name == "fixed 1:1":  # Mixture([1, 1])
                agent = ECMAgent(learner, skills=skill, epsilon=epsilon)
            else:
                ecm = AdaptiveMixture([1.0, 1.0], n_states=n_s)
                agent = AdaptiveECMAgent(learner, ecm, skill, epsilon=epsilon)
            frame = run_episodes(env, agent, int(episodes), np.random.default_rng(run_seed))
            frames.append(frame.assign(agent=name, seed=run_seed))
    out = pd.concat(frames, ignore_index=True)
    return out[["agent", "seed", "episode", "return", "length"]]
