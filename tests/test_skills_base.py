"""Tests of priorlab.skills.base: skills as distributions, checked at the door."""

import numpy as np
import pytest

from priorlab.skills.base import (
    FunctionSkill,
    TabularSkill,
    UniformSkill,
    check_distribution,
    tabulate,
)


def test_function_skill_accepts_an_action_or_a_distribution():
    """A plain function returning an action index or probabilities is a skill."""
    np.testing.assert_array_equal(FunctionSkill(lambda s: 2, 3).probabilities(0), [0, 0, 1])
    np.testing.assert_allclose(FunctionSkill(lambda s: [0.5, 0.5, 0], 3)(0), [0.5, 0.5, 0])


@pytest.mark.parametrize(
    ("fn", "message"),
    [
        (lambda s: 3, "outside"),
        (lambda s: 1.5, "not an action"),
        (lambda s: [0.5, 0.6, -0.1], "non-negative"),
        (lambda s: [0.5, 0.6, 0.1], "sum to 1"),
        (lambda s: [0.5, 0.5], "shape"),
        (lambda s: [np.nan, 0.5, 0.5], "finite"),
    ],
)
def test_function_skill_bad_outputs(fn, message):
    """A function skill whose output is no action and no distribution is refused."""
    with pytest.raises(ValueError, match=message):
        FunctionSkill(fn, 3).probabilities(0)


def test_tabular_skill_and_tabulate_round_trip():
    """tabulate(TabularSkill(p), range(S)) == p."""
    p = np.array([[1.0, 0.0], [0.25, 0.75]])
    np.testing.assert_array_equal(tabulate(TabularSkill(p), range(2)), p)
    np.testing.assert_allclose(UniformSkill(4).probabilities(None), [0.25] * 4)


def test_bad_tables_and_sizes():
    """Tables must be 2-D with distribution rows; sizes must be positive."""
    with pytest.raises(ValueError, match="shape"):
        TabularSkill(np.ones(3))
    with pytest.raises(ValueError, match="sums to"):
        TabularSkill(np.ones((2, 2)))
    with pytest.raises(ValueError, match="non-negative"):
        TabularSkill(np.array([[2.0, -1.0]]))
    with pytest.raises(ValueError, match="n_actions"):
        UniformSkill(0)
    with pytest.raises(ValueError, match="callable"):
        FunctionSkill(3, 2)
    with pytest.raises(ValueError, match="sum to 1"):
        check_distribution([0.2, 0.2], 2)
