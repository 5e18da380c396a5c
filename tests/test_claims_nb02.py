"""Notebook 02's claims about its numbers, checked with the same library calls and configs.

The notebook prints these numbers, and its computed prose (:mod:`priorlab.narration.nb02`) states
them for the run it made; at the stored settings (seed 0, S&B's set-up) they are the ones below.
It asserts nothing itself, so that a student who changes a seed or a parameter meets no
AssertionError (tests/test_prose_nb02.py runs it with other settings).
"""

import numpy as np
import pytest

from priorlab.envs.baird import baird_counterexample
from priorlab.experiments import divergence as dv
from priorlab.experiments.mdp import QLearningConfig, run_controllers


def test_tabular_recall_closes_the_gap():
    """Sec. 1: 3,000 steps shrink max |Q - Q*| more than tenfold under both controllers."""
    curves = run_controllers(QLearningConfig(steps=3000), runs=1, seed=0)
    first = curves[curves.step == 0].set_index("controller")["max_abs_error"]
    last = curves[curves.step == 3000].set_index("controller")["max_abs_error"]
    assert (last < first / 10).all()


def test_recall_step_size_is_the_stated_one():
    """Sec. 1: notebook 01's step is alpha_n = 1 / n^0.6, not a constant."""
    config = QLearningConfig()
    assert (config.alpha, config.alpha_decay) == (1.0, 0.6)


def test_two_state_diverges_exactly_above_one_half_for_alpha_up_to_one():
    """Sec. 2: for alpha in (0, 1], |1 + alpha (2 gamma - 1)| > 1 iff gamma > 1/2.

    Below 1/2 the factor lies in [0, 1); only alpha > 2 / (1 - 2 gamma) pushes it below -1.
    """
    from priorlab.envs.counterexamples import two_state_growth_factor

    for alpha in (0.01, 0.1, 0.5, 1.0):
        for gamma in np.linspace(0.0, 0.99, 100):
            factor = two_state_growth_factor(alpha, gamma)
            assert (abs(factor) > 1) == (gamma > 0.5), (alpha, gamma)
            if gamma < 0.5:
                assert 0.0 <= factor < 1.0
    assert two_state_growth_factor(2.5, 0.0) < -1  # a step far above 1 flips and grows


def test_learner_updates_are_the_closed_forms():
    """Sec. 3: the learner's w -> 2w and T&VR steps equal the closed forms at every gamma."""
    config = dv.DivergenceConfig()
    two_state = dv.run_two_state(config)
    growth = two_state[two_state.kind == "growth"]
    assert np.allclose(growth.w, growth.closed_form)
    tvr = dv.run_tsitsiklis_van_roy(config)
    assert np.allclose(tvr.growth, tvr.closed_form)
    traj = two_state[(two_state.kind == "trajectory") & (two_state.gamma == 0.9)]
    assert traj.w.iloc[-1] == pytest.approx(1.08**50)


@pytest.fixture(scope="module")
def baird_runs():
    """The notebook's Fig. 11.2 run (beta 0) and on-policy run (beta 1), same seeds."""
    config = dv.DivergenceConfig()
    rng_fig, rng_on = np.random.SeedSequence(0).spawn(2)
    off = dv.run_baird(np.random.default_rng(rng_fig), beta=0.0, n_steps=config.figure_steps)
    on = dv.run_baird(np.random.default_rng(rng_on), beta=1.0, n_steps=config.on_policy_steps)
    return off, on


def test_off_policy_diverges(baird_runs):
    """Sec. 5: after 1,000 updates both learners' ||w|| is over 30 times ||w0|| (about 42)."""
    w0 = np.linalg.norm(baird_counterexample().w0)
    assert all(v > 30 * w0 for v in dv.final_weight_norms(baird_runs[0]).values())


