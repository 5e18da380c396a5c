"""The expected update on Baird's problem, worked exactly: where the ECM removes divergence.

The mean of the sampled TD(0) update ``rho_t delta_t x_t`` over the ECM behaviour's state
distribution ``d_beta`` is ``alpha A(beta) w``, with the expected update matrix
``A(beta) = Phi^T D_beta (gamma P_pi - I) Phi`` (:func:`expected_update_matrix`). The weights
stay bounded iff no eigenvalue that the features see has a positive real part
(:func:`expected_growth_rate`); the smallest such ``beta`` is found by bisection
(:func:`beta_threshold_from_eigenvalues`) and by hand (:func:`beta_threshold_closed_form`).
On-policy (``beta = 1``) the expected update converges to :func:`on_policy_fixed_point`.
"""

from __future__ import annotations

import numpy as np

from priorlab.envs.baird import BairdCounterexample
from priorlab.experiments.divergence.experiment import behaviour_distribution
from priorlab.learners.linear import expected_td_matrix, policy_chain

__all__ = [
    "expected_update_matrix",
    "expected_growth_rate",
    "beta_threshold_from_eigenvalues",
    "beta_threshold_closed_form",
    "on_policy_fixed_point",
    "on_policy_fixed_point_error",
]

#: Growth rates closer to 0 than this are round-off of an exact 0 and reported as 0.0.
_ZERO_RATE = 1e-12


def expected_update_matrix(problem: BairdCounterexample, beta: float) -> np.ndarray:
    """``A(beta) = Phi^T D_beta (gamma P_pi - I) Phi``: the mean TD(0) update is ``alpha A w``.

    The mean of ``rho_t delta_t x_t`` over the ECM behaviour's state distribution ``d_beta`` is
    the target policy's expected TD error weighted by ``d_beta`` (the importance ratio turns
    ``b``'s actions into ``pi``'s); see :func:`priorlab.learners.expected_td_matrix`.

    Args:
        problem: Baird's problem.
        beta: ECM weight on the learner, in ``[0, 1]``.

    Returns:
        ``A(beta)``, shape ``(8, 8)``.

    Raises:
        ValueError: If ``beta`` is outside ``[0, 1]``.
    """
    P_pi, r_pi = policy_chain(problem.mdp, problem.target)
    A, _ = expected_td_matrix(
        problem.features, behaviour_distribution(problem, beta), P_pi, r_pi, problem.gamma
    )
    return A


def expected_growth_rate(
    problem: BairdCounterexample, beta: float, alpha: float | None = None
) -> float:
    """How fast the expected update grows the weights, per update.

    Only the part of ``w`` the features see can change (every update is a combination of
    feature vectors); the rest (Baird's ``w`` with ``Phi w = 0``) stays as it is and gives ``A``
    an eigenvalue 0 that does not count. The nonzero eigenvalues of
    ``A = Phi^T M Phi`` are those of ``M Phi Phi^T`` with ``M = D (gamma P_pi - I)``, which
    has no such structural zero for ``beta < 1``.

    Args:
        problem: Baird's problem.
        beta: ECM weight on the learner, in ``[0, 1]``.
        alpha: ``None`` for the continuous-time rate ``max Re(lambda)`` (bounded iff
            ``<= 0``; here the eigenvalues with real part 0 are semisimple and the rewards 0);
            a step size for the discrete rate ``log max |1 + alpha lambda|`` per update
            (bounded iff ``<= 0``).

    Returns:
        The rate (float); within ``1e-12`` of 0 it is returned as exactly ``0.0``, the exact
        zero eigenvalue at ``beta = 1`` (round-off would give ``+-1e-17``).

    Raises:
        ValueError: If ``beta`` is outside ``[0, 1]`` or ``alpha <= 0``.
    """
    d = behaviour_distribution(problem, beta)
    P_pi, _ = policy_chain(problem.mdp, problem.target)
    phi = problem.features
    n = phi.shape[0]
    M = (d[:, None] * (problem.gamma * P_pi - np.eye(n))) @ phi @ phi.T
    lam = np.linalg.eigvals(M)
    if alpha is None:
        rate = float(lam.real.max())
    else:
        if not float(alpha) > 0.0:
            raise ValueError(f"alpha must be > 0; got {alpha}")
        rate = float(np.log(np.abs(1.0 + float(alpha) * lam).max()))
    # At beta = 1 the largest eigenvalue is exactly 0 (the unvisited upper states); round-off
    # makes it +-1e-17. Report it as 0.0 (not -0.0), so that "rate <= 0" reads it as bounded.
    return 0.0 if abs(rate) < _ZERO_RATE else rate


