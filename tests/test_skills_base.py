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


@pytest.mark.parametrize("state", [-1, 5, 2.9, True, None, "1"])
def test_tabular_skill_refuses_a_state_that_is_not_an_index_in_range(state):
    """P9: -1 is not the last row, 2.9 not row 2, True not row 1, 5 no IndexError."""
    skill = TabularSkill(np.eye(3)[[0, 1, 2, 0, 1]])
    with pytest.raises(ValueError, match=r"state must be an integer >= 0 and < 5"):
        skill.probabilities(state)


def test_tabular_skill_accepts_every_state_index_numpy_ones_too():
    """P9 near misses: 0 and 4 (the edges) and a numpy integer are accepted."""
    skill = TabularSkill(np.eye(3)[[0, 1, 2, 0, 1]])
    np.testing.assert_array_equal(skill.probabilities(0), [1, 0, 0])
    np.testing.assert_array_equal(skill.probabilities(4), [0, 1, 0])
    np.testing.assert_array_equal(skill.probabilities(np.int64(2)), [0, 0, 1])


@pytest.mark.parametrize("n_actions", [3.7, "3", True, None, 0, 3.0])
def test_simple_skills_refuse_an_action_count_that_is_not_a_positive_integer(n_actions):
    """P10: UniformSkill and FunctionSkill refuse 3.7, '3', True, None, 0 and even 3.0."""
    with pytest.raises(ValueError, match="n_actions must be an integer >= 1"):
        UniformSkill(n_actions)
    with pytest.raises(ValueError, match="n_actions must be an integer >= 1"):
        FunctionSkill(lambda s: 0, n_actions)


def test_simple_skills_accept_one_action_and_numpy_integers():
    """P10 near misses: 1 action and ``np.int64(3)`` are accepted, as Python ints."""
    assert UniformSkill(1).n_actions == 1
    assert type(FunctionSkill(lambda s: 0, np.int64(3)).n_actions) is int


@pytest.mark.parametrize("out", [None, "a", 1j, True, 1.5, float("nan"), [True, False, False]])
def test_function_skill_refuses_an_output_that_is_neither_an_action_nor_a_distribution(out):
    """P10: None, a string, complex, a bool, 1.5, nan, bools: a ValueError naming the skill."""
    skill = FunctionSkill(lambda s: out, 3, "odd")
    with pytest.raises(ValueError, match="odd"):
        skill(0)


def test_function_skill_accepts_integer_valued_outputs_of_every_kind():
    """P10 near misses: an int, ``np.int64``, ``2.0`` and a 0-d array are action indices."""
    for out in (2, np.int64(2), 2.0, np.array(2)):
        np.testing.assert_array_equal(FunctionSkill(lambda s, o=out: o, 3)(0), [0, 0, 1])
    with pytest.raises(ValueError, match="outside 0..2"):
        FunctionSkill(lambda s: 3, 3)(0)


@pytest.mark.parametrize("p", [["0.5", "0.5"], [0.5 + 0j, 0.5], [None, 1.0], [[0.5], [0.5, 0]]])
def test_check_distribution_refuses_what_is_not_real_numbers(p):
    """Strings, complex numbers, None or a ragged list are not silently converted."""
    with pytest.raises(ValueError, match="real numbers"):
        check_distribution(p, 2)


def test_a_table_is_copied_not_frozen_in_place():
    """TabularSkill keeps a read-only copy: the caller's array stays writable and unshared."""
    given = np.array([[0.5, 0.5], [1.0, 0.0]])
    skill = TabularSkill(given)
    assert given.flags.writeable and not skill.p.flags.writeable
    given[0] = [0.0, 1.0]
    assert skill.probabilities(0).tolist() == [0.5, 0.5]


def test_a_bool_among_the_numbers_of_a_table_is_refused():
    """[1, True] is not read as [1, 1] (numpy's reading), in a table or a returned distribution."""
    with pytest.raises(ValueError, match=r"^p must be an array of real numbers; .*True \(bool\)"):
        TabularSkill([[0.5, 0.5], [True, 0]])
    skill = FunctionSkill(lambda s: [0, True], 2, "flag")
    with pytest.raises(ValueError, match=r"the output of skill 'flag' must be an array of real"):
        skill.probabilities(0)


def test_a_uniform_skill_too_large_is_refused_at_the_door():
    """UniformSkill(10**10) is a ValueError, not a MemoryError."""
    from priorlab.skills.base import MAX_ACTIONS

    for bad in (10**10, MAX_ACTIONS + 1):
        with pytest.raises(ValueError, match="n_actions must be an integer"):
            UniformSkill(bad)
    assert UniformSkill(MAX_ACTIONS).probabilities(0).size == MAX_ACTIONS
