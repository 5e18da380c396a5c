"""The ablations' kernel: one loop, the grid world's; each ECM's hooks compiled into it.

On the corridor of ``test_experiments_gridworld_kernel`` (0 -> 1 -> 2 -> G).
"""

import numpy as np
import pytest

from priorlab.ecm import AdaptiveMixture, Mixture, adaptive, rivals
from priorlab.ecm.base import ECM
from priorlab.ecm.rivals import PolicyReuse, ProductMixture, RollIn
from priorlab.experiments.ablations import kernel as akernel
from priorlab.experiments.gridworld import kernel as gkernel

NEXT = np.array([[1, 0], [2, 1], [2, 2]])
TERMINAL = np.array([[False, False], [False, False], [True, False]])
REWARD = np.where(TERMINAL, 1.0, 0.0)
DIST = np.array([3, 2, 1])
V_STAR = np.array([0.81, 0.9, 1.0])
SKILLS = np.array([[[0.9, 0.1], [0.7, 0.3], [0.2, 0.8]]])
RULE = "epsilon_greedy"

ECMS = {
    "adaptive": lambda: AdaptiveMixture([1.0, 1.0], 0.2, 0.3, 1.0, True, 3, RULE, 0.2),
    "policy_reuse": lambda: PolicyReuse([1.0], 1.0, 0.95, RULE, 0.2),
    "roll_in": lambda: RollIn([1.0], 5, 100, RULE, 0.2),
    "product": lambda: ProductMixture([1.0, 1.0], RULE, 0.2),
}


def _run(ecm, seed=0, budget=500, rule=gkernel.RULE_EPSILON_GREEDY):
    params, table = ecm.kernel_arrays(2)
    out = akernel.kernel_for(type(ecm))(
        np.random.default_rng(seed), NEXT, REWARD, TERMINAL, 0, SKILLS, np.zeros((3, 2)),
        0.5, 0.9, gkernel.P0_GREEDY, 0.0, rule, 0.2, params, table,
        budget, 50, 20, 0, DIST, V_STAR, gkernel.STOP_NEVER,
    )  # fmt: skip
    return (*out, params, table)


def test_the_hooks_and_formulas_are_the_library_functions_compiled():
    """Each hook and formula the kernel runs is compiled from the library's source."""
    for func in (
        adaptive.normalise_by_max,
        adaptive.source_losses,
        adaptive.adapt_weights,
        adaptive.adaptive_weights,
        adaptive.adaptive_observe,
        rivals.product_distribution,
        rivals.roll_in_steps,
        rivals.guide_or_learner,
    ):
        assert akernel.TWINS[func.__name__].py_func.__code__ is func.__code__
    assert akernel.kernel_for(PolicyReuse) is akernel.kernel_for(PolicyReuse)  # made once


def test_an_ecm_without_a_compiled_form_is_refused():
    """The base class has no kernel_choose: a clear error, not a numba failure."""
    with pytest.raises(ValueError, match="ECM has no compiled form"):
        akernel.kernel_for(ECM)
    with pytest.raises(ValueError, match="weight schedule has no compiled form"):
        Mixture(lambda t: [1.0, 1.0], n_sources=2).kernel_arrays(2)


@pytest.mark.parametrize("rule", [gkernel.RULE_SAMPLE, gkernel.RULE_EPSILON_GREEDY])
def test_the_mixture_is_the_grid_world_loop(rule):
    """The Mixture with Q_0 = 0 and the model's rewards: run_agent's numbers, bit for bit."""
    for seed in range(3):
        eval_t, eval_steps, q, taken, _, _ = _run(Mixture([1.0, 2.0]), seed, rule=rule)
        expected = gkernel.run_agent(
            np.random.default_rng(seed), NEXT, REWARD, TERMINAL, 0, SKILLS, np.array([1.0, 2.0]),
            0.5, 0.9, 0.0, gkernel.P0_GREEDY, 0.0, rule, 0.2,
            500, 50, 20, 0, DIST, V_STAR, gkernel.STOP_NEVER,
        )  # fmt: skip
        np.testing.assert_array_equal(eval_t, expected[0])
        np.testing.assert_array_equal(eval_steps, expected[1])
        np.testing.assert_array_equal(q, expected[2])
        assert taken == expected[3] == 500


@pytest.mark.parametrize("name", list(ECMS))
def test_every_ecm_learns_the_corridor(name):
    """Each ECM reaches G greedily in 3 steps; only the adaptive one moves its weights."""
    _, eval_steps, q, taken, params, table = _run(ECMS[name]())
    assert taken == 500 and eval_steps[-1] == 3
    assert q[0, 0] > q[0, 1]
    if name == "adaptive":
        local, quality = table[:3], table[3]
        assert table.shape == (3 + 4, 2) and np.all(local.max(axis=1) == 1.0)
        assert quality.max() == 1.0
    else:
        np.testing.assert_array_equal(table, np.zeros((1, 1)))


@pytest.mark.parametrize("name", list(ECMS))
def test_the_readable_ecm_and_its_compiled_hooks_draw_alike(name):
    """The readable select and the compiled choose: the same actions from the same generator."""
    rng_a, rng_b = np.random.default_rng(4), np.random.default_rng(4)
    readable, twin = ECMS[name](), ECMS[name]()
    params, table = twin.kernel_arrays(2)
    begin = akernel.compiled(type(twin).kernel_begin, **akernel.TWINS)
    choose = akernel.compiled(type(twin).kernel_choose, **akernel.TWINS)
    q_rows = np.random.default_rng(1).normal(size=(60, 2))
    for t in range(60):
        s = t % 3
        p = np.stack([np.array([0.5, 0.5]), SKILLS[0, s]])
        if t % 7 == 0:
            readable.begin_episode(t)
            begin(params, table, t)
        readable.observe(s, q_rows[t], p)
        a = readable.select(rng_a, p, t)
        b = choose(rng_b, s, q_rows[t], p, params, table, 1, 0.2, np.empty(2))
        assert a == b, (name, t)
