"""Dynamic programming on a finite MDP (Sec. 2.1-2.2): every Bellman formula of the package.

* ``Q^pi(s, a) = sum_s' p(s, a, s') (r(s, a, s') + gamma V^pi(s'))`` -- :func:`q_from_v`;
* ``V^pi(s) = sum_a pi(a|s) Q^pi(s, a)`` solved exactly or iteratively -- :func:`evaluate_policy`;
* ``V*(s) = max_a Q*(s, a)`` -- :func:`value_iteration`, :func:`policy_iteration`;
* ``pi*(s) = argmax_a Q*(s, a)`` -- :func:`greedy_policy`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from priorlab.checks import check_integer, check_real
from priorlab.mdp.model import FiniteMDP

__all__ = [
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
]

_ATOL = 1e-9


def _check_stopping(tol: object, max_iterations: object) -> tuple[float, int]:
    """``tol`` (finite, > 0) and ``max_iterations`` (an integer >= 1), checked before a sweep.

    A ``tol`` of 0, below 0 or NaN can never be met: every sweep would run, then "did not
    converge" (minutes on Taxi).

    Raises:
        ValueError: Naming the argument that is not a number of its kind or is out of range.
    """
    return (
        check_real("tol", tol, 0.0, low_open=True),
        check_integer("max_iterations", max_iterations, low=1),
    )


@dataclass(frozen=True)
class DPResult:
    """What a DP method returns.

    Attributes:
        v: Optimal state values ``V*``, shape ``(S,)``.
        q: Optimal action values ``Q*``, shape ``(S, A)``.
        policy: An optimal deterministic policy ``pi*``, shape ``(S,)`` of action indices.
        iterations: Sweeps (value iteration) or improvement steps (policy iteration) taken.
    """

    v: np.ndarray
    q: np.ndarray
    policy: np.ndarray
    iterations: int


@dataclass(frozen=True)
class GreedyPolicy:
    """A greedy policy with its ties reported.

    Attributes:
        actions: One greedy action per state (the lowest-numbered among ties), shape ``(S,)``.
        ties: Boolean mask ``ties[s, a]``: ``a`` is within ``tol`` of the best value in ``s``.
    """

    actions: np.ndarray
    ties: np.ndarray

    @property
    def tied_states(self) -> np.ndarray:
        """Indices of states with more than one greedy action."""
        return np.flatnonzero(self.ties.sum(axis=1) > 1)


def policy_matrix(mdp: FiniteMDP, policy: np.ndarray) -> np.ndarray:
    """Return a policy as a matrix ``pi[s, a]`` of action probabilities.

    Args:
        mdp: The MDP the policy acts in.
        policy: Either a deterministic policy (shape ``(S,)``, integer actions) or a stochastic
            one (shape ``(S, A)``, rows summing to 1).

    Returns:
        The ``(S, A)`` matrix of ``pi(a|s)``.

    Raises:
        ValueError: If the policy is not numeric (a bool array is refused: ``True`` is not
            action 1), the shape is wrong, an action is out of range, or a row is not a
            distribution.
    """
    pol = np.asarray(policy)
    if pol.dtype.kind not in "iuf":
        raise ValueError(
            f"policy must hold integer actions or real probabilities; got dtype {pol.dtype}"
        )
    S, A = mdp.n_states, mdp.n_actions
    if pol.shape == (S,):
        if not np.issubdtype(pol.dtype, np.integer):
            if not np.all(np.isfinite(pol)) or np.any(pol != np.round(pol)):
                raise ValueError("a deterministic policy must hold integer actions")
            pol = pol.astype(int)
        if np.any((pol < 0) | (pol >= A)):
            raise ValueError(f"policy actions must lie in 0..{A - 1}; got {pol.tolist()}")
        return np.eye(A)[pol]
    if pol.shape == (S, A):
        pol = pol.astype(float)
        if not np.all(np.isfinite(pol)) or np.any(pol < 0):
            raise ValueError("policy probabilities must be finite and >= 0")
        sums = pol.sum(axis=1)
        if np.any(np.abs(sums - 1.0) > 1e-8):
            s = int(np.argmax(np.abs(sums - 1.0)))
            raise ValueError(f"policy row {s} sums to {sums[s]:.6g}, expected 1")
        return pol
    raise ValueError(f"policy must have shape ({S},) or ({S}, {A}); got {pol.shape}")


def policy_chain(mdp: FiniteMDP, policy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Markov chain a policy induces: ``P_pi[s, s']`` and expected reward ``r_pi[s]``.

    Args:
        mdp: The MDP.
        policy: A deterministic ``(S,)`` or stochastic ``(S, A)`` policy.

    Returns:
        ``P_pi = sum_a pi(a|s) p(s, a, s')`` and ``r_pi = sum_a pi(a|s) sum_s' p r``.

    Raises:
        ValueError: If the policy is malformed (see :func:`priorlab.mdp.policy_matrix`).
    """
    pi = policy_matrix(mdp, policy)
    return np.einsum("sa,sat->st", pi, mdp.P), np.einsum("sa,sa->s", pi, mdp.expected_reward)


