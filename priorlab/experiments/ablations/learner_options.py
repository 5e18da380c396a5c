"""What the rivals change in the learner: its initial Q-table and the reward it receives.

``QINIT`` starts Q from the skills (:func:`q_init_from_skill`); ``SHAPE-POT`` and
``SHAPE-NAIVE`` add a shaping term to every reward (:func:`shaping_reward`), and
:func:`shaped_optimal_q` gives the optimum of the task such a learner then faces. The learner
itself is unchanged: the Q-learning of Eq. (1) with replay (Sec. 4.2.3).
"""

from __future__ import annotations

import numpy as np

from priorlab.experiments import gridworld as gw
from priorlab.experiments.gridworld.kernel import mixture_distribution

from .sweep import Condition

__all__ = ["q_init_from_skill", "shaping_reward", "shaped_optimal_q"]


def _skills_mixture(setup: gw.Setup, condition: Condition) -> np.ndarray:
    """p_ECM of the skills alone (Sec. 4.2.1): ``sum_j w_j p_j / sum_j w_j`` over ``j >= 1``.

    Equal weights if every skill weight is zero (the ``QINIT`` and ``SHAPE-*`` conditions give
    the learner all the say in the ECM, ``w = (1, 0, ..)``). The formula is the library's,
    compiled (:func:`priorlab.experiments.gridworld.kernel.mixture_distribution`): it mixes
    ``S x A`` numbers at once.
    """
    tables = np.stack([setup.tables[name] for name in condition.skills])
    w = np.asarray(condition.weights[1:], dtype=float)
    if not np.any(w > 0):
        w = np.ones_like(w)
    flat = np.ascontiguousarray(tables.reshape(len(tables), -1))
    return mixture_distribution(w, flat).reshape(tables.shape[1:])


def q_init_from_skill(p_skill: np.ndarray, kappa: float) -> np.ndarray:
    """Q-table initialised from a skill: ``Q_0(s, a) = kappa (p(a|s) - max_a' p(a'|s)) <= 0``.

    A learner option in the spirit of transfer by value initialisation (e.g. Taylor & Stone
    2009, Sec. 4 "Q-value reuse"): the skill's favourite action starts at 0, the others lower in
    proportion to how much less the skill likes them, so the greedy learner (ties broken
    uniformly) follows the skill where it knows nothing else. All values are ``<= 0``, like the
    paper's ``q0 = 0``, so the grid-world experiment's stopping certificate stays safe.

    Args:
        p_skill: The skill's table ``p[s, a]``.
        kappa: Scale, ``>= 0``.

    Returns:
        The initial Q-table.
    """
    p = np.asarray(p_skill, dtype=float)
    return kappa * (p - p.max(axis=1, keepdims=True))


def shaping_reward(
    setup: gw.Setup, condition: Condition, gamma: float, p_skill: np.ndarray
) -> np.ndarray:
    """The shaping term ``F[s, a]`` added to every reward the learner receives.

    * ``"potential"`` (Ng, Harada & Russell 1999, "Policy invariance under reward
      transformations", ICML): ``F = gamma Phi(s') - Phi(s)`` with ``Phi(s) = scale max_a
      Q_GH(s, a)`` (goal homing's values) and ``Phi = 0`` after entering G. It provably keeps the
      optimal policy.
    * ``"naive"``: ``F = scale p_skills(a|s)``, a bonus for doing what the skills advise -- the
      reward augmentation Sec. 2.5 criticises (Mataric 1994): the agent may end up maximising
      the bonus instead of its task (on the paper's 25x25 world the shaped task's optimal
      path to G is longer than the shortest one: the detour collects more bonus than it costs
      in the discounted +1 at G; see :func:`shaped_optimal_q`).

    Args:
        setup: The prepared world.
        condition: Its ``shaping`` and ``shaping_scale`` are used.
        gamma: Discount factor.
        p_skill: The skills' mixture ``p[s, a]`` (for ``"naive"``).

    Returns:
        ``F``, shape ``(S, 3)`` (zeros for ``"none"``).
    """
    m = setup.world.model
    if condition.shaping == "none":
        return np.zeros_like(m.reward)
    if condition.shaping == "naive":
        return condition.shaping_scale * np.asarray(p_skill, dtype=float)
    phi = condition.shaping_scale * np.asarray(setup.skills["GH"].q).max(axis=1)
    phi_next = np.where(m.terminal, 0.0, phi[m.next_state])
    return gamma * phi_next - phi[:, None]


def shaped_optimal_q(
    setup: gw.Setup, condition: Condition, config: gw.GridConfig, tol: float = 1e-12
) -> np.ndarray:
    """The optimal Q of the task a condition's learner faces: the reward plus its shaping term.

    Value iteration on the world's deterministic model, ``Q(s, a) = r(s, a) + F(s, a) +
    gamma max_a' Q(s', a')`` (no future after entering G), with ``F`` from
    :func:`shaping_reward`: the fixed point Q-learning (Eq. 1) converges to under that reward.
    With ``shaping="none"`` it is the task's own ``Q*``; a potential keeps the task's optimal
    policy (Ng et al. 1999); a naive bonus need not.

    Args:
        setup: The prepared world (see
            :func:`~priorlab.experiments.ablations.prepare_world`).
        condition: Its shaping (and skills, for the naive bonus) are used.
        config: Shared settings (``gamma``).
        tol: Stop when no value changes by more than this.

    Returns:
        ``Q``, shape ``(S, 3)``.

    Raises:
        ValueError: If the iteration does not settle (``gamma = 1`` with a bonus on a loop has
            no finite optimum).
    """
    m = setup.world.model
    _, reward = _learner_arrays(setup, condition, config)
    live = ~np.asarray(m.terminal, dtype=bool)
    q = np.zeros_like(reward)
    for _ in range(100_000):
        q_new = reward + config.gamma * np.where(live, q.max(axis=1)[m.next_state], 0.0)
        if np.max(np.abs(q_new - q)) <= tol:
            return q_new
        q = q_new
    raise ValueError(
        f"value iteration did not settle with gamma = {config.gamma}: expected gamma < 1"
    )


def _learner_arrays(
    setup: gw.Setup, condition: Condition, config: gw.GridConfig
) -> tuple[np.ndarray, np.ndarray]:
    """The initial Q-table and the reward the learner receives, for a condition."""
    m = setup.world.model
    n = setup.world.n_states
    needs_skill = condition.q_init_scale > 0.0 or condition.shaping != "none"
    p_skill = _skills_mixture(setup, condition) if needs_skill else None
    if condition.q_init_scale > 0.0:
        if config.q0 != 0.0:
            raise ValueError("Q-initialisation from a skill needs config.q0 == 0")
        q_init = q_init_from_skill(p_skill, condition.q_init_scale)
    else:
        q_init = np.full((n, 3), float(config.q0))
    reward = np.asarray(m.reward, dtype=float) + shaping_reward(
        setup, condition, config.gamma, p_skill
    )
    return np.ascontiguousarray(q_init), np.ascontiguousarray(reward)
