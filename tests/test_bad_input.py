"""A battery of bad input over the public entry points: each is a ValueError naming the problem.

Besides the message, each case checks *where* the error was raised: in priorlab's own code (a
check at the door), never deep inside numpy, pandas, gymnasium or a compiled kernel. Every
public door that takes a ``rng`` refuses anything but a ``np.random.Generator``, and every one
that takes a base ``seed`` refuses anything but an integer >= 0 (``None`` would draw fresh
entropy: a different result every call).
"""

from functools import cache
from pathlib import Path

import numpy as np
import pytest

import priorlab
from priorlab.agent import AdaptiveECMAgent, ECMAgent, run_episodes
from priorlab.ecm import Mixture
from priorlab.ecm.adaptive import AdaptiveMixture
from priorlab.envs.baird import baird_counterexample
from priorlab.envs.finite import FiniteMDPEnv
from priorlab.envs.gridworld import random_map
from priorlab.envs.tag import TagConfig
from priorlab.experiments import ablations as ab
from priorlab.experiments import divergence as dv
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mdp as mdp_experiment
from priorlab.experiments import tag
from priorlab.experiments.common import ReproduceOptions, world_seeds
from priorlab.learners.linear import run_off_policy_td
from priorlab.learners.linear_q import LinearQ
from priorlab.learners.tabular import QLearner
from priorlab.mdp import FiniteMDP, evaluate_policy, three_state_mdp, value_iteration
from priorlab.skills import FunctionSkill, GoalHoming, TabularSkill

PACKAGE = Path(priorlab.__file__).resolve().parent

GOOD_P = np.full((2, 1, 2), 0.5)
ZERO_R = np.zeros((2, 1, 2))

CASES = {
    "P wrong shape": (lambda: FiniteMDP(np.ones((2, 2)), np.ones((2, 2)), 0.9), "shape"),
    "P with NaN": (
        lambda: FiniteMDP(np.array([[[np.nan, 1.0]], [[0.5, 0.5]]]), ZERO_R, 0.9),
        "not a probability",
    ),
    "P negative": (
        lambda: FiniteMDP(np.array([[[1.5, -0.5]], [[0.5, 0.5]]]), ZERO_R, 0.9),
        "not a probability",
    ),
    "P rows not summing to 1": (lambda: FiniteMDP(GOOD_P * 0.9, ZERO_R, 0.9), "sums to"),
    "gamma out of range": (lambda: FiniteMDP(GOOD_P, ZERO_R, 0.0), "gamma"),
    "policy wrong shape": (
        lambda: evaluate_policy(three_state_mdp(), np.zeros(5, dtype=int)),
        "shape",
    ),
    "policy with NaN": (
        lambda: evaluate_policy(three_state_mdp(), np.full((3, 2), np.nan)),
        "finite",
    ),
    "weights negative": (lambda: Mixture([1.0, -0.5]), ">= 0"),
    "weights all zero": (lambda: Mixture([0.0, 0.0, 0.0]), "all be zero"),
    "weights wrong length": (lambda: Mixture([1.0, 1.0], n_sources=3), "expected 3 weights"),
    "weights NaN": (lambda: Mixture([np.nan, 1.0]), "finite"),
    "sources wrong shape": (
        lambda: Mixture([1.0, 1.0]).distribution(np.full((1, 3), 1 / 3)),
        "shape",
    ),
    "sources negative": (
        lambda: Mixture([1.0]).distribution(np.array([[1.5, -0.5]])),
        "non-negative",
    ),
    "skill table rows": (lambda: TabularSkill(np.array([[0.7, 0.7]])), "sums to"),
    "skill output NaN": (
        lambda: FunctionSkill(lambda s: [np.nan, 1.0], 2).probabilities(0),
        "finite",
    ),
    "skill action out of range": (
        lambda: FunctionSkill(lambda s: 5, 2).probabilities(0),
        "outside",
    ),
    "seed negative": (lambda: ReproduceOptions(seed=-3), "seed"),
    "runs zero": (lambda: ReproduceOptions(runs=0), "runs"),
    "unknown paper section": (lambda: priorlab.paper_facts("nowhere"), "unknown section"),
    # One rule for an integer (priorlab.checks): a float is not truncated, a bool is not 1.
    "skill state a float": (
        lambda: GoalHoming(np.zeros((4, 3))).probabilities(1.5),
        r"state must be an integer >= 0 and < 4; got 1.5 \(float\)",
    ),
    "skill state a bool": (
        lambda: GoalHoming(np.zeros((4, 3))).probabilities(True),
        r"state must be an integer >= 0 and < 4; got True \(bool\)",
    ),
    "curriculum seeds a float": (
        lambda: tag.compare_curriculum(tag.paper_curriculum(0.01), seeds=1.5),
        r"seeds must be an integer in 1\.\.1000; got 1.5 \(float\)",
    ),
    "curriculum seeds over the cap": (
        lambda: tag.compare_curriculum(tag.paper_curriculum(0.01), seeds=10**9),
        r"seeds must lie in 1\.\.1000 \(each seed learns both methods' curricula",
    ),
    "curriculum evaluation games a bool": (
        lambda: tag.compare_curriculum(tag.paper_curriculum(0.01), seeds=1, eval_games=True),
        r"eval_games must be an integer >= 1; got True \(bool\)",
    ),
    "sensitivity seeds over the cap": (
        lambda: tag.sensitivity(seeds=10**9),
        r"seeds must lie in 1\.\.1000 \(each seed learns both curricula at every point of the "
        r"grid\); got 1000000000",
    ),
    "sensitivity seeds a float": (lambda: tag.sensitivity(seeds=2.5), "seeds must be an integer"),
    "sensitivity eval_games zero": (
        lambda: tag.sensitivity(eval_games=0),
        "eval_games must be an integer >= 1; got 0",
    ),
    "sensitivity seed None": (lambda: tag.sensitivity(seed=None), "seed must be an integer"),
    "curriculum period a float": (
        lambda: tag.compare_curriculum(tag.paper_curriculum(0.01), period=2.5, seeds=1),
        "period must be an integer >= 1; got 2.5",
    ),
    "random map width a float": (
        lambda: random_map(10.0, 10, 20, np.random.default_rng(0)),
        r"width must be an integer >= 3; got 10.0 \(float\)",
    ),
}


