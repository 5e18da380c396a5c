"""A battery of bad input over the public entry points: each is a ValueError naming the problem.

Besides the message, each case checks *where* the error was raised: in priorlab's own code (a
check at the door), never deep inside numpy, pandas or gymnasium.
"""

from pathlib import Path

import numpy as np
import pytest

import priorlab
from priorlab.ecm import Mixture
from priorlab.experiments.common import ReproduceOptions
from priorlab.mdp import FiniteMDP, evaluate_policy, three_state_mdp
from priorlab.skills import FunctionSkill, TabularSkill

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