def stationary_distribution(P: np.ndarray) -> np.ndarray:
    """The stationary distribution ``d`` of a Markov chain: ``d P = d``, ``sum d = 1``.

    Args:
        P: Transition matrix ``P[s, s']``, rows summing to 1.

    Returns:
        ``d``, shape ``(S,)``.

    Raises:
        ValueError: If ``P`` is not a square stochastic matrix or its stationary distribution
            is not unique (more than one closed class).
    """
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[0] != P.shape[1] or P.shape[0] == 0:
        raise ValueError(f"P must be a square matrix (S, S); got shape {P.shape}")
    if np.any(P < 0) or np.any(np.abs(P.sum(axis=1) - 1.0) > 1e-8):
        raise ValueError("P must be a stochastic matrix: entries >= 0, rows summing to 1")
    n = P.shape[0]
    system = np.vstack([P.T - np.eye(n), np.ones((1, n))])
    if np.linalg.matrix_rank(system, tol=1e-10) < n:
        raise ValueError("the chain has more than one stationary distribution")
    d = np.linalg.lstsq(system, np.r_[np.zeros(n), 1.0], rcond=None)[0]
    d = np.clip(d, 0.0, None)
    return d / d.sum()


def q_from_v(mdp: FiniteMDP, v: np.ndarray) -> np.ndarray:
    """One-step lookahead: ``Q(s, a) = sum_s' p(s, a, s') (r(s, a, s') + gamma V(s'))`` (Sec. 2.1).

    Args:
        mdp: The MDP.
        v: State values, shape ``(S,)``.

    Returns:
        Action values, shape ``(S, A)``.

    Raises:
        ValueError: If ``v`` has the wrong shape or is not finite.
    """
    v = np.asarray(v, dtype=float)
    if v.shape != (mdp.n_states,):
        raise ValueError(f"v must have shape ({mdp.n_states},); got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("v must be finite")
    return np.einsum("ijk,ijk->ij", mdp.P, mdp.R + mdp.gamma * v[None, None, :])


def _reachable(P_pi: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Mask of the states reachable from ``start`` (a mask) in the chain ``P_pi``."""
    seen = start.copy()
    frontier = start.copy()
    while frontier.any():
        frontier = (P_pi[frontier] > 0).any(axis=0) & ~seen
        seen |= frontier
    return seen


def _never_ending(mdp: FiniteMDP, P_pi: np.ndarray, states: np.ndarray) -> np.ndarray:
    """The states of the mask ``states`` from which the chain never reaches a terminal state."""
    ends = mdp.terminal.copy()
    while True:
        more = ~ends & (P_pi[:, ends].sum(axis=1) > 0)
        if not more.any():
            break
        ends |= more
    return np.flatnonzero(states & ~ends)


def evaluate_policy(
    mdp: FiniteMDP,
    policy: np.ndarray,
    method: str = "exact",
    tol: float = 1e-12,
    max_iterations: int = 100_000,
    start_states: Sequence[int] | None = None,
) -> np.ndarray:
    """Compute ``V^pi`` of a policy (Sec. 2.1).

    ``exact`` solves the linear system ``(I - gamma P_pi) V = r_pi``; ``iterative`` repeats the
    Bellman expectation backup ``V <- r_pi + gamma P_pi V`` until the largest change is below
    ``tol``. Both give the same values; the notebook shows why.

    At ``gamma = 1`` a value is defined only where the policy ends an episode for sure. A
    policy that loops forever in some state the agent never visits need not spoil the others:
    with ``start_states`` only the states reachable from them under the policy are evaluated.

    Args:
        mdp: The MDP.
        policy: A deterministic ``(S,)`` or stochastic ``(S, A)`` policy.
        method: ``"exact"`` or ``"iterative"``.
        tol: Stopping tolerance of the iterative method, finite and > 0.
        max_iterations: Sweep limit of the iterative method, an integer >= 1.
        start_states: Evaluate only the states reachable from these (default: all states).

    Returns:
        ``V^pi``, shape ``(S,)``; NaN for the states not reachable from ``start_states``. Use
        :func:`q_from_v` for ``Q^pi``.

    Raises:
        ValueError: If the method is unknown, ``tol`` or ``max_iterations`` is not a number of
            its kind in range (checked for either method), the policy (a bool array included)
            or a start state is malformed, the values are not defined (``gamma = 1`` and the
            policy never ends from some state: the message names them), or iteration does not
            converge.
    """
    if method not in ("exact", "iterative"):
        raise ValueError(f"method must be 'exact' or 'iterative'; got {method!r}")
    tol, max_iterations = _check_stopping(tol, max_iterations)
    P_pi, r_pi = policy_chain(mdp, policy)
    S = mdp.n_states
    if start_states is None:
        evaluated = np.ones(S, dtype=bool)
    else:
        starts = np.asarray(start_states)
        if starts.ndim != 1 or starts.size == 0 or starts.dtype.kind not in "iu":
            raise ValueError(
                f"start_states must be a non-empty list of states; got {start_states!r}"
            )
        if np.any(starts < 0) or np.any(starts >= S):
            raise ValueError(f"start_states must lie in 0..{S - 1}; got {starts.tolist()}")
        mask = np.zeros(S, dtype=bool)
        mask[starts] = True
        evaluated = _reachable(P_pi, mask)
    v = np.where(evaluated, 0.0, np.nan)
    live = evaluated & ~mdp.terminal
    if mdp.gamma == 1.0:
        loops = _never_ending(mdp, P_pi, live)
        if loops.size:
            shown = ", ".join(str(s) for s in loops[:10]) + (", ..." if loops.size > 10 else "")
            raise ValueError(
                "V^pi is not defined: with gamma = 1 this policy never reaches a terminal state "
                f"from state(s) {shown}; evaluate from start_states that do not reach them"
            )
    if method == "exact":
        system = np.eye(int(live.sum())) - mdp.gamma * P_pi[np.ix_(live, live)]
        # Below gamma = 1 the system is never singular; at gamma = 1 the loops are refused
        # above, and this (an SVD, dearer than the solve) catches an end that is all but never.
        if mdp.gamma == 1.0 and np.linalg.cond(system) > 1e12:
            raise ValueError(
                "V^pi is not defined: with gamma = 1 this policy never reaches a terminal state"
            )
        v[live] = np.linalg.solve(system, r_pi[live])
        return v
    # The states reachable from the start form a closed chain: iterate on it alone.
    w = np.zeros(int(evaluated.sum()))
    P_sub, r_sub = P_pi[np.ix_(evaluated, evaluated)], r_pi[evaluated]
    for _ in range(max_iterations):
        w_new = r_sub + mdp.gamma * P_sub @ w
        if np.max(np.abs(w_new - w)) < tol:
            v[evaluated] = w_new
            return v
        w = w_new
    raise ValueError(f"iterative evaluation did not converge in {max_iterations} sweeps")


def greedy_policy(q: np.ndarray, tol: float = _ATOL) -> GreedyPolicy:
    """The greedy policy ``pi(s) = argmax_a Q(s, a)``, with ties reported (Sec. 2.1).

    Args:
        q: Action values, shape ``(S, A)``.
        tol: Two values closer than this count as tied.

    Returns:
        A :class:`GreedyPolicy`: one action per state and the mask of all tied greedy actions.

    Raises:
        ValueError: If ``q`` is not a finite 2-D array.
    """
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] == 0:
        raise ValueError(f"q must have shape (S, A); got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError("q must be finite")
    ties = q >= q.max(axis=1, keepdims=True) - tol
    return GreedyPolicy(actions=np.argmax(ties, axis=1), ties=ties)


def value_iteration(mdp: FiniteMDP, tol: float = 1e-12, max_iterations: int = 100_000) -> DPResult:
    """Value iteration: repeat ``V <- max_a Q(s, a)`` with ``Q = q_from_v(V)`` to ``V*`` (Sec. 2.2).

    Args:
        mdp: The MDP.
        tol: Stop when no value changes by more than this; finite and > 0.
        max_iterations: Sweep limit, an integer >= 1.

    Returns:
        ``V*``, ``Q*``, a greedy ``pi*`` and the number of sweeps.

    Raises:
        ValueError: If ``tol`` or ``max_iterations`` is not a number of its kind in range
            (checked before the first sweep), or it does not converge within
            ``max_iterations`` sweeps.
    """
    tol, max_iterations = _check_stopping(tol, max_iterations)
    v = np.zeros(mdp.n_states)
    for sweep in range(1, max_iterations + 1):
        q = q_from_v(mdp, v)
        v_new = q.max(axis=1)
        if np.max(np.abs(v_new - v)) < tol:
            q = q_from_v(mdp, v_new)
            return DPResult(v_new, q, greedy_policy(q).actions, sweep)
        v = v_new
    raise ValueError(f"value iteration did not converge in {max_iterations} sweeps")


def policy_iteration(
    mdp: FiniteMDP, max_iterations: int = 10_000, initial_policy: np.ndarray | None = None
) -> DPResult:
    """Policy iteration: evaluate exactly, improve greedily, until the policy is stable (Sec. 2.2).

    Starts from ``initial_policy``, by default the policy that always takes action 0. At
    ``gamma = 1`` the start must reach a terminal state from every state, or its values are
    not defined: give one that does (for example the greedy policy of a value-iteration run),
    since action 0 often does not (it walks into a wall of CliffWalking forever). An
    improvement step changes the action in a state only where another action is better by more
    than a tolerance, so the method stops even when several actions are optimal.

    Args:
        mdp: The MDP.
        max_iterations: Improvement-step limit, an integer >= 1.
        initial_policy: Deterministic starting policy, one action per state, shape ``(S,)``.

    Returns:
        ``V*``, ``Q*``, ``pi*`` and the number of improvement steps.

    Raises:
        ValueError: If ``max_iterations`` is not an integer >= 1, ``initial_policy`` is
            malformed, the starting policy has undefined values
            (``gamma = 1`` without an end), or the policy is not stable within
            ``max_iterations`` steps.
    """
    max_iterations = check_integer("max_iterations", max_iterations, low=1)
    if initial_policy is None:
        policy = np.zeros(mdp.n_states, dtype=int)
    else:
        policy = np.asarray(initial_policy)
        if (
            policy.shape != (mdp.n_states,)
            or policy.dtype.kind not in "iu"
            or np.any(policy < 0)
            or np.any(policy >= mdp.n_actions)
        ):
            raise ValueError(
                f"initial_policy must be {mdp.n_states} integer actions in 0..{mdp.n_actions - 1}; "
                f"got shape {policy.shape}, dtype {policy.dtype}"
            )
        policy = policy.astype(int)
    for step in range(1, max_iterations + 1):
        try:
            v = evaluate_policy(mdp, policy)
        except ValueError as exc:
            raise ValueError(
                f"{exc}. policy_iteration needs an initial_policy whose values are defined, "
                "for example value_iteration(mdp).policy"
            ) from None
        q = q_from_v(mdp, v)
        current = q[np.arange(mdp.n_states), policy]
        better = q.max(axis=1) > current + 1e-10
        if not np.any(better):
            return DPResult(v, q, policy, step)
        policy = np.where(better, np.argmax(q, axis=1), policy)
    raise ValueError(f"policy iteration did not stabilise in {max_iterations} steps")
