"""Tests of priorlab.mdp: hand-computed values, DP agreement, properties, bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from priorlab.mdp import (
    FiniteMDP,
    evaluate_policy,
    greedy_policy,
    policy_iteration,
    policy_matrix,
    q_from_v,
    three_state_mdp,
    value_iteration,
)


def test_paper_worked_examples_are_in_the_three_state_mdp():
    """Sec. 2.1's p(1, 0, 2) and r(2, 1, 0) are entries of our Figure 2 MDP."""
    mdp = three_state_mdp()
    assert mdp.P[1, 0, 2] == pytest.approx(0.8)
    assert mdp.R[2, 1, 0] == pytest.approx(10.0)


def test_evaluate_always_action_zero_by_hand():
    """Policy 'always action 0' at gamma = 0.9, worked on paper.

    V(0) = 1 + 0.9 V(0)                       -> V(0) = 10
    V(2) = 1 + 0.9 V(2)                       -> V(2) = 10
    V(1) = 0.8 (0 + 0.9 V(2)) + 0.2 (-1 + 0.9 V(0)) = 0.8 * 9 + 0.2 * 8 = 8.8
    """
    mdp = three_state_mdp(0.9)
    pi = np.zeros(3, dtype=int)
    np.testing.assert_allclose(evaluate_policy(mdp, pi), [10.0, 8.8, 10.0])
    np.testing.assert_allclose(evaluate_policy(mdp, pi, method="iterative"), [10.0, 8.8, 10.0])


def test_q_from_v_by_hand():
    """Q(0, travel) = 0.9 * 0.9 * V(1) + 0.1 * 0.9 * V(0) with V = (10, 8.8, 10)."""
    mdp = three_state_mdp(0.9)
    q = q_from_v(mdp, np.array([10.0, 8.8, 10.0]))
    assert q[0, 1] == pytest.approx(0.9 * 0.9 * 8.8 + 0.1 * 0.9 * 10.0)
    assert q[2, 1] == pytest.approx(10.0 + 0.9 * 10.0)


def test_value_iteration_equals_policy_iteration_equals_exact_evaluation():
    """V* from VI = V* from PI = exact V^pi* ; pi* = (travel, push on, cash in)."""
    mdp = three_state_mdp(0.9)
    vi, pi = value_iteration(mdp), policy_iteration(mdp)
    np.testing.assert_allclose(vi.v, pi.v, atol=1e-9)
    np.testing.assert_allclose(vi.q, pi.q, atol=1e-9)
    np.testing.assert_array_equal(vi.policy, [1, 0, 1])
    np.testing.assert_array_equal(pi.policy, [1, 0, 1])
    np.testing.assert_allclose(evaluate_policy(mdp, vi.policy), vi.v, atol=1e-9)


def test_short_horizon_changes_the_optimal_policy():
    """Below gamma ~ 0.485 resting at home beats the trip to the summit."""
    assert value_iteration(three_state_mdp(0.48)).policy[0] == 0
    assert value_iteration(three_state_mdp(0.49)).policy[0] == 1


def test_greedy_policy_reports_ties():
    """Ties are reported, the first tied action is returned."""
    g = greedy_policy(np.array([[1.0, 1.0], [0.0, 2.0]]))
    np.testing.assert_array_equal(g.actions, [0, 1])
    np.testing.assert_array_equal(g.ties, [[True, True], [False, True]])
    np.testing.assert_array_equal(g.tied_states, [0])


def test_stochastic_policy_evaluation_is_the_average():
    """A 50/50 policy's V solves the averaged linear system."""
    mdp = three_state_mdp(0.9)
    half = np.full((3, 2), 0.5)
    v = evaluate_policy(mdp, half)
    q = q_from_v(mdp, v)
    np.testing.assert_allclose(v, q.mean(axis=1), atol=1e-9)


def test_terminal_states_with_gamma_one():
    """An episodic chain with gamma = 1: V = number of +1 rewards left."""
    P = np.zeros((3, 1, 3))
    R = np.zeros((3, 1, 3))
    P[0, 0, 1] = P[1, 0, 2] = P[2, 0, 2] = 1.0
    R[0, 0, 1] = R[1, 0, 2] = 1.0
    mdp = FiniteMDP(P, R, 1.0, terminal=[False, False, True])
    np.testing.assert_allclose(evaluate_policy(mdp, np.zeros(3, dtype=int)), [2.0, 1.0, 0.0])
    np.testing.assert_allclose(value_iteration(mdp).v, [2.0, 1.0, 0.0])


