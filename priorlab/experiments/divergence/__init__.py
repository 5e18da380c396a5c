"""Experiment ``divergence``: off-policy divergence and how the ECM removes it (Sec. 2.4, 3.2).

The paper claims two things here. Sec. 2.4: with function approximation, "even linear
mappings", an off-policy controller may diverge, because "the states the static controller
visits are drawn from a different distribution than the off-policy controller would generate".
Sec. 3.2: the Exploration Control Module (ECM) "can be designed to have a state-visitation
distribution that is arbitrarily similar to that of the RL controller", which "alleviates the
divergence problems of strict off-policy controllers". The paper shows neither; we show both on
the standard examples of Sutton & Barto (S&B), 2nd ed., Sec. 11.2:

1. the two-state "w -> 2w" example: each off-policy update multiplies ``w`` by
   ``1 + alpha (2 gamma - 1)``, so it diverges for ``gamma > 1/2``; and Tsitsiklis & Van Roy's
   variant, where even least-squares DP diverges for ``gamma > 5 / (6 - 4 epsilon)``;
2. Baird's counterexample: semi-gradient off-policy TD(0) and semi-gradient DP diverge
   (S&B Fig. 11.2), while under the target policy's own (on-policy) distribution they converge;
3. the ECM as the remedy: the behaviour is the mixture ``Mixture([beta, 1 - beta])`` over
   (source 0) the learner's target policy and (source 1) the static controller, S&B's
   behaviour policy. ``beta = 0`` is the paper's plain off-policy controller (Fig. 4),
   ``beta = 1`` is on-policy (Fig. 3). The learner corrects with ``rho = pi / b`` where ``b`` is
   the mixture's distribution. We sweep ``beta`` and find where the weights stop growing,
   both by sampling and exactly from the eigenvalues of the expected update matrix
   ``A(beta) = Phi^T D_beta (gamma P_pi - I) Phi`` (``D_beta``: the behaviour's stationary
   distribution).

Choices the paper (and S&B) leave open are fields of :class:`DivergenceConfig`; the chief one:
in Baird's problem the learner's target policy is fixed (always solid), as in S&B -- a
prediction problem. In the paper's control setting the target is the learner's changing greedy
policy; we do not claim more than the fixed-target case shows.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from priorlab.ecm.mixture import Mixture
from priorlab.envs.baird import (
    BAIRD_ALPHA,
    BAIRD_GAMMA,
    BairdCounterexample,
    baird_counterexample,
)
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_features,
    tsitsiklis_van_roy_gamma_threshold,
    tsitsiklis_van_roy_growth_factor,
    tsitsiklis_van_roy_mdp,
    two_state_features,
    two_state_gamma_threshold,
    two_state_growth_factor,
)
from priorlab.experiments.common import Progress, ReproduceOptions, quiet, spawn_generators
from priorlab.learners.linear import (
    expected_td_matrix,
    least_squares_dp_step,
    policy_chain,
    run_expected_td,
    run_off_policy_td,
    run_off_policy_td_batch,
    semi_gradient_td_update,
    stationary_distribution,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "DivergenceConfig",
    "ecm_behaviour",
    "behaviour_distribution",
    "expected_update_matrix",
    "expected_growth_rate",
    "beta_threshold_from_eigenvalues",
    "beta_threshold_closed_form",
    "two_state_measured_growth",
    "run_two_state",
    "run_tsitsiklis_van_roy",
    "measured_gamma_threshold",
    "run_baird",
    "final_weight_norms",
    "trajectory_verdict",
    "show_weight_trajectories",
    "run_beta_sweep",
    "expected_growth_table",
    "summarise_sweep",
    "measured_beta_threshold",
    "bounded_runs",
    "per_run_beta_thresholds",
    "on_policy_fixed_point",
    "on_policy_fixed_point_error",
    "figure_baird_star",
    "figure_two_state",
    "figure_11_2",
    "figure_beta_sweep",
    "figure_trajectories",
    "reproduce",
    "report_section",
]

NAME = "divergence"

#: Subscript digits for figure labels (plain text renders much faster than mathtext).
_SUB = "₀₁₂₃₄₅₆₇₈₉"

#: Growth rates closer to 0 than this are round-off of an exact 0 and reported as 0.0.
_ZERO_RATE = 1e-12

#: Components of Baird's six upper weights ``w_1..w_6`` (S&B numbering).
_UPPER = range(1, 7)


def _default_betas() -> tuple[float, ...]:
    coarse = np.round(np.arange(0.0, 1.0001, 0.05), 4)
    fine = np.round(np.arange(0.75, 0.9501, 0.01), 4)
    return tuple(float(b) for b in np.unique(np.r_[coarse, fine]))


@dataclass(frozen=True)
class DivergenceConfig:
    """Settings of the divergence experiment. None of them comes from the paper.

    Attributes:
        gamma: Discount factor of Baird's problem; S&B's 0.99.
        alpha: Step size of TD(0) and DP on Baird's problem; S&B's 0.01.
        figure_steps: Updates (TD steps, DP sweeps) in the Fig. 11.2 reproduction; S&B's 1000.
        on_policy_steps: Updates of the same learners on-policy (``beta = 1``): 10,000,
            several time constants ``1 / (alpha (1 - gamma) ||x(7)||^2)`` of the approach to
            the fixed point (under 1% of ``v(7)`` is left), so that the figure shows the
            weights arrive.
        sweep_steps: TD steps per run in the ``beta`` sweep; long enough (10,000) that the
            slow growth just below the threshold shows.
        record_every: Keep ``w`` every this many steps in the sweep.
        betas: The ECM weights ``beta`` on the learner swept: steps of 0.05 over ``[0, 1]``,
            and of 0.01 over ``[0.75, 0.95]`` where the threshold lies; must include 0 and 1.
        runs: Independent runs (seeds) per ``beta``.
        two_state_alpha: Step size of the two-state example (S&B give none).
        two_state_gamma: Discount of the two-state example's headline growth factor.
        two_state_steps: Updates shown for the two-state example.
        tvr_epsilons: Termination probabilities of Tsitsiklis & Van Roy's chain tried
            (``<= 1/4``, else no ``gamma <= 1`` diverges).
        gamma_grid: The ``gamma`` values at which the growth factors are tabulated.
    """

    gamma: float = BAIRD_GAMMA
    alpha: float = BAIRD_ALPHA
    figure_steps: int = 1000
    on_policy_steps: int = 10_000
    sweep_steps: int = 10_000
    record_every: int = 100
    betas: tuple[float, ...] = field(default_factory=_default_betas)
    runs: int = 10
    two_state_alpha: float = 0.1
    two_state_gamma: float = 0.9
    two_state_steps: int = 50
    tvr_epsilons: tuple[float, ...] = (0.05, 0.1, 0.2)
    gamma_grid: tuple[float, ...] = tuple(float(g) for g in np.round(np.linspace(0, 1, 21), 4))

    def __post_init__(self) -> None:
        if not 0.0 < self.gamma < 1.0:
            raise ValueError(f"gamma must lie in (0, 1); got {self.gamma}")
        if not self.alpha > 0.0:
            raise ValueError(f"alpha must be > 0; got {self.alpha}")
        sizes = (self.figure_steps, self.on_policy_steps, self.sweep_steps, self.runs)
        if min(*sizes, self.record_every) < 1:
            raise ValueError(
                "figure_steps, on_policy_steps, sweep_steps, runs and record_every must be >= 1"
            )
        if self.sweep_steps % self.record_every:
            raise ValueError("sweep_steps must be a multiple of record_every")
        if not self.betas or any(not 0.0 <= b <= 1.0 for b in self.betas):
            raise ValueError(f"betas must lie in [0, 1]; got {self.betas}")
        if 0.0 not in self.betas or 1.0 not in self.betas:
            raise ValueError("betas must include 0 (off-policy, Fig. 4) and 1 (on-policy, Fig. 3)")


# --- The ECM view: behaviour = Mixture([beta, 1 - beta]) over (target, static) ------------


def _check_beta(beta: float) -> float:
    beta = float(beta)
    if not 0.0 <= beta <= 1.0:
        raise ValueError(f"beta (the ECM weight on the learner) must lie in [0, 1]; got {beta}")
    return beta


def ecm_behaviour(beta: float, target: np.ndarray, static: np.ndarray) -> np.ndarray:
    """The ECM's behaviour policy ``b_beta(.|s) = p_ECM(.|s)`` of ``Mixture([beta, 1 - beta])``.

    Source 0 is the learner's target policy ``pi``, source 1 the static controller (Sec. 3.2,
    4.2.1); the mixing formula is :meth:`priorlab.ecm.Mixture.distribution`'s.

    Args:
        beta: Weight on the learner, in ``[0, 1]``: 0 is the plain off-policy controller
            (Fig. 4), 1 on-policy (Fig. 3).
        target: ``pi[s, a]``, shape ``(S, A)``.
        static: The static controller's ``p[s, a]``, same shape.

    Returns:
        ``b_beta[s, a]``, shape ``(S, A)``.

    Raises:
        ValueError: If ``beta`` is outside ``[0, 1]`` or the policies are not distributions of
            the same shape.
    """
    beta = _check_beta(beta)
    target, static = np.asarray(target, dtype=float), np.asarray(static, dtype=float)
    if target.ndim != 2 or target.shape != static.shape:
        raise ValueError(
            f"target and static must be (S, A) tables of one shape; got {target.shape}, "
            f"{static.shape}"
        )
    mixture = Mixture([beta, 1.0 - beta])
    return np.stack(
        [mixture.distribution(np.stack([target[s], static[s]])) for s in range(len(target))]
    )


def behaviour_distribution(problem: BairdCounterexample, beta: float) -> np.ndarray:
    """The state distribution ``d_beta`` of the ECM's behaviour: its chain's stationary one.

    For Baird's problem every state moves alike, so ``d_beta`` is ``p_solid`` on the lower
    state and ``(1 - p_solid) / 6`` on each upper one, ``p_solid = beta + (1 - beta) / 7``
    (uniform at ``beta = 0``).

    Raises:
        ValueError: If ``beta`` is outside ``[0, 1]``.
    """
    b = ecm_behaviour(beta, problem.target, problem.behaviour)
    return stationary_distribution(policy_chain(problem.mdp, b)[0])


def expected_update_matrix(problem: BairdCounterexample, beta: float) -> np.ndarray:
    """``A(beta) = Phi^T D_beta (gamma P_pi - I) Phi``: the mean TD(0) update is ``alpha A w``.

    The mean of ``rho_t delta_t x_t`` over the ECM behaviour's state distribution ``d_beta`` is
    the target policy's expected TD error weighted by ``d_beta`` (the importance ratio turns
    ``b``'s actions into ``pi``'s); see :func:`priorlab.learners.expected_td_matrix`.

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

    Assumes one crossing (the rate falls as ``beta`` grows; :func:`expected_growth_table`
    shows it on a grid).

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


