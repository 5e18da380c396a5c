"""Tests of the linear value learners against hand-computed cases (S&B Sec. 9.4, 11.2)."""

import numpy as np
import pytest

from priorlab.envs.baird import baird_counterexample
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_features,
    tsitsiklis_van_roy_growth_factor,
    tsitsiklis_van_roy_mdp,
    two_state_features,
    two_state_growth_factor,
)
from priorlab.learners.linear import (
    expected_td_matrix,
    expected_td_update,
    importance_ratio,
    least_squares_dp_step,
    policy_chain,
    run_expected_td,
    run_off_policy_td,
    semi_gradient_td_update,
    stationary_distribution,
    td_error,
)


def test_td_error_and_update_by_hand():
    """delta = r + gamma x'.w - x.w; w' = w + alpha rho delta x."""
    w = np.array([1.0, 2.0])
    x_t, x_tp1 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    assert td_error(w, x_t, 0.5, x_tp1, 0.9) == pytest.approx(0.5 + 1.8 - 1.0)
    assert td_error(w, x_t, 0.5, x_tp1, 0.9, terminal=True) == pytest.approx(-0.5)
    new = semi_gradient_td_update(w, x_t, 0.5, x_tp1, 0.9, alpha=0.1, rho_t=2.0)
    np.testing.assert_allclose(new, [1.0 + 0.1 * 2.0 * 1.3, 2.0])
    np.testing.assert_array_equal(w, [1.0, 2.0])  # pure: the input is not modified
    assert importance_ratio(1.0, 1 / 7) == pytest.approx(7.0)


def test_two_state_update_is_the_closed_form_growth():
    """One TD(0) update on the w -> 2w transition multiplies w by 1 + alpha (2 gamma - 1)."""
    x = two_state_features()
    for alpha, gamma in [(0.1, 0.9), (0.5, 0.3), (0.01, 0.99)]:
        w = semi_gradient_td_update(np.array([3.0]), x[0], 0.0, x[1], gamma, alpha)
        assert w[0] == pytest.approx(3.0 * two_state_growth_factor(alpha, gamma))


def test_least_squares_dp_matches_tsitsiklis_van_roy():
    """The least-squares DP step on T&VR's chain is (6 - 4 eps) gamma / 5 times w."""
    for eps, gamma in [(0.1, 0.99), (0.2, 0.5)]:
        mdp = tsitsiklis_van_roy_mdp(eps, gamma)
        P_pi, r_pi = policy_chain(mdp, np.zeros(3, dtype=int))
        w = least_squares_dp_step(
            np.array([2.0]), tsitsiklis_van_roy_features(), np.full(3, 1 / 3), P_pi, r_pi, gamma
        )
        assert w[0] == pytest.approx(2.0 * tsitsiklis_van_roy_growth_factor(eps, gamma))


def test_expected_update_equals_matrix_form():
    """expected_td_update(w) = w + alpha (A w + b) with a random model."""
    rng = np.random.default_rng(0)
    phi = rng.normal(size=(4, 3))
    P = rng.random((4, 4))
    P /= P.sum(axis=1, keepdims=True)
    r, d, w = rng.normal(size=4), np.array([0.1, 0.2, 0.3, 0.4]), rng.normal(size=3)
    A, b = expected_td_matrix(phi, d, P, r, 0.9)
    np.testing.assert_allclose(
        expected_td_update(w, phi, d, P, r, 0.9, 0.05), w + 0.05 * (A @ w + b)
    )


def test_stationary_distribution():
    """Baird's behaviour chain is uniform; a two-class chain is rejected."""
    problem = baird_counterexample()
    P_b, _ = policy_chain(problem.mdp, problem.behaviour)
    np.testing.assert_allclose(stationary_distribution(P_b), 1 / 7)
    P_pi, _ = policy_chain(problem.mdp, problem.target)
    np.testing.assert_allclose(stationary_distribution(P_pi), np.eye(7)[6], atol=1e-12)
    with pytest.raises(ValueError, match="more than one"):
        stationary_distribution(np.eye(2))
    with pytest.raises(ValueError, match="stochastic"):
        stationary_distribution(np.array([[0.5, 0.4], [0.0, 1.0]]))


