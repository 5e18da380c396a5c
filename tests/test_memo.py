"""Tests of priorlab.memo: bounded, named memos that return copies, and their clearing."""

import numpy as np
import pandas as pd
import pytest

from priorlab import memo
from priorlab.memo import MEMOS, Memo, clear_all


@pytest.fixture
def fresh():
    """A memo that is taken out of MEMOS again afterwards."""
    made = []

    def make(name, maxsize, **kwargs):
        made.append(name)
        return Memo(name, maxsize, **kwargs)

    yield make
    for name in made:
        MEMOS.pop(name, None)


def test_computes_once_and_returns_copies(fresh):
    """The second get does not compute; changing a returned value leaves the memo as it was."""
    calls = []
    m = fresh("test.once", 2)

    def compute():
        calls.append(1)
        return {"a": np.zeros(2)}

    first = m.get("k", compute)
    first["a"][0] = 9.0
    second = m.get("k", compute)
    assert calls == [1] and second["a"][0] == 0.0 and "k" in m and len(m) == 1


def test_is_bounded_least_recently_used_first(fresh):
    """A memo of 2 keeps the two last used."""
    m = fresh("test.bounded", 2, copier=lambda v: v)
    m.get("a", lambda: 1)
    m.get("b", lambda: 2)
    m.get("a", lambda: 0)  # a used again: b is now the least recent
    m.get("c", lambda: 3)
    assert "a" in m and "c" in m and "b" not in m and len(m) == 2


def test_doors(fresh):
    """A taken name or a bad maxsize is refused."""
    fresh("test.door", 1)
    with pytest.raises(ValueError, match="exists already"):
        Memo("test.door", 1)
    for bad in (0, 1.5, True, None):
        with pytest.raises(ValueError, match="maxsize must be an integer"):
            Memo(f"test.bad.{bad!r}", bad)


def test_every_memo_of_the_experiments_is_listed_and_bounded():
    """The ablations' and the map family's memos are in MEMOS, bounded; clear_all empties them."""
    import priorlab.experiments.ablations  # noqa: F401  (makes their memos)
    import priorlab.experiments.mapfamily  # noqa: F401

    names = {
        "ablations.prepare_world",
        "ablations.run_conditions",
        "ablations.rule_comparison",
        "mapfamily.run_family",
    }
    assert names <= set(MEMOS)
    assert all(MEMOS[n].maxsize <= 512 for n in names)
    MEMOS["ablations.rule_comparison"].put("x", pd.DataFrame())
    clear_all()
    assert all(len(m) == 0 for m in memo.MEMOS.values())


def test_a_checkers_truth_does_not_depend_on_what_the_memo_holds():
    """nb05's family medians: the same from a cleared memo, and after a caller changed its copy."""
    from priorlab.exercises import nb05_family
    from priorlab.experiments import gridworld as gw
    from priorlab.experiments import mapfamily as mf

    clear_all()
    first = nb05_family._family_medians()
    runs, _ = mf.run_family_cached(nb05_family.FAMILY, gw.GridConfig(), nb05_family.FAMILY_SEED)
    runs["convergence_step"] = 1.0  # a notebook's cell changes what it was given
    assert nb05_family._family_medians() == first
    clear_all()
    assert nb05_family._family_medians() == first