# --- The two small examples ---------------------------------------------------------------


def two_state_measured_growth(alpha: float, gamma: float, k: float = 2.0) -> float:
    """One semi-gradient TD(0) update of the w -> k w transition from ``w = 1``, by the learner.

    Args:
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``[0, 1]``.
        k: The second state's feature; S&B's 2 (the "w -> 2w" example).

    Returns:
        ``w`` after the update, i.e. the growth factor.

    Raises:
        ValueError: If ``alpha <= 0``, ``gamma`` is outside ``[0, 1]`` or ``k <= 0``.
    """
    two_state_growth_factor(alpha, gamma, k)  # checks the arguments at the door
    x = two_state_features(k)
    return float(semi_gradient_td_update(np.ones(1), x[0], 0.0, x[1], gamma, alpha)[0])


def run_two_state(config: DivergenceConfig) -> pd.DataFrame:
    """Repeated w -> 2w updates, and the growth factor on a grid of ``gamma``.

    Returns:
        Tidy rows ``kind, gamma, alpha, step, w, closed_form``: ``kind = "trajectory"`` for
        ``w_t`` over ``two_state_steps`` updates at ``gamma = two_state_gamma`` and at
        ``gamma = 0.4``, and ``kind = "growth"`` for one update's factor (``step = 1``) at each
        ``gamma`` of ``gamma_grid``; ``closed_form`` is ``(1 + alpha (2 gamma - 1))^step``.
    """
    alpha = config.two_state_alpha
    x = two_state_features()
    rows = []
    for gamma in (config.two_state_gamma, 0.4):
        w = np.ones(1)
        factor = two_state_growth_factor(alpha, gamma)
        for step in range(config.two_state_steps + 1):
            rows.append(("trajectory", gamma, alpha, step, float(w[0]), factor**step))
            w = semi_gradient_td_update(w, x[0], 0.0, x[1], gamma, alpha)
    for gamma in config.gamma_grid:
        rows.append(
            (
                "growth",
                gamma,
                alpha,
                1,
                two_state_measured_growth(alpha, gamma),
                two_state_growth_factor(alpha, gamma),
            )
        )
    return pd.DataFrame(rows, columns=["kind", "gamma", "alpha", "step", "w", "closed_form"])


