"""The compiled form of semi-gradient off-policy TD(0) along one trajectory (S&B Eq. 11.2).

:func:`off_policy_td` is the fast twin of :func:`priorlab.learners.linear.run_off_policy_td`,
the readable reference: the same loop over the same arrays, consuming the random generator in
the same order (the start state, then per step the action and the next state, one
``rng.random()`` each; after a terminal state, a new start state), so that the two give the
same weights bit for bit (tested). The update, the TD error, the linear value, the importance
ratio and the inverse-CDF sampling are the library's own functions, compiled, not rewritten.
"""

from __future__ import annotations

import numpy as np

from priorlab.jit import compiled, njit
from priorlab.learners.linear import (
    importance_ratio,
    linear_value,
    semi_gradient_td_update,
    td_error,
)
from priorlab.sampling import index_from_uniform

__all__ = ["off_policy_td"]

_index_from_uniform = compiled(index_from_uniform)
_importance_ratio = compiled(importance_ratio)
_linear_value = compiled(linear_value)
_td_error = compiled(td_error, linear_value=_linear_value)
_semi_gradient_td_update = compiled(semi_gradient_td_update, td_error=_td_error)


@njit(cache=True, nogil=True)
def off_policy_td(
    rng: np.random.Generator,
    P: np.ndarray,
    R: np.ndarray,
    terminal: np.ndarray,
    gamma: float,
    features: np.ndarray,
    target: np.ndarray,
    behaviour: np.ndarray,
    start: np.ndarray,
    w0: np.ndarray,
    alpha: float,
    n_steps: int,
    record_every: int,
    out: np.ndarray,
) -> None:
    """Run ``n_steps`` TD(0) updates along the behaviour's trajectory; record ``w`` into ``out``.

    The arguments are trusted (the callers check them at the door, as the reference does).

    Args:
        rng: The random generator of this run.
        P: Transition probabilities ``p(s, a, s')``, shape ``(S, A, S)``.
        R: Rewards ``r(s, a, s')``, same shape.
        terminal: Whether each state is terminal, shape ``(S,)``.
        gamma: Discount factor.
        features: ``Phi``, shape ``(S, d)``; terminal states have zero features.
        target: Target policy ``pi[s, a]``, shape ``(S, A)``.
        behaviour: Behaviour policy ``b[s, a]``, same shape; covers ``pi``.
        start: Start-state distribution, shape ``(S,)``.
        w0: Initial weights, shape ``(d,)``.
        alpha: Step size.
        n_steps: Number of updates.
        record_every: Keep ``w`` every this many steps (``n_steps`` is a multiple of it).
        out: Filled with ``w`` at steps ``0, record_every, ..., n_steps``: shape
            ``(n_steps // record_every + 1, d)``.
    """
    w = w0.copy()
    out[0] = w
    s = _index_from_uniform(start, rng.random())
    for t in range(n_steps):
        a = _index_from_uniform(behaviour[s], rng.random())
        s_next = _index_from_uniform(P[s, a], rng.random())
        rho_t = _importance_ratio(target[s, a], behaviour[s, a])
        end = terminal[s_next]
        _semi_gradient_td_update(
            w, features[s], R[s, a, s_next], features[s_next], gamma, alpha, rho_t, end, w
        )
        if (t + 1) % record_every == 0:
            out[(t + 1) // record_every] = w
        s = _index_from_uniform(start, rng.random()) if end else s_next
