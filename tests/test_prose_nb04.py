"""Notebook 04's words follow its runs: other settings, fixed Markdown, no answer in the text.

The notebook runs twice (solutions edition) with its settings cell changed: another seed and
another ``GridConfig(rule_epsilon=...)``. Its computed prose must hold in both, and its key claims
(looked up by their ``what`` label) must state that run's own numbers.
"""

from pathlib import Path

import nbformat
import numpy as np
import pytest

from priorlab.course import student_edition
from priorlab.exercises import nb04 as check
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "04-skill-mixing.ipynb"
PROBES = {
    "epsilon": "config.rule_epsilon",
    "seed": "seed",
    "floor": "{k: v.get('ratio_mean_floor') for k, v in summary.items()}",
    "median": "{k: v.get('ratio_median') for k, v in summary.items()}",
    "alt_floor": "{k: v.get('ratio_mean_floor') for k, v in alt.items()}",
    "sba10": "summary['10x10']['SBA']['convergence_steps_mean_floor']",
    "tra_variant": "float(table_6.loc['no skill (TRA)', 'censored mean'])",
}


def _claims(nb) -> dict:
    """Every claim the run's prose made, by label (a label used twice: its last claim)."""
    return {c.what: c for _, _, claims in shown_prose(nb) for c in claims if c.what}


@pytest.fixture(
    scope="module",
    params=[("seed = 0", "seed = 7"), ("GridConfig()", "GridConfig(rule_epsilon=0.3)")],
)
def run(request):
    """The notebook with one setting changed: its node and the probes' values."""
    return run_with(NOTEBOOK, [request.param], PROBES)


def test_the_prose_holds_under_other_settings(run):
    """No claim with the wrong word, no number typed into a template; the setting took."""
    nb, values = run
    assert prose_problems(nb) == []
    assert (values["seed"], values["epsilon"]) in {(7, 0.5), (0, 0.3)}


def test_the_key_claims_state_this_run(run):
    """The gap verdicts, the ratios and the variants' TRA are the run's own numbers."""
    nb, values = run
    claims = _claims(nb)
    floor, median = values["floor"], values["median"]
    grows = floor["25x25"] > floor["10x10"] and median["25x25"] > median["10x10"]
    assert claims["these maps"].left == float(grows)
    assert claims["censored ratio small, these maps"].left == pytest.approx(floor["10x10"])
    assert claims["censored ratio large, these maps"].left == pytest.approx(floor["25x25"])
    alt = list(values["alt_floor"].values())
    assert claims["censored ratio large, the second maps"].left == pytest.approx(alt[1])
    assert claims["SBA 10x10 censored mean"].left == pytest.approx(values["sba10"])
    assert claims["TRA variant censored mean"].left == pytest.approx(values["tra_variant"])


def test_epsilon_03_changes_the_verdict_words(run):
    """With epsilon 0.3 the censored gap grows (about 30.7x -> 87.1x): the text says so."""
    nb, values = run
    if values["epsilon"] != 0.3:
        pytest.skip("the seed run")
    text = "".join(md for _, md, _ in shown_prose(nb))
    assert "on censored means it grows, from 30.7× to 87.1×" in text
    assert "holds only on censored means on these maps" in text


def test_the_stored_notebook_prose_holds():
    """The stored outputs (seed 0, GridConfig()) make no wrong claim."""
    assert prose_problems(nbformat.read(NOTEBOOK, as_version=4)) == []


SETTING = "stated setting (GridConfig(), the paper's protocol, run counts, budgets)"
MAP = "map fact (fixed maps and model, the paper's counts)"
MATH = "math or the question's format"
ALLOWED = {
    "0": MATH,  # rewards 0, action 0 = FWD, q_0 = 0
    "0,": MATH,  # "$q_0 = 0$, ..." tokens read with their comma
    "1": MATH,  # rewards, probability 1, T = 1, weights 1
    "1,": MATH,
    "−1": MATH,  # the reward for striking a wall
    "2": MATH,  # action 2 = CCW, two skills
    "3": MATH,  # three actions, 3 decimals
    "4": MATH,  # 4 decimals
    "8": MAP,  # eight headings
    "10": MATH,  # 10 % per action at gamma 0.9
    "12": "the questions' points",
    "13": MAP,  # 13 obstacles
    "14": MAP,  # the shortest path at 10x10
    "15": MAP,  # a path one action longer
    "16": MAP,  # two actions longer
    "20": "the paper's",  # its 10x10 ratio, its 20 runs at 25x25
    "30": SETTING,  # runs at 10x10
    "36": MAP,  # border cells
    "45": MAP,  # a 45-degree turn
    "49": MAP,  # blocked cells
    "51": MAP,
    "60": SETTING,  # the random walk drawn is cut at 60 actions
    "75": "the paper's",  # its 25x25 ratio
    "95": MATH,  # the 95% band
    "250": SETTING,  # eval_every
    "406": MAP,
    "1,000": SETTING,  # the evaluation cap
    "1,224": MAP,
    "1.96": MATH,
    "1993": "a citation (Koenig & Simmons)",
    "2,500": "the paper's",  # its 10x10 SBA steps
    "9,744": MAP,
    "100,000": SETTING,  # the variants' budget
    "0.001": MATH,  # answer tolerances
    "0.0001": MATH,
}


def test_no_run_number_in_fixed_markdown():
    """Every number left in a Markdown cell is fixed for every setting (ALLOWED says why)."""
    found = markdown_numbers(nbformat.read(NOTEBOOK, as_version=4))
    assert [(i, n) for i, n in found if n not in ALLOWED] == []


def _answers() -> list[str]:
    """The published answers of questions 1-4 as the checks print them (3 or 4 decimals)."""
    g1, g2, g3, g4 = check.q1_givens(), check.q2_givens(), check.q3_givens(), check.q4_givens()
    q, t = np.array(g1["q"]), g1["temperature"]
    p1 = np.exp(q / t) / np.exp(q / t).sum()
    q_far = g2["gamma"] ** (np.array(g2["actions_to_goal"]) - 1.0)
    p2 = np.exp(q_far) / np.exp(q_far).sum()
    p3 = np.array(g3["weights"]) @ np.array(g3["p_sources"]) / sum(g3["weights"])
    eps = g4["epsilon"]
    out = [f"{v:.3f}" for v in (*p1, *p3)] + [f"{p2.max():.4f}"]
    return out + [f"{(3 - 2 * eps) / 3:.3f}", f"{eps / 3:.3f}"]


ISSUE_ITEMS = [
    "the gap shrinks",
    "does not hold on these maps",
    "about 1,400 steps",
    "about 62,000",
    "1,433 against 1,000",
    "6–8× on means",
    "ratio of medians is about 8",
    "about 15,800",
    "931,000",
    "8,250",
]


def test_no_answer_in_the_student_text():
    """The student edition states no published answer and none of the issue's run numbers."""
    text = nbformat.writes(student_edition(NOTEBOOK))
    assert len(_answers()) == 9
    for answer in _answers() + ISSUE_ITEMS:
        assert answer not in text, answer
