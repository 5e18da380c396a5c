"""The ablations' kernel: its rules are the library's functions compiled, its loop the grid world's.

On the corridor of ``test_experiments_gridworld_kernel`` (0 -> 1 -> 2 -> G).
"""

import numpy as np
import pytest

from priorlab.ecm import adaptive, rivals
from priorlab.experiments.ablations import kernel as akernel
from priorlab.experiments.gridworld import kernel as gkernel

NEXT = np.array([[1, 0], [2, 1], [2, 2]])
TERMINAL = np.array([[False, False], [False, False], [True, False]])
REWARD = np.where(TERMINAL, 1.0, 0.0)
DIST = np.array([3, 2, 1])
V_STAR = np.array([0.81, 0.9, 1.0])
SKILLS = np.array([[[0.9, 0.1], [0.7, 0.3], [0.2, 0.8]]])
#: eta, loss_scale, per_state, psi, upsilon, h0, anneal_steps, eta_quality
PARAMS = np.array([0.2, 1.0, 1.0, 1.0, 0.95, 5.0, 100.0, 0.3])


def _run_rule(method, weights, seed=0, budget=500, rule=gkernel.RULE_EPSILON_GREEDY):
    return akernel.run_rule(
        np.random.default_rng(seed), NEXT, REWARD, TERMINAL, 0, SKILLS, np.asarray(weights),
        np.zeros((3, 2)), 0.5, 0.9, gkernel.P0_GREEDY, 0.0, rule, 0.2, method, PARAMS,
        budget, 50, 20, 0, DIST, V_STAR, gkernel.STOP_NEVER,
    )  # fmt: skip


def test_rules_are_the_library_functions_compiled():
    """Each rule the kernel runs is compiled from the library's source, not rewritten."""
    rules = (adaptive.normalise_by_max, adaptive.source_losses, adaptive.adapt_weights)
    for rule in (
        *rules,
        adaptive.adaptive_weights,
        rivals.product_distribution,
        rivals.roll_in_steps,
    ):
        assert getattr(akernel, rule.__name__).py_func.__code__ is rule.__code__


@pytest.mark.parametrize("rule", [gkernel.RULE_SAMPLE, gkernel.RULE_EPSILON_GREEDY])
def test_the_mixture_method_is_the_grid_world_loop(rule):
    """METHOD_MIXTURE with Q_0 = 0 and the model's rewards: run_agent's numbers, bit for bit."""
    for seed in range(3):
        eval_t, eval_steps, q, _, _, taken = _run_rule(
            akernel.METHOD_MIXTURE, [1.0, 2.0], seed, rule=rule
        )
        expected = gkernel.run_agent(
            np.random.default_rng(seed), NEXT, REWARD, TERMINAL, 0, SKILLS, np.array([1.0, 2.0]),
            0.5, 0.9, 0.0, gkernel.P0_GREEDY, 0.0, rule, 0.2,
            500, 50, 20, 0, DIST, V_STAR, gkernel.STOP_NEVER,
        )  # fmt: skip
        np.testing.assert_array_equal(eval_t, expected[0])
        np.testing.assert_array_equal(eval_steps, expected[1])
        np.testing.assert_array_equal(q, expected[2])
        assert taken == expected[3] == 500


@pytest.mark.parametrize(
    "method",
    [
        akernel.METHOD_ADAPTIVE,
        akernel.METHOD_POLICY_REUSE,
        akernel.METHOD_ROLL_IN,
        akernel.METHOD_PRODUCT,
    ],
)
def test_every_method_learns_the_corridor(method):
    """Each rule reaches G greedily in 3 steps; only the adaptive rule moves its weights."""
    weights = (
        [0.0, 1.0]
        if method in (akernel.METHOD_POLICY_REUSE, akernel.METHOD_ROLL_IN)
        else [1.0, 1.0]
    )
    _, eval_steps, q, local, quality, taken = _run_rule(method, weights)
    assert taken == 500 and eval_steps[-1] == 3
    assert q[0, 0] > q[0, 1]
    if method == akernel.METHOD_ADAPTIVE:
        assert local.shape == (3, 2) and np.all(local.max(axis=1) == 1.0)
        assert quality.max() == 1.0
    else:
        np.testing.assert_array_equal(local, np.ones((1, 2)))
        np.testing.assert_array_equal(quality, np.ones(2))
