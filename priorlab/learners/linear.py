"""Linear (single-layer) value learners, on and off policy (Sec. 2.4; Sutton & Barto Ch. 9, 11).

The paper (Sec. 2.4) warns that with function approximation, "even linear mappings", an
off-policy controller may diverge, because the static controller visits states with a
distribution different from the learner's. This module holds the learners that show it, as
pure functions named after the maths (``w``, ``x_t``, ``r_t``, ``gamma``, ``rho_t``) and runners
that return the trajectory of the weights ``w``:

* the linear value ``v(s, w) = x(s) . w`` and the TD error
  ``delta_t = r_t + gamma v(S_{t+1}, w) - v(S_t, w)``, where ``r_t`` is the reward that follows
  ``S_t, A_t`` (Sutton & Barto write it ``R_{t+1}``);
* semi-gradient off-policy TD(0): ``w <- w + alpha rho_t delta_t x_t`` with the importance
  ratio ``rho_t = pi(A_t|S_t) / b(A_t|S_t)`` (S&B Eq. 11.2); ``rho_t = 1`` is on-policy TD(0);
* the expected (DP-style) semi-gradient update over a state distribution ``d``:
  ``w <- w + alpha sum_s d(s) (E_pi[r + gamma v(S', w) | s] - v(s, w)) x(s)``; with ``d``
  uniform this is S&B's semi-gradient DP, Eq. (11.9). Its matrix form is
  ``w <- w + alpha (A w + b)`` with ``A = Phi^T D (gamma P_pi - I) Phi``, ``b = Phi^T D r_pi``;
* the least-squares DP step of Tsitsiklis & Van Roy: fit ``Phi w`` to the one-step targets.

Randomness comes only through a passed generator; actions and next states are drawn with
:func:`priorlab.sampling.categorical`, one ``rng.random()`` draw each. The fast form is
:mod:`priorlab.experiments.divergence.kernel`, the same loop compiled with numba (these
functions compiled, not rewritten); it consumes the generator in the same order as the
reference :func:`run_off_policy_td` and is tested equal to it bit for bit.
"""

from __future__ import annotations

import numpy as np

from priorlab.mdp import FiniteMDP, policy_chain, policy_matrix, stationary_distribution
from priorlab.sampling import categorical, check_rng

__all__ = [
    "linear_value",
    "td_error",
    "importance_ratio",
    "semi_gradient_td_update",
    "policy_chain",
    "stationary_distribution",
    "expected_td_update",
    "expected_td_matrix",
    "least_squares_dp_step",
    "run_off_policy_td",
    "run_expected_td",
]


def linear_value(w: np.ndarray, x: np.ndarray) -> float:
    """The linear value estimate ``v(s, w) = x(s) . w``, summed left to right (numba-compilable)."""
    v = 0.0
    for i in range(w.shape[0]):
        v += x[i] * w[i]
    return float(v)


def td_error(
    w: np.ndarray,
    x_t: np.ndarray,
    r_t: float,
    x_tp1: np.ndarray,
    gamma: float,
    terminal: bool = False,
) -> float:
    """The TD error ``delta_t = r_t + gamma v(S_{t+1}, w) - v(S_t, w)`` (S&B Eq. 6.5).

    Args:
        w: Weights, shape ``(d,)``.
        x_t: Features of ``S_t``.
        r_t: Reward following ``S_t, A_t``.
        x_tp1: Features of ``S_{t+1}``.
        gamma: Discount factor.
        terminal: ``S_{t+1}`` is terminal (its value is 0).

    Returns:
        ``delta_t``.
    """
    v_tp1 = 0.0 if terminal else linear_value(w, x_tp1)
    return r_t + gamma * v_tp1 - linear_value(w, x_t)


def importance_ratio(pi_t: float, b_t: float) -> float:
    """The importance-sampling ratio ``rho_t = pi(A_t|S_t) / b(A_t|S_t)`` (S&B Eq. 11.1).

    Args:
        pi_t: Target-policy probability of the action taken.
        b_t: Behaviour-policy probability of the action taken (``> 0``: it was taken).

    Returns:
        ``rho_t``.
    """
    return pi_t / b_t