@st.composite
def random_mdps(draw):
    """Random small MDPs with gamma < 1."""
    n_s = draw(st.integers(1, 5))
    n_a = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    gamma = draw(st.floats(0.1, 0.95))
    rng = np.random.default_rng(seed)
    P = rng.random((n_s, n_a, n_s)) + 1e-3
    P /= P.sum(axis=2, keepdims=True)
    R = rng.normal(size=(n_s, n_a, n_s))
    return FiniteMDP(P, R, gamma)


@settings(max_examples=40, deadline=None)
@given(random_mdps())
def test_dp_methods_agree_on_random_mdps(mdp):
    """Property: VI and PI give the same V*, and V* dominates every deterministic policy's V."""
    vi, pi = value_iteration(mdp), policy_iteration(mdp)
    np.testing.assert_allclose(vi.v, pi.v, atol=1e-7)
    np.testing.assert_allclose(evaluate_policy(mdp, pi.policy), vi.v, atol=1e-7)
    rng = np.random.default_rng(0)
    other = rng.integers(0, mdp.n_actions, size=mdp.n_states)
    assert np.all(evaluate_policy(mdp, other) <= vi.v + 1e-7)
    # Bellman optimality: V* = max_a Q*(s, a) with Q* = q_from_v(V*).
    np.testing.assert_allclose(q_from_v(mdp, vi.v).max(axis=1), vi.v, atol=1e-7)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"P": np.ones((2, 1)), "R": np.ones((2, 1)), "gamma": 0.9}, "shape"),
        ({"P": np.full((2, 1, 2), 0.5), "R": np.zeros((2, 1, 3)), "gamma": 0.9}, "same shape"),
        ({"P": np.full((2, 1, 2), 0.6), "R": np.zeros((2, 1, 2)), "gamma": 0.9}, "sums to"),
        (
            {"P": np.array([[[1.5, -0.5]], [[0.5, 0.5]]]), "R": np.zeros((2, 1, 2)), "gamma": 0.9},
            "not a probability",
        ),
        (
            {
                "P": np.array([[[np.nan, 1.0]], [[0.5, 0.5]]]),
                "R": np.zeros((2, 1, 2)),
                "gamma": 0.9,
            },
            "not a probability",
        ),
        (
            {"P": np.full((2, 1, 2), 0.5), "R": np.full((2, 1, 2), np.inf), "gamma": 0.9},
            "not finite",
        ),
        ({"P": np.full((2, 1, 2), 0.5), "R": np.zeros((2, 1, 2)), "gamma": 0.0}, "gamma"),
        ({"P": np.full((2, 1, 2), 0.5), "R": np.zeros((2, 1, 2)), "gamma": 1.5}, "gamma"),
    ],
)
def test_bad_mdps_raise_value_error(kwargs, message):
    """Malformed MDPs are refused with a message naming the problem."""
    with pytest.raises(ValueError, match=message):
        FiniteMDP(**kwargs)


def test_bad_policies_and_values_raise_value_error():
    """Policies and value vectors are checked at the door."""
    mdp = three_state_mdp()
    with pytest.raises(ValueError, match="shape"):
        policy_matrix(mdp, np.zeros(4, dtype=int))
    with pytest.raises(ValueError, match="lie in"):
        policy_matrix(mdp, np.array([0, 1, 2]))
    with pytest.raises(ValueError, match="sums to"):
        policy_matrix(mdp, np.full((3, 2), 0.4))
    with pytest.raises(ValueError, match="method"):
        evaluate_policy(mdp, np.zeros(3, dtype=int), method="magic")
    with pytest.raises(ValueError, match="shape"):
        q_from_v(mdp, np.zeros(2))
    with pytest.raises(ValueError, match="push_success"):
        three_state_mdp(push_success=1.2)


def test_undefined_values_with_gamma_one_raise():
    """gamma = 1 on a continuing MDP has no finite V^pi."""
    mdp = three_state_mdp().with_gamma(1.0)
    with pytest.raises(ValueError, match="not defined"):
        evaluate_policy(mdp, np.zeros(3, dtype=int))


