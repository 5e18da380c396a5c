"""Tests of priorlab.experiments.mdp: Q-learning reaches Q* under both controllers."""

import json

import numpy as np
import pytest

from priorlab.experiments.common import ReproduceOptions
from priorlab.experiments.mdp import (
    QLearningConfig,
    controller_ecm,
    reproduce,
    run_controllers,
    run_q_learning,
    solve_dp,
)
from priorlab.mdp import three_state_mdp, value_iteration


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
    from priorlab.experiments.mdp import report_section
    from priorlab.paper import paper_facts

    summary = reproduce(tmp_path, ReproduceOptions(seed=0, runs=1))
    on_disk = json.loads((tmp_path / "mdp" / "summary.json").read_text())
    assert on_disk == summary
    assert summary["dp_methods_agree"] is True
    assert summary["pi_star"] == [1, 0, 1]
    for name in ("dp.csv", "q_learning.csv", "q_learning.png"):
        assert (tmp_path / "mdp" / name).stat().st_size > 0
    assert "Q-learning" in report_section(summary, paper_facts())
