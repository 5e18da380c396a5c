"""Compiled (numba) form of the grid-world learning loop of :mod:`priorlab.experiments.gridworld`.

This module is the fast form; the readable reference form is
:func:`priorlab.experiments.gridworld.run_reference`. Both consume the run's
``np.random.Generator`` in exactly the same order (one ``random()`` draw per sample, per
epsilon test, per tie broken), so for the same seed they give bit-for-bit the same results;
``tests/test_experiments_gridworld.py`` checks it.

The formulas are not written here: each is the library's own function, compiled from its source
by :func:`priorlab.jit.compiled` (its module-level twin here has the library function's name):

* Eq. (1): :func:`priorlab.learners.tabular.q_learning_update` and ``q_learning_target``;
* the learner's own ``p_0^t(.|s)``: :func:`~priorlab.learners.tabular.greedy_distribution`,
  :func:`~priorlab.learners.tabular.epsilon_greedy_distribution` and the Boltzmann row of
  Sec. 4.2.2, :func:`priorlab.skills.gridworld.boltzmann_distribution`;
* ``p_ECM = w^T p / sum w`` (Sec. 4.2.1): :func:`priorlab.ecm.base.mixture_distribution`;
* both selection rules of Sec. 4.2.1: :func:`priorlab.ecm.mixture.select_action`;
* the draws: :func:`priorlab.sampling.categorical`, :func:`~priorlab.sampling.uniform_argmax`.

What is written here is the loop around them, in small ``@njit`` pieces:

* :func:`p0_row` -- ``p_0^t(.|s)`` chosen by its code (:data:`P0_GREEDY`, ...);
* :func:`evaluate_greedy` -- the evaluation run from S with random tie-breaking,
  :func:`greedy_is_optimal` -- the early-stopping test, and :func:`evaluate_point` -- both at
  one evaluation point;
* :func:`learn_and_replay` -- Eq. (1) on one step, and the reverse replay at an episode's end;
* :func:`run_buffers` -- the working arrays of a run;
* :func:`run_ecm` -- one run: act, learn, replay each episode in reverse, evaluate; the one
  compiled loop of the tabular learner, whatever the ECM: :func:`kernel_for` compiles it with
  an ECM class's own hooks (the paper's :class:`~priorlab.ecm.Mixture` here, the ablations'
  rules in :mod:`priorlab.experiments.ablations`), its settings one :class:`RunSettings`.

The pieces called once per step are inlined (``inline="always"``) or are plain calls that
return nothing: a compiled function that returns an array costs a reference count on every
call, so the formulas write into preallocated rows (their ``out`` argument) instead.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from priorlab import sampling
from priorlab.ecm import adaptive, base, mixture, rivals
from priorlab.jit import compiled, njit
from priorlab.learners import tabular
from priorlab.skills import gridworld as skills

__all__ = [
    "P0_GREEDY",
    "P0_EPSILON_GREEDY",
    "P0_BOLTZMANN",
    "RULE_SAMPLE",
    "RULE_EPSILON_GREEDY",
    "STOP_NEVER",
    "STOP_OPTIMAL",
    "STOP_CERTIFIED",
    "RunSettings",
    "TWINS",
    "kernel_for",
    "run_ecm",
    "learn_and_replay",
    "evaluate_point",
    "evaluate_greedy",
    "greedy_is_optimal",
]

#: Codes of the learner's own distribution p_0.
P0_GREEDY = 0
P0_EPSILON_GREEDY = 1
P0_BOLTZMANN = 2
#: Codes of the ECM's selection rule (:data:`priorlab.ecm.mixture.RULE_SAMPLE`, ...).
RULE_SAMPLE = mixture.RULE_SAMPLE
RULE_EPSILON_GREEDY = mixture.RULE_EPSILON_GREEDY
#: Codes of the early-stopping rule of a run.
STOP_NEVER = 0
STOP_OPTIMAL = 1
STOP_CERTIFIED = 2

# The library's formulas, compiled from their own source (priorlab.jit.compiled), not rewritten.
index_from_uniform = compiled(sampling.index_from_uniform)
categorical = compiled(sampling.categorical, index_from_uniform=index_from_uniform)
uniform_argmax = compiled(sampling.uniform_argmax)
greedy_distribution = compiled(tabular.greedy_distribution)
epsilon_greedy_distribution = compiled(
    tabular.epsilon_greedy_distribution, greedy_distribution=greedy_distribution
)
boltzmann_distribution = compiled(skills.boltzmann_distribution)
mixture_distribution = compiled(base.mixture_distribution)
select_action = compiled(
    mixture.select_action, categorical=categorical, uniform_argmax=uniform_argmax
)
q_learning_target = compiled(tabular.q_learning_target)
q_learning_update = compiled(tabular.q_learning_update, q_learning_target=q_learning_target)


@njit(cache=True, nogil=True, inline="always")
def p0_row(q_row: np.ndarray, kind: int, p0_parameter: float, out: np.ndarray) -> None:
    """Write the learner's own distribution ``p_0(.|s)`` of code ``kind`` into ``out``.

    Args:
        q_row: ``Q(s, .)``.
        kind: :data:`P0_GREEDY`, :data:`P0_EPSILON_GREEDY` or :data:`P0_BOLTZMANN`.
        p0_parameter: The epsilon of :data:`P0_EPSILON_GREEDY`, or the temperature of
            :data:`P0_BOLTZMANN` (unused by :data:`P0_GREEDY`).
        out: ``p_0(.|s)``, written.
    """
    if kind == P0_BOLTZMANN:
        boltzmann_distribution(q_row, p0_parameter, out)
    elif kind == P0_EPSILON_GREEDY:
        epsilon_greedy_distribution(q_row, p0_parameter, out)
    else:
        greedy_distribution(q_row, out)


@njit(cache=True, nogil=True)
def evaluate_greedy(
    gen: np.random.Generator,
    q: np.ndarray,
    next_state: np.ndarray,
    terminal: np.ndarray,
    start: int,
    cap: int,
) -> int:
    """Steps the greedy policy (ties broken at random) takes from ``start`` to G, or ``cap``."""
    s = start
    for step in range(1, cap + 1):
        a = uniform_argmax(gen, q[s])
        if terminal[s, a]:
            return step
        s = next_state[s, a]
    return cap


@njit(cache=True, nogil=True)
def greedy_is_optimal(
    q: np.ndarray,
    next_state: np.ndarray,
    terminal: np.ndarray,
    dist: np.ndarray,
    start: int,
    v_star: np.ndarray,
    exact: bool,
) -> bool:
    """Whether every greedy path from ``start`` (every way of breaking ties) is a shortest path.

    It is when every greedy action in every state those paths reach lowers the distance to G
    (``dist``, from BFS on the model) by one. With ``exact`` the greedy value must moreover
    equal ``v_star`` (the optimal value) in each of those states: the *certificate* of
    :func:`priorlab.experiments.gridworld.certified`, after which no later update can make the
    greedy policy from ``start`` suboptimal.
    """
    n = q.shape[0]
    seen = np.zeros(n, dtype=np.bool_)
    stack = np.empty(n, dtype=np.int64)
    stack[0] = start
    top = 1
    seen[start] = True
    while top > 0:
        top -= 1
        s = stack[top]
        best = q[s, 0]
        for i in range(1, q.shape[1]):
            if q[s, i] > best:
                best = q[s, i]
        if exact and best != v_star[s]:
            return False
        for a in range(q.shape[1]):
            if q[s, a] != best:
                continue
            if terminal[s, a]:
                if dist[s] != 1:
                    return False
                continue
            s2 = next_state[s, a]
            if dist[s2] != dist[s] - 1:
                return False
            if not seen[s2]:
                seen[s2] = True
                stack[top] = s2
                top += 1
    return True


@njit(cache=True, nogil=True, inline="always")
def learn_and_replay(
    q: np.ndarray,
    s: int,
    a: int,
    next_state: np.ndarray,
    reward: np.ndarray,
    terminal: np.ndarray,
    alpha: float,
    gamma: float,
    ep_s: np.ndarray,
    ep_a: np.ndarray,
    ep_len: int,
    ep_cap: int,
) -> int:
    """Learn from ``(s, a)`` by Eq. (1); at the episode's end replay it in reverse (Sec. 4.2.2).

    The episode is recorded in ``ep_s`` / ``ep_a`` (its first ``ep_len`` entries). It ends on
    entering G or after ``ep_cap`` steps; then every step is replayed, last first, and the
    agent restarts at the start state.

    Returns:
        The new episode length: 0 when the episode has just ended (restart at the start).
    """
    s2 = next_state[s, a]
    q_learning_update(q, s, a, reward[s, a], s2, terminal[s, a], alpha, gamma)
    ep_s[ep_len] = s
    ep_a[ep_len] = a
    ep_len += 1
    if terminal[s, a] or ep_len >= ep_cap:
        for i in range(ep_len - 1, -1, -1):
            si = ep_s[i]
            ai = ep_a[i]
            q_learning_update(
                q, si, ai, reward[si, ai], next_state[si, ai], terminal[si, ai], alpha, gamma
            )
        return 0
    return ep_len


@njit(cache=True, nogil=True, inline="always")
def evaluate_point(
    gen: np.random.Generator,
    q: np.ndarray,
    next_state: np.ndarray,
    terminal: np.ndarray,
    start: int,
    eval_cap: int,
    dist: np.ndarray,
    v_star: np.ndarray,
    stop_rule: int,
) -> tuple[int, bool]:
    """An evaluation point: the greedy policy's steps to G, and whether the run may stop.

    Returns:
        ``(steps, stop)``: :func:`evaluate_greedy`'s steps, and whether ``stop_rule`` says the
        greedy policy from S is optimal (certified with exact values under
        :data:`STOP_CERTIFIED`).
    """
    steps = evaluate_greedy(gen, q, next_state, terminal, start, eval_cap)
    stop = stop_rule != STOP_NEVER and greedy_is_optimal(
        q, next_state, terminal, dist, start, v_star, stop_rule == STOP_CERTIFIED
    )
    return steps, stop


@njit(cache=True, nogil=True, inline="always")
def run_buffers(
    budget: int, eval_every: int, episode_cap: int, n_sources: int, n_actions: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The working arrays of one run of ``budget`` learning steps.

    Args:
        budget: Learning steps in the run.
        eval_every: Learning steps between evaluations (the first is at step 0).
        episode_cap: Step cap of a learning episode (0 for none: the budget).
        n_sources: Sources of the ECM (the learner's ``p_0`` and the skills).
        n_actions: Actions.

    Returns:
        ``(eval_t, eval_steps, ep_s, ep_a, p_sources, p_ecm)``: room for the learning step and
        the greedy policy's steps at every evaluation point, for the states and actions of one
        episode (its length is the episode cap), for the sources' rows ``p_j(.|s)`` and for
        ``p_ECM``.
    """
    n_evals = budget // eval_every + 1
    ep_cap = budget if episode_cap <= 0 else min(episode_cap, budget)
    return (
        np.zeros(n_evals, dtype=np.int64),
        np.zeros(n_evals, dtype=np.int64),
        np.empty(ep_cap, dtype=np.int64),
        np.empty(ep_cap, dtype=np.int64),
        np.empty((n_sources, n_actions)),
        np.empty(n_actions),
    )