def _tvr_measured_growth(epsilon: float, gamma: float, k: float = 2.0) -> float:
    """One least-squares DP step on Tsitsiklis & Van Roy's chain from ``w = 1``."""
    mdp = tsitsiklis_van_roy_mdp(epsilon, max(gamma, 1e-12))
    P_pi, r_pi = policy_chain(mdp, np.zeros(3, dtype=int))
    d = np.full(3, 1.0 / 3.0)
    x = tsitsiklis_van_roy_features(k)
    return float(least_squares_dp_step(np.ones(1), x, d, P_pi, r_pi, gamma)[0])


def run_tsitsiklis_van_roy(config: DivergenceConfig) -> pd.DataFrame:
    """The least-squares DP growth factor of Tsitsiklis & Van Roy's chain, measured and exact.

    States are weighted equally in the fit, as in S&B (the terminal state has value 0 and
    adds nothing).

    Returns:
        Tidy rows ``epsilon, gamma, growth, closed_form``.
    """
    rows = [
        (eps, g, _tvr_measured_growth(eps, g), tsitsiklis_van_roy_growth_factor(eps, g))
        for eps in config.tvr_epsilons
        for g in config.gamma_grid
    ]
    return pd.DataFrame(rows, columns=["epsilon", "gamma", "growth", "closed_form"])


def measured_gamma_threshold(
    example: str, alpha: float = 0.1, epsilon: float = 0.1, k: float = 2.0
) -> float:
    """The ``gamma`` where one update's growth factor, computed by the learner code, crosses 1.

    Bisection on ``gamma`` in ``[0, 1]`` of the measured factor (the learner's own update, not
    the closed form), to ``1e-12``.

    Args:
        example: ``"two_state"`` (semi-gradient TD(0)) or ``"tsitsiklis_van_roy"``
            (least-squares DP).
        alpha: Step size of the two-state example.
        epsilon: Termination probability of Tsitsiklis & Van Roy's chain.
        k: The second state's feature in both examples; S&B's 2.

    Returns:
        The threshold, or ``nan`` if no ``gamma <= 1`` diverges.

    Raises:
        ValueError: If ``example`` is unknown or an argument is out of range.
    """
    if example == "two_state":

        def growth(g: float) -> float:
            return two_state_measured_growth(alpha, g, k)
    elif example == "tsitsiklis_van_roy":

        def growth(g: float) -> float:
            return _tvr_measured_growth(epsilon, g, k)
    else:
        raise ValueError(f"example must be 'two_state' or 'tsitsiklis_van_roy'; got {example!r}")
    if growth(1.0) <= 1.0:
        return float("nan")
    lo, hi = 0.0, 1.0
    while hi - lo > 1e-12:
        mid = 0.5 * (lo + hi)
        if growth(mid) > 1.0:
            hi = mid
        else:
            lo = mid
    return hi


# --- Baird's counterexample ---------------------------------------------------------------


def _tidy_weights(
    trajectory: np.ndarray, method: str, beta: float, alpha: float, gamma: float
) -> pd.DataFrame:
    steps, n = trajectory.shape
    return pd.DataFrame(
        {
            "method": method,
            "beta": beta,
            "alpha": alpha,
            "gamma": gamma,
            "step": np.repeat(np.arange(steps), n),
            "component": np.tile(np.arange(1, n + 1), steps),
            "w": trajectory.ravel(),
        }
    )


def run_baird(
    rng: np.random.Generator,
    beta: float = 0.0,
    alpha: float = BAIRD_ALPHA,
    gamma: float = BAIRD_GAMMA,
    n_steps: int = 1000,
) -> pd.DataFrame:
    """Weight trajectories on Baird's problem under the ECM behaviour ``b_beta`` (Fig. 11.2).

    Two learners from S&B's ``w0``: semi-gradient off-policy TD(0) along one sampled
    trajectory of ``b_beta`` (rho = pi / b_beta), and the expected update over the
    behaviour's state distribution ``d_beta`` -- at ``beta = 0`` that distribution is uniform
    and the expected update is S&B's semi-gradient DP, Eq. (11.9).

    Args:
        rng: Random generator of the sampled run.
        beta: ECM weight on the learner, in ``[0, 1]``.
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``(0, 1)``.
        n_steps: TD steps and DP sweeps.

    Returns:
        Tidy rows ``method, beta, alpha, gamma, step, component, w`` (``component`` 1..8 as
        in S&B);
        ``method`` is ``"semi-gradient TD(0)"`` or ``"semi-gradient DP"``.

    Raises:
        ValueError: If an argument is out of range.
    """
    problem = baird_counterexample(gamma)
    b = ecm_behaviour(beta, problem.target, problem.behaviour)
    td = run_off_policy_td(
        rng, problem.mdp, problem.features, problem.target, b, problem.w0, alpha, n_steps
    )
    P_pi, r_pi = policy_chain(problem.mdp, problem.target)
    dp = run_expected_td(
        problem.features,
        behaviour_distribution(problem, beta),
        P_pi,
        r_pi,
        gamma,
        problem.w0,
        alpha,
        n_steps,
    )
    return pd.concat(
        [
            _tidy_weights(td, "semi-gradient TD(0)", beta, alpha, gamma),
            _tidy_weights(dp, "semi-gradient DP", beta, alpha, gamma),
        ],
        ignore_index=True,
    )