def test_on_policy_converges_with_the_stated_time_constant(baird_runs):
    """Sec. 5: ||w|| ends below ||w0||; v(7) of the expected update shrinks by c per update."""
    problem = baird_counterexample()
    on = baird_runs[1]
    assert all(v < np.linalg.norm(problem.w0) for v in dv.final_weight_norms(on).values())
    dp = on[on.method == "semi-gradient DP"].pivot(index="step", columns="component", values="w")
    v7 = dp.to_numpy() @ problem.features[6]
    x7 = problem.features[6]
    c = 1 - problem.alpha * (1 - problem.gamma) * (x7 @ x7)
    assert c == pytest.approx(1 - 5e-4)
    assert v7[1000] / v7[0] == pytest.approx(c**1000)
    assert v7[1000] / v7[0] > 0.5  # 'after 1,000 steps most of the way is still to go'
    assert abs(v7[-1] / v7[0]) < 0.01  # '10,000 steps leave less than 1% of v(7)'
    factors = v7[1:] / v7[:-1]
    assert np.allclose(factors, c)  # 'one constant factor per update'
    upper = on[(on.method == "semi-gradient TD(0)") & on.component.between(1, 6)]
    last = upper[upper.step == upper.step.max()].set_index("component")["w"]
    assert [k for k, w in last.items() if w != 1.0] == [5]  # 'here w_5'
    assert dv.on_policy_fixed_point_error(problem, alpha=0.01, n=100_000) < 1e-6


@pytest.fixture(scope="module")
def sweep():
    """The notebook's beta sweep, seed 0."""
    return dv.run_beta_sweep(dv.DivergenceConfig(), seed=0)


def test_beta_threshold_measured_and_exact(sweep):
    """Sec. 7: bounded from 0.85 (seed 0), 0.8394 exactly, run by run 0.83-0.85."""
    problem = baird_counterexample()
    table = dv.summarise_sweep(sweep).set_index("beta")
    assert not table.loc[0.0, "bounded"] and table.loc[1.0, "bounded"]
    measured = dv.measured_beta_threshold(dv.summarise_sweep(sweep))
    exact = dv.beta_threshold_from_eigenvalues(problem)
    assert exact == pytest.approx(dv.beta_threshold_closed_form(0.99), abs=1e-8)
    assert round(exact, 4) == 0.8394
    assert exact <= measured <= exact + 0.05
    assert measured == pytest.approx(0.85)
    per_run = dv.per_run_beta_thresholds(sweep).beta_threshold
    assert per_run.min() == pytest.approx(0.83) and per_run.max() == pytest.approx(0.85)


@pytest.mark.parametrize("seed", [1, 2])
def test_other_base_seeds(seed):
    """Sec. 7: all ten runs bounded from 0.87 with base seeds 1 and 2."""
    config = dv.DivergenceConfig()
    table = dv.summarise_sweep(dv.run_beta_sweep(config, seed=seed))
    assert dv.measured_beta_threshold(table) == pytest.approx(0.87)


def test_mean_reward_term_is_zero_on_baird():
    """Sec. 6: Baird's rewards are 0, so r-bar = 0: the mean update is w <- (I + alpha A) w."""
    problem = baird_counterexample()
    assert not np.any(problem.mdp.R)
    d = dv.behaviour_distribution(problem, 0.0)
    r_pi = (problem.target * problem.mdp.expected_reward).sum(axis=1)
    assert not np.any(problem.features.T @ np.diag(d) @ r_pi)


def test_small_gamma_makes_even_the_off_policy_controller_stable():
    """Sec. 8 (after Question 5): below 45/51 ~ 0.88 even beta = 0 is stable; above it grows."""
    assert dv.expected_growth_rate(baird_counterexample(0.88), 0.0) <= 0
    assert dv.expected_growth_rate(baird_counterexample(0.885), 0.0) > 0
    assert dv.beta_threshold_closed_form(0.88) == 0.0
    assert 45 / 51 == pytest.approx(0.8824, abs=1e-4)
