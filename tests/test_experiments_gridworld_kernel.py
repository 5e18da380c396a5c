"""The grid-world kernel's own pieces on a hand-made corridor; its formulas are the library's.

The corridor has states 0 -> 1 -> 2 -> G: action 0 (FWD) moves on, action 1 stays; entering G
(FWD in state 2) pays 1 and ends the episode. With gamma = 0.9 the optimal values are
``V = (0.81, 0.9, 1)`` and the distances to G ``(3, 2, 1)``.
"""

import numpy as np
import pytest

from priorlab import sampling
from priorlab.ecm import AdaptiveMixture, Mixture, adaptive, base, mixture, rivals
from priorlab.ecm.base import ECM
from priorlab.ecm.rivals import PolicyReuse, ProductMixture, RollIn
from priorlab.experiments.gridworld import kernel
from priorlab.learners import tabular
from priorlab.skills import gridworld as skills

NEXT = np.array([[1, 0], [2, 1], [2, 2]])
TERMINAL = np.array([[False, False], [False, False], [True, False]])
REWARD = np.where(TERMINAL, 1.0, 0.0)
DIST = np.array([3, 2, 1])
V_STAR = np.array([0.81, 0.9, 1.0])
FORWARD = np.array([[[1.0, 0.0]] * 3])  # one skill: always FWD


def test_formulas_are_the_library_functions_compiled():
    """Each formula the kernel runs is compiled from the library's source, not rewritten."""
    formulas = (
        sampling.index_from_uniform,
        sampling.categorical,
        sampling.uniform_argmax,
        tabular.greedy_distribution,
        tabular.epsilon_greedy_distribution,
        skills.boltzmann_distribution,
        base.mixture_distribution,
        mixture.select_action,
        tabular.q_learning_target,
        tabular.q_learning_update,
    )
    for formula in formulas:
        assert getattr(kernel, formula.__name__).py_func.__code__ is formula.__code__


def test_p0_row_by_code():
    """Q(s, .) = (1, 3, 3): greedy (0, 1/2, 1/2); eps = 0.3 adds 0.1; Boltzmann of (0, ln 2, 0)."""
    out = np.empty(3)
    kernel.p0_row(np.array([1.0, 3.0, 3.0]), kernel.P0_GREEDY, 0.3, out)
    np.testing.assert_array_equal(out, [0.0, 0.5, 0.5])
    kernel.p0_row(np.array([1.0, 3.0, 3.0]), kernel.P0_EPSILON_GREEDY, 0.3, out)
    np.testing.assert_allclose(out, [0.1, 0.45, 0.45])
    kernel.p0_row(np.array([0.0, np.log(2.0), 0.0]), kernel.P0_BOLTZMANN, 1.0, out)
    np.testing.assert_allclose(out, [0.25, 0.5, 0.25])


def test_evaluate_greedy_and_the_stopping_test():
    """Greedy FWD reaches G in 3 steps; staying in 1 never does (the cap).

    Only the first is optimal, and only exact values give the certificate.
    """
    good = np.array([[0.5, 0.0], [0.6, 0.0], [0.7, 0.0]])
    stuck = np.array([[0.5, 0.0], [0.0, 0.6], [0.7, 0.0]])
    gen = np.random.default_rng(0)
    assert kernel.evaluate_greedy(gen, good, NEXT, TERMINAL, 0, 10) == 3
    assert kernel.evaluate_greedy(gen, stuck, NEXT, TERMINAL, 0, 10) == 10
    assert kernel.greedy_is_optimal(good, NEXT, TERMINAL, DIST, 0, V_STAR, False)
    assert not kernel.greedy_is_optimal(good, NEXT, TERMINAL, DIST, 0, V_STAR, True)
    assert not kernel.greedy_is_optimal(stuck, NEXT, TERMINAL, DIST, 0, V_STAR, False)
    exact = np.column_stack([V_STAR, np.zeros(3)])
    assert kernel.greedy_is_optimal(exact, NEXT, TERMINAL, DIST, 0, V_STAR, True)
    args = (NEXT, TERMINAL, 0, 10, DIST, V_STAR)
    assert kernel.evaluate_point(gen, good, *args, kernel.STOP_NEVER) == (3, False)
    assert kernel.evaluate_point(gen, good, *args, kernel.STOP_OPTIMAL) == (3, True)
    assert kernel.evaluate_point(gen, good, *args, kernel.STOP_CERTIFIED) == (3, False)


def test_learn_and_replay_replays_the_episode_in_reverse():
    """alpha = 1, gamma = 0.5: the reverse replay at G carries the reward back to S.

    Online only Q(2, FWD) = 1; the replay gives Q(1, FWD) = 0.5 and Q(0, FWD) = 0.25, and the
    episode restarts (length 0); the episode cap ends an episode too.
    """
    q = np.zeros((3, 2))
    ep_s, ep_a = np.empty(10, dtype=np.int64), np.empty(10, dtype=np.int64)
    ep_len = 0
    for s in range(3):
        ep_len = kernel.learn_and_replay(
            q, s, 0, NEXT, REWARD, TERMINAL, 1.0, 0.5, ep_s, ep_a, ep_len, 10
        )
    assert ep_len == 0
    np.testing.assert_array_equal(q[:, 0], [0.25, 0.5, 1.0])
    assert kernel.learn_and_replay(q, 0, 1, NEXT, REWARD, TERMINAL, 1.0, 0.5, ep_s, ep_a, 0, 1) == 0


