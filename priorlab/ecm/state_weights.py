"""Weights that vary over the state space: a fixed weighting function ``w_j(s)`` (Sec. 6).

The paper's mixture gives each source one weight everywhere (Sec. 4.2.1) and names, as future
work, a weighting function that "varies over the state space" (Sec. 6). :class:`StateMixture`
is the simplest such ECM: a table ``w_j(s)``, one row of weights per state, fixed before
learning, in the paper's formula ``p_ECM(.|s) = w(s)^T p / sum_j w_j(s)``. Where its table comes
from is the caller's knowledge of the task; :func:`masked_weights` builds the common case, a
skill that counts only in the states where it is meant to act (obstacle avoidance only where
the way ahead is blocked, say). Unlike :class:`~priorlab.ecm.adaptive.AdaptiveMixture` it learns
nothing.

It is an ECM like the others: :meth:`StateMixture.observe` tells it the state before each
:meth:`StateMixture.select`, and its compiled form is :func:`state_mixture_choose`, which the
grid-world loop compiles (:func:`priorlab.experiments.gridworld.kernel.kernel_for`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from priorlab.checks import check_integer, check_real_array
from priorlab.ecm.base import ECM, mixture_distribution
from priorlab.ecm.mixture import check_rule, check_weights, select_action, select_by_rule

__all__ = ["StateMixture", "masked_weights", "state_mixture_choose"]


def state_mixture_choose(
    gen: np.random.Generator,
    s: int,
    q_row: np.ndarray,
    p_sources: np.ndarray,
    params: np.ndarray,
    table: np.ndarray,
    rule: int,
    epsilon: float,
    p_ecm: np.ndarray,
) -> int:
    """The compiled form's step: the paper's mixture with the weights of state ``s``, the rule.

    The arguments are the hooks' own (:attr:`priorlab.ecm.base.ECM.kernel_choose`).

    Returns:
        The action.
    """
    mixture_distribution(table[s], p_sources, p_ecm)
    return select_action(gen, p_ecm, rule, epsilon)


def masked_weights(weights: Sequence[float], masks: Sequence[np.ndarray | None]) -> np.ndarray:
    """A weighting function ``w_j(s) = w_j`` where source ``j``'s mask holds, else 0.

    Args:
        weights: ``w_0..w_N``, as for :class:`~priorlab.ecm.Mixture`.
        masks: One boolean array over the states per source, or ``None`` for "every state"
            (at least one mask must be an array, to give the number of states).

    Returns:
        The table, shape ``(S, N + 1)``.

    Raises:
        ValueError: If the weights are bad, the masks do not match them or each other, or a
            state would have no weight left (no source to follow there).
    """
    w = check_weights(weights)
    if len(masks) != w.size:
        raise ValueError(f"need one mask per source ({w.size}); got {len(masks)}")
    sizes = {np.asarray(m).shape for m in masks if m is not None}
    if len(sizes) != 1 or len(next(iter(sizes))) != 1:
        raise ValueError("the masks must be 1-D arrays over the same states (None: all states)")
    (n,) = next(iter(sizes))
    table = np.empty((n, w.size))
    for j, m in enumerate(masks):
        table[:, j] = w[j] * (np.ones(n, bool) if m is None else np.asarray(m, dtype=bool))
    if np.any(table.sum(axis=1) <= 0.0):
        raise ValueError("every state needs a source with a weight > 0 (check the masks)")
    return table


class StateMixture(ECM):
    """The paper's mixture with a weight per source and state, ``w_j(s)`` (Sec. 6).

    Args:
        table: Shape ``(S, N + 1)``: row ``s`` holds ``w_0(s)..w_N(s)`` (non-negative, a
            positive sum in every state), e.g. from :func:`masked_weights`.
        rule: Selection rule on ``p_ECM``, as :class:`~priorlab.ecm.Mixture`.
        epsilon: Epsilon of the ``"epsilon_greedy"`` rule.

    Raises:
        ValueError: If the table is not a 2-D array of finite non-negative numbers with a
            positive sum in every row, or the rule or epsilon is bad.
    """

    kernel_choose = staticmethod(state_mixture_choose)

    def __init__(self, table: np.ndarray, rule: str = "sample", epsilon: float = 0.1) -> None:
        w = check_real_array("table", table)
        if w.ndim != 2 or w.shape[0] < 1 or w.shape[1] < 1:
            raise ValueError(f"table must have shape (n_states, n_sources); got {w.shape}")
        if not np.all(np.isfinite(w)) or np.any(w < 0.0) or np.any(w.sum(axis=1) <= 0.0):
            raise ValueError("table must be finite, >= 0, with a positive sum in every state")
        self.table = w
        self.n_sources = w.shape[1]
        self.rule = rule
        self.epsilon = check_rule(rule, epsilon)
        self._state = 0

    def observe(self, state: int, q_row: np.ndarray, p_sources: np.ndarray) -> None:
        """Remember the state, whose row of weights the next :meth:`select` uses."""
        self._state = check_integer("state", state, 0, self.table.shape[0])

    def weights_at(self, t: int) -> np.ndarray:
        """``w(s)`` of the state last observed (``t`` is unused)."""
        return self.table[self._state]

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Select the action from ``p_ECM`` of the state last observed, by the rule."""
        return select_by_rule(rng, self.distribution(p_sources, t, check), self.rule, self.epsilon)

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """No settings, and (a copy of) the table."""
        return np.zeros(1), self.table.copy()
