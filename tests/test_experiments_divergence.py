"""Tests of the divergence experiment: the ECM view, the thresholds, the written outputs."""

import json

import numpy as np
import pandas as pd
import pytest

from priorlab.envs.baird import baird_counterexample
from priorlab.experiments import EXPERIMENTS
from priorlab.experiments import divergence as dv
from priorlab.experiments.common import ReproduceOptions
from priorlab.paper import paper_facts


@pytest.fixture(scope="module")
def problem():
    """S&B's Baird problem."""
    return baird_counterexample()


def test_ecm_behaviour_interpolates_off_and_on_policy(problem):
    """beta = 0 is S&B's b (Fig. 4), beta = 1 the target (Fig. 3), linear in between."""
    b0 = dv.ecm_behaviour(0.0, problem.target, problem.behaviour)
    b1 = dv.ecm_behaviour(1.0, problem.target, problem.behaviour)
    bh = dv.ecm_behaviour(0.5, problem.target, problem.behaviour)
    np.testing.assert_allclose(b0, problem.behaviour)
    np.testing.assert_allclose(b1, problem.target)
    np.testing.assert_allclose(bh[:, 1], 0.5 + 0.5 / 7)
    for beta in (-0.1, 1.1):
        with pytest.raises(ValueError, match="beta"):
            dv.ecm_behaviour(beta, problem.target, problem.behaviour)
    with pytest.raises(ValueError, match="shape"):
        dv.ecm_behaviour(0.5, problem.target, problem.behaviour[:3])


def test_behaviour_distribution(problem):
    """d_beta: p_solid on state 7 and (1 - p_solid) / 6 on each upper state."""
    np.testing.assert_allclose(dv.behaviour_distribution(problem, 0.0), 1 / 7)
    d = dv.behaviour_distribution(problem, 0.3)
    p = 0.3 + 0.7 / 7
    np.testing.assert_allclose(d, [(1 - p) / 6] * 6 + [p])


@pytest.mark.parametrize("gamma", [0.9, 0.95, 0.99])
def test_eigenvalue_threshold_matches_the_closed_form(gamma):
    """Bisection on the eigenvalues of A(beta) finds the hand-worked beta*."""
    p = baird_counterexample(gamma)
    assert dv.beta_threshold_from_eigenvalues(p) == pytest.approx(
        dv.beta_threshold_closed_form(gamma), abs=1e-8
    )


def test_small_gamma_is_stable_even_off_policy():
    """For gamma <= 45/51 the expected update is stable at beta = 0."""
    assert dv.beta_threshold_closed_form(0.85) == 0.0
    assert dv.expected_growth_rate(baird_counterexample(0.85), 0.0) < 0.0
    assert dv.expected_growth_rate(baird_counterexample(0.99), 0.0) > 0.0


def test_rates_and_discrete_threshold(problem):
    """The rate falls through 0 at the threshold; the discrete one lies just above it."""
    exact = dv.beta_threshold_from_eigenvalues(problem)
    assert (
        dv.expected_growth_rate(problem, exact - 0.01)
        > 0
        > dv.expected_growth_rate(problem, exact + 0.01)
    )
    discrete = dv.beta_threshold_from_eigenvalues(problem, alpha=0.01)
    assert exact < discrete < exact + 0.01
    with pytest.raises(ValueError, match="alpha"):
        dv.expected_growth_rate(problem, 0.5, alpha=0.0)


def test_growth_rate_at_beta_one_is_exactly_zero(problem):
    """On-policy the largest eigenvalue is 0 (unvisited upper states): 0.0, not -0.0 or 1e-17."""
    for alpha in (None, 0.01):
        rate = dv.expected_growth_rate(problem, 1.0, alpha)
        assert rate == 0.0 and str(rate) == "0.0"