@pytest.mark.parametrize(
    ("env_id", "kwargs", "gamma", "expected"),
    [
        ("FrozenLake-v1", {}, 0.99, 0.542026),
        ("FrozenLake-v1", {"map_name": "8x8"}, 0.99, 0.414640),
        ("CliffWalking-v1", {}, 1.0, -13.0),
        ("Taxi-v4", {}, 0.99, 6.32746),
    ],
)
def test_from_gymnasium_gives_the_known_optimal_values(env_id, kwargs, gamma, expected):
    """V* of Gymnasium's toy-text models, from the env's own start distribution."""
    import gymnasium

    env = gymnasium.make(env_id, **kwargs)
    mdp = FiniteMDP.from_gymnasium(env, gamma)
    n = env.observation_space.n
    assert mdp.n_states == n + 1 and mdp.terminal.tolist() == [False] * n + [True]
    starts = np.flatnonzero(env.unwrapped.initial_state_distrib)
    v = value_iteration(mdp, tol=1e-10).v
    assert np.mean(v[starts]) == pytest.approx(expected, abs=5e-6)
    pi = policy_iteration(mdp, initial_policy=value_iteration(mdp, tol=1e-10).policy)
    np.testing.assert_allclose(pi.v, v, atol=1e-6)


def test_from_gymnasium_merges_entries_and_keeps_expected_rewards():
    """Two entries to one s' add their probabilities; R is their weighted mean reward."""

    class Tiny:
        class observation_space:  # noqa: N801 - the attribute names of a Gymnasium env
            n = 2

        class action_space:  # noqa: N801
            n = 1

        P = {  # noqa: RUF012
            0: {0: [(0.25, 1, 2.0, False), (0.25, 1, 4.0, False), (0.5, 0, 0.0, True)]},
            1: {0: [(1.0, 1, 0.0, True)]},
        }

    mdp = FiniteMDP.from_gymnasium(Tiny(), 0.5)
    np.testing.assert_allclose(mdp.P[0, 0], [0.0, 0.5, 0.5])
    assert mdp.R[0, 0, 1] == 3.0
    np.testing.assert_allclose(mdp.expected_reward[:, 0], [1.5, 0.0, 0.0])
    assert mdp.state_names == ("0", "1", "end")


def test_from_gymnasium_refuses_an_env_without_a_model():
    """An env with no tabular model is refused by name."""
    import gymnasium

    with pytest.raises(ValueError, match="tabular model"):
        FiniteMDP.from_gymnasium(gymnasium.make("CartPole-v1"), 0.9)


def test_policy_iteration_from_a_given_policy_and_a_helpful_error():
    """At gamma 1 action 0 walks into CliffWalking's wall forever; a given start policy works."""
    import gymnasium

    mdp = FiniteMDP.from_gymnasium(gymnasium.make("CliffWalking-v1"), 1.0)
    with pytest.raises(ValueError, match="initial_policy"):
        policy_iteration(mdp)
    start = value_iteration(mdp).policy
    assert policy_iteration(mdp, initial_policy=start).v[36] == pytest.approx(-13.0)
    for bad in (np.zeros(3, dtype=int), np.full(mdp.n_states, 4), np.zeros(mdp.n_states)):
        with pytest.raises(ValueError, match="initial_policy"):
            policy_iteration(mdp, initial_policy=bad)


def test_evaluate_policy_names_the_looping_states_and_evaluates_from_starts():
    """A loop in an unvisited state is named; from start states that avoid it, V^pi is defined."""
    # 0 -> 1 -> terminal 2; state 3 loops on itself (never visited from 0)
    P = np.zeros((4, 1, 4))
    P[0, 0, 1] = P[1, 0, 2] = P[2, 0, 2] = P[3, 0, 3] = 1.0
    R = np.zeros((4, 1, 4))
    R[0, 0, 1] = R[1, 0, 2] = -1.0
    mdp = FiniteMDP(P, R, 1.0, terminal=np.array([False, False, True, False]))
    policy = np.zeros(4, dtype=int)
    with pytest.raises(ValueError, match=r"from state\(s\) 3;"):
        evaluate_policy(mdp, policy)
    for method in ("exact", "iterative"):
        v = evaluate_policy(mdp, policy, method=method, start_states=[0])
        np.testing.assert_allclose(v[:3], [-2.0, -1.0, 0.0])
        assert np.isnan(v[3])
    for bad in ([], [4], [0.5]):
        with pytest.raises(ValueError, match="start_states"):
            evaluate_policy(mdp, policy, start_states=bad)


