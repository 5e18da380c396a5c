"""The compiled form of the ``mdp`` experiment's Q-learning loop (Sec. 2.2-2.3).

:func:`learn` is the fast twin of
:func:`priorlab.experiments.mdp.experiment.run_q_learning_reference`, which spells the same
loop out with :class:`~priorlab.envs.FiniteMDPEnv`, :class:`~priorlab.learners.QLearner` and
:class:`~priorlab.ecm.Mixture` objects. The two consume the random generator in the same order
(per step one draw for the ECM's action, then one for the environment's next state) and give
the same numbers bit for bit (tested). Each formula is the library's own function compiled by
:func:`priorlab.jit.compiled`, not rewritten: the learner's epsilon-greedy ``p_0``, the ECM's
selection rule (Sec. 4.2.1), the environment's inverse-CDF sampling, the step size of
:meth:`QLearner.step_size <priorlab.learners.tabular.QLearner.step_size>` and Eq. (1).
``p_ECM = w^T p / sum_j w_j`` (Sec. 4.2.1) is :func:`priorlab.ecm.base.mixture_distribution`
and the selection rule :func:`priorlab.ecm.mixture.select_action`, both compiled.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from priorlab import sampling
from priorlab.ecm.base import mixture_distribution
from priorlab.ecm.mixture import select_action
from priorlab.jit import compiled, njit
from priorlab.learners.tabular import (
    QLearner,
    epsilon_greedy_distribution,
    greedy_distribution,
    q_learning_target,
    q_learning_update,
)

__all__ = ["learn"]

_index_from_uniform = compiled(sampling.index_from_uniform)
_categorical = compiled(sampling.categorical, index_from_uniform=_index_from_uniform)
_uniform_argmax = compiled(sampling.uniform_argmax)
_select = compiled(select_action, categorical=_categorical, uniform_argmax=_uniform_argmax)
_p_ecm = compiled(mixture_distribution)
_greedy = compiled(greedy_distribution)
_epsilon_greedy = compiled(epsilon_greedy_distribution, greedy_distribution=_greedy)
_target = compiled(q_learning_target)
_update = compiled(q_learning_update, q_learning_target=_target)

#: The fields of a :class:`~priorlab.learners.QLearner` that its ``step_size`` reads: compiled
#: code reads them from this named tuple as the method reads them from the learner.
_StepSizeFields = namedtuple("_StepSizeFields", ["alpha", "alpha_decay", "visits"])
_step_size = compiled(QLearner.step_size)


@njit(cache=True, nogil=True)
def learn(
    rng: np.random.Generator,
    P: np.ndarray,
    R: np.ndarray,
    terminal: np.ndarray,
    start_state: int,
    episode_steps: int,
    p_sources: np.ndarray,
    weights: np.ndarray,
    rule: int,
    rule_epsilon: float,
    epsilon: float,
    alpha: float,
    alpha_decay: float,
    gamma: float,
    q: np.ndarray,
    visits: np.ndarray,
    steps: int,
    every: int,
    q_records: np.ndarray,
) -> None:
    """Q-learning from ``steps`` sampled transitions, ``Q`` recorded every ``every`` steps.

    Args:
        rng: The run's generator (per step: the ECM's action, then the next state).
        P: Transition probabilities ``P[s, a, s']`` of the MDP.
        R: Rewards ``R[s, a, s']``.
        terminal: Terminal-state mask ``(S,)``.
        start_state: State each episode starts in.
        episode_steps: Steps after which an episode is truncated (and restarted).
        p_sources: The ECM's sources ``(n_sources, A)``; row 0, the learner's ``p_0``, is
            overwritten each step, the other rows are static controllers.
        weights: The ECM's weights on the sources.
        rule: The ECM's selection rule by code (:data:`priorlab.ecm.mixture.RULE_SAMPLE` or
            :data:`~priorlab.ecm.mixture.RULE_EPSILON_GREEDY`).
        rule_epsilon: The epsilon of the ECM's ``"epsilon_greedy"`` rule.
        epsilon: Exploration rate of the learner's epsilon-greedy ``p_0``.
        alpha: Step size of the first update of each pair.
        alpha_decay: The ``n``-th update of a pair uses ``alpha / n ** alpha_decay``.
        gamma: Discount factor.
        q: The Q-table ``(S, A)``, learned in place.
        visits: Updates made of each pair ``(S, A)``, counted in place.
        steps: Learning steps (actions taken).
        every: Steps between two records.
        q_records: Written: ``Q`` at steps ``0, every, 2 every, ...`` up to ``steps``, shape
            ``(steps // every + 1, S, A)``.
    """
    p_ecm = np.empty(q.shape[1])
    fields = _StepSizeFields(alpha, alpha_decay, visits)
    s = start_state
    t_episode = 0
    q_records[0] = q
    k = 1
    for t in range(1, steps + 1):
        _epsilon_greedy(q[s], epsilon, p_sources[0])
        _p_ecm(weights, p_sources, p_ecm)
        a = _select(rng, p_ecm, rule, rule_epsilon)
        s_next = _categorical(rng, P[s, a])
        t_episode += 1
        terminated = terminal[s_next]
        _update(q, s, a, R[s, a, s_next], s_next, terminated, _step_size(fields, s, a), gamma)
        visits[s, a] += 1
        s = s_next
        if terminated or t_episode >= episode_steps:
            s = start_state
            t_episode = 0
        if t % every == 0:
            q_records[k] = q
            k += 1
