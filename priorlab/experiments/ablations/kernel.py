"""Compiled (numba) form of the ablations' learning runs: one loop, an ECM's hooks compiled in.

The readable reference form is :func:`priorlab.experiments.ablations.run_reference`. Both
consume the run's generator in the same order, so for the same seed they agree bit for bit
(``tests/test_experiments_ablations.py``).

:func:`run_ecm` is the grid-world experiment's loop (act, learn by Eq. (1), replay each
episode in reverse, evaluate every ``eval_every`` steps), built from that kernel's pieces
(:func:`~priorlab.experiments.gridworld.kernel.run_buffers`, ``evaluate_point``, ``p0_row``,
``learn_and_replay``). It does not know which ECM it runs: at each episode's first step it calls
``begin_episode(params, table, t)`` and at every step ``choose(gen, s, Q(s, .), p_sources,
params, table, rule, epsilon, p_ecm)``, the two hooks every ECM class carries
(:attr:`priorlab.ecm.base.ECM.kernel_begin`, ``kernel_choose``; its state is
``ECM.kernel_arrays``). :func:`kernel_for` compiles the loop once per ECM class with that
class's hooks compiled in (:func:`priorlab.jit.compiled`), each hook from its own source, and
the library's formulas the hooks call swapped for their compiled twins (:data:`TWINS`). So a new
ECM variant needs no code here: its class, with its two hooks, is enough.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.ecm import adaptive, rivals
from priorlab.experiments.gridworld import kernel as gkernel
from priorlab.experiments.gridworld.kernel import (
    evaluate_point,
    learn_and_replay,
    p0_row,
    run_buffers,
)
from priorlab.jit import compiled

__all__ = ["TWINS", "kernel_for", "run_ecm"]

#: The library's formulas an ECM's hooks may call, by name, compiled from their own source.
TWINS: dict[str, Any] = {
    "index_from_uniform": gkernel.index_from_uniform,
    "categorical": gkernel.categorical,
    "uniform_argmax": gkernel.uniform_argmax,
    "mixture_distribution": gkernel.mixture_distribution,
    "select_action": gkernel.select_action,
    "roll_in_steps": compiled(rivals.roll_in_steps),
    "product_distribution": compiled(rivals.product_distribution),
    "source_losses": compiled(adaptive.source_losses),
    "adaptive_weights": compiled(adaptive.adaptive_weights),
}
TWINS["normalise_by_max"] = compiled(adaptive.normalise_by_max)
TWINS["adapt_weights"] = compiled(
    adaptive.adapt_weights, normalise_by_max=TWINS["normalise_by_max"]
)
TWINS["guide_or_learner"] = compiled(rivals.guide_or_learner, **TWINS)
TWINS["adaptive_observe"] = compiled(adaptive.adaptive_observe, **TWINS)


def run_ecm(
    gen: np.random.Generator,
    next_state: np.ndarray,
    reward: np.ndarray,
    terminal: np.ndarray,
    start: int,
    skills: np.ndarray,
    q_init: np.ndarray,
    alpha: float,
    gamma: float,
    p0_kind: int,
    p0_parameter: float,
    rule: int,
    epsilon: float,
    params: np.ndarray,
    table: np.ndarray,
    budget: int,
    eval_every: int,
    eval_cap: int,
    episode_cap: int,
    dist: np.ndarray,
    v_star: np.ndarray,
    stop_rule: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One learning run with an ECM's hooks (compiled by :func:`kernel_for`; not called as is).

    Args:
        gen: The run's random generator.
        next_state: Model ``next_state[s, a]``.
        reward: Reward ``reward[s, a]`` the learner receives (the model's, plus any shaping).
        terminal: Model ``terminal[s, a]``.
        start: Start state.
        skills: Tabulated skills, shape ``(K, S, A)``.
        q_init: Initial Q-table, shape ``(S, A)`` (copied).
        alpha: Step size of Eq. (1).
        gamma: Discount factor.
        p0_kind: Code of the learner's own distribution (``gridworld.kernel.P0_*``).
        p0_parameter: Epsilon of an epsilon-greedy ``p_0``, or the temperature of a Boltzmann
            one (unused by a greedy one).
        rule: Selection-rule code (``gridworld.kernel.RULE_*``).
        epsilon: Epsilon of the epsilon-greedy rule.
        params: The ECM's settings and running values (``ECM.kernel_arrays``), updated.
        table: The ECM's table (``ECM.kernel_arrays``), updated.
        budget: Learning steps in the run.
        eval_every: Learning steps between evaluations (the first at step 0).
        eval_cap: Step cap of an evaluation run.
        episode_cap: Step cap of a learning episode (0 for none).
        dist: Distance to G of every state.
        v_star: Optimal value of every state (for the certificate).
        stop_rule: ``gridworld.kernel.STOP_*``.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)`` as ``gridworld.kernel.run_agent``; the ECM's
        final state is left in ``params`` and ``table``.
    """
    n_actions = next_state.shape[1]
    n_skills = skills.shape[0]
    q = q_init.copy()
    eval_t, eval_steps, ep_s, ep_a, p_sources, p_ecm = run_buffers(
        budget, eval_every, episode_cap, n_skills + 1, n_actions
    )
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
            begin_episode(params, table, t)  # noqa: F821  (the ECM's hook, see kernel_for)
        p0_row(q[s], p0_kind, p0_parameter, p_sources[0])
        for j in range(n_skills):
            for i in range(n_actions):
                p_sources[j + 1, i] = skills[j, s, i]
        a = choose(gen, s, q[s], p_sources, params, table, rule, epsilon, p_ecm)  # noqa: F821
        ep_len = learn_and_replay(
            q, s, a, next_state, reward, terminal, alpha, gamma, ep_s, ep_a, ep_len, ep_s.size
        )
        s = start if ep_len == 0 else next_state[s, a]
        t += 1
    return eval_t[:k].copy(), eval_steps[:k].copy(), q, t


def kernel_for(ecm_class: type) -> Any:
    """:func:`run_ecm` compiled with ``ecm_class``'s hooks (made once per class and process).

    Args:
        ecm_class: A subclass of :class:`priorlab.ecm.base.ECM` with a ``kernel_choose``.

    Returns:
        The compiled run.

    Raises:
        ValueError: If the class has no compiled form.
    """
    if getattr(ecm_class, "kernel_choose", None) is None:
        raise ValueError(f"{ecm_class.__name__} has no compiled form (no kernel_choose)")
    begin = compiled(ecm_class.kernel_begin, **TWINS)
    choose = compiled(ecm_class.kernel_choose, **TWINS)
    return compiled(run_ecm, begin_episode=begin, choose=choose)
