"""Notebook 02's words follow its runs: other settings, fixed numbers, no answer for the student.

The notebook is run (solutions edition) with another seed and with another discount of Baird's
problem, ``DivergenceConfig(gamma=0.85)``, below 45/51, where even the plain off-policy
controller is stable; its computed prose must hold for each run's own numbers, read back by
probes. The fixed Markdown may state only numbers that no setting changes, and the student
edition no answer.
"""

import math
from pathlib import Path

import nbformat
import pytest

from priorlab.course import student_edition
from priorlab.envs.baird import baird_counterexample
from priorlab.exercises import nb02 as check
from priorlab.experiments import divergence as dv
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "02-off-policy-divergence.ipynb"
DP, TD = "semi-gradient DP", "semi-gradient TD(0)"

#: What the tests read back from a run: its settings and its own results.
PROBES = {
    "seed": "seed",
    "gamma": "config.gamma",
    "norm_off": "norm_off",
    "norm_on": "norm_on",
    "w0_norm": "w0_norm",
    "rate_off": "rate_off",
    "v7_left": "float(v7[-1] / v7[0])",
    "moved": "[int(k) for k in moved]",
    "measured": "measured",
    "exact": "exact",
    "per_run": "per_run.beta_threshold.tolist()",
    "others": "{str(k): v for k, v in others.items()}",
    "bounded_at_0": "bool(table.sort_values('beta').bounded.iloc[0])",
}

#: The two other settings a student tries: another seed, a discount at which nothing diverges.
CHANGES = {
    "seed 7": [("seed = 0", "seed = 7")],
    "gamma 0.85": [("dv.DivergenceConfig()", "dv.DivergenceConfig(gamma=0.85)")],
}


@pytest.fixture(scope="module", params=sorted(CHANGES))
def run(request):
    """The solutions edition run with one of :data:`CHANGES`: (notebook, probe values)."""
    return run_with(NOTEBOOK, CHANGES[request.param], PROBES)


def _paragraph(nb, opening):
    """The claims of the one paragraph that opens with ``opening``, by their label."""
    found = [claims for _, text, claims in shown_prose(nb) if text.startswith(opening)]
    assert len(found) == 1, opening
    return {c.what: c for c in found[0]}


def test_the_run_has_no_prose_problem(run):
    """Every comparison's word is its values' and no number is typed into a template."""
    nb, _ = run
    assert prose_problems(nb) == []


def test_fig_11_2_claims_are_the_runs_own(run):
    """Sec. 5: the norms' ratios, the expected update's verdict, Fig. 11.2 reproduced or not."""
    nb, got = run
    claims = _paragraph(nb, "After")
    for method, name in ((DP, "semi-gradient DP"), (TD, "TD($0$)")):
        ratio = got["norm_off"][method] / got["w0_norm"]
        assert claims[f"{name}: ||w|| / ||w0||"].left == pytest.approx(ratio)
    grows = got["rate_off"] > 0
    assert claims["expected update grows"].left == float(grows)
    both = all(v > got["w0_norm"] for v in got["norm_off"].values())
    assert claims["Fig. 11.2 reproduced"].left == float(grows and both)


def test_on_policy_claims_are_the_runs_own(run):
    """Sec. 5 on-policy: the norms, under 1% of v(7) left or not, the upper weights moved."""
    nb, got = run
    claims = _paragraph(nb, "On-policy")
    assert claims["TD($0$): ||w||"].left == pytest.approx(got["norm_on"][TD])
    assert claims["v(7) under 1%"].left == float(abs(got["v7_left"]) < 0.01)
    moved = [c.left for _, _, cs in shown_prose(nb) for c in cs if c.what == "upper weight moved"]
    assert moved == got["moved"]


def test_sweep_claims_are_the_runs_own(run):
    """Sec. 7: the measured, per-run, other seeds' and exact thresholds; the paper's claim."""
    nb, got = run
    claims = _paragraph(nb, "**What we see.**")
    assert claims["seed"].left == got["seed"]
    assert claims["exact threshold"].left == pytest.approx(got["exact"])
    if not math.isnan(got["measured"]):
        assert claims["measured threshold"].left == pytest.approx(got["measured"])
        relation, d = claims["measured vs exact"], got["measured"] - got["exact"]
        words = {True: "above", False: "below"}.get(None if d == 0 else d > 0, "at")
        assert relation.words == words
    per_run = [t for t in got["per_run"] if not math.isnan(t)]
    if per_run:
        assert claims["per-run threshold: min"].left == pytest.approx(min(per_run))
        assert claims["per-run threshold: max"].left == pytest.approx(max(per_run))
    others = [c.left for _, _, cs in shown_prose(nb) for c in cs if c.what == "other threshold"]
    assert others == [v for v in got["others"].values() if not math.isnan(v)]
    claim = _paragraph(nb, "With your settings the plain")
    diverges = not got["bounded_at_0"] and got["exact"] > 0
    assert claim["off-policy diverges"].left == float(diverges)
    remedied = not math.isnan(got["measured"]) and got["measured"] < 1
    assert claim["mechanism shown"].left == float(diverges and remedied)