def final_weight_norms(weights: pd.DataFrame) -> dict[str, float]:
    """``||w||`` at the last step of each method of a :func:`run_baird` table.

    Returns:
        Method name -> the norm of its final weight vector.
    """
    last = weights[weights["step"] == weights["step"].max()]
    return {
        str(method): float(np.linalg.norm(rows.sort_values("component")["w"].to_numpy()))
        for method, rows in last.groupby("method")
    }


def trajectory_verdict(weights: pd.DataFrame) -> str:
    """What a :func:`run_baird` table shows, in one line: final norms and the expected rate.

    Args:
        weights: Rows of :func:`run_baird` (one ``beta``, ``alpha`` and ``gamma``).

    Returns:
        The final ``||w||`` of each method beside ``||w0||``, and the discrete growth rate
        :func:`expected_growth_rate` of the expected update at ``alpha`` with its verdict
        (bounded iff ``<= 0``).
    """
    beta, alpha, gamma = (float(weights[c].iloc[0]) for c in ("beta", "alpha", "gamma"))
    problem = baird_counterexample(gamma)
    rate = expected_growth_rate(problem, beta, alpha)
    norms = ", ".join(f"{m} {v:.3g}" for m, v in final_weight_norms(weights).items())
    verdict = "stays bounded" if rate <= 0.0 else "grows without bound"
    return (
        f"final ||w||: {norms} (||w0|| = {np.linalg.norm(problem.w0):.3g}). "
        f"Expected update: log max|1 + alpha lambda| = {rate:+.2e} per step, so it {verdict}."
    )


def show_weight_trajectories(
    beta: float, alpha: float, gamma: float, steps: int = 1000, seed: int = 0
) -> tuple[Figure, str]:
    """Re-run both learners on Baird's problem, draw and judge them: notebook 02's widget.

    :func:`run_baird` from ``np.random.default_rng(seed)``, drawn with
    :func:`figure_trajectories` (and shown), and :func:`trajectory_verdict` printed. About
    0.1 s per 1,000 steps plus the drawing.

    Args:
        beta: ECM weight on the learner, in ``[0, 1]``.
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``(0, 1)``.
        steps: TD steps and DP sweeps.
        seed: Seed of the sampled TD(0) run.

    Returns:
        The Figure and the verdict text.

    Raises:
        ValueError: If an argument is out of range.
    """
    import matplotlib.pyplot as plt

    weights = run_baird(np.random.default_rng(seed), beta, alpha, gamma, steps)
    fig = figure_trajectories(
        weights, f"beta = {beta:.2f}, alpha = {alpha:.3g}, gamma = {gamma:.3f}"
    )
    plt.show()
    verdict = trajectory_verdict(weights)
    print(verdict)
    return fig, verdict


def run_beta_sweep(config: DivergenceConfig, seed: int = 0) -> pd.DataFrame:
    """Semi-gradient off-policy TD(0) on Baird's problem for every ``beta`` and run.

    All runs go in lockstep through :func:`priorlab.learners.run_off_policy_td_batch`
    (equal to the reference runner, run by run). Run ``j`` uses the same generator at every
    ``beta`` (common random numbers), from ``SeedSequence(seed).spawn(runs)``.

    Returns:
        Tidy rows ``beta, run, step, w_norm, value_norm`` every ``record_every`` steps:
        ``w_norm = ||w||``, ``value_norm = ||Phi w||`` (the true values are 0, so this is the
        value error; ``w`` is bounded iff it is, since the part of ``w`` with ``Phi w = 0``
        never changes).
    """
    problem = baird_counterexample(config.gamma)
    behaviours = np.stack(
        [ecm_behaviour(b, problem.target, problem.behaviour) for b in config.betas]
    )
    seeds = np.random.SeedSequence(seed).spawn(config.runs)
    rngs = [np.random.default_rng(s) for _ in config.betas for s in seeds]
    records = run_off_policy_td_batch(
        rngs,
        problem.mdp,
        problem.features,
        problem.target,
        np.repeat(behaviours, config.runs, axis=0),
        problem.w0,
        config.alpha,
        config.sweep_steps,
        record_every=config.record_every,
    )
    n_rec = records.shape[1]
    beta = np.repeat(np.asarray(config.betas), config.runs * n_rec)
    run = np.tile(np.repeat(np.arange(config.runs), n_rec), len(config.betas))
    step = np.tile(np.arange(n_rec) * config.record_every, len(config.betas) * config.runs)
    flat = records.reshape(-1, records.shape[2])
    return pd.DataFrame(
        {
            "beta": beta,
            "run": run,
            "step": step,
            "w_norm": np.linalg.norm(flat, axis=1),
            "value_norm": np.linalg.norm(flat @ problem.features.T, axis=1),
        }
    )


def expected_growth_table(config: DivergenceConfig) -> pd.DataFrame:
    """The expected update on Baird's problem for every ``beta``: rates and final norm.

    Returns:
        Rows ``beta, p_solid, rate, rate_discrete, w_norm_final``: the continuous and discrete
        growth rates of :func:`expected_growth_rate`, and ``||w||`` after ``sweep_steps``
        expected updates ``w <- (I + alpha A(beta)) w`` from ``w0`` (the matrix form of
        :func:`priorlab.learners.expected_td_update`; here ``r = 0`` so ``b = 0``).
    """
    problem = baird_counterexample(config.gamma)
    rows = []
    for beta in config.betas:
        A = expected_update_matrix(problem, beta)
        step = np.eye(A.shape[0]) + config.alpha * A
        w_final = np.linalg.matrix_power(step, config.sweep_steps) @ problem.w0
        b = ecm_behaviour(beta, problem.target, problem.behaviour)
        rows.append(
            (
                beta,
                float(b[0, 1]),
                expected_growth_rate(problem, beta),
                expected_growth_rate(problem, beta, config.alpha),
                float(np.linalg.norm(w_final)),
            )
        )
    return pd.DataFrame(rows, columns=["beta", "p_solid", "rate", "rate_discrete", "w_norm_final"])