# -- bad input at the door (audit P15-P18) ----------------------------------------------------

_ONE, _ZERO = np.ones((1, 1, 1)), np.zeros((1, 1, 1))


@pytest.mark.parametrize("gamma", [None, "0.9", True, np.True_, 1 + 0j, float("nan"), 0.0, 1.0001])
def test_finite_mdp_refuses_a_gamma_that_is_not_a_real_in_range(gamma):
    """gamma must be a real number in (0, 1]: None, strings and bools are refused, not converted."""
    with pytest.raises(ValueError, match="gamma"):
        FiniteMDP(_ONE, _ZERO, gamma)


@pytest.mark.parametrize("gamma", [1, 1.0, np.float32(0.5), 1e-9])
def test_finite_mdp_accepts_a_gamma_just_inside(gamma):
    """Near misses: 1, a numpy float and a tiny positive gamma are accepted."""
    assert FiniteMDP(_ONE, _ZERO, gamma).gamma == float(gamma)


@pytest.mark.parametrize(
    ("name", "P", "R"),
    [
        ("P", _ONE + 1j, _ZERO),
        ("P", np.array([[["1"]]]), _ZERO),
        ("P", np.ones((1, 1, 1), bool), _ZERO),
        ("R", _ONE, np.array([[[None]]])),
    ],
)
def test_finite_mdp_refuses_arrays_that_are_not_real(name, P, R):
    """Complex, string, bool and object arrays are refused by name (no imaginary part dropped)."""
    with pytest.raises(ValueError, match=f"^{name} must be an array of real numbers"):
        FiniteMDP(P, R, 0.9)


def test_finite_mdp_accepts_integer_arrays():
    """Near miss: an integer P (or list of ints) is real and accepted."""
    mdp = FiniteMDP([[[1]]], [[[0]]], 0.9)
    assert mdp.P.dtype == float and mdp.P[0, 0, 0] == 1.0


@pytest.mark.parametrize("terminal", [["no"], [1], [0.0]])
def test_finite_mdp_refuses_a_terminal_mask_that_is_not_bool(terminal):
    """terminal must be bools: 'no' (truthy) and 0/1 are refused, not converted."""
    with pytest.raises(ValueError, match="terminal must be a mask of bools"):
        FiniteMDP(_ONE, _ZERO, 0.9, terminal=terminal)


def test_finite_mdp_accepts_a_bool_terminal_mask():
    """Near miss: a list of bools and an np.bool_ array are accepted."""
    assert FiniteMDP(_ONE, _ZERO, 0.9, terminal=[True]).terminal.tolist() == [True]
    assert FiniteMDP(_ONE, _ZERO, 0.9, terminal=np.array([False])).terminal.tolist() == [False]


class _FakeEnv:
    """A toy-text-like env with a hand-made model."""

    def __init__(self, n, P, n_actions=1, start=0):
        import gymnasium

        self.observation_space = gymnasium.spaces.Discrete(n, start=start)
        self.action_space = gymnasium.spaces.Discrete(n_actions)
        self.P = P


_END = {0: [(1.0, 1, 0.0, True)]}


@pytest.mark.parametrize(
    ("entry", "match"),
    [
        ((1.0, -1, 0.0, False), "state 0, action 0.*next state must be an integer in 0..1; got -1"),
        ((1.0, 0.7, 0.0, False), "state 0, action 0.*next state .* got 0.7"),
        ((1.0, 2, 0.0, False), "state 0, action 0.*next state .* got 2"),
        ((1.0, True, 0.0, False), "state 0, action 0.*next state .* got True"),
        ((1.0, 1, 0.0, "False"), "state 0, action 0.*terminated must be True or False"),
        ((1.0, 1, 0.0, 0), "state 0, action 0.*terminated must be True or False"),
        ((1.0, 1, None, True), r"state 0, action 0.*: r must be a real number; got None"),
        ((1.0, 1, float("inf"), True), "state 0, action 0.*r must be a finite"),
        (("1", 1, 0.0, True), r"state 0, action 0.*: p must be a real number; got '1'"),
        ((1.0, 1, 0.0), r"state 0, action 0.*must be \(p, s', r, terminated\)"),
    ],
)
def test_from_gymnasium_refuses_a_bad_model_entry(entry, match):
    """Each bad entry of env.P is refused naming its state and action, never routed elsewhere."""
    env = _FakeEnv(2, {0: {0: [entry]}, 1: _END})
    with pytest.raises(ValueError, match=match):
        FiniteMDP.from_gymnasium(env, 0.9)


