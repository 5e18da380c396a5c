"""The compiled TD(0) loop of the divergence experiment against the readable reference.

The kernel (priorlab.experiments.divergence.kernel) must give the weights of
:func:`priorlab.learners.linear.run_off_policy_td` bit for bit, on Baird's problem at several
``beta``, ``alpha``, ``gamma`` and seeds, and on a chain with a terminal state (the restart
branch); and the compiled twins of the update and the TD error it calls give the reference
functions' numbers on a hand-computed case.
"""

import numpy as np
import pytest

from priorlab.envs.baird import baird_counterexample
from priorlab.envs.counterexamples import tsitsiklis_van_roy_features, tsitsiklis_van_roy_mdp
from priorlab.experiments import divergence as dv
from priorlab.experiments.divergence import kernel
from priorlab.learners.linear import (
    run_off_policy_td,
    semi_gradient_td_update,
    td_error,
)


@pytest.mark.parametrize("update", [semi_gradient_td_update, kernel._semi_gradient_td_update])
def test_update_by_hand_in_both_forms(update):
    """w' = w + alpha rho (r + gamma x'.w - x.w) x: (1, 2) -> (1 + 0.1 * 2 * 1.3, 2)."""
    w = np.array([1.0, 2.0])
    x_t, x_tp1 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    new = update(w, x_t, 0.5, x_tp1, 0.9, 0.1, 2.0, False)
    np.testing.assert_allclose(new, [1.0 + 0.1 * 2.0 * 1.3, 2.0])
    np.testing.assert_array_equal(w, [1.0, 2.0])  # pure: the input is not modified
    terminal = update(w, x_t, 0.5, x_tp1, 0.9, 0.1, 1.0, True)  # target r alone
    np.testing.assert_allclose(terminal, [1.0 + 0.1 * (0.5 - 1.0), 2.0])


@pytest.mark.parametrize("update", [semi_gradient_td_update, kernel._semi_gradient_td_update])
def test_update_in_place_in_both_forms(update):
    """With ``out=w`` the same step is written into ``w`` (as the compiled loop does)."""
    w = np.array([1.0, 2.0])
    x_t, x_tp1 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    assert update(w, x_t, 0.5, x_tp1, 0.9, 0.1, 2.0, False, w) is None
    np.testing.assert_allclose(w, [1.0 + 0.1 * 2.0 * 1.3, 2.0])


@pytest.mark.parametrize("error", [td_error, kernel._td_error])
def test_td_error_by_hand_in_both_forms(error):
    """delta = r + gamma x'.w - x.w = 0.5 + 0.9 * 2 - 1 = 1.3, and r - x.w when terminal."""
    w = np.array([1.0, 2.0])
    x_t, x_tp1 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    assert error(w, x_t, 0.5, x_tp1, 0.9, False) == pytest.approx(1.3)
    assert error(w, x_t, 0.5, x_tp1, 0.9, True) == pytest.approx(-0.5)


@pytest.mark.parametrize(
    ("seed", "beta", "alpha", "gamma"),
    [(0, 0.0, 0.01, 0.99), (1, 0.5, 0.01, 0.99), (2, 1.0, 0.01, 0.99), (3, 0.87, 0.05, 0.9)],
)
def test_baird_runs_equal_the_reference_bit_for_bit(seed, beta, alpha, gamma):
    """run_baird_td (the kernel) = run_off_policy_td at every step, and every 50th step."""
    p = baird_counterexample(gamma)
    b = dv.ecm_behaviour(beta, p.target, p.behaviour)
    ref = run_off_policy_td(
        np.random.default_rng(seed), p.mdp, p.features, p.target, b, p.w0, alpha, 1500
    )
    fast = dv.run_baird_td([np.random.default_rng(seed)], [beta], alpha, gamma, 1500)
    np.testing.assert_array_equal(fast[0], ref)
    every = dv.run_baird_td([np.random.default_rng(seed)], [beta], alpha, gamma, 1500, 50)
    np.testing.assert_array_equal(every[0], ref[::50])


def test_runs_in_one_call_are_independent():
    """Run r of a call equals the same run alone: each run reads only its own generator."""
    betas = [0.0, 0.9, 0.9, 1.0]
    together = dv.run_baird_td([np.random.default_rng(s) for s in range(4)], betas, n_steps=300)
    for r, beta in enumerate(betas):
        alone = dv.run_baird_td([np.random.default_rng(r)], [beta], n_steps=300)
        np.testing.assert_array_equal(together[r], alone[0])


def test_terminal_states_restart_as_in_the_reference():
    """On Tsitsiklis & Van Roy's chain (a terminal state) the kernel restarts like the reference."""
    mdp = tsitsiklis_van_roy_mdp(0.2, 0.9)
    features = tsitsiklis_van_roy_features()
    policy = np.zeros((mdp.n_states, mdp.n_actions))
    policy[:, 0] = 1.0
    start = np.array([0.5, 0.5, 0.0])
    w0 = np.array([1.0])
    for seed in (4, 5):
        ref = run_off_policy_td(
            np.random.default_rng(seed), mdp, features, policy, policy, w0, 0.1, 400, start
        )
        assert np.any(mdp.terminal), "the chain must have a terminal state"
        out = np.empty_like(ref)
        kernel.off_policy_td(
            np.random.default_rng(seed),
            mdp.P,
            mdp.R,
            mdp.terminal,
            mdp.gamma,
            features,
            policy,
            policy,
            start,
            w0,
            0.1,
            400,
            1,
            out,
        )
        np.testing.assert_array_equal(out, ref)


def test_run_baird_td_checks_at_the_door():
    """Bad arguments raise ValueError naming what was wrong."""
    rng = [np.random.default_rng(0)]
    with pytest.raises(ValueError, match="one beta per generator"):
        dv.run_baird_td(rng, [0.0, 1.0])
    with pytest.raises(ValueError, match="alpha"):
        dv.run_baird_td(rng, [0.0], alpha=0.0)
    with pytest.raises(ValueError, match="multiple"):
        dv.run_baird_td(rng, [0.0], n_steps=1050, record_every=100)
    with pytest.raises(ValueError, match="beta"):
        dv.run_baird_td(rng, [1.5])
    with pytest.raises(ValueError, match="gamma"):
        dv.run_baird_td(rng, [0.0], gamma=1.0)


def test_sweep_equals_the_reference_run_by_run():
    """The sweep's runs equal the library's reference, run_off_policy_td, exactly."""
    config = dv.DivergenceConfig(betas=(0.0, 0.85, 1.0), runs=3, sweep_steps=600, record_every=50)
    p = baird_counterexample(config.gamma)
    seeds = np.random.SeedSequence(7).spawn(config.runs)
    behaviours = [dv.ecm_behaviour(b, p.target, p.behaviour) for b in config.betas]
    ref = np.stack(
        [
            run_off_policy_td(
                np.random.default_rng(s),
                p.mdp,
                p.features,
                p.target,
                behaviour,
                p.w0,
                config.alpha,
                config.sweep_steps,
            )[:: config.record_every]
            for behaviour in behaviours
            for s in seeds
        ]
    )
    sweep = dv.run_beta_sweep(config, seed=7)
    np.testing.assert_array_equal(sweep["w_norm"], np.linalg.norm(ref.reshape(-1, 8), axis=1))
