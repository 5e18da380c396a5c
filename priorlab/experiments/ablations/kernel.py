"""Compiled (numba) form of the new ECM rules and learner options of the ablations.

The readable reference form is :func:`priorlab.experiments.ablations.run_reference`, built from
:class:`~priorlab.ecm.adaptive.AdaptiveMixture`, :class:`~priorlab.ecm.rivals.PolicyReuse`,
:class:`~priorlab.ecm.rivals.RollIn` and :class:`~priorlab.ecm.rivals.ProductMixture`. Both forms
consume the run's generator in the same order, so for the same seed they agree bit for bit
(``tests/test_experiments_ablations.py``).

The loop is the grid-world experiment's (:func:`priorlab.experiments.gridworld.kernel.run_agent`:
act, learn by Eq. (1), replay each episode in reverse, evaluate every ``eval_every`` steps) and is
built from that kernel's pieces (:func:`~priorlab.experiments.gridworld.kernel.run_buffers`,
``evaluate_point``, ``p0_row``, ``learn_and_replay``, and its compiled ``mixture_distribution``,
``select_action`` and ``categorical``). The rules' own formulas are the library's functions,
compiled by :func:`priorlab.jit.compiled`: :func:`priorlab.ecm.adaptive.source_losses`,
:func:`~priorlab.ecm.adaptive.adapt_weights`, :func:`~priorlab.ecm.adaptive.adaptive_weights`,
:func:`~priorlab.ecm.adaptive.normalise_by_max`, :func:`priorlab.ecm.rivals.product_distribution`
and :func:`~priorlab.ecm.rivals.roll_in_steps`. What is new here: the ECM rule is a code
(:data:`METHOD_MIXTURE`, ...), the initial Q-table is an array (Q-initialisation from a skill),
and the reward array may carry a shaping term.
"""

from __future__ import annotations

import numpy as np

from priorlab.ecm import adaptive, rivals
from priorlab.experiments.gridworld.kernel import (
    categorical,
    evaluate_point,
    learn_and_replay,
    mixture_distribution,
    p0_row,
    run_buffers,
    select_action,
)
from priorlab.jit import compiled, njit

__all__ = [
    "METHOD_MIXTURE",
    "METHOD_ADAPTIVE",
    "METHOD_POLICY_REUSE",
    "METHOD_ROLL_IN",
    "METHOD_PRODUCT",
    "run_rule",
]

#: The paper's mixture (fixed weights), Sec. 4.2.1.
METHOD_MIXTURE = 0
#: :class:`priorlab.ecm.adaptive.AdaptiveMixture`.
METHOD_ADAPTIVE = 1
#: :class:`priorlab.ecm.rivals.PolicyReuse`.
METHOD_POLICY_REUSE = 2
#: :class:`priorlab.ecm.rivals.RollIn`.
METHOD_ROLL_IN = 3
#: :class:`priorlab.ecm.rivals.ProductMixture`.
METHOD_PRODUCT = 4

# The rules' own functions, compiled from their source (priorlab.jit.compiled), not rewritten.
normalise_by_max = compiled(adaptive.normalise_by_max)
source_losses = compiled(adaptive.source_losses)
adapt_weights = compiled(adaptive.adapt_weights, normalise_by_max=normalise_by_max)
adaptive_weights = compiled(adaptive.adaptive_weights)
product_distribution = compiled(rivals.product_distribution)
roll_in_steps = compiled(rivals.roll_in_steps)