def test_from_gymnasium_accepts_numpy_next_states_and_int_rewards():
    """Near miss: np.int64 s' (CliffWalking's), an int reward and np.bool_ are accepted."""
    env = _FakeEnv(2, {0: {0: [(1.0, np.int64(1), -1, np.False_)]}, 1: _END})
    mdp = FiniteMDP.from_gymnasium(env, 0.9)
    assert mdp.P[0, 0, 1] == 1.0 and mdp.R[0, 0, 1] == -1.0


def test_from_gymnasium_refuses_missing_states_and_actions():
    """A state or an action missing from env.P is named, not a KeyError."""
    with pytest.raises(ValueError, match="no transitions for state 1"):
        FiniteMDP.from_gymnasium(_FakeEnv(2, {0: {0: [(1.0, 1, 0.0, True)]}}), 0.9)
    with pytest.raises(ValueError, match="no transitions for state 0, action 1"):
        FiniteMDP.from_gymnasium(_FakeEnv(1, {0: {0: [(1.0, 0, 0.0, True)]}}, n_actions=2), 0.9)


def test_from_gymnasium_refuses_a_space_not_starting_at_zero():
    """Discrete(start=1) would shift every state: refused; start=0 is accepted."""
    model = {1: {0: [(1.0, 1, 0.0, True)]}}
    with pytest.raises(ValueError, match="observation_space must be a Discrete space starting"):
        FiniteMDP.from_gymnasium(_FakeEnv(1, model, start=1), 0.9)
    ok = {0: {0: [(1.0, 0, 0.0, True)]}}
    assert FiniteMDP.from_gymnasium(_FakeEnv(1, ok, start=0), 0.9).n_states == 2


@pytest.mark.parametrize("gamma", [None, "0.9", True, 0.0])
def test_from_gymnasium_refuses_a_bad_gamma_first(gamma):
    """gamma is checked at from_gymnasium's door, before the model is read."""
    with pytest.raises(ValueError, match="gamma"):
        FiniteMDP.from_gymnasium(_FakeEnv(1, {}), gamma)


def test_from_gymnasium_caps_the_model_size_before_allocating():
    """Above MAX_MODEL_ENTRIES the model is refused (saying the cap); just inside it builds."""
    from priorlab.mdp.model import MAX_MODEL_ENTRIES

    class Lazy(dict):
        """A model that must never be read."""

        def get(self, key, default=None):
            raise AssertionError("the model was read before the size check")

    # (n + 1)^2 * 1 > cap for n = 3163 (3164^2 = 10,010,896); n = 3161 gives 3162^2 < cap.
    with pytest.raises(ValueError, match="too large.*MAX_MODEL_ENTRIES = 10,000,000"):
        FiniteMDP.from_gymnasium(_FakeEnv(3163, Lazy()), 0.9)
    assert 3162**2 <= MAX_MODEL_ENTRIES < 3164**2
    n = 3161
    big = {s: {0: [(1.0, s, 0.0, True)]} for s in range(n)}
    assert FiniteMDP.from_gymnasium(_FakeEnv(n, big), 0.9).n_states == n + 1


