"""Tests of the rival ECMs (pi-reuse, roll-in, product) by hand and on a tiny world."""

import numpy as np
import pytest

from priorlab.ecm.rivals import (
    PolicyReuse,
    ProductMixture,
    RollIn,
    product_distribution,
    roll_in_steps,
    select_by_rule,
)
from priorlab.envs.gridworld import GridWorld
from priorlab.experiments import ablations as ab
from priorlab.experiments.gridworld import GridConfig, Setup, optimal_values
from priorlab.jit import compiled
from priorlab.skills.gridworld import GoalHoming, ObstacleAvoidance

TINY = """
######
#S...#
#.##.#
#...G#
######
"""
P = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # learner says FWD, the skill says CW
FORMS = {"ids": ["readable", "compiled"]}
PRODUCT = pytest.mark.parametrize(
    "product", [product_distribution, compiled(product_distribution)], **FORMS
)
ROLL_IN = pytest.mark.parametrize("steps", [roll_in_steps, compiled(roll_in_steps)], **FORMS)


class _Draws:
    """A stand-in generator returning fixed numbers from ``random()``."""

    def __init__(self, values):
        self.values = list(values)

    def random(self):
        """The next fixed number."""
        return self.values.pop(0)


def test_policy_reuse_decays_within_the_episode():
    """psi_h = psi upsilon^h: reuse at h = 0 w.p. 1, then 0.5, then 0.25; reset per episode."""
    ecm = PolicyReuse([1.0], psi=1.0, upsilon=0.5, rule="sample")
    ecm.begin_episode(0)
    assert ecm.select(_Draws([0.99, 0.0]), P) == 1  # u < 1: reuse the skill (CW)
    assert ecm.select(_Draws([0.6, 0.0]), P) == 0  # u >= 0.5: the learner (FWD)
    np.testing.assert_allclose(ecm.weights_at(0), [0.75, 0.25])
    ecm.begin_episode(10)
    np.testing.assert_allclose(ecm.weights_at(0), [0.0, 1.0])


def test_roll_in_guides_the_first_h_steps_and_h_shrinks():
    """h = h0 (anneal - t) // anneal: 4 guide steps at t = 0, 2 at t = 50, none from t = 100."""
    ecm = RollIn([1.0], h0=4, anneal_steps=100, rule="sample")
    assert [ecm.guide_steps(t) for t in (0, 50, 99, 100, 500)] == [4, 2, 0, 0, 0]
    ecm.begin_episode(50)
    actions = [ecm.select(_Draws([0.0]), P) for _ in range(4)]
    assert actions == [1, 1, 0, 0]


@PRODUCT
def test_product_distribution_by_hand(product):
    """(0.5, 0.5, 0) x (0, 0.5, 0.5) -> (0, 1, 0); (0.5, 0.25, 0.25)^2 -> (4, 1, 1) / 6."""
    p = np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5]])
    np.testing.assert_allclose(product(np.array([1.0, 1.0]), p), [0.0, 1.0, 0.0])
    np.testing.assert_array_equal(product(np.array([1.0, 1.0]), P), P[0])  # disjoint: p_0
    out = np.empty(3)
    assert product(np.array([2.0]), np.array([[0.5, 0.25, 0.25]]), out) is None
    np.testing.assert_allclose(out, [4 / 6, 1 / 6, 1 / 6])


@ROLL_IN
def test_roll_in_steps_by_hand(steps):
    """h = h0 (anneal - t) // anneal with h0 = 4, anneal = 100: 4, 2, 0, 0, 0."""
    assert [steps(4, 100, t) for t in (0, 50, 99, 100, 500)] == [4, 2, 0, 0, 0]


def test_product_rules_out_what_either_source_rules_out():
    """(0.5, 0.5, 0) x (0, 0.5, 0.5) -> (0, 1, 0); disjoint supports fall back on p_0."""
    ecm = ProductMixture([1.0, 1.0])
    p = np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5]])
    np.testing.assert_allclose(ecm.distribution(p), [0.0, 1.0, 0.0])
    np.testing.assert_allclose(ecm.distribution(P), P[0])
    half = ProductMixture([1.0, 0.0]).distribution(p)  # w = 0 ignores the skill
    np.testing.assert_allclose(half, p[0])


def test_epsilon_greedy_rule_matches_the_mixture():
    """w.p. epsilon a uniform action, else the greedy one."""
    p = np.array([0.2, 0.7, 0.1])
    assert select_by_rule(_Draws([0.5]), p, "epsilon_greedy", 0.1) == 1
    assert select_by_rule(_Draws([0.05, 0.0]), p, "epsilon_greedy", 0.1) == 0


def test_door_checks():
    """Bad parameters are refused with a message naming them."""
    with pytest.raises(ValueError, match="psi"):
        PolicyReuse([1.0], psi=1.5)
    with pytest.raises(ValueError, match="h0"):
        RollIn([1.0], h0=-1)
    with pytest.raises(ValueError, match="rule"):
        ProductMixture([1.0, 1.0], rule="greedy")


@pytest.fixture(scope="module")
def tiny_setup():
    """The tiny world with OA and an exact goal-homing skill (Q* of its homing world)."""
    world = GridWorld(map_text=TINY)
    homing = world.homing_world()
    config = GridConfig()
    dist = world.distance_to_goal()
    setup = Setup(
        world, homing, dist, optimal_values(dist, config.gamma), int(dist[world.start_state])
    )
    hd = homing.distance_to_goal()
    v = optimal_values(hd, config.gamma)
    m = homing.model
    q_gh = m.reward + np.where(m.terminal, 0.0, config.gamma * v[m.next_state])
    setup.skills = {"OA": ObstacleAvoidance(world), "GH": GoalHoming(q_gh)}
    setup.tables = {k: np.ascontiguousarray(s.table()) for k, s in setup.skills.items()}
    return setup, config


@pytest.mark.parametrize(
    "name", ["REUSE", "ROLLIN", "PRODUCT", "QINIT", "SHAPE-POT", "SHAPE-NAIVE", "ADAPT:OA+GH"]
)
def test_each_rival_learns_the_tiny_world(tiny_setup, name):
    """Each rival reaches the optimal greedy path from S on the tiny world within 20k steps.

    The naive bonus instead teaches values no policy of the true task has (Q > 1: the bonus
    collected on the way outweighs the goal's +1), the Sec. 2.5 criticism.
    """
    setup, config = tiny_setup
    cond = {c.name: c for c in ab.CONDITIONS}[name]
    _, steps, q, _ = ab.run_fast(setup, cond, config, np.random.default_rng(1), 20_000)
    if name == "SHAPE-NAIVE":
        assert q.max() > 1.0
    else:
        assert steps[-1] == setup.optimal
        assert q.max() <= 1.0 or cond.shaping == "potential"