def bounded_runs(sweep: pd.DataFrame) -> pd.Series:
    """Whether each run of a sweep stayed bounded, indexed by ``(beta, run)``.

    A run counts as bounded when the largest value error ``||Phi w||`` of the second half of
    the run is no larger than the largest of the first half (step 0 included): the envelope
    did not grow. (A single late snapshot would mislead: near the threshold the weights
    oscillate with a period of several thousand steps.)
    """
    half = sweep["step"].max() / 2
    first = sweep[sweep["step"] <= half].groupby(["beta", "run"])["value_norm"].max()
    second = sweep[sweep["step"] > half].groupby(["beta", "run"])["value_norm"].max()
    return (second <= first).rename("bounded")


def summarise_sweep(sweep: pd.DataFrame) -> pd.DataFrame:
    """Per ``beta``: final ``||w||`` across runs and how many runs stayed bounded.

    Returns:
        Rows ``beta, runs, w_norm_median, w_norm_min, w_norm_max, bounded_runs, bounded``
        (:func:`bounded_runs` says what bounded means; ``bounded``: every run was).
    """
    last = sweep["step"].max()
    bounded = bounded_runs(sweep).groupby(level="beta").agg(["sum", "size"])
    final = sweep[sweep["step"] == last].groupby("beta")["w_norm"]
    out = pd.DataFrame(
        {
            "runs": bounded["size"],
            "w_norm_median": final.median(),
            "w_norm_min": final.min(),
            "w_norm_max": final.max(),
            "bounded_runs": bounded["sum"],
        }
    ).reset_index()
    out["bounded"] = out["bounded_runs"] == out["runs"]
    return out


def measured_beta_threshold(summary: pd.DataFrame) -> float:
    """The smallest swept ``beta`` from which on every run stays bounded (at it and above).

    Returns:
        That ``beta``, or ``nan`` if even the largest swept ``beta`` has an unbounded run.
    """
    s = summary.sort_values("beta")
    bounded = s["bounded"].to_numpy()
    if not bounded[-1]:
        return float("nan")
    k = len(bounded)
    while k > 0 and bounded[k - 1]:
        k -= 1
    return float(s["beta"].iloc[k])


def per_run_beta_thresholds(sweep: pd.DataFrame) -> pd.DataFrame:
    """For each run (seed), the smallest swept ``beta`` from which that run stays bounded.

    Every run uses the same generator at every ``beta``, so each run gives its own measured
    threshold; their spread shows how much the sampled threshold depends on the seed.
    :func:`measured_beta_threshold` is their maximum.

    Returns:
        Rows ``run, beta_threshold`` (``nan`` where the run is unbounded at the largest beta).
    """
    flags = bounded_runs(sweep).reset_index()
    rows = []
    for run, part in flags.groupby("run"):
        rows.append((run, measured_beta_threshold(part)))
    return pd.DataFrame(rows, columns=["run", "beta_threshold"])


# --- Figures --------------------------------------------------------------------------------