def test_taxi_and_frozenlake_8x8_are_well_inside_the_cap():
    """The toy-text models we use stay far below MAX_MODEL_ENTRIES and build unchanged."""
    import gymnasium

    from priorlab.mdp.model import MAX_MODEL_ENTRIES

    taxi = FiniteMDP.from_gymnasium(gymnasium.make("Taxi-v4"), 0.99)
    assert taxi.P.size * 5 < MAX_MODEL_ENTRIES
    lake = FiniteMDP.from_gymnasium(gymnasium.make("FrozenLake-v1", map_name="8x8"), 0.99)
    assert lake.n_states == 65


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tol": 0}, r"tol must lie in \(0, inf\)"),
        ({"tol": -1}, r"tol must lie in \(0, inf\)"),
        ({"tol": float("nan")}, "tol must be a finite"),
        ({"tol": float("inf")}, "tol must be a finite"),
        ({"tol": None}, "tol must be a real number"),
        ({"tol": True}, "tol must be a real number"),
        ({"max_iterations": 0}, "max_iterations must be an integer >= 1"),
        ({"max_iterations": None}, "max_iterations must be an integer >= 1"),
        ({"max_iterations": "5"}, "max_iterations must be an integer >= 1"),
        ({"max_iterations": 2.5}, "max_iterations must be an integer >= 1"),
    ],
)
def test_value_iteration_and_evaluation_refuse_bad_stopping_rules(kwargs, match):
    """tol finite > 0 and max_iterations an integer >= 1, refused before any sweep."""
    mdp = three_state_mdp()
    with pytest.raises(ValueError, match=match):
        value_iteration(mdp, **kwargs)
    for method in ("exact", "iterative"):
        with pytest.raises(ValueError, match=match):
            evaluate_policy(mdp, np.zeros(3, int), method=method, **kwargs)


def test_stopping_rules_just_inside_are_accepted():
    """Near misses: a tiny tol, max_iterations as np.int64 and 1 are accepted."""
    mdp = three_state_mdp()
    vi = value_iteration(mdp, tol=np.float64(1e-12), max_iterations=np.int64(100_000))
    assert vi.iterations >= 1
    with pytest.raises(ValueError, match="did not converge in 1 sweeps"):
        value_iteration(mdp, max_iterations=1)
    v = evaluate_policy(mdp, vi.policy, method="iterative", tol=1e-10)
    assert np.allclose(v, vi.v, atol=1e-8)


@pytest.mark.parametrize("max_iterations", [0, None, True, 1.0])
def test_policy_iteration_refuses_a_bad_max_iterations(max_iterations):
    """policy_iteration's step limit must be an integer >= 1; 1 is accepted (may not stabilise)."""
    with pytest.raises(ValueError, match="max_iterations must be an integer >= 1"):
        policy_iteration(three_state_mdp(), max_iterations=max_iterations)


def test_evaluate_policy_refuses_a_bool_policy_as_policy_iteration_does():
    """A bool policy is not action 1: refused by evaluate_policy as by policy_iteration."""
    mdp = three_state_mdp()
    with pytest.raises(ValueError, match="policy must hold integer actions"):
        evaluate_policy(mdp, np.ones(3, bool))
    with pytest.raises(ValueError, match="policy must hold integer actions"):
        evaluate_policy(mdp, np.ones((3, 2), bool))
    with pytest.raises(ValueError, match="initial_policy"):
        policy_iteration(mdp, initial_policy=np.ones(3, bool))
    assert np.all(np.isfinite(evaluate_policy(mdp, np.ones(3, int))))


def test_from_gymnasium_refuses_a_wrapper_the_model_would_ignore():
    """TransformReward (or any wrapper but make's own) is refused, not silently ignored."""
    import gymnasium
    from gymnasium.wrappers import TransformObservation, TransformReward

    env = gymnasium.make("FrozenLake-v1")
    FiniteMDP.from_gymnasium(env, 0.9)  # make's TimeLimit, OrderEnforcing, PassiveEnvChecker
    FiniteMDP.from_gymnasium(env.unwrapped, 0.9)
    with pytest.raises(ValueError, match="wrapped in TransformReward"):
        FiniteMDP.from_gymnasium(TransformReward(env, lambda r: 10 * r), 0.9)
    inner = TransformObservation(env.unwrapped, lambda s: s, env.observation_space)
    with pytest.raises(ValueError, match="wrapped in TransformObservation"):
        FiniteMDP.from_gymnasium(gymnasium.wrappers.TimeLimit(inner, 50), 0.9)

    class TimeLimit(gymnasium.Wrapper):  # a look-alike name outside gymnasium is refused too
        pass

    with pytest.raises(ValueError, match="wrapped in TimeLimit"):
        FiniteMDP.from_gymnasium(TimeLimit(env.unwrapped), 0.9)