class RunSettings(NamedTuple):
    """The settings of one compiled run, passed whole (a numba-friendly named tuple).

    Attributes:
        alpha: Step size of Eq. (1).
        gamma: Discount factor.
        p0_kind: :data:`P0_GREEDY`, :data:`P0_EPSILON_GREEDY` or :data:`P0_BOLTZMANN`.
        p0_parameter: Epsilon of an epsilon-greedy ``p_0``, or the temperature of a Boltzmann
            one (unused by a greedy one).
        rule: :data:`RULE_SAMPLE` or :data:`RULE_EPSILON_GREEDY`.
        rule_epsilon: Epsilon of the epsilon-greedy selection rule.
        budget: Learning steps (actions taken) in the run.
        eval_every: Learning steps between evaluations (the first is at step 0).
        eval_cap: Step cap of an evaluation run.
        episode_cap: Step cap of a learning episode (0 for none).
        stop_rule: :data:`STOP_NEVER` (run the whole budget), :data:`STOP_OPTIMAL` (stop at
            the first evaluation point where every greedy path from S is shortest) or
            :data:`STOP_CERTIFIED` (stop once that holds with exact values).
    """

    alpha: float
    gamma: float
    p0_kind: int
    p0_parameter: float
    rule: int
    rule_epsilon: float
    budget: int
    eval_every: int
    eval_cap: int
    episode_cap: int
    stop_rule: int