def test_below_45_51_nothing_diverges(run):
    """At gamma 0.85 the words say so: no Fig. 11.2, no mechanism shown, threshold 0."""
    nb, got = run
    if got["gamma"] != 0.85:
        pytest.skip("the gamma-0.85 run only")
    assert _paragraph(nb, "After")["Fig. 11.2 reproduced"].words.startswith("is not reproduced")
    assert _paragraph(nb, "With your settings the plain")["mechanism shown"].left == 0.0
    assert got["exact"] == 0.0


def test_the_stored_notebook_has_no_prose_problem():
    """The stored outputs (seed 0, S&B's set-up) say 0.85 measured, 0.8394 exact."""
    stored = nbformat.read(NOTEBOOK, as_version=4)
    assert prose_problems(stored) == []
    claims = _paragraph(stored, "**What we see.**")
    assert claims["measured threshold"].words == "0.85"
    assert claims["exact threshold"].words == "0.8394"


#: The numbers the fixed Markdown may state, and why no setting changes them.
ALLOWED = {
    "0": "map fact: Baird's rewards, state indices 0..6; math: beta 0, rho 0",
    "1": "map fact: w_1..w_6 start at 1, feature x = 1, probability 1/7; math: beta 1",
    "2": "map fact: feature x = 2 of the two-state example; S&B's 2nd ed.",
    "3": "stated setting: answers to 3 decimals",
    "5": "stated setting: question 3's c to 5 decimals",
    "6": "map fact: Baird's six upper states, dashed w.p. 6/7",
    "7": "map fact: Baird's seven states, state 7, probability 1/7",
    "9": "stated setting: the notebook's 9 points",
    "10": "stated setting: the sweep's default 10 runs per beta",
    "0.1": "stated setting: the two-state example's default step size",
    "0.9": "stated setting: the two-state example's default discount",
    "0.5": "stated setting: question 3's example of a fraction, 0.5",
    "0.001": "stated setting: the tolerance of the answers",
    "0.00001": "stated setting: the tolerance of question 3's c",
    "1,000": "the paper's (S&B's): Fig. 11.2's 1,000 steps",
    "3,000": "stated setting: Sec. 1's short tabular run",
    "20,000": "stated setting: notebook 01's run",
    "10,000": "stated setting: Sec. 5's default on-policy steps",
}


def test_no_fixed_markdown_number_of_a_run():
    """Every number left in a Markdown cell is in :data:`ALLOWED` (a trailing comma aside)."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    unexplained = [(i, n) for i, n in markdown_numbers(nb) if n.rstrip(",") not in ALLOWED]
    assert unexplained == []


def _answers():
    """The published answers, in the forms they would be printed.

    Where the checker computes no threshold (questions 1, 2 and 5), the test's own closed forms
    and bisection give it.
    """
    k = 1 / check.q1_givens()["gamma"]
    g2 = check.q2_givens()
    eps = 1 - ((1 + g2["k"] ** 2) / (g2["k"] * g2["gamma"]) - 1) / g2["k"]
    g3 = check.q3_givens()
    c = 1 - g3["alpha"] * (1 - g3["gamma"]) * 5
    fraction = c ** g3["updates"]
    problem = baird_counterexample()
    truth = tuple(dv.expected_growth_rate(problem, b) <= 0 for b in check.PREDICTION_BETAS)
    exact = dv.beta_threshold_from_eigenvalues(problem)
    gamma_star = _gamma_switch(check.q5_givens()["beta"])
    return [
        f"{k:.3f}",
        f"{eps:.3f}",
        f"{eps:.4f}",
        f"{c:.5f}",
        f"{c:.4f}",
        f"{fraction:.3f}",
        f"{fraction:.1%}",
        str(truth),
        "lies between 0.7 and 0.9",
        "lies between them",
        f"{exact:.4f}",
        f"{exact:.2f}",
        f"{100 * exact:.0f}%",
        f"{gamma_star:.3f}",
        f"{gamma_star:.4f}",
    ]


def _gamma_switch(beta):
    """Question 5's discount, by the test's own bisection on the growth rate."""
    low, high = 0.5, 0.999
    while high - low > 1e-7:
        mid = (low + high) / 2
        if dv.expected_growth_rate(baird_counterexample(mid), beta) > 0:
            high = mid
        else:
            low = mid
    return (low + high) / 2


def test_no_answer_in_the_students_text():
    """The student edition states no published answer, nor the sweep's thresholds."""
    text = "\n".join(c.source for c in student_edition(NOTEBOOK).cells)
    answers = _answers()
    assert {"2.500", "0.164", "0.99950", "0.606", "(False, True)", "0.8394", "0.962"} <= set(
        answers
    )
    for answer in [*answers, "0.85", "0.87", "0.83"]:
        assert answer not in text, answer