def test_run_buffers():
    """Budget 10, an evaluation every 4 steps: 3 points (0, 4, 8); the episode record is capped."""
    eval_t, eval_steps, ep_s, ep_a, p_sources, p_ecm = kernel.run_buffers(10, 4, 0, 2, 3)
    assert (eval_t.size, eval_steps.size, ep_s.size, ep_a.size) == (3, 3, 10, 10)
    assert p_sources.shape == (2, 3) and p_ecm.shape == (3,)
    assert kernel.run_buffers(10, 4, 3, 2, 3)[2].size == 3


def _settings(budget=3, eval_every=3, eval_cap=10, alpha=1.0, rule=kernel.RULE_SAMPLE, eps=0.0):
    return kernel.RunSettings(
        alpha=alpha, gamma=0.9, p0_kind=kernel.P0_GREEDY, p0_parameter=0.0, rule=rule,
        rule_epsilon=eps, budget=budget, eval_every=eval_every, eval_cap=eval_cap, episode_cap=0,
        stop_rule=kernel.STOP_NEVER,
    )  # fmt: skip


def test_the_loop_follows_a_forward_skill_down_the_corridor():
    """All weight on an always-FWD skill: three steps to G, then Q(S, FWD) = gamma^2 (replay)."""
    ecm = Mixture([0.0, 1.0])
    eval_t, eval_steps, q, taken = kernel.kernel_for(Mixture)(
        np.random.default_rng(0), NEXT, REWARD, TERMINAL, 0, DIST, V_STAR, FORWARD,
        np.zeros((3, 3)), _settings(), *ecm.kernel_arrays(3),
    )  # fmt: skip
    assert taken == 3
    np.testing.assert_array_equal(eval_t, [0, 3])
    assert eval_steps[1] == 3
    assert q[0, 0] == pytest.approx(0.81)


# -- the loop with the ablations' ECMs (their hooks compiled in) ---------------------------------

#: The ablations' corridor: two actions, 0 -> 1 -> 2 -> G.
NEXT2 = np.array([[1, 0], [2, 1], [2, 2]])
TERMINAL2 = np.array([[False, False], [False, False], [True, False]])
REWARD2 = np.where(TERMINAL2, 1.0, 0.0)
SKILLS2 = np.array([[[0.9, 0.1], [0.7, 0.3], [0.2, 0.8]]])
RULE = "epsilon_greedy"
ECMS = {
    "adaptive": lambda: AdaptiveMixture([1.0, 1.0], 0.2, 0.3, 1.0, True, 3, RULE, 0.2),
    "policy_reuse": lambda: PolicyReuse([1.0], 1.0, 0.95, RULE, 0.2),
    "roll_in": lambda: RollIn([1.0], 5, 100, RULE, 0.2),
    "product": lambda: ProductMixture([1.0, 1.0], RULE, 0.2),
}


def _run2(ecm, seed=0):
    params, table = ecm.kernel_arrays(2)
    settings = _settings(500, 50, 20, alpha=0.5, rule=kernel.RULE_EPSILON_GREEDY, eps=0.2)
    out = kernel.kernel_for(type(ecm))(
        np.random.default_rng(seed), NEXT2, REWARD2, TERMINAL2, 0, np.array([3, 2, 1]),
        np.array([0.81, 0.9, 1.0]), SKILLS2, np.zeros((3, 2)), settings, params, table,
    )  # fmt: skip
    return (*out, params, table)


def test_the_hooks_and_formulas_are_the_library_functions_compiled():
    """Each hook and formula the loop may run is compiled from the library's source."""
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
        assert kernel.TWINS[func.__name__].py_func.__code__ is func.__code__
    assert kernel.kernel_for(PolicyReuse) is kernel.kernel_for(PolicyReuse)  # made once


def test_an_ecm_without_a_compiled_form_is_refused():
    """The base class has no kernel_choose: a clear error, not a numba failure."""
    with pytest.raises(ValueError, match="ECM has no compiled form"):
        kernel.kernel_for(ECM)
    with pytest.raises(ValueError, match="weight schedule has no compiled form"):
        Mixture(lambda t: [1.0, 1.0], n_sources=2).kernel_arrays(2)


@pytest.mark.parametrize("name", list(ECMS))
def test_every_ecm_learns_the_corridor(name):
    """Each ECM reaches G greedily in 3 steps; only the adaptive one moves its weights."""
    _, eval_steps, q, taken, params, table = _run2(ECMS[name]())
    assert taken == 500 and eval_steps[-1] == 3
    assert q[0, 0] > q[0, 1]
    if name == "adaptive":
        local, quality = table[:3], table[3]
        assert table.shape == (3 + 4, 2) and np.all(local.max(axis=1) == 1.0)
        assert quality.max() == 1.0
    else:
        np.testing.assert_array_equal(table, np.zeros((1, 1)))


@pytest.mark.parametrize("name", [*ECMS, "mixture"])
def test_the_readable_ecm_and_its_compiled_hooks_draw_alike(name):
    """The readable select and the compiled choose: the same actions from the same generator."""
    make = ECMS.get(name, lambda: Mixture([1.0, 2.0], RULE, 0.2))
    rng_a, rng_b = np.random.default_rng(4), np.random.default_rng(4)
    readable, twin = make(), make()
    params, table = twin.kernel_arrays(2)
    begin = kernel.compiled(type(twin).kernel_begin, **kernel.TWINS)
    choose = kernel.compiled(type(twin).kernel_choose, **kernel.TWINS)
    q_rows = np.random.default_rng(1).normal(size=(60, 2))
    for t in range(60):
        s = t % 3
        p = np.stack([np.array([0.5, 0.5]), SKILLS2[0, s]])
        if t % 7 == 0:
            readable.begin_episode(t)
            begin(params, table, t)
        readable.observe(s, q_rows[t], p)
        a = readable.select(rng_a, p, t)
        b = choose(rng_b, s, q_rows[t], p, params, table, 1, 0.2, np.empty(2))
        assert a == b, (name, t)