def test_measured_gamma_thresholds_match_closed_forms():
    """The learner code's growth crosses 1 at gamma = 1/2 and 5 / (6 - 4 eps)."""
    assert dv.measured_gamma_threshold("two_state", alpha=0.2) == pytest.approx(0.5, abs=1e-9)
    assert dv.measured_gamma_threshold("tsitsiklis_van_roy", epsilon=0.1) == pytest.approx(
        5 / 5.6, abs=1e-9
    )
    assert np.isnan(dv.measured_gamma_threshold("tsitsiklis_van_roy", epsilon=0.5))
    assert dv.measured_gamma_threshold("two_state", alpha=0.1, k=3.0) == pytest.approx(
        1 / 3, abs=1e-9
    )
    assert dv.measured_gamma_threshold("tsitsiklis_van_roy", epsilon=0.1, k=3.0) == pytest.approx(
        10 / 11.1, abs=1e-9
    )
    with pytest.raises(ValueError, match="example"):
        dv.measured_gamma_threshold("three_state")


def test_on_policy_fixed_point(problem):
    """w* = w0 minus its projection on x(7) solves A(1) w = 0 and is reached."""
    w_star = dv.on_policy_fixed_point(problem)
    np.testing.assert_allclose(dv.expected_update_matrix(problem, 1.0) @ w_star, 0, atol=1e-12)
    assert dv.on_policy_fixed_point_error(problem, 0.01, 20_000) < 1e-3


def test_summarise_sweep_by_hand():
    """A run whose envelope grows is unbounded; the threshold is the start of the bounded tail."""
    rows = []
    for beta, values in [(0.0, [1, 2, 4, 8]), (0.5, [1, 3, 2, 1.5]), (1.0, [1, 0.5, 0.4, 0.3])]:
        for step, v in enumerate(values):
            rows.append((beta, 0, step, v, v))
    sweep = pd.DataFrame(rows, columns=["beta", "run", "step", "w_norm", "value_norm"])
    table = dv.summarise_sweep(sweep)
    assert table["bounded"].tolist() == [False, True, True]
    assert dv.measured_beta_threshold(table) == 0.5
    table.loc[2, "bounded"] = False
    assert np.isnan(dv.measured_beta_threshold(table))


def test_per_run_thresholds_and_their_maximum():
    """Each run's own threshold; the all-runs threshold is the largest of them."""
    growing, shrinking = [1, 2, 4, 8], [1, 0.5, 0.4, 0.3]
    curves = {
        (0.0, 0): growing,
        (0.0, 1): growing,
        (0.5, 0): growing,
        (0.5, 1): shrinking,
        (1.0, 0): shrinking,
        (1.0, 1): shrinking,
    }
    rows = [
        (beta, run, step, v, v)
        for (beta, run), values in curves.items()
        for step, v in enumerate(values)
    ]
    sweep = pd.DataFrame(rows, columns=["beta", "run", "step", "w_norm", "value_norm"])
    per_run = dv.per_run_beta_thresholds(sweep)
    assert per_run["beta_threshold"].tolist() == [1.0, 0.5]
    assert dv.measured_beta_threshold(dv.summarise_sweep(sweep)) == 1.0


def test_sweep_diverges_at_zero_and_not_at_one():
    """Fixed seeds: beta = 0 grows by orders of magnitude, beta = 1 stays below ||w0||."""
    config = dv.DivergenceConfig(betas=(0.0, 1.0), runs=3, sweep_steps=3000)
    table = dv.summarise_sweep(dv.run_beta_sweep(config, seed=0)).set_index("beta")
    w0 = np.linalg.norm(baird_counterexample().w0)
    assert table.loc[0.0, "w_norm_min"] > 1e3 * w0
    assert table.loc[1.0, "w_norm_max"] < w0
    assert not table.loc[0.0, "bounded"] and table.loc[1.0, "bounded"]


