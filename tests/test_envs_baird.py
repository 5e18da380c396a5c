"""Tests of Baird's counterexample and the two small divergence examples (S&B Sec. 11.2)."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import priorlab  # noqa: F401  (registers the environments)
from priorlab.envs.baird import (
    BAIRD_W0,
    DASHED,
    SOLID,
    BairdEnv,
    baird_counterexample,
    baird_features,
    baird_mdp,
)
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_features,
    tsitsiklis_van_roy_gamma_threshold,
    tsitsiklis_van_roy_growth_factor,
    tsitsiklis_van_roy_mdp,
    two_state_features,
    two_state_gamma_threshold,
    two_state_growth_factor,
)


def test_features_are_those_of_fig_11_1():
    """Upper state i is valued 2 w_i + w_8, the lower state w_7 + 2 w_8."""
    phi = baird_features()
    w = np.arange(1.0, 9.0)  # w_1..w_8 = 1..8
    np.testing.assert_array_equal(phi @ w, [2 * i + 8 for i in range(1, 7)] + [7 + 16])
    assert np.linalg.matrix_rank(phi) == 7


def test_dynamics_policies_and_start():
    """Dashed: uniform over the six upper states; solid: to state 7; b = (6/7, 1/7); pi = solid."""
    problem = baird_counterexample()
    P = problem.mdp.P
    np.testing.assert_allclose(P[:, DASHED, :6], 1 / 6)
    np.testing.assert_array_equal(P[:, DASHED, 6], 0.0)
    np.testing.assert_array_equal(P[:, SOLID, 6], 1.0)
    assert not problem.mdp.R.any()
    np.testing.assert_allclose(problem.behaviour, np.tile([6 / 7, 1 / 7], (7, 1)))
    np.testing.assert_array_equal(problem.target, np.tile([0.0, 1.0], (7, 1)))
    np.testing.assert_array_equal(problem.w0, BAIRD_W0)
    assert problem.w0[6] == 10.0 and problem.alpha == 0.01 and problem.gamma == 0.99
    # The behaviour's next-state distribution is uniform from every state.
    np.testing.assert_allclose(np.einsum("sa,sat->st", problem.behaviour, P), 1 / 7)


@pytest.mark.parametrize("gamma", [0.0, 1.0, -0.5, 1.5])
def test_bad_gamma_raises(gamma):
    """Baird's continuing task needs gamma in (0, 1)."""
    with pytest.raises(ValueError, match="gamma"):
        baird_mdp(gamma)


def test_check_env_through_gymnasium_make():
    """priorlab/Baird-v0 is registered and passes Gymnasium's check_env."""
    env = gymnasium.make("priorlab/Baird-v0")
    assert isinstance(env.unwrapped, BairdEnv)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_env_steps_like_the_model():
    """Solid always leads to state 6 (S&B's 7); info carries the features; reward 0."""
    env = BairdEnv()
    obs, info = env.reset(seed=3)
    np.testing.assert_array_equal(info["features"], baird_features()[obs])
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(SOLID)
        assert (obs, reward, terminated, truncated) == (6, 0.0, False, False)
    starts = {BairdEnv().reset(seed=s)[0] for s in range(60)}
    assert starts == set(range(7))
    with pytest.raises(ValueError, match="action"):
        env.step(2)


def test_two_state_growth_factor_closed_form():
    """1 + alpha (2 gamma - 1): 1.08 at alpha 0.1, gamma 0.9; exactly 1 at gamma 1/2."""
    assert two_state_growth_factor(0.1, 0.9) == pytest.approx(1.08)
    assert two_state_growth_factor(0.3, two_state_gamma_threshold()) == 1.0
    assert two_state_growth_factor(0.1, 0.4) < 1.0
    with pytest.raises(ValueError, match="alpha"):
        two_state_growth_factor(0.0, 0.9)
    with pytest.raises(ValueError, match="gamma"):
        two_state_growth_factor(0.1, 1.2)


def test_two_state_with_another_feature():
    """Second state valued k w: factor 1 + alpha (k gamma - 1), threshold 1 / k (1/3 at k = 3)."""
    assert two_state_features(3.0).ravel().tolist() == [1.0, 3.0]
    assert two_state_growth_factor(0.1, 0.9, k=3.0) == pytest.approx(1.17)
    assert two_state_gamma_threshold(3.0) == pytest.approx(1 / 3)
    assert two_state_growth_factor(0.2, two_state_gamma_threshold(3.0), k=3.0) == pytest.approx(1)
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(ValueError, match="k"):
            two_state_growth_factor(0.1, 0.9, k=bad)


def test_tsitsiklis_van_roy_with_another_feature():
    """Values w, 3w: factor (12 - 9 eps) gamma / 10 (by hand), threshold 10 / (12 - 9 eps)."""
    assert tsitsiklis_van_roy_features(3.0).ravel().tolist() == [1.0, 3.0, 0.0]
    assert tsitsiklis_van_roy_growth_factor(0.1, 0.9, k=3.0) == pytest.approx(11.1 * 0.9 / 10)
    assert tsitsiklis_van_roy_gamma_threshold(0.1, k=3.0) == pytest.approx(10 / 11.1)
    assert tsitsiklis_van_roy_gamma_threshold(0.1, k=2.0) == pytest.approx(5 / 5.6)
    with pytest.raises(ValueError, match="k"):
        tsitsiklis_van_roy_gamma_threshold(0.1, k=0.0)


def test_tsitsiklis_van_roy_chain_and_closed_form():
    """The chain 0 -> 1 -> (1 w.p. 1 - eps, terminal w.p. eps); factor (6 - 4 eps) gamma / 5."""
    mdp = tsitsiklis_van_roy_mdp(0.1, 0.9)
    np.testing.assert_allclose(mdp.P[1, 0], [0.0, 0.9, 0.1])
    assert mdp.terminal.tolist() == [False, False, True]
    assert tsitsiklis_van_roy_growth_factor(0.1, 0.9) == pytest.approx(5.6 * 0.9 / 5)
    g = tsitsiklis_van_roy_gamma_threshold(0.1)
    assert g == pytest.approx(5 / 5.6)
    assert tsitsiklis_van_roy_growth_factor(0.1, g) == pytest.approx(1.0)
    for bad in (0.0, 1.5):
        with pytest.raises(ValueError, match="epsilon"):
            tsitsiklis_van_roy_mdp(bad)


@pytest.mark.parametrize(
    "action", [SOLID, np.int64(SOLID), np.int8(SOLID), np.array(SOLID), np.array(SOLID, np.uint8)]
)
def test_every_valid_action_type_steps_like_an_int(action):
    """An int, a numpy integer scalar and a 0-d integer array all take the solid action."""
    env = BairdEnv()
    env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(action)
    assert (obs, reward, terminated, truncated) == (6, 0.0, False, False)
    np.testing.assert_array_equal(info["features"], baird_features()[6])


@pytest.mark.parametrize(
    "action",
    [True, False, np.bool_(False), 1.0, np.float64(0.0), "0", None, np.array([1]),
     np.array([[0]]), np.array(1.0), np.array(True), -1, 2, np.uint8(2)],
)  # fmt: skip
def test_invalid_actions_are_refused_naming_value_and_range(action):
    """Bools (Python counts True as 1), floats, strings, None, shaped arrays, out of range."""
    env = BairdEnv()
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"action must be an integer in 0\.\.1; got"):
        env.step(action)