@njit(cache=True, nogil=True)
def run_rule(
    gen: np.random.Generator,
    next_state: np.ndarray,
    reward: np.ndarray,
    terminal: np.ndarray,
    start: int,
    skills: np.ndarray,
    weights: np.ndarray,
    q_init: np.ndarray,
    alpha: float,
    gamma: float,
    p0_kind: int,
    p0_parameter: float,
    rule: int,
    epsilon: float,
    method: int,
    params: np.ndarray,
    budget: int,
    eval_every: int,
    eval_cap: int,
    episode_cap: int,
    dist: np.ndarray,
    v_star: np.ndarray,
    stop_rule: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """One learning run with an ablation's ECM rule: the fast form of ``ablations.run_reference``.

    Args:
        gen: The run's random generator.
        next_state: Model ``next_state[s, a]``.
        reward: Reward ``reward[s, a]`` the learner receives (the model's, plus any shaping).
        terminal: Model ``terminal[s, a]``.
        start: Start state.
        skills: Tabulated skills, shape ``(K, S, A)``.
        weights: ``w_0..w_K`` (prior weights, skill weights or exponents, by method).
        q_init: Initial Q-table, shape ``(S, A)`` (copied).
        alpha: Step size of Eq. (1).
        gamma: Discount factor.
        p0_kind: Code of the learner's own distribution (``gridworld.kernel.P0_*``).
        p0_parameter: Epsilon of an epsilon-greedy ``p_0``, or the temperature of a Boltzmann
            one (unused by a greedy one).
        rule: Selection-rule code (``gridworld.kernel.RULE_*``).
        epsilon: Epsilon of the epsilon-greedy rule.
        method: :data:`METHOD_MIXTURE`, :data:`METHOD_ADAPTIVE`, :data:`METHOD_POLICY_REUSE`,
            :data:`METHOD_ROLL_IN` or :data:`METHOD_PRODUCT`.
        params: ``[eta, loss_scale, per_state, psi, upsilon, h0, anneal_steps, eta_quality]``
            (each used only by its method).
        budget: Learning steps in the run.
        eval_every: Learning steps between evaluations (the first at step 0).
        eval_cap: Step cap of an evaluation run.
        episode_cap: Step cap of a learning episode (0 for none).
        dist: Distance to G of every state.
        v_star: Optimal value of every state (for the certificate).
        stop_rule: ``gridworld.kernel.STOP_*``.

    Returns:
        ``(eval_t, eval_steps, q, w, quality, steps_taken)``: as ``run_agent``, plus the adaptive
        rule's local weight table and quality factors at the end (ones for the other methods).
    """
    n_states, n_actions = next_state.shape
    n_skills = skills.shape[0]
    q = q_init.copy()
    eval_t, eval_steps, ep_s, ep_a, p_sources, p_ecm = run_buffers(
        budget, eval_every, episode_cap, n_skills + 1, n_actions
    )
    eta = params[0]
    loss_scale = params[1]
    per_state = params[2] > 0.0
    psi = params[3]
    upsilon = params[4]
    h0 = int(params[5])
    anneal = int(params[6])
    eta_quality = params[7]
    rows = n_states if (method == METHOD_ADAPTIVE and per_state) else 1
    w_table = np.ones((rows, n_skills + 1))
    quality = np.ones(n_skills + 1)
    w_row = np.empty(n_skills + 1)
    losses = np.empty((2, n_skills + 1))
    if method == METHOD_ADAPTIVE:
        prior = weights.copy()
        normalise_by_max(prior)
        for r in range(rows):
            for j in range(n_skills + 1):
                w_table[r, j] = prior[j]
    skill_w = weights[1:]
    psi_h = psi
    horizon = 0
    h = 0
    s = start
    ep_len = k = t = 0
    while True:
        if t % eval_every == 0:
            eval_t[k] = t
            eval_steps[k], stop = evaluate_point(
                gen, q, next_state, terminal, start, eval_cap, dist, v_star, stop_rule
            )
            k += 1
            if stop:
                break
        if t >= budget:
            break
        if ep_len == 0:
            h = 0
            psi_h = psi
            horizon = roll_in_steps(h0, anneal, t)
        p0_row(q[s], p0_kind, p0_parameter, p_sources[0])
        for j in range(n_skills):
            for i in range(n_actions):
                p_sources[j + 1, i] = skills[j, s, i]
        if method == METHOD_MIXTURE:
            mixture_distribution(weights, p_sources, p_ecm)
            a = select_action(gen, p_ecm, rule, epsilon)
        elif method == METHOD_ADAPTIVE:
            row = s if per_state else 0
            source_losses(q[s], p_sources, loss_scale, losses)
            adapt_weights(w_table[row], quality, losses[0], losses[1], eta, eta_quality)
            adaptive_weights(w_table[row], quality, w_row)
            mixture_distribution(w_row, p_sources, p_ecm)
            a = select_action(gen, p_ecm, rule, epsilon)
        elif method == METHOD_POLICY_REUSE:
            if gen.random() < psi_h:
                mixture_distribution(skill_w, p_sources[1:], p_ecm)
                a = categorical(gen, p_ecm)
            else:
                a = select_action(gen, p_sources[0], rule, epsilon)
            psi_h = psi_h * upsilon  # psi_h = psi upsilon^h, as PolicyReuse.select
        elif method == METHOD_ROLL_IN:
            if h < horizon:
                mixture_distribution(skill_w, p_sources[1:], p_ecm)
                a = categorical(gen, p_ecm)
            else:
                a = select_action(gen, p_sources[0], rule, epsilon)
        else:
            product_distribution(weights, p_sources, p_ecm)
            a = select_action(gen, p_ecm, rule, epsilon)
        h += 1
        ep_len = learn_and_replay(
            q, s, a, next_state, reward, terminal, alpha, gamma, ep_s, ep_a, ep_len, ep_s.size
        )
        s = start if ep_len == 0 else next_state[s, a]
        t += 1
    return eval_t[:k].copy(), eval_steps[:k].copy(), q, w_table, quality, t
