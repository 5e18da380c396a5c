"""Notebook 03's words follow its runs: other settings, fixed Markdown, no answer in the text.

The notebook runs twice (solutions edition) with its settings cell changed: another seed and
a faster Defender (``TagConfig(defender_speed=0.7)``). Its computed prose must hold in both, and
its key claims (looked up by their ``what`` label) must state that run's own numbers.
"""

from pathlib import Path

import nbformat
import pytest

from priorlab.course import student_edition
from priorlab.exercises import nb03 as check
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "03-multiplexor-curriculum.ipynb"
PROBES = {
    "seed": "seed",
    "defender_speed": "game.defender_speed",
    "difference": "summary['difference']['mean']",
    "ci": "list(summary['difference']['ci95_seeds'])",
    "better_seeds": "summary['difference']['better_seeds']",
    "incremental": "summary['incremental']['p_score']",
    "straight_in": "rates[2]['straight_in']",
    "period_p": "s1['incremental']['p_score']",
    "period_ci": "list(s1['difference']['ci95_seeds'])",
}
CHANGES = [("seed = 0", "seed = 7"), ("TagConfig()", "TagConfig(defender_speed=0.7)")]


def _claims(nb) -> dict:
    """Every claim the run's prose made, by label (a label used twice: its last claim)."""
    return {c.what: c for _, _, claims in shown_prose(nb) for c in claims if c.what}


def _all_claims(nb) -> list:
    return [c for _, _, claims in shown_prose(nb) for c in claims]


@pytest.fixture(scope="module", params=CHANGES, ids=["seed 7", "defender 0.7"])
def run(request):
    """The notebook with one setting changed: its node and the probes' values."""
    return run_with(NOTEBOOK, [request.param], PROBES)


def test_the_prose_holds_under_other_settings(run):
    """No claim with the wrong word, no number typed into a template; the setting took."""
    nb, values = run
    assert prose_problems(nb) == []
    assert (values["seed"], values["defender_speed"]) in {(7, 0.6), (0, 0.7)}


def test_the_key_claims_state_this_run(run):
    """The paired difference, its interval, its verdict and the game's rates are this run's."""
    nb, values = run
    claims = _claims(nb)
    assert claims["difference"].left == pytest.approx(values["difference"])
    low, high = values["ci"]
    assert claims["difference low"].left == pytest.approx(low)
    assert claims["difference high"].left == pytest.approx(high)
    assert claims["better seeds"].left == values["better_seeds"]
    assert claims["incremental P(score)"].left == pytest.approx(values["incremental"])
    assert claims["straight in scored"].left == round(values["straight_in"] * 200)
    assert claims["period P(score)"].left == pytest.approx(values["period_p"])
    for label, (low, high) in (
        ("difference", values["ci"]),
        ("period difference", values["period_ci"]),
    ):
        above = [c for c in _all_claims(nb) if c.what == f"{label} above zero"]
        below = [c for c in _all_claims(nb) if c.what == f"{label} below zero"]
        assert above or below, label
        assert all(c.left == float(low > 0) for c in above)
        assert all(high < 0 for _ in below)


def test_the_stored_notebook_prose_holds():
    """The stored outputs (seed 0, our game) make no wrong claim."""
    assert prose_problems(nbformat.read(NOTEBOOK, as_version=4)) == []


PAPER = "the paper's"
SETTING = "stated setting (our game, learners, seeds, protocol)"
TUNING = "stated setting: the tuning runs (seeds of base 0), named in the text"
STATED_RUN = "stated setting: a run of TagConfig(), LearningConfig(), named in the text"
SENSITIVITY = "stated setting: the sensitivity grid (10 seeds of base 100), named in the text"
MATH = "math, a count of the model or the question's format"
ALLOWED = {
    **dict.fromkeys(["4,000", "100", "1,900", "2,000"], PAPER),  # games, the curriculum
    **dict.fromkeys(["0.6", "0.5", "0.7", "0.8", "1.5", "200", "10", "25", "300", "8"], SETTING),
    **dict.fromkeys(["1", "2", "3", "4", "5", "0", "64", "192", "1,536", "262", "144"], MATH),
    **dict.fromkeys(["0.95", "2.5", "6"], SETTING),  # gamma, ring edges
    **dict.fromkeys(["262,144", "95", "2,500", "25,000", "20", "1,000", "0.05"], SETTING),
    **dict.fromkeys(["17", "22", "61", "98", "55", "0.01"], TUNING),
    **dict.fromkeys(["0.191", "+0.004", "+0.377", "0.055", "0.021", "0.478", "0.558"], STATED_RUN),
    **dict.fromkeys(["0.475", "0.518", "0.08", "0.111", "0.304", "101", "1,899", "99"], STATED_RUN),
    **dict.fromkeys(["1,901", "2,001", "1,999", "3,900", "0.4", "0.1", "0.2"], STATED_RUN),
}
SENSITIVITY_TABLE = [
    "0.807", "0.846", "+0.039", "−0.010", "+0.088", "0.727", "0.675", "−0.051", "−0.100",
    "−0.002", "0.119", "0.026", "−0.093", "−0.124", "−0.062", "0.028", "0.655", "+0.627",
    "+0.508", "+0.745", "0.305", "0.562", "+0.258", "+0.164", "+0.351", "0.056", "0.013",
    "−0.043", "−0.065", "−0.022", "0.005", "0.644", "+0.638", "+0.557", "+0.720", "0.041",
    "0.330", "+0.289", "+0.234", "+0.344", "0.021", "0.010", "−0.011", "−0.027", "+0.006",
]  # fmt: skip
ALLOWED.update(dict.fromkeys(SENSITIVITY_TABLE, SENSITIVITY))


def test_no_run_number_in_fixed_markdown():
    """Every number left in a Markdown cell is fixed for every setting (ALLOWED says why)."""
    allowed = {_bare(n) for n in ALLOWED}
    found = markdown_numbers(nbformat.read(NOTEBOOK, as_version=4))
    assert [(i, n) for i, n in found if _bare(n) not in allowed] == []


def _bare(number: str) -> str:
    """A number without its sign or a comma read after it ("2,000," in a list)."""
    return number.strip("+−-,")


ANSWER_TEXTS = [
    "some decompositions help",  # the conclusion of question 3's prediction
    "do far worse than tabula rasa",
    "changes the performance itself",
    "about 0.62",
    "+0.313",  # the solution's measured difference
]


def test_no_answer_in_the_student_text():
    """The student edition states no published answer of questions 1 and 3."""
    text = nbformat.writes(student_edition(NOTEBOOK))
    g1 = check.q1_givens()
    from priorlab.ecm import Multiplexor

    answer_1 = [
        Multiplexor(periods=g1["periods"], start=g1["start"]).active(t) for t in g1["steps"]
    ]
    assert str(answer_1) not in text
    for answer in ANSWER_TEXTS:
        assert answer not in text, answer
