"""Notebook 01's computed prose on small hand-made curves: each branch's words."""

import pandas as pd
import pytest

from priorlab.narration import nb01 as narrate
from priorlab.notebooks import numbers_in
from priorlab.prose import Prose


def _curves(errors, optimal):
    """Curves at steps 0, 100, 200: ``errors[controller][run]`` and ``optimal[...]`` per step."""
    rows = []
    for controller, per_run in errors.items():
        for run, values in enumerate(per_run):
            for k, (error, ok) in enumerate(zip(values, optimal[controller][run], strict=True)):
                rows.append((controller, run, 100 * k, error, ok))
    columns = ["controller", "run", "step", "max_abs_error", "greedy_is_optimal"]
    return pd.DataFrame(rows, columns=columns)


GOOD = _curves(
    {"on-policy": [(30, 2, 0.2), (30, 3, 0.3)], "off-policy": [(30, 5, 0.5), (30, 6, 0.6)]},
    {
        "on-policy": [(False, True, True), (False, False, True)],
        "off-policy": [(False, True, True), (False, True, True)],
    },
)
BAD = _curves(
    {"on-policy": [(30, 2, 1.0)], "off-policy": [(30, 40, 60)]},
    {"on-policy": [(False, True, True)], "off-policy": [(False, False, False)]},
)


def _claims(text: Prose) -> dict:
    return {c.what: c for c in text.claims}


def _no_typed_number(text: Prose) -> None:
    printed = {n for c in text.claims for n in numbers_in(c.words)}
    assert set(numbers_in(text.markdown)) <= printed, text.markdown


def test_a_run_that_converges_says_so():
    """Factors of the worst runs, the closer controller, pi* in every run, the claim holds."""
    text = narrate.convergence(GOOD, 200)
    md, claims = text.markdown, _claims(text)
    _no_typed_number(text)
    assert "start at $\\max|\\hat Q - Q^*|$ = 30.0" in md
    assert "shrank by a factor of 50 off-policy (to 0.60)" in md
    assert "shrank by a factor of 100 on-policy (to 0.30)" in md
    assert "the on-policy learner ends closer to $Q^*$" in md and "(0.25 against 0.55)" in md
    assert "reaches $\\pi^*$ in every run, at the latest after 200 steps" in md
    assert "optimal in 4 of the 4 runs" in md and "worst of 2 runs" in md
    assert "learned $\\pi^*$ in every run" in md and md.endswith("holds in this run.")
    assert claims["paper's claim holds"].left == 1.0
    assert claims["off-policy: factor"].left == pytest.approx(50)


def test_a_run_that_does_not_converge_says_so():
    """An error that grew, a greedy policy never optimal: the claim does not hold."""
    text = narrate.convergence(BAD, 200)
    md = text.markdown
    _no_typed_number(text)
    assert "grew by a factor of 2 off-policy (to 60.00)" in md
    assert "shrank by a factor of 30 on-policy (to 1.00)" in md
    assert "on-policy learner ends closer to" in md
    assert "does not reach $\\pi^*$ in every run;" in md and "at the latest" not in md
    assert "optimal in 1 of the 2 runs" in md
    assert "it has not learned $\\pi^*$ in every run" in md
    assert md.endswith("does not hold in this run (a longer run may change that).")
    assert _claims(text)["paper's claim holds"].left == 0.0


def test_the_other_comparisons():
    """Farther from, as close to; an error that stayed where it started."""
    farther = _curves(
        {"on-policy": [(30, 5, 3.0)], "off-policy": [(30, 5, 1.0)]},
        {"on-policy": [(True,) * 3], "off-policy": [(True,) * 3]},
    )
    assert "on-policy learner ends farther from $Q^*$" in narrate.convergence(farther, 200).markdown
    same = _curves(
        {"on-policy": [(30, 5, 1.0)], "off-policy": [(30, 5, 1.0)]},
        {"on-policy": [(True,) * 3], "off-policy": [(True,) * 3]},
    )
    assert "ends as close to $Q^*$" in narrate.convergence(same, 200).markdown
    text = Prose()
    assert narrate.change(text, 2.0, 2.0, "x") == "stayed where it started"
    assert narrate.change(text, 2.0, 1.0, "x") == "shrank by a factor of 2"


def test_bad_curves_are_refused():
    """A missing controller or record says what was expected."""
    with pytest.raises(ValueError, match="both controllers"):
        narrate.convergence(GOOD[GOOD.controller == "on-policy"], 200)
    with pytest.raises(ValueError, match="step 300"):
        narrate.convergence(GOOD, 300)