def beta_threshold_from_eigenvalues(
    problem: BairdCounterexample, alpha: float | None = None, tol: float = 1e-10
) -> float:
    """The smallest ``beta`` whose expected update keeps the weights bounded (bisection).

    Assumes one crossing (the rate falls as ``beta`` grows;
    :func:`~priorlab.experiments.divergence.analysis.expected_growth_table` shows it on a grid).

    Args:
        problem: Baird's problem.
        alpha: ``None`` for the continuous-time criterion, else the discrete one at ``alpha``.
        tol: Bisection tolerance on ``beta``.

    Returns:
        The threshold in ``[0, 1]`` (0 if even ``beta = 0`` is stable).
    """
    if expected_growth_rate(problem, 0.0, alpha) <= 0.0:
        return 0.0
    lo, hi = 0.0, 1.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if expected_growth_rate(problem, mid, alpha) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


def beta_threshold_closed_form(gamma: float) -> float:
    """The continuous-time threshold for Baird's problem, worked by hand.

    Let ``p`` be the behaviour's probability of solid, so ``d`` is ``p`` on the lower state and
    ``q = (1 - p) / 6`` on each upper one. In value space (``v = Phi w``) the mean update is
    ``dv/dt = Phi Phi^T D (gamma P_pi - I) v``. Differences between upper values decay at rate
    ``-4 q``. On (equal upper value ``U``, lower value ``L``) the update is
    ``dU = 10 q (gamma L - U) + 2 p (gamma - 1) L`` and
    ``dL = 12 q (gamma L - U) + 5 p (gamma - 1) L``, whose determinant ``26 q p (1 - gamma)``
    is positive; so it is stable iff its trace ``-10 q + 12 q gamma - 5 p (1 - gamma) < 0``,
    i.e. ``p > (6 gamma - 5) / (10 - 9 gamma)``. With ``p = beta + (1 - beta) / 7``,
    ``beta* = (7 p* - 1) / 6``.

    Args:
        gamma: Discount factor in ``(0, 1)``.

    Returns:
        ``beta*``, clipped at 0 (for ``gamma <= 45/51`` even S&B's behaviour is stable).

    Raises:
        ValueError: If ``gamma`` is outside ``(0, 1)``.
    """
    gamma = float(gamma)
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"gamma must lie in (0, 1); got {gamma}")
    p_star = (6.0 * gamma - 5.0) / (10.0 - 9.0 * gamma)
    return max(0.0, (7.0 * p_star - 1.0) / 6.0)


def on_policy_fixed_point(problem: BairdCounterexample) -> np.ndarray:
    """The limit of the expected update from ``w0`` under the on-policy distribution.

    Under the on-policy distribution (all mass on the lower state) ``A = (gamma - 1) x_7 x_7^T``,
    so each update only shrinks the component of ``w`` along ``x_7`` (by the factor
    ``1 - alpha (1 - gamma) ||x_7||^2``): the limit is ``w0`` minus its projection on ``x_7``,
    a solution of ``A w = 0`` (``v(7) = w_7 + 2 w_8 = 0``, the true value).

    Args:
        problem: Baird's problem.

    Returns:
        ``w*``, shape ``(8,)``.
    """
    x7 = problem.features[6]
    return problem.w0 - (x7 @ problem.w0) / (x7 @ x7) * x7


def on_policy_fixed_point_error(problem: BairdCounterexample, alpha: float, n: int) -> float:
    """``||w_n - w*||`` after ``n`` expected on-policy updates ``w <- (I + alpha A(1)) w``.

    Args:
        problem: Baird's problem.
        alpha: Step size.
        n: Number of expected updates.

    Returns:
        The distance to :func:`on_policy_fixed_point`.
    """
    A = expected_update_matrix(problem, 1.0)
    w_n = np.linalg.matrix_power(np.eye(A.shape[0]) + alpha * A, n) @ problem.w0
    return float(np.linalg.norm(w_n - on_policy_fixed_point(problem)))
