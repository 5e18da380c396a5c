"""Notebook 05's words follow its runs: another seed, another epsilon, the stored run.

The solutions edition runs twice with its settings cell changed (``seed = 7``, and
``GridConfig(rule_epsilon=0.3)``, under which GH alone is slower than TRA on 10x10); each run's
computed prose must hold (:func:`priorlab.notebooks.prose_problems`), and its key claims are
checked against that run's own numbers, read back by probes. The fixed Markdown may state only
numbers that no setting changes, and the student edition no answer of a question.
"""

from pathlib import Path

import nbformat
import pytest

from priorlab.course import student_edition
from priorlab.exercises import nb05 as check
from priorlab.narration import nb05 as narrate
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "05-ablations.ipynb"
PROBES = {
    "censored": "{f'{w} {k}': v for (w, k), v in "
    "stats.set_index(['world', 'condition'])['censored_mean'].items()}",
    "ci": "{f'{w} {k}': [r.ci_low, r.ci_high] for (w, k), r in "
    "stats.set_index(['world', 'condition']).iterrows()}",
    "tra_sample": "int(rule_table.loc[('10x10', 'TRA', 'sample'), 'converged_runs'])",
    "medians": "{s: family_summary[s]['ratio_median'] for s in ('10x10', '25x25')}",
    "size_effect": "family_summary['size_effect']['ratio_of_median_ratios']",
}


def claims(nb, what: str) -> list:
    """Every claim labelled ``what`` the run's prose made."""
    found = [c for _, _, cs in shown_prose(nb) for c in cs if c.what == what]
    assert found, what
    return found


def outputs(nb) -> str:
    """All the text a run printed."""
    return "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))


@pytest.fixture(scope="module")
def seed7():
    """The notebook run with seed 7."""
    return run_with(NOTEBOOK, [("seed = 0", "seed = 7")], PROBES)


@pytest.fixture(scope="module")
def epsilon03():
    """The notebook run with GridConfig(rule_epsilon=0.3)."""
    return run_with(NOTEBOOK, [("gw.GridConfig()", "gw.GridConfig(rule_epsilon=0.3)")], PROBES)


def check_run(nb, values) -> None:
    """The run's prose holds, and its key claims are of the run's own numbers."""
    assert prose_problems(nb) == []
    c = values["censored"]
    for w in ("10x10", "25x25"):
        for k in ("OA", "GH", "OA+GH"):
            for claim in claims(nb, f"speed-up {w} {k}"):
                assert claim.left == pytest.approx(c[f"{w} TRA"] / c[f"{w} {k}"])
        (vs,) = claims(nb, f"OA vs GH {w}")
        assert (vs.left, vs.right) == (c[f"{w} GH"], c[f"{w} OA"])
        (lo_a, hi_a), (lo_b, hi_b) = values["ci"][f"{w} OA"], values["ci"][f"{w} GH"]
        (overlap,) = claims(nb, f"intervals overlap {w} OA GH")
        assert overlap.left == float(lo_a <= hi_b and lo_b <= hi_a)
    ups = [c[f"{w} TRA"] / c[f"{w} {k}"] for w in ("10x10", "25x25") for k in ("OA", "GH")]
    (first,) = claims(nb, "guess 1")
    assert first.left == float(min(ups) >= narrate.DRAMATIC)
    for claim in claims(nb, "TRA sample converged"):
        assert claim.left == values["tra_sample"]
    for s in ("10x10", "25x25"):
        for claim in claims(nb, f"family median {s}"):
            assert claim.left == pytest.approx(values["medians"][s])
    for claim in claims(nb, "family 25x25 vs 10x10"):
        larger = values["medians"]["25x25"] > values["medians"]["10x10"]
        assert (claim.words == "larger") == larger
    for claim in claims(nb, "size effect"):
        assert claim.left == pytest.approx(values["size_effect"])


def test_another_seed(seed7):
    """Seed 7: the prose is of the seed-7 tables; the checks name the stated setting."""
    nb, values = seed7
    check_run(nb, values)
    text = outputs(nb)
    assert text.count("`seed` is not the stated base seed 0") == 3  # q2, q6, q7
    assert text.count("Correct!") >= 7 and "Not yet" not in text