def _raised_in_priorlab(excinfo) -> bool:
    last = Path(excinfo.traceback[-1].path).resolve()
    return PACKAGE in last.parents


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_a_clear_value_error_from_priorlab(case):
    """ValueError, with a message naming the problem, raised by priorlab's own check."""
    call, message = CASES[case]
    with pytest.raises(ValueError, match=message) as excinfo:
        call()
    assert _raised_in_priorlab(excinfo), f"raised at {excinfo.traceback[-1].path}"


# --- rng and seed at the door ---------------------------------------------------------------

#: What is not a ``np.random.Generator``: a seed, ``None``, a bare bit generator, the legacy API.
BAD_RNGS = {
    "int": lambda: 0,
    "None": lambda: None,
    "PCG64": lambda: np.random.PCG64(0),
    "RandomState": lambda: np.random.RandomState(0),
}

GRID_MAP = "#######\n#S..#.#\n#..#..#\n#....G#\n#######\n"
CONDITIONS = {c.name: c for c in ab.CONDITIONS}


@cache
def _grid() -> gw.Setup:
    """A small grid world prepared (goal homing learned) with the default config."""
    return gw.prepare(GRID_MAP, None, gw.GridConfig(), np.random.default_rng(0))


def _agent() -> ECMAgent:
    return ECMAgent(QLearner(3, 2), Mixture([1.0]))


def _adaptive_agent() -> AdaptiveECMAgent:
    return AdaptiveECMAgent(QLearner(3, 2), AdaptiveMixture([1.0], n_states=3))


def _q_learning(rng, fast):
    mdp = three_state_mdp()
    config = mdp_experiment.QLearningConfig(steps=10, every=5)
    q_star = value_iteration(mdp.with_gamma(config.gamma)).q
    if fast is None:
        return mdp_experiment.run_q_learning_reference(mdp, q_star, "on-policy", config, rng)
    return mdp_experiment.run_q_learning(mdp, q_star, "on-policy", config, rng, fast)