def test_config_checks_at_the_door():
    """Bad settings raise ValueError."""
    with pytest.raises(ValueError, match="betas"):
        dv.DivergenceConfig(betas=(0.0, 0.5, 1.5))
    with pytest.raises(ValueError, match="include 0"):
        dv.DivergenceConfig(betas=(0.5, 1.0))
    with pytest.raises(ValueError, match="multiple"):
        dv.DivergenceConfig(sweep_steps=1050, record_every=100)
    with pytest.raises(ValueError, match="gamma"):
        dv.DivergenceConfig(gamma=1.0)
    with pytest.raises(ValueError, match="on_policy_steps"):
        dv.DivergenceConfig(on_policy_steps=0)


def test_reproduce_writes_summary_figures_and_report(tmp_path):
    """reproduce (small settings) writes the summary keys, CSVs and PNGs; the report reads it."""
    assert "divergence" in EXPERIMENTS
    config = dv.DivergenceConfig(
        betas=(0.0, 0.5, 0.9, 1.0), runs=2, sweep_steps=2000, figure_steps=200
    )
    summary = dv.reproduce(tmp_path, ReproduceOptions(seed=1), config=config)
    folder = tmp_path / "divergence"
    on_disk = json.loads((folder / "summary.json").read_text())
    for key in (
        "two_state_growth_factor",
        "baird_td_final_norm",
        "baird_onpolicy_final_norm",
        "beta_threshold",
    ):
        assert on_disk[key] == pytest.approx(summary[key])
    assert summary["two_state_growth_factor"] == pytest.approx(1.08)
    assert summary["baird_td_final_norm"] > 100 * summary["baird_onpolicy_final_norm"]
    for name in ("figure_11_2.png", "beta_sweep.png", "baird_star.png", "beta_sweep.csv"):
        assert (folder / name).stat().st_size > 0
    text = dv.report_section(on_disk, paper_facts())
    assert "divergence/beta_sweep.png" in text and "does not show" in text


def test_on_policy_run_reaches_the_fixed_point_within_on_policy_steps(problem):
    """10,000 on-policy steps are five time constants 1 / (alpha (1 - gamma) ||x7||^2) = 2,000."""
    config = dv.DivergenceConfig()
    x7 = problem.features[6]
    assert config.on_policy_steps * config.alpha * (1 - config.gamma) * (x7 @ x7) == pytest.approx(
        5
    )
    weights = dv.run_baird(np.random.default_rng(0), 1.0, n_steps=config.on_policy_steps)
    last = weights[
        (weights.step == config.on_policy_steps) & (weights.method == "semi-gradient DP")
    ]
    w_star = dv.on_policy_fixed_point(problem)
    np.testing.assert_allclose(last.sort_values("component").w, w_star, atol=0.02 * 2.4)


def test_trajectory_figure_merges_equal_upper_weights_and_labels_every_panel():
    """DP's w1..w6 coincide: one line, said in the legend; TD's differ: six lines; two legends."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    weights = dv.run_baird(np.random.default_rng(0), 0.0, n_steps=200)
    fig = dv.figure_trajectories(weights)
    td, dp = fig.axes
    assert td.get_legend() is not None and dp.get_legend() is not None
    assert len(td.get_lines()) == 8 + 1  # eight weights and the zero line
    labels = [t.get_text() for t in dp.get_legend().get_texts()]
    assert labels == ["w₁ … w₆ (all equal)", "w₇", "w₈"]
    plt.close(fig)


def test_beta_sweep_threshold_labels_stay_inside_the_axes():
    """The threshold labels sit in axes coordinates, inside [0, 1] vertically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    config = dv.DivergenceConfig(betas=(0.0, 0.9, 1.0), runs=1, sweep_steps=200)
    sweep = dv.run_beta_sweep(config)
    fig = dv.figure_beta_sweep(sweep, dv.expected_growth_table(config), 0.9, 0.839)
    texts = [t for t in fig.axes[0].texts if "exact" in t.get_text() or "measured" in t.get_text()]
    assert len(texts) == 2
    assert all(0.0 < t.get_position()[1] < 1.0 for t in texts)
    plt.close(fig)