def test_another_epsilon(epsilon03):
    """Epsilon 0.3: GH alone is slower than TRA on 10x10, and the words say so."""
    nb, values = epsilon03
    check_run(nb, values)
    c = values["censored"]
    assert c["10x10 GH"] > c["10x10 TRA"]  # the case: GH alone 0.6x
    (first,) = claims(nb, "guess 1")
    assert first.words == "does not hold"
    text = outputs(nb)
    assert text.count("is not the stated GridConfig()") == 3
    assert text.count("Correct!") >= 7 and "Not yet" not in text


def test_the_stored_run():
    """The stored outputs' prose holds (the stated setting)."""
    assert prose_problems(nbformat.read(NOTEBOOK, as_version=4)) == []


#: The numbers fixed Markdown may state, and why no setting changes them.
ALLOWED = {
    "0": "stated setting (seed 0, w_0, q0), math",
    "0,": "stated setting (seed 0, ...)",
    "1": "math (weights 1 : 1, Q = -1 .. 1, 1 - epsilon), stated setting, point references",
    "1,": "stated setting (the weight grid 0, 0.5, 1, 2, 4)",
    "2": "points of a question, the stated weight grid",
    "2,": "the stated weight grid",
    "3": "the stated family's runs per map, question 6's tolerance",
    "4": "the stated weight grid, point references",
    "5": "map fact: obstacle blocks of 1 to 5 cells a side",
    "10": "the stated family's and the full study's counts",
    "11": "the notebook's points",
    "20": "stated setting: 25x25 runs",
    "30": "stated setting: 10x10 runs, the full study's maps",
    "51": "the paper's counts (free cells at 10x10)",
    "406": "the paper's counts (free cells at 25x25)",
    "95": "the method: 95% intervals",
    "0.05": "the stated temperatures",
    "0.1": "the stated temperatures",
    "0.3": "the stated temperatures",
    "0.5": "the stated epsilon and weight grid",
    "0.9": "the stated gamma",
    "-1": "math: Q(A, FWD) after a strike, the range of Q",
    "2,000": "the method: bootstrap resamples",
    "100,000": "the stated rule budget",
    "1,000,000": "the stated 10x10 budget",
    "3,000,000": "the stated 25x25 budget",
}


def test_no_fixed_markdown_number_of_a_run():
    """Every number of a Markdown cell is one no setting changes (:data:`ALLOWED`)."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert sorted({n for _, n in markdown_numbers(nb)} - set(ALLOWED)) == []


def published_answers() -> list[str]:
    """Each question's published answer, in the forms a text would print it."""
    g1, g5 = check.q1_givens(), check.q5_givens()
    q1 = check._q1_truth(g1, g1["epsilon"])
    q5 = check._q5_truth(g5)
    return [
        *(f"{v:.3f}" for k, v in q1.items() if k != "TRA"),
        *(f"{v:.3f}" for k, v in q5.items() if k != "TRA"),
        "two times in three",
        "one time in six",
        "2: FWD",
        "outvotes the learner",
        "0.05: FWD",
        "drive the pair into the obstacle",
        "costs the pair one strike",
        "OA alone is faster",
        "OA alone is clearly ahead",
        "none of its 30 runs",
        "converges in none",
        "answer is *smaller*",
        "The family's answer",
        "2.8 over the 25x25",
        "3.6 at 10x10",
    ]


def test_no_answer_in_the_students_text():
    """The student edition states no question's answer (the conclusions are printed by code)."""
    student = student_edition(NOTEBOOK)
    text = "\n".join(c.source for c in student.cells)
    assert all(not c.get("outputs") for c in student.cells)  # outputs cleared: no prose shown
    assert [a for a in published_answers() if a in text] == []
    solutions = nbformat.writes(nbformat.read(NOTEBOOK, as_version=4))
    assert "two times in three" in solutions and "outvotes the learner" in solutions
