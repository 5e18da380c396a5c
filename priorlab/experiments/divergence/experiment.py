"""Running the divergence experiment: the ECM's behaviour, the small examples, Baird's runs.

The ECM view (Sec. 3.2, 4.2.1): the behaviour is ``Mixture([beta, 1 - beta])`` over (source 0)
the learner's target policy and (source 1) the static controller, S&B's behaviour policy
(:func:`ecm_behaviour`), with the state distribution :func:`behaviour_distribution`.

The runs return tidy DataFrames and draw nothing: :func:`run_two_state` and
:func:`run_tsitsiklis_van_roy` (the growth factors of S&B's two small examples, measured by the
learner code), :func:`run_baird` (S&B Fig. 11.2 at any ``beta``) and :func:`run_beta_sweep`.
The sampled TD(0) runs go through :func:`run_baird_td`, which calls the compiled twin
(:mod:`.kernel`) of the readable reference :func:`priorlab.learners.linear.run_off_policy_td`
and gives its numbers bit for bit (tested).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd

from priorlab.checks import check_seed
from priorlab.ecm.mixture import Mixture
from priorlab.envs.baird import (
    BAIRD_ALPHA,
    BAIRD_GAMMA,
    BairdCounterexample,
    baird_counterexample,
)
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_features,
    tsitsiklis_van_roy_growth_factor,
    tsitsiklis_van_roy_mdp,
    two_state_features,
    two_state_growth_factor,
)
from priorlab.experiments.divergence.kernel import off_policy_td
from priorlab.experiments.divergence.sweep import TWO_STATE_STABLE_GAMMA, DivergenceConfig
from priorlab.learners.linear import (
    least_squares_dp_step,
    policy_chain,
    run_expected_td,
    semi_gradient_td_update,
    stationary_distribution,
)
from priorlab.sampling import check_rng

__all__ = [
    "ecm_behaviour",
    "behaviour_distribution",
    "two_state_measured_growth",
    "run_two_state",
    "run_tsitsiklis_van_roy",
    "measured_gamma_threshold",
    "run_baird_td",
    "run_baird",
    "run_beta_sweep",
]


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

    Args:
        problem: Baird's problem.
        beta: ECM weight on the learner, in ``[0, 1]``.

    Returns:
        ``d_beta``, shape ``(7,)``.

    Raises:
        ValueError: If ``beta`` is outside ``[0, 1]``.
    """
    b = ecm_behaviour(beta, problem.target, problem.behaviour)
    return stationary_distribution(policy_chain(problem.mdp, b)[0])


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

    Args:
        config: The settings (``two_state_*`` and ``gamma_grid``).

    Returns:
        Tidy rows ``kind, gamma, alpha, step, w, closed_form``: ``kind = "trajectory"`` for
        ``w_t`` over ``two_state_steps`` updates at ``gamma = two_state_gamma`` and at
        ``gamma = 0.4``, and ``kind = "growth"`` for one update's factor (``step = 1``) at each
        ``gamma`` of ``gamma_grid``; ``closed_form`` is ``(1 + alpha (2 gamma - 1))^step``.
    """
    alpha = config.two_state_alpha
    x = two_state_features()
    rows = []
    for gamma in (config.two_state_gamma, TWO_STATE_STABLE_GAMMA):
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

    Args:
        config: The settings (``tvr_epsilons`` and ``gamma_grid``).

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
    growth: Callable[[float], float]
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


def run_baird_td(
    rngs: Sequence[np.random.Generator],
    betas: Sequence[float],
    alpha: float = BAIRD_ALPHA,
    gamma: float = BAIRD_GAMMA,
    n_steps: int = 1000,
    record_every: int = 1,
) -> np.ndarray:
    """Semi-gradient off-policy TD(0) on Baird's problem, one run per generator (fast form).

    Run ``r`` follows the ECM behaviour ``b_beta`` at ``beta = betas[r]`` with ``rngs[r]``
    from S&B's ``w0`` and start distribution (uniform), and equals
    ``run_off_policy_td(rngs[r], problem.mdp, problem.features, problem.target, b_beta,
    problem.w0, alpha, n_steps)[::record_every]`` bit for bit
    (:func:`priorlab.learners.linear.run_off_policy_td`, the reference form).

    Args:
        rngs: One generator per run.
        betas: The ECM weight on the learner of each run, in ``[0, 1]``.
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``(0, 1)``.
        n_steps: Updates per run, ``>= 0``.
        record_every: Keep ``w`` every this many steps (``n_steps`` must be a multiple).

    Returns:
        ``w`` at steps ``0, record_every, ..., n_steps``: shape
        ``(len(rngs), n_steps // record_every + 1, 8)``.

    Raises:
        ValueError: If an entry of ``rngs`` is not a ``np.random.Generator`` (or ``rngs`` is
            not a sequence), an argument is out of range, or ``rngs`` and ``betas`` differ in
            length.
    """
    if not isinstance(rngs, Sequence):
        raise ValueError(
            "rngs must be a sequence with one np.random.Generator per run (for example [rng]); "
            f"got {type(rngs).__name__}"
        )
    for r, rng in enumerate(rngs):
        check_rng(rng, f"rngs[{r}]")
    if len(rngs) != len(betas):
        raise ValueError(f"one beta per generator; got {len(betas)} betas, {len(rngs)} rngs")
    if not float(alpha) > 0.0:
        raise ValueError(f"alpha must be > 0; got {alpha}")
    n_steps, record_every = int(n_steps), int(record_every)
    if n_steps < 0 or record_every < 1 or n_steps % record_every:
        raise ValueError(
            f"n_steps ({n_steps}) must be >= 0 and a multiple of record_every ({record_every}) >= 1"
        )
    problem = baird_counterexample(gamma)
    mdp = problem.mdp
    behaviours = {b: ecm_behaviour(b, problem.target, problem.behaviour) for b in set(betas)}
    out = np.empty((len(rngs), n_steps // record_every + 1, problem.w0.size))
    for r, (rng, beta) in enumerate(zip(rngs, betas, strict=True)):
        off_policy_td(
            rng,
            mdp.P,
            mdp.R,
            mdp.terminal,
            mdp.gamma,
            problem.features,
            problem.target,
            behaviours[beta],
            problem.start,
            problem.w0,
            float(alpha),
            n_steps,
            record_every,
            out[r],
        )
    return out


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
    trajectory of ``b_beta`` (rho = pi / b_beta; :func:`run_baird_td`), and the expected
    update over the behaviour's state distribution ``d_beta`` -- at ``beta = 0`` that
    distribution is uniform and the expected update is S&B's semi-gradient DP, Eq. (11.9).

    Args:
        rng: Random generator of the sampled run.
        beta: ECM weight on the learner, in ``[0, 1]``.
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``(0, 1)``.
        n_steps: TD steps and DP sweeps.

    Returns:
        Tidy rows ``method, beta, alpha, gamma, step, component, w`` (``component`` 1..8 as
        in S&B); ``method`` is ``"semi-gradient TD(0)"`` or ``"semi-gradient DP"``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or an argument is out of range.
    """
    check_rng(rng)
    problem = baird_counterexample(gamma)
    td = run_baird_td([rng], [_check_beta(beta)], alpha, gamma, n_steps)[0]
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


def run_beta_sweep(config: DivergenceConfig, seed: int = 0) -> pd.DataFrame:
    """Semi-gradient off-policy TD(0) on Baird's problem for every ``beta`` and run.

    Run ``j`` uses the same generator at every ``beta`` (common random numbers), from
    ``SeedSequence(seed).spawn(runs)``; the runs go through :func:`run_baird_td`.

    Args:
        config: The settings (``betas``, ``runs``, ``sweep_steps``, ``record_every``, ...).
        seed: The base seed, an integer >= 0.

    Returns:
        Tidy rows ``beta, run, step, w_norm, value_norm`` every ``record_every`` steps:
        ``w_norm = ||w||``, ``value_norm = ||Phi w||`` (the true values are 0, so this is the
        value error; ``w`` is bounded iff it is, since the part of ``w`` with ``Phi w = 0``
        never changes).

    Raises:
        ValueError: If ``seed`` is not an integer >= 0 (``None`` would draw fresh entropy, a
            different sweep every call), or a setting is out of range.
    """
    seed = check_seed(seed)
    problem = baird_counterexample(config.gamma)
    seeds = np.random.SeedSequence(seed).spawn(config.runs)
    rngs = [np.random.default_rng(s) for _ in config.betas for s in seeds]
    records = run_baird_td(
        rngs,
        np.repeat(np.asarray(config.betas), config.runs).tolist(),
        config.alpha,
        config.gamma,
        config.sweep_steps,
        config.record_every,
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
