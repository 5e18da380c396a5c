"""Notebook 02's computed prose on small hand-made results: each branch's words."""

import math

import pandas as pd
import pytest

from priorlab.narration import nb02 as narrate
from priorlab.notebooks import numbers_in
from priorlab.prose import Prose

DP, TD = "semi-gradient DP", "semi-gradient TD(0)"


def _no_typed_number(text: Prose) -> None:
    printed = {n for c in text.claims for n in numbers_in(c.words)}
    assert set(numbers_in(text.markdown)) <= printed, text.markdown


def _claims(text: Prose) -> dict:
    return {c.what: c for c in text.claims}


def _curves(start, on, off):
    rows = [("on-policy", 0, 0, start), ("off-policy", 0, 0, start)]
    rows += [("on-policy", 0, 3000, on), ("off-policy", 0, 3000, off)]
    return pd.DataFrame(rows, columns=["controller", "run", "step", "max_abs_error"])


def test_recall_says_how_far_each_controller_got():
    """One controller shrank its error, the other grew it."""
    text = narrate.recall(_curves(30.0, 3.0, 60.0))
    _no_typed_number(text)
    assert text.markdown == (
        "In this table, after 3,000 steps, $\\max|\\hat Q - Q^*|$ shrank by a factor of 10 "
        "on-policy and grew by a factor of 2 off-policy."
    )


def test_off_policy_that_diverges_reproduces_fig_11_2():
    """Both norms grew and the expected update grows: reproduced."""
    text = narrate.off_policy({DP: 40.0, TD: 20.0}, 10.0, 1000, rate=0.2)
    _no_typed_number(text)
    md = text.markdown
    assert "After 1,000 updates, semi-gradient DP's $\\|w\\|$ is 4.0 times" in md
    assert "TD($0$)'s $\\|w\\|$ is 2.0 times $\\|w_0\\|$ (it grew)" in md
    assert "grows without bound" in md and md.endswith(
        "is reproduced: off-policy TD($0$) and DP diverge."
    )


def test_off_policy_that_stays_bounded_does_not():
    """A norm that shrank and a bounded expected update: not reproduced."""
    text = narrate.off_policy({DP: 5.0, TD: 20.0}, 10.0, 500, rate=-0.1)
    md = text.markdown
    assert "(it shrank)" in md and "(it grew)" in md and "stays bounded" in md
    assert md.endswith("is not reproduced: off-policy TD($0$) and DP do not both diverge here.")
    assert _claims(text)["Fig. 11.2 reproduced"].left == 0.0
    with pytest.raises(ValueError, match="both learners"):
        narrate.off_policy({DP: 5.0}, 10.0, 500, rate=-0.1)


def test_on_policy_branches():
    """Below or above ||w0||, constant factor or not, under 1% or not, one, none or more moved."""
    text = narrate.on_policy({DP: 8.0, TD: 9.0}, 10.0, 10_000, True, 0.005, [5])
    _no_typed_number(text)
    md = text.markdown
    assert "semi-gradient DP's $\\|w\\|$ is 8.000 and TD($0$)'s $\\|w\\|$ is 9.000, below" in md
    assert "$\\|w_0\\|$ = 10.00" in md and "by one constant factor $c$" in md
    assert "less than 1% of $v(7)$ is left" in md and "only $w_{5}$ (the start state's" in md
    text = narrate.on_policy({DP: 8.0, TD: 12.0}, 10.0, 100, False, -0.5, [])
    md = text.markdown
    assert ", above $\\|w_0\\|$" in md and "does not shrink $v(7)$" in md
    assert "more than 1% of $v(7)$" in md and "none: the run started in the lower state" in md
    md = narrate.on_policy({DP: 8.0, TD: 9.0}, 10.0, 100, True, 0.5, [2, 5]).markdown
    assert "TD($0$) moved $w_{2}$, $w_{5}$." in md


def _table(bounded, medians):
    betas = [0.0, 0.5, 0.8, 0.9, 1.0][: len(bounded)]
    return pd.DataFrame({"beta": betas, "runs": 10, "w_norm_median": medians, "bounded": bounded})


def test_sweep_with_a_threshold():
    """A measured threshold above the exact one; another seed with none."""
    table = _table([False, False, False, True, True], [1e6, 100, 20, 9, 8])
    per_run = pd.DataFrame({"run": [0, 1], "beta_threshold": [0.8, 0.9]})
    text = narrate.sweep(table, per_run, 0.9, 0.85, 0, {1: 0.9, 2: math.nan})
    _no_typed_number(text)
    md = text.markdown
    assert "is 1e+06 at the smallest swept $\\beta$ and 8 at the largest: smaller" in md
    assert "From $\\beta$ = 0.90 on, all 10 runs of seed 0 stay bounded" in md
    assert "(0.90 with base seed 1 and none with base seed 2)" in md
    assert "between 0.80 and 0.90" in md
    assert "exact threshold is 0.8500; the sampled one lies above it, by 0.0500." in md


def test_sweep_without_a_threshold():
    """No swept beta keeps every run bounded; a measured threshold below the exact."""
    table = _table([False, False, False, False, False], [1, 2, 3, 4, 5])
    per_run = pd.DataFrame({"run": [0], "beta_threshold": [math.nan]})
    text = narrate.sweep(table, per_run, math.nan, 0.95, 3, {})
    _no_typed_number(text)
    md = text.markdown
    assert "larger with more of the learner" in md
    assert "No swept $\\beta$ keeps all 10 runs of seed 3 bounded." in md
    assert "run by run" not in md and "sampled one" not in md
    below = narrate.sweep(table, per_run, 0.8, 0.85, 0, {}).markdown
    assert "lies below it, by 0.0500." in below
    assert narrate.sweep(table, per_run, 0.0, 0.0, 0, {}).markdown.endswith("lies at it.")


def test_paper_claim_branches():
    """Diverges and remedied; no divergence to remove; no remedy short of on-policy."""
    diverging = _table([False, False, True, True, True], [9, 9, 9, 9, 9])
    text = narrate.paper_claim(diverging, 0.8, 0.84)
    _no_typed_number(text)
    md = text.markdown
    assert "runs diverge, and an ECM with $\\beta$ from 0.80 on keeps every run bounded" in md
    assert "this run shows the mechanism" in md and "84% of the time, more than half" in md
    assert md.endswith("little room for guidance by prior knowledge.")
    stable = _table([True] * 5, [9] * 5)
    md = narrate.paper_claim(stable, 0.0, 0.0).markdown
    assert "runs do not diverge" in md and "does not show the mechanism" in md
    assert "less than half" in md and "little room" not in md
    never = _table([False] * 5, [9] * 5)
    md = narrate.paper_claim(never, math.nan, 0.95).markdown
    assert "no ECM weight short of the on-policy one" in md and "does not show" in md
