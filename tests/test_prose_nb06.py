"""Notebook 06's words follow its runs: two other settings, the stored run, the student's text.

The notebook is run twice as a student would change it (another seed; another epsilon), and
each time its computed prose must hold (``prose_problems``) and its key claims must be the ones
the run's own numbers, read back by probes, call for. Its fixed Markdown keeps only numbers
that no setting changes, and the student edition carries no answer.
"""

from pathlib import Path

import nbformat
import pytest

from priorlab.course import student_edition
from priorlab.notebooks import markdown_numbers, prose_problems, run_with, shown_prose

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "06-beyond-the-paper.ipynb"
PROBES = {
    "stats": "stats.to_dict('records')",
    "early": "{f'{k[0]}|{k[1]}': v for k, v in first.items()}",
    "quality": "quality.tolist()",
}
BAD = ("WALL", "AVOID", "GH-WRONG")


def _run(changes):
    nb, values = run_with(NOTEBOOK, changes, PROBES)
    rows = {(r["world"], r["condition"]): r for r in values["stats"]}
    return nb, rows, values


@pytest.fixture(scope="module")
def seed_7():
    """The notebook with ``seed = 7``."""
    return _run([("seed = 0", "seed = 7")])


@pytest.fixture(scope="module")
def epsilon_3():
    """The notebook with ``config = gw.GridConfig(rule_epsilon=0.3)``."""
    return _run([("config = gw.GridConfig()", "config = gw.GridConfig(rule_epsilon=0.3)")])


def _claims(nb):
    return {c.what: c for _, _, claims in shown_prose(nb) for c in claims if c.what}


def _check_key_claims(nb, rows, values):
    """The key claims, by label, against the run's own table and returns."""
    assert prose_problems(nb) == []
    claims = _claims(nb)
    every = all(
        rows[(w, f"ADAPT:{b}")]["censored_mean"] < rows[(w, b)]["censored_mean"]
        and rows[(w, f"ADAPT:{b}")]["censored_median"] < rows[(w, b)]["censored_median"]
        and rows[(w, f"ADAPT:{b}")]["median_exact"]
        for w in ("10x10", "25x25")
        for b in BAD
    )
    assert bool(claims["adaptive beats fixed with every bad skill"].left) == every
    wall = claims["10x10 ADAPT:WALL vs WALL by mean"]
    assert (wall.left, wall.right) == (
        rows[("10x10", "ADAPT:WALL")]["censored_mean"],
        rows[("10x10", "WALL")]["censored_mean"],
    )
    for world, rivals in (
        ("10x10", ("REUSE", "ROLLIN", "PRODUCT", "QINIT", "SHAPE-POT")),
        ("25x25", ("REUSE", "PRODUCT", "QINIT", "SHAPE-POT")),
    ):
        best = min(rows[(world, n)]["censored_mean"] for n in rivals)
        claim = claims[f"{world} OA+GH vs rivals censored mean"]
        assert (claim.left, claim.right) == (rows[(world, "OA+GH")]["censored_mean"], best)
    assert ("25x25", "ROLLIN") not in rows  # so the prose cannot speak of it there
    for world in ("10x10", "25x25"):
        k = claims[f"{world} WALL vs TRA converged"]
        assert (k.left, k.right) == (
            rows[(world, "WALL")]["converged_runs"],
            rows[(world, "TRA")]["converged_runs"],
        )
    edge = claims["conclusion edge vs safe early"]
    assert (edge.left, edge.right) == (
        values["early"]["edge|fixed 1:1"],
        values["early"]["safe|fixed 1:1"],
    )
    assert bool(claims["WALL ignored everywhere"].left) == (values["quality"][1] < 5e-5)


def _outputs(nb):
    return "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))


def test_another_seed(seed_7):
    """seed = 7: the prose holds and follows the run; the checks say whose numbers they print."""
    nb, rows, values = seed_7
    _check_key_claims(nb, rows, values)
    out = _outputs(nb)
    assert out.count("Note: your seed") >= 1 and "In the stated setting" in out
    assert "Recomputed in the stated setting" in out


def test_another_epsilon(epsilon_3):
    """epsilon = 0.3: the prose holds and follows the run."""
    nb, rows, values = epsilon_3
    _check_key_claims(nb, rows, values)
    assert "Note: your config differs" in _outputs(nb)


def test_the_stored_run_has_no_prose_problem():
    """The stored outputs' claims hold and no number is typed into a template."""
    stored = nbformat.read(NOTEBOOK, as_version=4)
    assert prose_problems(stored) == []
    assert len(shown_prose(stored)) == 8  # the eight paragraphs


