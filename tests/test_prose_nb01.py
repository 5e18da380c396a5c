"""Notebook 01's words follow its run: other settings, fixed numbers, no answer for the student.

The notebook is run (solutions edition) with another seed and with another ``QLearningConfig``;
its computed prose must hold for each run's own numbers, read back by probes. The fixed
Markdown may state only numbers that no setting changes, and the student edition no answer.
"""

from pathlib import Path

import nbformat
import numpy as np
import pytest

from priorlab.course import student_edition
from priorlab.ecm import Mixture
from priorlab.exercises import nb01 as check
from priorlab.learners.tabular import (
    epsilon_greedy_distribution,
    q_learning_target,
    q_learning_update,
)
from priorlab.mdp import evaluate_policy, three_state_mdp, value_iteration
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "01-mdp-basics.ipynb"

#: What the tests read back from a run: its settings and its own results.
PROBES = {
    "steps": "config.steps",
    "seed": "seed",
    "start": "float(curves[curves.step == 0].max_abs_error.max())",
    "worst": "curves[curves.step == config.steps].groupby('controller').max_abs_error.max()"
    ".to_dict()",
    "mean": "curves[curves.step == config.steps].groupby('controller').max_abs_error.mean()"
    ".to_dict()",
    "end_optimal": "int(curves[curves.step == config.steps].greedy_is_optimal.sum())",
    "runs": "int(curves.run.nunique())",
    "reached": "curves[curves.greedy_is_optimal].groupby(['controller', 'run']).step.min()"
    ".tolist()",
}

#: The two other settings a student tries: another seed, a run too short to find pi* everywhere.
CHANGES = {
    "seed 7": [("seed = 0", "seed = 7")],
    "300 steps": [("QLearningConfig()", "QLearningConfig(steps=300)")],
}


@pytest.fixture(scope="module", params=sorted(CHANGES))
def run(request):
    """The solutions edition run with one of :data:`CHANGES`: (notebook, probe values)."""
    return run_with(NOTEBOOK, CHANGES[request.param], PROBES)


def _claims(nb):
    """The claims of the "What we see" paragraph, by their label."""
    found = [claims for _, text, claims in shown_prose(nb) if text.startswith("**What we see.**")]
    assert len(found) == 1
    return {c.what: c for c in found[0]}


def test_the_run_has_no_prose_problem(run):
    """Every comparison's word is its values' and no number is typed into a template."""
    nb, _ = run
    assert prose_problems(nb) == []


def test_the_key_claims_are_the_runs_own_numbers(run):
    """Start and worst errors, factors, the closer controller, pi*, the paper's claim."""
    nb, got = run
    claims = _claims(nb)
    assert claims["steps"].left == got["steps"] and claims["runs"].left == got["runs"]
    assert claims["start error"].left == pytest.approx(got["start"])
    for controller in ("off-policy", "on-policy"):
        worst = got["worst"][controller]
        assert claims[f"{controller}: worst final error"].left == pytest.approx(worst)
        factor = max(got["start"] / worst, worst / got["start"])
        assert claims[f"{controller}: factor"].words == f"{factor:,.0f}"
        assert claims[f"{controller}: mean final error"].left == pytest.approx(
            got["mean"][controller]
        )
    closer = claims["mean final error: on- vs off-policy"]
    assert closer.words == (
        "closer to" if got["mean"]["on-policy"] < got["mean"]["off-policy"] else "farther from"
    )
    everyone = len(got["reached"]) == 2 * got["runs"]
    assert claims["greedy reaches pi* every run"].left == float(everyone)
    if everyone:
        assert claims["steps to pi*"].left == max(got["reached"])
    assert claims["runs optimal at end"].left == got["end_optimal"]
    holds = got["end_optimal"] == 2 * got["runs"] and all(
        w < got["start"] for w in got["worst"].values()
    )
    assert claims["paper's claim holds"].left == float(holds)


def test_seed_7_prints_its_own_factors(run):
    """The issue's case: seed 7 shows 121 and 185, not seed 0's 59 and 129."""
    nb, got = run
    if got["seed"] != 7:
        pytest.skip("the seed-7 run only")
    claims = _claims(nb)
    assert (claims["off-policy: factor"].words, claims["on-policy: factor"].words) == ("121", "185")