def semi_gradient_td_update(
    w: np.ndarray,
    x_t: np.ndarray,
    r_t: float,
    x_tp1: np.ndarray,
    gamma: float,
    alpha: float,
    rho_t: float = 1.0,
    terminal: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray | None:
    """Semi-gradient off-policy TD(0): ``w + alpha rho_t delta_t x_t`` (S&B Eq. 11.2).

    The gradient of ``v(S_t, w)`` is ``x_t``; the target's dependence on ``w`` is ignored
    ("semi-gradient"). With ``rho_t = 1`` this is on-policy semi-gradient TD(0). The step
    ``alpha rho_t delta_t`` is one number, multiplied into each feature.

    Args:
        w: Weights, shape ``(d,)`` (not modified, unless it is ``out``).
        x_t: Features of ``S_t``.
        r_t: Reward following ``S_t, A_t``.
        x_tp1: Features of ``S_{t+1}``.
        gamma: Discount factor.
        alpha: Step size.
        rho_t: Importance ratio of the action taken.
        terminal: ``S_{t+1}`` is terminal.
        out: Array of shape ``(d,)`` to write the new weights into, in place (``w`` itself, as
            a compiled loop does, so that nothing is allocated or returned); ``None`` for a
            new array.

    Returns:
        The new weights; ``None`` when written into ``out``.
    """
    delta_t = td_error(w, x_t, r_t, x_tp1, gamma, terminal)
    step = alpha * rho_t * delta_t
    w_new = np.empty(w.shape[0]) if out is None else out
    for i in range(w.shape[0]):
        w_new[i] = w[i] + step * x_t[i]
    if out is None:
        return w_new
    return None


def _check_model(
    features: np.ndarray, d: np.ndarray, P_pi: np.ndarray, r_pi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    features = np.asarray(features, dtype=float)
    d = np.asarray(d, dtype=float)
    P_pi = np.asarray(P_pi, dtype=float)
    r_pi = np.asarray(r_pi, dtype=float)
    if features.ndim != 2:
        raise ValueError(f"features must have shape (S, d); got {features.shape}")
    n = features.shape[0]
    if d.shape != (n,) or np.any(d < 0) or abs(d.sum() - 1.0) > 1e-8:
        raise ValueError(f"d must be a distribution over the {n} states; got {d.tolist()}")
    if P_pi.shape != (n, n):
        raise ValueError(f"P_pi must have shape ({n}, {n}); got {P_pi.shape}")
    if r_pi.shape != (n,):
        raise ValueError(f"r_pi must have shape ({n},); got {r_pi.shape}")
    return features, d, P_pi, r_pi


def expected_td_update(
    w: np.ndarray,
    features: np.ndarray,
    d: np.ndarray,
    P_pi: np.ndarray,
    r_pi: np.ndarray,
    gamma: float,
    alpha: float,
) -> np.ndarray:
    """One expected semi-gradient TD(0) update over the state distribution ``d``.

    ``w + alpha sum_s d(s) (r_pi(s) + gamma sum_s' P_pi(s, s') v(s', w) - v(s, w)) x(s)``:
    every state updated at once, by its expected TD error under the target policy, weighted by
    how often the behaviour visits it. With ``d`` uniform this is S&B's semi-gradient DP,
    Eq. (11.9); with ``d`` the behaviour's stationary distribution it is the mean of
    :func:`semi_gradient_td_update` with importance ratios. Terminal states must have zero
    features (their value is then 0).

    Args:
        w: Weights, shape ``(d,)``.
        features: ``Phi``, shape ``(S, d)``.
        d: State distribution, shape ``(S,)``.
        P_pi: Target-policy transition matrix, shape ``(S, S)``.
        r_pi: Target-policy expected reward, shape ``(S,)``.
        gamma: Discount factor.
        alpha: Step size.

    Returns:
        The new weights.
    """
    v = features @ w
    delta = r_pi + gamma * (P_pi @ v) - v
    return w + alpha * (features.T @ (d * delta))


def expected_td_matrix(
    features: np.ndarray,
    d: np.ndarray,
    P_pi: np.ndarray,
    r_pi: np.ndarray,
    gamma: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The matrix form of :func:`expected_td_update`: ``w <- w + alpha (A w + b)``.

    ``A = Phi^T D (gamma P_pi - I) Phi`` and ``b = Phi^T D r_pi`` with ``D = diag(d)``
    (S&B Sec. 9.4). For small ``alpha`` the updates stay bounded if and only if every
    eigenvalue of ``A`` has a real part ``<= 0`` (a zero eigenvalue only keeps the component
    of ``w`` that the features cannot see).

    Args:
        features: ``Phi``, shape ``(S, d)``.
        d: State distribution, shape ``(S,)``.
        P_pi: Target-policy transition matrix, shape ``(S, S)``.
        r_pi: Target-policy expected reward, shape ``(S,)``.
        gamma: Discount factor.

    Returns:
        ``(A, b)``.

    Raises:
        ValueError: If the shapes do not agree or ``d`` is not a distribution.
    """
    features, d, P_pi, r_pi = _check_model(features, d, P_pi, r_pi)
    n = features.shape[0]
    A = features.T @ (d[:, None] * (gamma * P_pi - np.eye(n))) @ features
    b = features.T @ (d * r_pi)
    return A, b


def least_squares_dp_step(
    w: np.ndarray,
    features: np.ndarray,
    d: np.ndarray,
    P_pi: np.ndarray,
    r_pi: np.ndarray,
    gamma: float,
) -> np.ndarray:
    """The best linear fit of the one-step DP targets (Tsitsiklis & Van Roy; S&B Sec. 11.2).

    ``w_{k+1} = argmin_w sum_s d(s) (x(s) . w - y(s))^2`` with the one-step targets
    ``y(s) = r_pi(s) + gamma sum_s' P_pi(s, s') v(s', w_k)``.

    Args:
        w: Current weights ``w_k``, shape ``(d,)``.
        features: ``Phi``, shape ``(S, d)``; terminal states have zero features.
        d: Weights of the states in the fit, shape ``(S,)``.
        P_pi: Target-policy transition matrix.
        r_pi: Target-policy expected reward.
        gamma: Discount factor.

    Returns:
        ``w_{k+1}``.

    Raises:
        ValueError: If the shapes disagree or ``Phi^T D Phi`` is singular.
    """
    features, d, P_pi, r_pi = _check_model(features, d, P_pi, r_pi)
    target = r_pi + gamma * (P_pi @ (features @ w))
    gram = features.T @ (d[:, None] * features)
    if np.linalg.matrix_rank(gram) < gram.shape[0]:
        raise ValueError("Phi^T D Phi is singular: the fit has no unique solution")
    return np.linalg.solve(gram, features.T @ (d * target))


def _check_run(
    mdp: FiniteMDP,
    features: np.ndarray,
    target: np.ndarray,
    behaviour: np.ndarray,
    w0: np.ndarray,
    alpha: float,
    n_steps: int,
    start: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Check the arguments of a TD run at the door; return them as float arrays."""
    S = mdp.n_states
    features = np.asarray(features, dtype=float)
    if features.ndim != 2 or features.shape[0] != S:
        raise ValueError(f"features must have shape ({S}, d); got {features.shape}")
    if np.any(features[mdp.terminal] != 0):
        raise ValueError("terminal states must have zero features (their value is 0)")
    w0 = np.asarray(w0, dtype=float)
    if w0.shape != (features.shape[1],) or not np.all(np.isfinite(w0)):
        raise ValueError(f"w0 must be finite with shape ({features.shape[1]},); got {w0.shape}")
    target = policy_matrix(mdp, target)
    behaviour = np.asarray(behaviour, dtype=float)
    behaviours = behaviour if behaviour.ndim == 3 else behaviour[None]
    for b in behaviours:
        policy_matrix(mdp, b)
        if np.any((target > 0) & (b == 0)):
            raise ValueError(
                "the behaviour must take every action the target takes (coverage: "
                "pi(a|s) > 0 implies b(a|s) > 0), else rho_t is undefined"
            )
    if not float(alpha) > 0.0:
        raise ValueError(f"alpha must be > 0; got {alpha}")
    if int(n_steps) < 0:
        raise ValueError(f"n_steps must be >= 0; got {n_steps}")
    start = np.full(S, 1.0 / S) if start is None else np.asarray(start, dtype=float)
    if start.shape != (S,) or np.any(start < 0) or abs(start.sum() - 1.0) > 1e-8:
        raise ValueError(f"start must be a distribution over the {S} states")
    return features, target, behaviour, w0, start


def run_off_policy_td(
    rng: np.random.Generator,
    mdp: FiniteMDP,
    features: np.ndarray,
    target: np.ndarray,
    behaviour: np.ndarray,
    w0: np.ndarray,
    alpha: float,
    n_steps: int,
    start: np.ndarray | None = None,
) -> np.ndarray:
    """Semi-gradient off-policy TD(0) along one trajectory of the behaviour (reference form).

    Draws, in this order: the start state from ``start``; then per step the action
    ``A_t ~ b(.|S_t)`` and the next state ``S_{t+1} ~ p(S_t, A_t, .)`` (one ``rng.random()``
    each, via :func:`priorlab.sampling.categorical`); after a terminal state, a new start
    state. ``behaviour = target`` gives on-policy TD(0).

    Args:
        rng: Random generator.
        mdp: The MDP (its ``gamma`` is the discount).
        features: ``Phi``, shape ``(S, d)``.
        target: Target policy ``pi``, ``(S,)`` or ``(S, A)``.
        behaviour: Behaviour policy ``b``, ``(S, A)``; must cover ``pi``.
        w0: Initial weights, shape ``(d,)``.
        alpha: Step size, ``> 0``.
        n_steps: Number of updates.
        start: Start-state distribution (default uniform).

    Returns:
        The weights after each update, ``w_0`` first: shape ``(n_steps + 1, d)``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or an argument is malformed
            (shapes, distributions, coverage, alpha).
    """
    check_rng(rng)
    features, target, behaviour, w, start = _check_run(
        mdp, features, target, behaviour, w0, alpha, n_steps, start
    )
    if behaviour.ndim != 2:
        raise ValueError(f"behaviour must have shape (S, A); got {behaviour.shape}")
    trajectory = np.empty((int(n_steps) + 1, w.size))
    trajectory[0] = w
    s = categorical(rng, start)
    for t in range(int(n_steps)):
        a = categorical(rng, behaviour[s])
        s_next = categorical(rng, mdp.P[s, a])
        rho_t = importance_ratio(target[s, a], behaviour[s, a])
        terminal = bool(mdp.terminal[s_next])
        w = semi_gradient_td_update(
            w, features[s], mdp.R[s, a, s_next], features[s_next], mdp.gamma, alpha, rho_t, terminal
        )
        trajectory[t + 1] = w
        s = categorical(rng, start) if terminal else s_next
    return trajectory


def run_expected_td(
    features: np.ndarray,
    d: np.ndarray,
    P_pi: np.ndarray,
    r_pi: np.ndarray,
    gamma: float,
    w0: np.ndarray,
    alpha: float,
    n_sweeps: int,
) -> np.ndarray:
    """Repeat :func:`expected_td_update` (semi-gradient DP when ``d`` is uniform).

    Args:
        features: ``Phi``, shape ``(S, d)``.
        d: State distribution of the updates.
        P_pi: Target-policy transition matrix.
        r_pi: Target-policy expected reward.
        gamma: Discount factor.
        w0: Initial weights.
        alpha: Step size, ``> 0``.
        n_sweeps: Number of updates.

    Returns:
        The weights after each sweep, ``w_0`` first: shape ``(n_sweeps + 1, d)``.

    Raises:
        ValueError: If an argument is malformed.
    """
    features, d, P_pi, r_pi = _check_model(features, d, P_pi, r_pi)
    w = np.asarray(w0, dtype=float)
    if w.shape != (features.shape[1],):
        raise ValueError(f"w0 must have shape ({features.shape[1]},); got {w.shape}")
    if not float(alpha) > 0.0:
        raise ValueError(f"alpha must be > 0; got {alpha}")
    if int(n_sweeps) < 0:
        raise ValueError(f"n_sweeps must be >= 0; got {n_sweeps}")
    trajectory = np.empty((int(n_sweeps) + 1, w.size))
    trajectory[0] = w
    for k in range(int(n_sweeps)):
        w = expected_td_update(w, features, d, P_pi, r_pi, gamma, alpha)
        trajectory[k + 1] = w
    return trajectory
