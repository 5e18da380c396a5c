"""Notebook 05: the reference solutions pass the checkers on the notebook's tables; wrong fail."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from priorlab.exercises import nb05
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw


@pytest.fixture(scope="module")
def tables():
    """The notebook's 10x10 tables: statistics, weight sweep, temperatures, rules."""
    w10 = ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0]
    results, _ = ab.run_conditions([w10], ab.PAPER_CONDITIONS)
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    sweep = ab.weight_sweep(w10, nb05.W_OA, nb05.W_GH)
    temps = ab.temperature_sweep(w10, nb05.TEMPERATURES)
    rules = ab.rule_comparison(replace(w10, budget=nb05.RULE_BUDGET))
    return stats, sweep, temps, rules


def test_reference_solutions_pass(capsys, solutions, tables):
    """All five reference answers are accepted."""
    ns = solutions("05")
    stats, sweep, temps, rules = tables
    assert nb05.check_best_single_skill(ns["answer_1"], stats)
    assert nb05.check_share_of_speedup(ns["answer_2"], stats)
    assert nb05.check_fastest_weights(ns["answer_3"], sweep)
    assert nb05.check_best_temperature(ns["answer_4"], temps)
    assert nb05.check_sample_rule_tra(ns["answer_5"], rules)
    assert capsys.readouterr().out.count("Correct") == 5


@pytest.mark.parametrize("answer", [None, "GH", 3, "", ["OA"]])
def test_wrong_single_skill_answers(tables, answer):
    """GH (slower) and garbage are refused, never raising."""
    assert nb05.check_best_single_skill(answer, tables[0]) is False


@pytest.mark.parametrize(
    "answer", [None, 98.8, 0.5, "most", float("nan"), 0.94, 0.96, 1.0, "0.99", True]
)
def test_wrong_share_answers(tables, answer):
    """A percentage, near misses (0.96 is GH's share), a string, a bool and garbage are refused."""
    assert nb05.check_share_of_speedup(answer, tables[0]) is False


@pytest.mark.parametrize(
    "answer", [None, (0.0, 0.0), (0.5, 1.0), (1.0, 1.0), (1.0, 0.5), (3.0, 3.0), "2,1", (1,)]
)
def test_wrong_weight_answers(tables, answer):
    """TRA's cell, cells 5% off the best (1,1), a cell not in the grid and garbage are refused."""
    assert nb05.check_fastest_weights(answer, tables[1]) is False


@pytest.mark.parametrize("answer", [None, 0.1, 1.0, 0.7, "cold", "0.05"])
def test_wrong_temperature_answers(tables, answer):
    """Temperatures outside the best one's interval, one not swept and garbage are refused."""
    assert nb05.check_best_temperature(answer, tables[2]) is False


@pytest.mark.parametrize("answer", [None, 30, 1.5, "none", False, "0"])
def test_wrong_rule_answers(tables, answer):
    """A wrong count, a fraction, a bool, a string and garbage are refused."""
    assert nb05.check_sample_rule_tra(answer, tables[3]) is False


@pytest.mark.parametrize("answer", [0.05, 0.3])
def test_noise_tied_temperatures_pass(tables, answer):
    """Both temperatures whose means lie inside the best mean's bootstrap interval count."""
    assert nb05.check_best_temperature(answer, tables[2]) is True


@pytest.mark.parametrize("answer", [0.98, 0.995])
def test_close_share_answers_pass(tables, answer):
    """A share within 0.01 of the true 0.988 counts."""
    assert nb05.check_share_of_speedup(answer, tables[0]) is True


def test_checkers_survive_an_empty_table():
    """Handed an empty table, every checker says so instead of raising."""
    empty = pd.DataFrame()
    assert nb05.check_best_single_skill("OA", empty) is False
    assert nb05.check_share_of_speedup(0.9, empty) is False
    assert nb05.check_fastest_weights((1.0, 1.0), empty) is False
    assert nb05.check_best_temperature(1.0, empty) is False
    assert nb05.check_sample_rule_tra(0, empty) is False
