"""Tests of priorlab.experiments.mdp: Q-learning reaches Q* under both controllers.

The compiled loop and the readable one give the same curves and Q-tables bit for bit.
"""

import json

import numpy as np
import pandas as pd
import pytest

from priorlab.experiments.common import ReproduceOptions
from priorlab.experiments.mdp import (
    QLearningConfig,
    controller_ecm,
    figure_convergence,
    report_section,
    reproduce,
    run_controllers,
    run_q_learning,
    run_q_learning_reference,
    solve_dp,
    summarise,
)
from priorlab.mdp import FiniteMDP, three_state_mdp, value_iteration
from priorlab.paper import paper_facts


def _episodic_mdp() -> FiniteMDP:
    """A stochastic chain 0 -> 1 -> 2 with an absorbing terminal state 2 (episodes end)."""
    P = np.zeros((3, 2, 3))
    R = np.zeros((3, 2, 3))
    P[0, 0, 1], P[0, 0, 0] = 0.7, 0.3
    P[0, 1, 0] = 1.0
    R[0, 1, 0] = 0.1
    P[1, 0, 2], P[1, 0, 0] = 0.6, 0.4
    R[1, 0, 2] = 1.0
    P[1, 1, 1] = 1.0
    P[2, :, 2] = 1.0
    return FiniteMDP(P, R, 0.9, terminal=np.array([False, False, True]))


#: (MDP, config, seed): constant and decaying steps, pure exploration and none, a start away
#: from zero, a run length that is no multiple of ``every``, terminal states.
FORMS_CASES = [
    (three_state_mdp(0.9), QLearningConfig(steps=3_000), 0),
    (three_state_mdp(0.9), QLearningConfig(alpha=0.3, alpha_decay=0.0, steps=2_050), 7),
    (three_state_mdp(0.5), QLearningConfig(gamma=0.5, epsilon=1.0, steps=1_000, every=7), 3),
    (three_state_mdp(0.9), QLearningConfig(epsilon=0.0, q0=5.0, episode_steps=3, steps=999), 11),
    (_episodic_mdp(), QLearningConfig(alpha_decay=1.0, steps=2_000, every=50), 5),
]


@pytest.mark.parametrize("controller", ["on-policy", "off-policy"])
def test_q_learning_within_1e_2_of_q_star(controller):
    """Deterministic transitions, alpha = 1: Q-learning reaches Q* to 1e-2 from samples alone."""
    mdp = three_state_mdp(0.9, travel_success=1.0, push_success=1.0)
    q_star = value_iteration(mdp).q
    config = QLearningConfig(alpha=1.0, alpha_decay=0.0, steps=3_000, every=1_000)
    curve, q = run_q_learning(mdp, q_star, controller, config, np.random.default_rng(0))
    assert np.max(np.abs(q - q_star)) < 1e-2
    assert curve["max_abs_error"].iloc[-1] < 1e-2


@pytest.mark.parametrize("controller", ["on-policy", "off-policy"])
def test_q_learning_error_shrinks_on_the_stochastic_mdp(controller):
    """With stochastic transitions and decaying steps the error falls by two orders of magnitude."""
    mdp = three_state_mdp(0.9)
    q_star = value_iteration(mdp).q
    config = QLearningConfig(steps=20_000, every=10_000)
    curve, _ = run_q_learning(mdp, q_star, controller, config, np.random.default_rng(1))
    assert curve["max_abs_error"].iloc[-1] < curve["max_abs_error"].iloc[0] / 30
    assert curve["greedy_is_optimal"].iloc[-1]
    assert not curve["greedy_is_optimal"].iloc[0]  # all-zero Q: every action ties


@pytest.mark.parametrize("controller", ["on-policy", "off-policy"])
@pytest.mark.parametrize(("mdp", "config", "seed"), FORMS_CASES)
def test_compiled_loop_equals_reference_bit_for_bit(mdp, config, seed, controller):
    """Same generator, same draws: identical curves, Q-tables and generator states after."""
    q_star = value_iteration(mdp.with_gamma(config.gamma)).q
    rng_fast, rng_ref = np.random.default_rng(seed), np.random.default_rng(seed)
    curve, q = run_q_learning(mdp, q_star, controller, config, rng_fast)
    curve_ref, q_ref = run_q_learning_reference(mdp, q_star, controller, config, rng_ref)
    assert curve.equals(curve_ref)
    assert np.array_equal(q, q_ref)
    assert rng_fast.random() == rng_ref.random()  # the same number of draws was made
    assert len(curve) == config.steps // config.every + 1


def test_run_controllers_fast_and_reference_tables_are_equal():
    """The tidy table of both controllers is the same from either loop."""
    config = QLearningConfig(steps=1_500, every=100)
    fast = run_controllers(config, runs=3, seed=2)
    assert fast.equals(run_controllers(config, runs=3, seed=2, fast=False))


def test_fast_loop_checks_parameters_at_the_door():
    """A bad step size is refused by the compiled path as by the reference."""
    mdp = three_state_mdp()
    q_star = value_iteration(mdp).q
    for fast in (True, False):
        with pytest.raises(ValueError, match="alpha"):
            config = QLearningConfig(alpha=0.0)
            run_q_learning(mdp, q_star, "on-policy", config, np.random.default_rng(0), fast)