#: The numbers fixed Markdown may state, each with why no setting changes it.
ALLOWED = {
    "30": "stated setting: the 10x10 world's runs (ab.ABLATION_WORLDS)",
    "300,000": "stated setting: the 10x10 budget",
    "10": "stated setting: the 25x25 world's runs; the first 10 episodes of question 6",
    "1,000,000": "stated setting: notebook 04's budget",
    "1": "math and stated settings (T = 1, psi = 1, 'in units of 1', Q(s, FWD) = -1, +1 at G)",
    "0.2": "stated setting: eta",
    "0.3": "stated setting: eta_quality",
    "0": "math: the initial Q-values; stated eta_quality option",
    "0.05": "stated setting: an eta_quality option",
    "0.95": "stated setting: upsilon (Fernandez & Veloso's) and the CliffWalking gamma",
    "100": "stated setting: roll-in's h; -100 a fall (map fact)",
    "-100": "map fact: CliffWalking's fall",
    "5,000": "stated setting: roll-in's schedule",
    "0.1": "stated setting: the Q-initialisation and the naive bonus's scale",
    "11": "course fact: the notebook's points",
    "0.5": "stated setting: epsilon, alpha",
    "0.667": "stated setting (state A, epsilon 0.5): math",
    "0.167": "stated setting (state A, epsilon 0.5): math",
    "20,000": "stated setting: the separate run's length",
    "1999": "the paper cited (Ng et al. 1999)",
    "1995": "the paper cited (Maclin 1995)",
    "2006": "the paper cited",
    "2022": "the paper cited",
    "2013": "the paper cited",
    "4": "map fact (4 x 12 grid, 4 steps wasted); stated: 4 runs per agent",
    "12": "map fact: CliffWalking's columns",
    "17": "map fact: the safe path",
    "13": "map fact: the optimal path",
    "-1": "map fact: CliffWalking's step reward",
    "200": "stated setting: the episode cap",
    "3": "question text: 3 decimals, 3 floats",
    "2": "question and section numbers; question text",
    "5": "question numbers (questions 2-4, 5 is a skill)",
    "6": "question numbers (1 and 6 are predictions)",
    "61,958": "named setting: stated, seed 0, notebook 04's budget",
    "1.70": "named setting: stated, seed 0, notebook 04's budget",
    "36,383": "named setting: stated, seed 0",
    "300": "stated setting: the 10x10 budget (300,000)",
    "8,250": "named setting: stated, seed 0",
    "1.34": "named setting: stated, seed 0, notebook 04's budget",
    "1.03": "named setting: stated, seed 0, notebook 04's budget",
}


def test_fixed_markdown_states_no_number_of_a_run():
    """Every number in a Markdown cell of the instructor notebook is one ALLOWED explains."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    solution_only = {
        i for i, c in enumerate(nb.cells) if "solution-only" in c.metadata.get("tags", [])
    }
    found = {token.rstrip(",") for i, token in markdown_numbers(nb) if i not in solution_only}
    assert sorted(found - set(ALLOWED)) == []


#: Text that answers a question, which the student edition must not carry.
ANSWERS = {
    "q1": ["Why reversed goal homing costs the most", 'prediction_1 = "AVOID"', "AVOID costs"],
    "q2": ["0.717", "0.43]"],
    "q3": ["0.461", "0.328"],
    "q4": ["44 steps", "44-step", "0.670", "0.034", "11 more"],
    "q5": ["row < 2", "if row == 3"],
    "q6": ["-183.2", "-166.3", 'prediction_6 = "safe"', "starts worse"],
}


@pytest.mark.parametrize("question", sorted(ANSWERS))
def test_no_answer_in_the_students_text(question):
    """The student edition (text and code, outputs cleared) carries none of the answers."""
    text = nbformat.writes(student_edition(NOTEBOOK))
    for answer in ANSWERS[question]:
        assert answer not in text, (question, answer)


def test_the_student_edition_still_reads_through():
    """Each removed cell leaves its section: the headings, the settings cell, the conclusions."""
    nb = student_edition(NOTEBOOK)
    sources = [c.source for c in nb.cells]
    assert sum("settings" in c.metadata.get("tags", []) for c in nb.cells) == 1
    for heading in ("## 1.", "## 2.", "## 3.", "## Conclusions"):
        assert any(s.startswith(heading) for s in sources), heading
    assert any("narrate.conclusions" in s for s in sources)