def figure_baird_star() -> Figure:
    """Baird's star (S&B Fig. 11.1): six upper states, the lower state, both actions.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    xs = np.linspace(-5, 5, 6)
    top, bottom = 2.0, -1.5
    labels = [f"2w{_SUB[i + 1]} + w₈" for i in range(6)]
    for x, label in zip(xs, labels, strict=True):
        ax.add_patch(plt.Circle((x, top), 0.62, fill=False, lw=1.5))
        ax.text(x, top, label, ha="center", va="center", fontsize=9)
        ax.annotate(
            "",
            xy=(0.0, bottom + 0.62),
            xytext=(x, top - 0.62),
            arrowprops={"arrowstyle": "->", "lw": 1.2, "color": "tab:blue"},
        )
    ax.add_patch(plt.Circle((0.0, bottom), 0.7, fill=False, lw=1.5))
    ax.text(0.0, bottom, "w₇ + 2w₈", ha="center", va="center", fontsize=9)
    ax.annotate(
        "",
        xy=(0.45, bottom - 0.55),
        xytext=(-0.45, bottom - 0.55),
        arrowprops={
            "arrowstyle": "->",
            "lw": 1.2,
            "color": "tab:blue",
            "connectionstyle": "arc3,rad=1.2",
        },
    )
    # Dashed: from every state to the six upper states; drawn as a bus above the upper row,
    # fed from the lower state (the upper states reach it directly).
    bus = top + 1.0
    ax.plot([xs[0], xs[-1]], [bus, bus], ls="--", lw=1.2, color="tab:orange")
    for x in xs:
        ax.annotate(
            "",
            xy=(x, top + 0.62),
            xytext=(x, bus),
            arrowprops={"arrowstyle": "->", "lw": 1.2, "ls": "--", "color": "tab:orange"},
        )
    ax.plot([5.9, 5.9, 0.75], [bus, bottom, bottom], ls="--", lw=1.2, color="tab:orange")
    ax.plot([xs[-1], 5.9], [bus, bus], ls="--", lw=1.2, color="tab:orange")
    for i, x in enumerate(xs):
        ax.text(x - 0.75, top + 0.55, str(i + 1), fontsize=8, color="grey")
    ax.text(-0.95, bottom + 0.6, "7", fontsize=8, color="grey")
    ax.text(
        0,
        bus + 0.25,
        "dashed: to one of the six upper states, each w.p. 1/6 (from every state)",
        ha="center",
        fontsize=9,
        color="tab:orange",
    )
    ax.text(
        0,
        bottom - 1.45,
        "solid: to the lower state (from every state)",
        ha="center",
        fontsize=9,
        color="tab:blue",
    )
    ax.text(
        -5.9,
        -0.3,
        "b: dashed 6/7, solid 1/7\nπ: solid always\nreward 0, γ = 0.99",
        fontsize=9,
        ha="left",
        va="top",
    )
    ax.set_xlim(-6, 6.2)
    ax.set_ylim(-3.3, bus + 0.8)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Baird's counterexample (Sutton & Barto Fig. 11.1)")
    fig.tight_layout()
    return fig


def figure_two_state(two_state: pd.DataFrame, tvr: pd.DataFrame) -> Figure:
    """Growth factor per update against ``gamma``: measured (points) and closed form (lines).

    Args:
        two_state: :func:`run_two_state`'s table.
        tvr: :func:`run_tsitsiklis_van_roy`'s table.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4))
    g = two_state[two_state["kind"] == "growth"]
    alpha = g["alpha"].iloc[0]
    ax.plot(g["gamma"], g["closed_form"], color="k", lw=1)
    ax.plot(
        g["gamma"],
        g["w"],
        "o",
        color="k",
        ms=4,
        label=f"w → 2w, TD(0), α = {alpha:g}: 1 + α(2γ − 1)",
    )
    for eps, rows in tvr.groupby("epsilon"):
        line = ax.plot(rows["gamma"], rows["closed_form"], lw=1)[0]
        ax.plot(
            rows["gamma"],
            rows["growth"],
            "s",
            ms=3.5,
            color=line.get_color(),
            label=f"T&VR, LS-DP, ε = {eps:g}: (6 − 4ε)γ/5",
        )
    ax.axhline(1.0, color="grey", ls=":")
    ax.set_xlabel("γ")
    ax.set_ylabel("w(k+1) / w(k)")
    ax.set_title("Growth per update (above 1: divergence)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure_trajectories(weights: pd.DataFrame, title: str | None = None) -> Figure:
    """The components ``w_1..w_8`` against steps, one panel per method (S&B Fig. 11.2 style).

    Where the six upper weights ``w_1..w_6`` are equal all the way, up to round-off (the
    expected update treats the upper states alike; on-policy they are never updated), they are
    drawn as one line, labelled so. Each component keeps its colour across panels, and each
    panel has a legend.

    Args:
        weights: Rows of :func:`run_baird` (one ``beta``).
        title: Figure title (default: the ``beta``).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    methods = list(dict.fromkeys(weights["method"]))
    fig, axes = plt.subplots(1, len(methods), figsize=(5.2 * len(methods), 4.0), squeeze=False)
    for ax, method in zip(axes[0], methods, strict=True):
        table = weights[weights["method"] == method].pivot(
            index="step", columns="component", values="w"
        )
        upper = table[list(_UPPER)].to_numpy()
        if np.allclose(upper, upper[:, :1], rtol=1e-9, atol=1e-12):  # equal up to round-off
            ax.plot(table.index, upper[:, 0], lw=1.2, color="C0", label="w₁ … w₆ (all equal)")
            shown = [c for c in table.columns if c not in _UPPER]
        else:
            shown = list(table.columns)
        for comp in shown:
            ax.plot(table.index, table[comp], lw=1.2, color=f"C{comp - 1}", label=f"w{_SUB[comp]}")
        ax.set_title(method)
        ax.set_xlabel("steps" if "TD" in method else "sweeps")
        ax.axhline(0.0, color="grey", lw=0.5)
        # Below the panel: with eight curves no corner inside is free.
        ax.legend(fontsize=8, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    axes[0][0].set_ylabel("weight")
    beta = weights["beta"].iloc[0]
    fig.suptitle(title or f"Baird's counterexample, ECM weight on the learner beta = {beta:g}")
    # A fixed layout, not tight_layout: that would cost a second full draw on every widget re-run.
    fig.subplots_adjust(left=0.075, right=0.985, top=0.85, bottom=0.26, wspace=0.2)
    return fig


def figure_11_2(weights: pd.DataFrame) -> Figure:
    """S&B Fig. 11.2: off-policy semi-gradient TD(0) and semi-gradient DP diverge (``beta = 0``).

    Args:
        weights: :func:`run_baird` rows at ``beta = 0``.

    Returns:
        The matplotlib Figure.
    """
    return figure_trajectories(
        weights, "Sutton & Barto Fig. 11.2 reproduced: beta = 0, the plain off-policy controller"
    )


def figure_beta_sweep(
    sweep: pd.DataFrame,
    expected: pd.DataFrame,
    measured_threshold: float,
    exact_threshold: float,
) -> Figure:
    """``||w||`` after the sweep's steps against the ECM weight ``beta``, and the exact rates.

    Args:
        sweep: :func:`run_beta_sweep`'s table.
        expected: :func:`expected_growth_table`'s table.
        measured_threshold: :func:`measured_beta_threshold` of the sweep.
        exact_threshold: :func:`beta_threshold_from_eigenvalues` (continuous time).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    last = sweep["step"].max()
    final = sweep[sweep["step"] == last]
    med = final.groupby("beta")["w_norm"].median()
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(7, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    ax.semilogy(
        final["beta"],
        final["w_norm"],
        ".",
        color="tab:blue",
        alpha=0.4,
        ms=5,
        label=f"sampled TD(0), each of {final['run'].nunique()} runs",
    )
    ax.semilogy(med.index, med.to_numpy(), "-", color="tab:blue", label="median")
    ax.semilogy(
        expected["beta"], expected["w_norm_final"], "--", color="k", lw=1, label="expected update"
    )
    w0_norm = float(np.linalg.norm(baird_counterexample().w0))
    ax.axhline(w0_norm, color="grey", ls=":", label="‖w₀‖")
    for a in (ax, ax2):
        a.axvline(exact_threshold, color="k", lw=0.8)
        if np.isfinite(measured_threshold):
            a.axvline(measured_threshold, color="tab:red", lw=0.8, ls="--")
    # Labels in axes coordinates (y), right-aligned against the threshold lines: inside the
    # axes whatever the data limits.
    ax.text(
        exact_threshold,
        0.55,
        f"exact {exact_threshold:.3f} ",
        ha="right",
        va="center",
        fontsize=8,
        transform=ax.get_xaxis_transform(),
    )
    if np.isfinite(measured_threshold):
        ax.text(
            measured_threshold,
            0.45,
            f" measured {measured_threshold:.2f}",
            ha="left",
            va="center",
            color="tab:red",
            fontsize=8,
            transform=ax.get_xaxis_transform(),
        )
    ax.set_ylabel(f"‖w‖ after {last:,} steps")
    ax.set_title("ECM behaviour Mixture([beta, 1 - beta]) over (target, static controller)")
    ax.legend(fontsize=8, loc="lower left")
    ax2.plot(expected["beta"], expected["rate"], "k-", lw=1)
    ax2.axhline(0.0, color="grey", lw=0.5)
    ax2.set_ylabel("max Re λ(A(β))")
    ax2.set_xlabel("beta: ECM weight on the learner (0 = off-policy, 1 = on-policy)")
    fig.tight_layout()
    return fig


# --- reproduce and report -------------------------------------------------------------------


def on_policy_fixed_point(problem: BairdCounterexample) -> np.ndarray:
    """The limit of the expected update from ``w0`` under the on-policy distribution.

    Under the on-policy distribution (all mass on the lower state) ``A = (gamma - 1) x_7 x_7^T``,
    so each update only shrinks the component of ``w`` along ``x_7`` (by the factor
    ``1 - alpha (1 - gamma) ||x_7||^2``): the limit is ``w0`` minus its projection on ``x_7``,
    a solution of ``A w = 0`` (``v(7) = w_7 + 2 w_8 = 0``, the true value).
    """
    x7 = problem.features[6]
    return problem.w0 - (x7 @ problem.w0) / (x7 @ x7) * x7


def on_policy_fixed_point_error(problem: BairdCounterexample, alpha: float, n: int) -> float:
    """``||w_n - w*||`` after ``n`` expected on-policy updates ``w <- (I + alpha A(1)) w``."""
    A = expected_update_matrix(problem, 1.0)
    w_n = np.linalg.matrix_power(np.eye(A.shape[0]) + alpha * A, n) @ problem.w0
    return float(np.linalg.norm(w_n - on_policy_fixed_point(problem)))


def reproduce(
    out_dir: Path,
    options: ReproduceOptions,
    progress: Progress = quiet,
    config: DivergenceConfig | None = None,
) -> dict[str, Any]:
    """Run the divergence experiment and write ``out_dir/divergence/``.

    Args:
        out_dir: Output folder.
        options: ``seed`` and ``runs`` (runs per ``beta``; default ``config.runs``).
        progress: Progress callback.
        config: Settings (default :class:`DivergenceConfig`).

    Returns:
        The summary dict (also written to ``summary.json``).
    """
    from dataclasses import replace

    from priorlab.io import ensure_dir, write_csv, write_figure, write_json

    start = time.perf_counter()
    config = config or DivergenceConfig()
    if options.runs is not None:
        config = replace(config, runs=int(options.runs))
    folder = ensure_dir(Path(out_dir) / NAME)
    problem = baird_counterexample(config.gamma)

    two_state = run_two_state(config)
    tvr = run_tsitsiklis_van_roy(config)
    progress("divergence: two-state and Tsitsiklis-Van Roy examples done")

    rng_fig, rng_on = spawn_generators(options.seed, 2)
    fig_off = run_baird(rng_fig, 0.0, config.alpha, config.gamma, config.figure_steps)
    fig_on = run_baird(rng_on, 1.0, config.alpha, config.gamma, config.on_policy_steps)
    progress("divergence: Fig. 11.2 runs done")

    sweep = run_beta_sweep(config, options.seed)
    expected = expected_growth_table(config)
    table = summarise_sweep(sweep)
    measured = measured_beta_threshold(table)
    per_run = per_run_beta_thresholds(sweep)
    exact = beta_threshold_from_eigenvalues(problem)
    exact_discrete = beta_threshold_from_eigenvalues(problem, config.alpha)
    progress(f"divergence: beta sweep done ({len(config.betas)} betas x {config.runs} runs)")

    norms_off, norms_on = final_weight_norms(fig_off), final_weight_norms(fig_on)
    last = sweep["step"].max()
    at = table.set_index("beta")
    eps = config.tvr_epsilons[len(config.tvr_epsilons) // 2]
    summary: dict[str, Any] = {
        "two_state_alpha": config.two_state_alpha,
        "two_state_gamma": config.two_state_gamma,
        "two_state_growth_factor": two_state_measured_growth(
            config.two_state_alpha, config.two_state_gamma
        ),
        "two_state_growth_factor_closed_form": two_state_growth_factor(
            config.two_state_alpha, config.two_state_gamma
        ),
        "two_state_gamma_threshold_measured": measured_gamma_threshold(
            "two_state", config.two_state_alpha
        ),
        "two_state_gamma_threshold_closed_form": two_state_gamma_threshold(),
        "tvr_epsilon": eps,
        "tvr_gamma_threshold_measured": measured_gamma_threshold("tsitsiklis_van_roy", epsilon=eps),
        "tvr_gamma_threshold_closed_form": tsitsiklis_van_roy_gamma_threshold(eps),
        "gamma": config.gamma,
        "alpha": config.alpha,
        "figure_steps": config.figure_steps,
        "baird_td_norm_fig_11_2": norms_off["semi-gradient TD(0)"],
        "baird_dp_norm_fig_11_2": norms_off["semi-gradient DP"],
        "on_policy_steps": config.on_policy_steps,
        "baird_onpolicy_td_norm": norms_on["semi-gradient TD(0)"],
        "baird_onpolicy_fixed_point": on_policy_fixed_point(problem).tolist(),
        "baird_onpolicy_fixed_point_error": on_policy_fixed_point_error(
            problem, config.alpha, 10 * config.sweep_steps
        ),
        "baird_onpolicy_fixed_point_updates": 10 * config.sweep_steps,
        "sweep_steps": int(last),
        "runs": config.runs,
        "seed": options.seed,
        "baird_td_final_norm": float(at.loc[0.0, "w_norm_median"]),
        "baird_onpolicy_final_norm": float(at.loc[1.0, "w_norm_median"]),
        "beta_threshold": measured,
        "beta_threshold_per_run_min": float(per_run["beta_threshold"].min()),
        "beta_threshold_per_run_median": float(per_run["beta_threshold"].median()),
        "beta_threshold_per_run_max": float(per_run["beta_threshold"].max()),
        "beta_threshold_exact": exact,
        "beta_threshold_exact_discrete_alpha": exact_discrete,
        "beta_threshold_closed_form": beta_threshold_closed_form(config.gamma),
        "betas": list(config.betas),
        "config": {k: v for k, v in asdict(config).items() if k not in ("betas", "gamma_grid")},
    }
    write_csv(folder / "two_state.csv", two_state)
    write_csv(folder / "tsitsiklis_van_roy.csv", tvr)
    write_csv(folder / "figure_11_2.csv", pd.concat([fig_off, fig_on], ignore_index=True))
    write_csv(folder / "beta_sweep.csv", sweep)
    write_csv(folder / "beta_sweep_summary.csv", table)
    write_csv(folder / "expected_update.csv", expected)
    write_figure(folder / "baird_star.png", figure_baird_star())
    write_figure(folder / "two_state.png", figure_two_state(two_state, tvr))
    write_figure(folder / "figure_11_2.png", figure_11_2(fig_off))
    write_figure(
        folder / "on_policy.png",
        figure_trajectories(fig_on, "The same learners on-policy: beta = 1"),
    )
    write_figure(folder / "beta_sweep.png", figure_beta_sweep(sweep, expected, measured, exact))
    progress(f"divergence: written in {time.perf_counter() - start:.1f} s")
    write_json(folder / "summary.json", summary)
    return summary


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """The Markdown section of ``report.md`` for this experiment.

    Args:
        summary: :func:`reproduce`'s summary.
        paper: :func:`priorlab.paper.paper_facts` (the ``divergence`` section holds the claim).

    Returns:
        Markdown text.
    """
    facts = paper.get(NAME, {})
    claim = facts.get("claim", "the ECM alleviates the divergence of strict off-policy controllers")
    section = facts.get("section", "2.4, 3.2")
    s = summary
    gap = s["beta_threshold"] - s["beta_threshold_exact"]
    relation = f"{gap:+.3f} from"
    fig_n, sweep_n = f"{s['figure_steps']:,}", f"{s['sweep_steps']:,}"
    rows = [
        (
            f"w -> 2w: growth per update (alpha {s['two_state_alpha']:g}, "
            f"gamma {s['two_state_gamma']:g})",
            f"{s['two_state_growth_factor']:.6g}",
            f"{s['two_state_growth_factor_closed_form']:.6g}",
        ),
        (
            "w -> 2w: diverges above gamma",
            f"{s['two_state_gamma_threshold_measured']:.6f}",
            f"{s['two_state_gamma_threshold_closed_form']:g}",
        ),
        (
            f"Tsitsiklis & Van Roy (epsilon {s['tvr_epsilon']:g}): diverges above gamma",
            f"{s['tvr_gamma_threshold_measured']:.6f}",
            f"{s['tvr_gamma_threshold_closed_form']:.6f}",
        ),
        (
            f"Baird, off-policy TD(0): ||w|| after {fig_n} steps",
            f"{s['baird_td_norm_fig_11_2']:.4g}",
            "grows without bound (Fig. 11.2)",
        ),
        (
            f"Baird, semi-gradient DP: ||w|| after {fig_n} sweeps",
            f"{s['baird_dp_norm_fig_11_2']:.4g}",
            "grows without bound (Fig. 11.2)",
        ),
        (
            f"Baird, beta = 0 (off-policy): median ||w|| after {sweep_n} steps",
            f"{s['baird_td_final_norm']:.4g}",
            "--",
        ),
        (
            f"Baird, beta = 1 (on-policy): median ||w|| after {sweep_n} steps",
            f"{s['baird_onpolicy_final_norm']:.4g}",
            "bounded",
        ),
        (
            f"smallest beta keeping w bounded, sampled TD(0), {s['runs']} runs",
            f"{s['beta_threshold']:.3g}",
            "--",
        ),
        (
            "the same, run by run (each run its own seed): min / median / max",
            f"{s['beta_threshold_per_run_min']:.3g} / {s['beta_threshold_per_run_median']:.3g} / "
            f"{s['beta_threshold_per_run_max']:.3g}",
            "--",
        ),
        (
            f"the same from the eigenvalues of A(beta) (continuous / alpha = {s['alpha']:g})",
            f"{s['beta_threshold_exact']:.4f} / {s['beta_threshold_exact_discrete_alpha']:.4f}",
            f"{s['beta_threshold_closed_form']:.4f} (worked by hand)",
        ),
    ]
    table = "\n".join(f"| {a} | {b} | {c} |" for a, b, c in rows)
    return f"""## Off-policy divergence and the ECM (Sec. {section})

The paper claims, without an experiment: "{claim}". We show it on the standard examples of
Sutton & Barto (2nd ed., Sec. 11.2); the paper gives no numbers to compare with.

| quantity | ours | closed form / S&B |
| --- | --- | --- |
{table}

![Baird's star](divergence/baird_star.png)
![Fig. 11.2 reproduced](divergence/figure_11_2.png)
![On-policy](divergence/on_policy.png)
![beta sweep](divergence/beta_sweep.png)
![growth factors](divergence/two_state.png)

**What this shows.** Off-policy linear TD(0) and DP diverge on Baird's problem, as the paper's
Sec. 2.4 says, and the cause is the state distribution: the same updates weighted by the
on-policy distribution converge (after {s["baird_onpolicy_fixed_point_updates"]:,} expected
on-policy updates the weights are {s["baird_onpolicy_fixed_point_error"]:.2g} from the
closed-form fixed point, ``w0`` minus its projection on ``x(7)``). Mixing the learner's target
policy into the behaviour with the ECM weight beta moves the behaviour's state distribution
toward the learner's, and from beta = {s["beta_threshold"]:.3g} on (sampled;
{s["beta_threshold_exact"]:.3f} for the expected update) the weights stay bounded: on this
problem the ECM does remove the divergence, as Sec. 3.2 claims.

**What it does not show.** That the ECM removes divergence in general, or in the paper's own
experiments. The bound is problem-specific (on Baird's problem it depends on gamma and falls to
0 for gamma <= 45/51); beta must be large, so the behaviour follows the learner most of the
time -- the opposite of strong guidance by the prior controller; and the target policy here is
fixed, whereas the paper's learner is a Q-learner whose greedy target changes as it learns.
The sampled threshold is measured on a grid of {len(s["betas"])} values of beta (step 0.01 near
the threshold) over {sweep_n} steps and {s["runs"]} runs, so it is known only to that
resolution; it lies {relation} the expected-update threshold. It also depends on the seeds:
run by run the threshold ranges from {s["beta_threshold_per_run_min"]:.3g} to
{s["beta_threshold_per_run_max"]:.3g}, and the all-runs threshold is the largest of these, so
more runs can only raise it. The paper's own experiments
(Sec. 4) are tabular or use a multiplexor, where the question does not arise in this form.
"""
