"""Notebook 01's claims about its numbers, checked with the same library calls and configs.

The notebook prints these numbers, and its computed prose (:mod:`priorlab.narration.nb01`) states
them for the run it made; at the stored settings (seed 0, the defaults) they are the ones below.
It asserts nothing itself, so that a student who changes a seed or a parameter meets no
AssertionError (tests/test_prose_nb01.py runs it with other settings).
"""

import numpy as np
import pytest

from priorlab.experiments.mdp import QLearningConfig, run_controllers
from priorlab.mdp import (
    evaluate_policy,
    greedy_policy,
    policy_iteration,
    q_from_v,
    three_state_mdp,
    value_iteration,
)


def test_lazy_policy_values_as_worked_by_hand():
    """Sec. 2: V^pi of "always action 0" at gamma 0.9 is (10, 8.8, 10), exactly and iteratively."""
    mdp = three_state_mdp(gamma=0.9)
    lazy = np.zeros(3, dtype=int)
    v_exact = evaluate_policy(mdp, lazy, method="exact")
    assert np.allclose(v_exact, [10.0, 8.8, 10.0])
    assert np.allclose(evaluate_policy(mdp, lazy, method="iterative"), v_exact)


def test_lazy_policy_q_values_and_its_improvement():
    """Sec. 2's Q^pi, its greedy improvement [0, 1, 1], and home's switch at the third one.

    Q^pi(summit) = (10, 19), Q^pi(road) = (8.8, 9), Q^pi(home) = (10, 8.028).
    """
    mdp = three_state_mdp(gamma=0.9)
    policy = np.zeros(3, dtype=int)
    q = q_from_v(mdp, evaluate_policy(mdp, policy, method="exact"))
    assert np.allclose(q, [[10.0, 8.028], [8.8, 9.0], [10.0, 19.0]])
    improvements = []
    for _ in range(3):
        policy = greedy_policy(q_from_v(mdp, evaluate_policy(mdp, policy))).actions
        improvements.append(policy.tolist())
    assert improvements[0] == [0, 1, 1]
    assert [p[0] for p in improvements] == [0, 0, 1]  # home travels from the third on
    assert improvements[2] == value_iteration(mdp).policy.tolist()


def test_library_demos_use_other_inputs():
    """Sec. 4's demos use another transition and other weights than Questions 3 and 4.

    Road -> summit gives target 8.55 and new Q 6.6375; weights (3, 1) at the road give
    p_ECM = (0.8, 0.2).
    """
    from priorlab.ecm import Mixture
    from priorlab.exercises import nb01
    from priorlab.learners.tabular import (
        epsilon_greedy_distribution,
        q_learning_target,
        q_learning_update,
    )

    g = nb01.q3_givens()
    mdp = three_state_mdp(g["gamma"])
    r = mdp.R[1, 0, 2]
    assert mdp.P[1, 0, 2] > 0 and r == 0.0
    assert q_learning_target(r, g["q"][2].max(), False, g["gamma"]) == pytest.approx(8.55)
    new = q_learning_update(g["q"].copy(), 1, 0, r, 2, False, g["alpha"], g["gamma"])
    assert new == pytest.approx(6.6375)
    sources = np.stack([epsilon_greedy_distribution(g["q"][1], 0.2), [0.5, 0.5]])
    assert np.allclose(Mixture((3.0, 1.0)).distribution(sources), [0.8, 0.2])


def test_step_size_config_is_the_stated_one():
    """Cell 0 and Sec. 5: alpha_n = alpha / n^decay with alpha = 1 and decay 0.6."""
    config = QLearningConfig()
    assert (config.alpha, config.alpha_decay, config.epsilon, config.gamma) == (1.0, 0.6, 0.2, 0.9)


def test_value_and_policy_iteration_agree():
    """Sec. 3: both DP methods find the same V* and pi* = (travel, push on, cash in)."""
    mdp = three_state_mdp(gamma=0.9)
    vi, pi = value_iteration(mdp), policy_iteration(mdp)
    assert np.allclose(vi.v, pi.v) and np.array_equal(vi.policy, pi.policy)
    assert vi.policy.tolist() == [1, 0, 1]
    assert np.allclose(evaluate_policy(mdp, vi.policy), vi.v)


@pytest.fixture(scope="module")
def curves():
    """The notebook's experiment: 4 runs per controller, seed 0, the default config."""
    return run_controllers(QLearningConfig(), runs=4, seed=0)


def test_both_controllers_close_the_gap(curves):
    """Seed 0's "What we see": from 31.3 to at most 0.53; worst runs shrink 59x and 129x."""
    config = QLearningConfig()
    start = curves[curves.step == 0]["max_abs_error"]
    assert start.round(1).unique().tolist() == [31.3]
    final = curves[curves.step == config.steps].groupby("controller")["max_abs_error"]
    worst = final.max()
    assert worst.max() <= 0.535
    factor = start.max() / worst
    assert 55 <= factor["off-policy"] <= 65
    assert 120 <= factor["on-policy"] <= 140
    assert (final.mean() < worst).all()  # 'the means are lower still'


def test_greedy_policy_is_optimal_early_and_at_the_end(curves):
    """Seed 0's "What we see": pi* after at most 600 steps in every run; optimal at the end in 8."""
    first = curves[curves.greedy_is_optimal].groupby(["controller", "run"])["step"].min()
    assert len(first) == 8 and first.max() <= 600
    last = curves[curves.step == QLearningConfig().steps]
    assert last.greedy_is_optimal.all()


def test_convergence_figure_shows_every_run(curves):
    """The figure draws each of the 4 runs per controller (thin) and their mean (bold)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from priorlab.experiments.mdp import figure_convergence_runs

    fig = figure_convergence_runs(curves)
    lines = fig.axes[0].get_lines()
    thin = [line for line in lines if line.get_linewidth() < 1 and len(line.get_xdata())]
    bold = [line for line in lines if line.get_linewidth() > 2]
    assert len(thin) == 8 and len(bold) == 2
    assert min(min(line.get_xdata()) for line in thin) > 0  # step 0 left out (log axis)
    assert "4 runs" in " ".join(t.get_text() for t in fig.axes[0].get_legend().get_texts())
    plt.close(fig)