def test_summarise_mean_and_quantiles_over_runs():
    """Per controller and step: the mean and the 5% and 95% quantiles of the runs (by hand)."""
    curves = pd.DataFrame(
        {
            "controller": ["on-policy"] * 6,
            "run": [0, 1, 2, 0, 1, 2],
            "step": [0, 0, 0, 10, 10, 10],
            "max_abs_error": [1.0, 2.0, 6.0, 0.5, 0.0, 1.0],
        }
    )
    stats = summarise(curves)
    assert list(stats.columns) == ["mean", "low", "high"]
    assert np.allclose(stats.loc[("on-policy", 0)], [3.0, 1.1, 5.6])
    assert np.allclose(stats.loc[("on-policy", 10)], [0.5, 0.05, 0.95])


def test_figure_convergence_band_or_each_run():
    """Band: one mean line per controller; each_run: a thin line per run and a bold mean."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = run_controllers(QLearningConfig(steps=300, every=100), runs=2, seed=0)
    band = figure_convergence(curves)
    assert len(band.axes[0].collections) == 2  # one 5-95% band per controller
    assert len(band.axes[0].get_lines()) == 2
    runs = figure_convergence(curves, each_run=True)
    widths = sorted(line.get_linewidth() for line in runs.axes[0].get_lines())
    assert widths.count(2.2) == 2 and len(widths) == 2 * 2 + 2 + 1
    assert not runs.axes[0].collections
    plt.close("all")


def test_runs_are_reproducible_bit_for_bit():
    """Same seed, same curves."""
    config = QLearningConfig(steps=500, every=100)
    a = run_controllers(config, runs=2, seed=5)
    b = run_controllers(config, runs=2, seed=5)
    assert a.equals(b)
    assert set(a.columns) == {"controller", "run", "step", "max_abs_error", "greedy_is_optimal"}


def test_dp_agreement_and_bad_controller():
    """VI and PI agree; an unknown controller is a ValueError."""
    assert solve_dp(three_state_mdp())["agree"]
    with pytest.raises(ValueError, match="controller"):
        controller_ecm("sideways")


def test_reproduce_writes_summary_and_report_section(tmp_path):
    """Reproduce writes complete files whose summary matches DP."""
    summary = reproduce(tmp_path, ReproduceOptions(seed=0, runs=1))
    on_disk = json.loads((tmp_path / "mdp" / "summary.json").read_text())
    assert on_disk == summary
    assert summary["dp_methods_agree"] is True
    assert summary["pi_star"] == [1, 0, 1]
    for name in ("dp.csv", "q_learning.csv", "q_learning.png"):
        assert (tmp_path / "mdp" / name).stat().st_size > 0
    assert "Q-learning" in report_section(summary, paper_facts())


# -- bad input at the door (audit P21, P22) ---------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("gamma", None, "gamma must be a real number"),
        ("gamma", "0.9", "gamma must be a real number"),
        ("gamma", 0.0, r"gamma must lie in \(0, 1\]"),
        ("alpha", "1", "alpha must be a real number"),
        ("alpha", True, "alpha must be a real number"),
        ("alpha_decay", None, "alpha_decay must be a real number"),
        ("alpha_decay", 1.5, r"alpha_decay must lie in \[0, 1\]"),
        ("epsilon", None, "epsilon must be a real number"),
        ("epsilon", -0.01, r"epsilon must lie in \[0, 1\]"),
        ("q0", float("nan"), "q0 must be a finite real number"),
        ("steps", 250.5, "steps must be an integer >= 1"),
        ("steps", 0, "steps must be an integer >= 1"),
        ("every", "100", "every must be an integer >= 1"),
        ("episode_steps", True, "episode_steps must be an integer >= 1"),
    ],
)
def test_q_learning_config_checks_every_field_at_construction(field, value, match):
    """Each field's type and range is checked when the config is made, never mid-run."""
    with pytest.raises(ValueError, match=match):
        QLearningConfig(**{field: value})


def test_q_learning_config_accepts_values_just_inside():
    """Near misses: gamma 1, epsilon 0 and 1, numpy numbers, steps 1 are accepted as given."""
    cfg = QLearningConfig(
        gamma=1, alpha=np.float64(0.5), epsilon=0, alpha_decay=1.0, steps=np.int64(1), every=1
    )
    assert cfg.gamma == 1 and cfg.steps == 1
    assert QLearningConfig(epsilon=1.0).epsilon == 1.0


def test_run_controllers_caps_runs_like_the_cli():
    """runs above MAX_RUNS is refused before any generator is made; MAX_RUNS itself is fine."""
    from priorlab.checks import MAX_RUNS

    cfg = QLearningConfig(steps=2, every=1)
    with pytest.raises(ValueError, match=rf"runs must lie in 1\.\.{MAX_RUNS} \(.*\); got 1001"):
        run_controllers(cfg, MAX_RUNS + 1, 0)
    with pytest.raises(ValueError, match="runs must lie in"):
        run_controllers(cfg, 10**9, 0)
    with pytest.raises(ValueError, match=rf"runs must lie in 1\.\.{MAX_RUNS} \(.*\); got 0$"):
        run_controllers(cfg, 0, 0)
    rows = run_controllers(cfg, MAX_RUNS, 0)
    assert rows["run"].nunique() == MAX_RUNS