#: The library's formulas an ECM's hooks may call, by name, each compiled from its own source.
TWINS: dict[str, Any] = {
    "index_from_uniform": index_from_uniform,
    "categorical": categorical,
    "uniform_argmax": uniform_argmax,
    "mixture_distribution": mixture_distribution,
    "select_action": select_action,
    "roll_in_steps": compiled(rivals.roll_in_steps),
    "product_distribution": compiled(rivals.product_distribution),
    "source_losses": compiled(adaptive.source_losses),
    "adaptive_weights": compiled(adaptive.adaptive_weights),
    "normalise_by_max": compiled(adaptive.normalise_by_max),
}
TWINS["adapt_weights"] = compiled(adaptive.adapt_weights, **TWINS)
TWINS["guide_or_learner"] = compiled(rivals.guide_or_learner, **TWINS)
TWINS["adaptive_observe"] = compiled(adaptive.adaptive_observe, **TWINS)


def run_ecm(
    gen: np.random.Generator,
    next_state: np.ndarray,
    reward: np.ndarray,
    terminal: np.ndarray,
    start: int,
    dist: np.ndarray,
    v_star: np.ndarray,
    skills: np.ndarray,
    q_init: np.ndarray,
    settings: RunSettings,
    params: np.ndarray,
    table: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """One learning run: the fast form of ``run_reference`` (compiled by :func:`kernel_for`).

    The loop does not know which ECM it runs: at each episode's first step it calls the ECM's
    ``begin_episode(params, table, t)`` and at every step its ``choose(gen, s, Q(s, .),
    p_sources, params, table, rule, epsilon, p_ecm)``, the hooks every ECM class carries
    (:attr:`priorlab.ecm.base.ECM.kernel_begin`, ``kernel_choose``, ``kernel_arrays``).

    Args:
        gen: The run's random generator.
        next_state: Model ``next_state[s, a]``.
        reward: Reward ``reward[s, a]`` the learner receives (the model's, or shaped).
        terminal: Model ``terminal[s, a]``.
        start: Start state.
        dist: Distance to G of every state (BFS on the model).
        v_star: Optimal value of every state (for the certificate).
        skills: Tabulated skills, shape ``(K, S, A)`` (``K = 0`` for the tabula rasa agent).
        q_init: Initial Q-table, shape ``(S, A)`` (copied).
        settings: The run's settings (:class:`RunSettings`).
        params: The ECM's settings and running values (``ECM.kernel_arrays``), updated.
        table: The ECM's table (``ECM.kernel_arrays``), updated.

    Returns:
        ``(eval_t, eval_steps, q, steps_taken)``: learning steps at each evaluation, the greedy
        policy's steps to G there, the final Q-table, and the learning steps taken; the ECM's
        final state is left in ``params`` and ``table``.
    """
    n_actions = next_state.shape[1]
    n_skills = skills.shape[0]
    budget, eval_every = settings.budget, settings.eval_every
    rule, epsilon = settings.rule, settings.rule_epsilon
    q = q_init.copy()
    eval_t, eval_steps, ep_s, ep_a, p_sources, p_ecm = run_buffers(
        budget, eval_every, settings.episode_cap, n_skills + 1, n_actions
    )
    s = start
    ep_len = k = t = 0
    while True:
        if t % eval_every == 0:
            eval_t[k] = t
            eval_steps[k], stop = evaluate_point(
                gen, q, next_state, terminal, start, settings.eval_cap, dist, v_star,
                settings.stop_rule,
            )  # fmt: skip
            k += 1
            if stop:
                break
        if t >= budget:
            break
        if ep_len == 0:
            begin_episode(params, table, t)  # noqa: F821  (the ECM's hook, see kernel_for)
        p0_row(q[s], settings.p0_kind, settings.p0_parameter, p_sources[0])
        for j in range(n_skills):
            for i in range(n_actions):
                p_sources[j + 1, i] = skills[j, s, i]
        a = choose(gen, s, q[s], p_sources, params, table, rule, epsilon, p_ecm)  # noqa: F821
        ep_len = learn_and_replay(
            q, s, a, next_state, reward, terminal, settings.alpha, settings.gamma, ep_s, ep_a,
            ep_len, ep_s.size,
        )  # fmt: skip
        s = start if ep_len == 0 else next_state[s, a]
        t += 1
    return eval_t[:k].copy(), eval_steps[:k].copy(), q, t


def kernel_for(ecm_class: type) -> Any:
    """:func:`run_ecm` compiled with ``ecm_class``'s hooks (made once per class and process).

    Each hook is compiled from its own source, the library's formulas it calls swapped for
    their compiled twins (:data:`TWINS`), so a new ECM variant needs no code here.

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