def _off_policy_td(rng):
    p = baird_counterexample()
    return run_off_policy_td(rng, p.mdp, p.features, p.target, p.behaviour, p.w0, 0.01, 5)


def _tag_weights(game: TagConfig) -> np.ndarray:
    return np.zeros((game.n_runners, game.n_actions, tag.N_FEATURES))


def _grid_q() -> np.ndarray:
    return np.zeros((_grid().world.n_states, 3))


def _grid_eval_point(rng):
    s = _grid()
    return gw.evaluate_point(_grid_q(), s.world, rng, 10, s.dist, s.v_star, True)


def _grid_run(run, rng):
    return run(_grid(), gw.AgentSpec("TRA", (), (1.0,)), gw.GridConfig(), rng, 10)


def _ablation_run(run, condition, rng):
    return run(_grid(), CONDITIONS[condition], gw.GridConfig(), rng, 10)


def _misplaced_goal_homing(rng):
    world = _grid().world
    return ab.misplaced_goal_homing(world, ab.wrong_goal_cell(world), rng)


SOLO = TagConfig(n_runners=1, max_time=2.0)

#: Every public door that takes a ``rng``, called with good arguments and the given ``rng``.
RNG_DOORS = {
    "ECMAgent.act": lambda rng: _agent().act(rng, 0),
    "AdaptiveECMAgent.act": lambda rng: _adaptive_agent().act(rng, 0),
    "run_episodes": lambda rng: run_episodes(
        FiniteMDPEnv(three_state_mdp(), max_episode_steps=5), _agent(), 1, rng
    ),
    "LinearQ.act": lambda rng: LinearQ(4, 2).act(rng, np.array([0, 2])),
    "run_off_policy_td": _off_policy_td,
    "mdp.run_q_learning_reference": lambda rng: _q_learning(rng, None),
    "mdp.run_q_learning fast": lambda rng: _q_learning(rng, True),
    "mdp.run_q_learning reference": lambda rng: _q_learning(rng, False),
    "divergence.run_baird_td": lambda rng: dv.run_baird_td([rng], [0.0], n_steps=5),
    "divergence.run_baird": lambda rng: dv.run_baird(rng, n_steps=5),
    "tag.play_games": lambda rng: tag.play_games(
        rng, SOLO, _tag_weights(SOLO), None, 1, tag.LearningConfig(), learn=False
    ),
    "tag.play_games_reference": lambda rng: tag.play_games_reference(
        rng, SOLO, [LinearQ(tag.N_FEATURES, SOLO.n_actions)], [], 1, tag.LearningConfig(), False
    ),
    "tag.run_curriculum": lambda rng: tag.run_curriculum(
        rng, [tag.Increment(1, False, 1)], SOLO, tag.LearningConfig()
    ),
    "tag.evaluate": lambda rng: tag.evaluate(rng, SOLO, _tag_weights(SOLO), 1),
    "tag.record_games": lambda rng: tag.record_games(rng, SOLO, None),
    "gridworld.greedy_path": lambda rng: gw.greedy_path(_grid_q(), _grid().world, rng, 10),
    "gridworld.evaluate_greedy": lambda rng: gw.evaluate_greedy(_grid_q(), _grid().world, rng, 10),
    "gridworld.evaluate_point": _grid_eval_point,
    "gridworld.run_reference": lambda rng: _grid_run(gw.run_reference, rng),
    "gridworld.run_fast": lambda rng: _grid_run(gw.run_fast, rng),
    "ablations.misplaced_goal_homing": _misplaced_goal_homing,
    "ablations.run_reference": lambda rng: _ablation_run(ab.run_reference, "PRODUCT", rng),
    "ablations.run_fast paper mixture": lambda rng: _ablation_run(ab.run_fast, "TRA", rng),
    "ablations.run_fast new rule": lambda rng: _ablation_run(ab.run_fast, "PRODUCT", rng),
    "ablations.final_weights": lambda rng: _ablation_run(ab.final_weights, "ADAPT:OA+GH", rng),
}