def test_a_short_run_says_the_claim_does_not_hold(run):
    """300 steps leave some greedy policy not optimal: the words say the claim fails here."""
    nb, got = run
    if got["steps"] != 300:
        pytest.skip("the 300-step run only")
    assert _claims(nb)["paper's claim holds"].words.startswith("does not hold")


def test_the_stored_notebook_has_no_prose_problem():
    """The stored outputs (seed 0, the defaults) say seed 0's factors, 59 and 129."""
    stored = nbformat.read(NOTEBOOK, as_version=4)
    assert prose_problems(stored) == []
    claims = _claims(stored)
    assert (claims["off-policy: factor"].words, claims["on-policy: factor"].words) == ("59", "129")


#: The numbers the fixed Markdown may state, and why no setting changes them.
ALLOWED = {
    "0": "math: Q-hat starts at 0, state and action indices, decay 0 (Eq. (1)'s constant step)",
    "1": "math: state and action indices, alpha 1, a decay of 1",
    "2": "the paper's: its state indices p(1, 0, 2), r(2, 1, 0)",
    "3": "stated setting: answers to 3 decimals; the third improvement (fixed MDP at gamma 0.9)",
    "4": "stated setting: the experiment's 4 runs per controller",
    "8": "stated setting: the notebook's 8 points",
    "8.8": "map fact: V^pi(road) of the fixed MDP at gamma 0.9, worked by hand",
    "10": "map fact: the summit's reward and V^pi at gamma 0.9 of the fixed MDP",
    "50": "stated setting: the episode restarts every 50 steps (QLearningConfig's default)",
    "0.001": "stated setting: the tolerance of the answers",
    "0.5": "math: a decay of 0.5 or less breaks the Robbins-Monro conditions",
    "5,000": "stated setting: the widget's steps per run",
}


def test_no_fixed_markdown_number_of_a_run():
    """Every number left in a Markdown cell is in :data:`ALLOWED` (a trailing comma aside)."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    unexplained = [(i, n) for i, n in markdown_numbers(nb) if n.rstrip(",") not in ALLOWED]
    assert unexplained == []


def _switch_point(mdp):
    """Question 2's switch, the test's own bisection (the checker computes none)."""
    low, high = 0.01, 0.99
    while high - low > 1e-7:
        mid = (low + high) / 2
        low, high = (
            (mid, high)
            if value_iteration(three_state_mdp(mid, **mdp)).policy[0] == 0
            else (low, mid)
        )
    return (low + high) / 2


def _answers():
    """The published answers of the four questions, in the forms they would be printed."""
    gamma = check.q1_givens()["gamma"]
    v = evaluate_policy(three_state_mdp(gamma), np.zeros(3, dtype=int), method="exact")
    g = check.q3_givens()
    target = q_learning_target(g["r"], g["q"][g["s_next"]].max(), False, g["gamma"])
    new = q_learning_update(
        g["q"].copy(), g["s"], g["a"], g["r"], g["s_next"], False, g["alpha"], g["gamma"]
    )
    g4 = check.q4_givens()
    sources = np.stack([epsilon_greedy_distribution(g4["q_home"], g4["epsilon"]), g4["static"]])
    p = [float(Mixture(w).distribution(sources)[1]) for w in g4["weights"]]
    switch = _switch_point(check.q2_givens()["mdp"])
    return [
        str([round(x, 3) for x in v.tolist()]),
        ", ".join(f"{x:.3f}" for x in v),
        f"{switch:.3f}",
        f"{switch:.4f}",
        f"{target:.3f}",
        f"{target:.2f}",
        f"{new:.4f}",
        f"{new:.3f}",
        str([round(x, 3) for x in p]),
        ", ".join(f"{x:.3f}" for x in p),
        " ".join(f"{x:g}" for x in p),
    ]


def test_no_answer_in_the_students_text():
    """The student edition states no published answer, nor the run's old fixed numbers."""
    text = "\n".join(c.source for c in student_edition(NOTEBOOK).cells)
    answers = _answers()
    assert "0.485" in answers and "3.950" in answers and "[0.9, 0.5, 0.6]" in answers
    for answer in [*answers, "about 60", "31.3", "0.53", "first 600 steps"]:
        assert answer not in text, answer
