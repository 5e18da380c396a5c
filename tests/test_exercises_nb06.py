"""Notebook 06: the reference solutions pass the checkers on the notebook's tables; wrong fail."""

import numpy as np
import pandas as pd
import pytest

from priorlab.exercises import nb06
from priorlab.experiments import ablations as ab


@pytest.fixture(scope="module")
def stats():
    """The notebook's 25x25 statistics for TRA, the bad skills and naive shaping.

    Only the first 4 of the notebook's 10 runs (the same seed streams) to keep the test fast.
    """
    by = {c.name: c for c in ab.CONDITIONS}
    names = ("TRA", "WALL", "AVOID", "GH-WRONG", "SHAPE-NAIVE")
    world = ab.paper_worlds(runs=4)[1]
    results, _ = ab.run_conditions([world], [by[n] for n in names], world_indices=(1,))
    return ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))


def test_reference_solutions_pass(capsys, solutions, stats):
    """Both reference answers are accepted."""
    ns = solutions("06")
    assert nb06.check_costliest_bad_skill(ns["answer_1"], stats)
    assert nb06.check_naive_shaping_runs(ns["answer_2"], stats)
    assert capsys.readouterr().out.count("Correct") == 2


@pytest.mark.parametrize("answer", [None, "WALL", "GH-WRONG", "TRA", 3])
def test_wrong_bad_skill_answers(stats, answer):
    """The cheaper bad skills, a non-bad condition and garbage are refused."""
    assert nb06.check_costliest_bad_skill(answer, stats) is False


@pytest.mark.parametrize("answer", [None, 10, 0.5, "none", float("inf"), False, "0"])
def test_wrong_shaping_answers(stats, answer):
    """A wrong count, a fraction, a bool, a string and garbage are refused, never raising."""
    assert nb06.check_naive_shaping_runs(answer, stats) is False


def test_checkers_survive_an_empty_table():
    """Handed an empty table, the checkers say so instead of raising."""
    assert nb06.check_costliest_bad_skill("AVOID", pd.DataFrame()) is False
    assert nb06.check_naive_shaping_runs(0, pd.DataFrame()) is False
