"""Finite Markov decision processes as arrays, and dynamic programming on them (Sec. 2.1-2.2).

The paper specifies an MDP by a finite state set S, a finite action set A, transition
probabilities ``p(s, a, s')`` and rewards ``r(s, a, s')``. Here both are arrays indexed
``[s, a, s']``, so that the paper's ``p(1, 0, 2)`` is ``mdp.P[1, 0, 2]``.

Dynamic programming (DP) needs this model and finds the global optimum (Sec. 2.2); the
learners in :mod:`priorlab.learners` do without it. The Bellman formulas on a model given as
``P[s, a, s']`` live in this package (the grid world, whose model is a deterministic
``next_state[s, a]`` table too large for dense ``P``, has its own optimal values: shortest-path
distances, :func:`priorlab.experiments.gridworld.optimal_values`, and the ablations' shaped
tasks a value iteration on that table, :func:`priorlab.experiments.ablations.shaped_optimal_q`):

* ``Q^pi(s, a) = sum_s' p(s, a, s') (r(s, a, s') + gamma V^pi(s'))`` -- :func:`q_from_v`;
* ``V^pi(s) = sum_a pi(a|s) Q^pi(s, a)`` solved exactly or iteratively -- :func:`evaluate_policy`;
* ``V*(s) = max_a Q*(s, a)`` -- :func:`value_iteration`, :func:`policy_iteration`;
* ``pi*(s) = argmax_a Q*(s, a)`` -- :func:`greedy_policy`.

The package is cut in three: :mod:`.model` (:class:`FiniteMDP`, also built from a Gymnasium
toy-text env), :mod:`.dp` (the Bellman formulas and the DP methods) and :mod:`.examples` (the
three-state MDP of the notebooks).
"""

from priorlab.mdp.dp import (
    DPResult,
    GreedyPolicy,
    evaluate_policy,
    greedy_policy,
    policy_chain,
    policy_iteration,
    policy_matrix,
    q_from_v,
    stationary_distribution,
    value_iteration,
)
from priorlab.mdp.examples import three_state_mdp
from priorlab.mdp.model import FiniteMDP

__all__ = [
    "FiniteMDP",
    "DPResult",
    "GreedyPolicy",
    "evaluate_policy",
    "q_from_v",
    "value_iteration",
    "policy_iteration",
    "greedy_policy",
    "policy_matrix",
    "policy_chain",
    "stationary_distribution",
    "three_state_mdp",
]