def test_off_policy_td_diverges_on_baird():
    """S&B's b: ||w|| grows far past ||w0|| in 1000 steps, for several seeds."""
    p = baird_counterexample()
    for seed in range(3):
        traj = run_off_policy_td(
            np.random.default_rng(seed), p.mdp, p.features, p.target, p.behaviour, p.w0, 0.01, 1000
        )
        assert traj.shape == (1001, 8)
        assert np.linalg.norm(traj[-1]) > 10 * np.linalg.norm(p.w0)


def test_on_policy_td_converges_to_the_fixed_point():
    """On-policy from state 7: w -> w0 minus its projection on x(7), the solution of A w = 0."""
    p = baird_counterexample()
    start = np.eye(7)[6]
    traj = run_off_policy_td(
        np.random.default_rng(0), p.mdp, p.features, p.target, p.target, p.w0, 0.5, 2000, start
    )
    x7 = p.features[6]
    w_star = p.w0 - (x7 @ p.w0) / (x7 @ x7) * x7
    np.testing.assert_allclose(traj[-1], w_star, atol=1e-6)
    assert x7 @ traj[-1] == pytest.approx(0.0, abs=1e-6)


def test_semi_gradient_dp_diverges_off_policy_and_converges_on_policy():
    """Uniform d (S&B Eq. 11.9) grows; d on state 7 (on-policy) shrinks v(7) geometrically."""
    p = baird_counterexample()
    P_pi, r_pi = policy_chain(p.mdp, p.target)
    off = run_expected_td(p.features, np.full(7, 1 / 7), P_pi, r_pi, 0.99, p.w0, 0.01, 1000)
    assert np.linalg.norm(off[-1]) > 10 * np.linalg.norm(p.w0)
    on = run_expected_td(p.features, np.eye(7)[6], P_pi, r_pi, 0.99, p.w0, 0.01, 10)
    v7 = on @ p.features[6]
    np.testing.assert_allclose(v7[1:] / v7[:-1], 1 - 0.01 * (1 - 0.99) * 5)


def test_same_seed_same_numbers():
    """Randomness comes only from the passed generator."""
    p = baird_counterexample()

    def run(seed):
        rng = np.random.default_rng(seed)
        return run_off_policy_td(rng, p.mdp, p.features, p.target, p.behaviour, p.w0, 0.01, 200)

    np.testing.assert_array_equal(run(5), run(5))
    assert not np.array_equal(run(5), run(6))


def test_bad_arguments_raise_value_error():
    """Shapes, coverage, step sizes and distributions are checked at the door."""
    p = baird_counterexample()
    rng = np.random.default_rng(0)
    args = (p.mdp, p.features, p.target, p.behaviour, p.w0)
    with pytest.raises(ValueError, match="alpha"):
        run_off_policy_td(rng, *args, 0.0, 10)
    with pytest.raises(ValueError, match="n_steps"):
        run_off_policy_td(rng, *args, 0.01, -1)
    with pytest.raises(ValueError, match="features"):
        run_off_policy_td(rng, p.mdp, p.features[:3], p.target, p.behaviour, p.w0, 0.01, 10)
    with pytest.raises(ValueError, match="w0"):
        run_off_policy_td(rng, p.mdp, p.features, p.target, p.behaviour, p.w0[:3], 0.01, 10)
    dashed_only = np.tile([1.0, 0.0], (7, 1))
    with pytest.raises(ValueError, match="coverage"):
        run_off_policy_td(rng, p.mdp, p.features, p.target, dashed_only, p.w0, 0.01, 10)
    with pytest.raises(ValueError, match="start"):
        run_off_policy_td(rng, *args, 0.01, 10, np.ones(7))
    with pytest.raises(ValueError, match="d must be"):
        expected_td_matrix(p.features, np.ones(7), np.eye(7), np.zeros(7), 0.9)