@pytest.mark.parametrize("bad", sorted(BAD_RNGS))
@pytest.mark.parametrize("door", sorted(RNG_DOORS))
def test_a_rng_that_is_not_a_generator_is_refused_at_the_door(door, bad):
    """An int, None, a PCG64 or a RandomState: a ValueError from priorlab, not deep inside."""
    with pytest.raises(ValueError, match="must be a np.random.Generator") as excinfo:
        RNG_DOORS[door](BAD_RNGS[bad]())
    assert _raised_in_priorlab(excinfo), f"raised at {excinfo.traceback[-1].path}"


@pytest.mark.parametrize("door", sorted(RNG_DOORS))
def test_every_rng_door_runs_with_a_generator(door):
    """The same calls with a Generator run: the cases above fail on the rng alone."""
    RNG_DOORS[door](np.random.default_rng(0))


def test_an_int_rng_is_told_how_to_make_a_generator():
    """The message says what to pass: the seed given, wrapped in np.random.default_rng."""
    with pytest.raises(ValueError, match=r"np\.random\.default_rng\(7\)"):
        LinearQ(4, 2).act(7, np.array([0]))
    with pytest.raises(ValueError, match=r"rngs\[1\] must be a np.random.Generator"):
        dv.run_baird_td([np.random.default_rng(0), 1], [0.0, 0.0], n_steps=5)
    with pytest.raises(ValueError, match="one np.random.Generator per run"):
        dv.run_baird_td(np.random.default_rng(0), [0.0], n_steps=5)


#: Not a seed: fresh entropy (``None``), a float, a string, a bool, a negative number.
BAD_SEEDS = {"None": None, "float": 1.5, "str": "0", "bool": True, "negative": -1}
TINY_WORLD = gw.paper_world("10x10", 1, 10)

#: Every public door of these modules that takes a base ``seed``.
SEED_DOORS = {
    "mdp.run_controllers": lambda seed: mdp_experiment.run_controllers(
        mdp_experiment.QLearningConfig(steps=10, every=5), 1, seed
    ),
    "divergence.run_beta_sweep": lambda seed: dv.run_beta_sweep(dv.DivergenceConfig(), seed),
    "common.world_seeds": lambda seed: world_seeds(seed, 0),
    "ablations.prepare_world": lambda seed: ab.prepare_world(TINY_WORLD, gw.GridConfig(), seed, 0),
    "ablations.prepare_world_cached": lambda seed: ab.prepare_world_cached(
        TINY_WORLD, gw.GridConfig(), seed, 0
    ),
    "ablations.run_conditions": lambda seed: ab.run_conditions([TINY_WORLD], seed=seed),
    "ablations.run_conditions_cached": lambda seed: ab.run_conditions_cached(
        [TINY_WORLD], seed=seed
    ),
    "tag.run_experiment": lambda seed: tag.run_experiment(seed=seed),
    "tag.run_method": lambda seed: tag.run_method(tag.paper_curriculum(), seed=seed),
}


@pytest.mark.parametrize("bad", sorted(BAD_SEEDS))
@pytest.mark.parametrize("door", sorted(SEED_DOORS))
def test_a_seed_that_is_not_an_integer_is_refused_at_the_door(door, bad):
    """``seed=None`` (or a float, a string, a bool, a negative) is a ValueError, not a run."""
    with pytest.raises(ValueError, match="must be an integer >= 0") as excinfo:
        SEED_DOORS[door](BAD_SEEDS[bad])
    assert _raised_in_priorlab(excinfo), f"raised at {excinfo.traceback[-1].path}"


def test_run_controllers_needs_at_least_one_run():
    """No runs would give an empty concatenation deep inside pandas."""
    config = mdp_experiment.QLearningConfig(steps=10, every=5)
    with pytest.raises(ValueError, match=r"runs must lie in 1\.\.1000 \(.*\); got 0$"):
        mdp_experiment.run_controllers(config, 0, 0)


def test_numpy_integers_are_integers_at_every_door():
    """What numpy's sums and ``Discrete.sample()`` return is accepted where an int is."""
    assert tag.Increment(1, False, np.int64(3)).games == 3
    assert tag.LearningConfig(period=np.int32(5)).period == 5
    skill = GoalHoming(np.zeros((4, 3)))
    np.testing.assert_array_equal(skill.probabilities(np.int64(2)), skill.probabilities(2))
