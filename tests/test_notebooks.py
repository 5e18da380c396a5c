"""The notebooks' harness: run with other settings, read the computed prose and fixed numbers."""

import nbformat
import pytest

from priorlab.notebooks import (
    SETTINGS_TAG,
    markdown_numbers,
    numbers_in,
    prose_problems,
    run_with,
    shown_prose,
)

#: A paragraph printed from the run, and one that types a number into its template.
PROSE = """from priorlab.prose import Prose
text = Prose()
text.add(f"Run {text.num(seed, '{:d}')}: {text.compare(seed, 3, 'above', 'below', 'at')} three.")
text.show()
"""
TYPED = """bad = Prose()
bad.add(f"{bad.num(seed, '{:d}')} runs, 42 of them right.")
bad.show()
"""


def _notebook(tmp_path, cells=(PROSE,), settings="seed = 0\n"):
    nb = nbformat.v4.new_notebook()
    first = nbformat.v4.new_code_cell(settings)
    first.metadata["tags"] = [SETTINGS_TAG]
    nb.cells = [
        nbformat.v4.new_markdown_cell("## 2 · Sec. 4.2, Fig. 14: 30 runs at 10×10, $T = 1$"),
        first,
        *(nbformat.v4.new_code_cell(c) for c in cells),
    ]
    path = tmp_path / "07-tiny.ipynb"
    nbformat.write(nb, path)
    return path


def test_numbers_in_leaves_out_math_code_references_and_sizes():
    """Section, figure and question numbers, grid sizes, math and code are not results."""
    text = (
        "Sec. 4.2 (Figs. 11–13), Question 5 (3 points), 25×25, $T = 1$, `eps=0.3`: 1,433 and -13.0"
    )
    assert numbers_in(text) == ["1,433", "-13.0"]


def test_a_run_with_another_setting_prints_its_own_words(tmp_path):
    """seed 0 says "below", seed 7 "above"; the probes read the namespace; no problem found."""
    path = _notebook(tmp_path)
    nb, values = run_with(path, edition="instructor", probes={"seed": "seed"})
    assert values == {"seed": 0} and prose_problems(nb) == []
    assert shown_prose(nb)[0][1] == "Run 0: below three."
    nb, values = run_with(path, [("seed = 0", "seed = 7")], {"seed": "seed"}, "instructor")
    assert values == {"seed": 7} and shown_prose(nb)[0][1] == "Run 7: above three."
    assert [c.relation for c in shown_prose(nb)[0][2]] == ["", ">"]
    assert markdown_numbers(nb) == [(0, "30")]


def test_a_number_typed_into_a_template_is_a_problem(tmp_path):
    """42 was not printed by a claim: it would not follow the run."""
    nb, _ = run_with(_notebook(tmp_path, (PROSE, TYPED)), edition="instructor")
    assert prose_problems(nb) == ["cell 3: the number 42 is typed into the template"]


def test_a_claim_whose_word_was_changed_is_a_problem(tmp_path):
    """A stored output edited to the wrong word is found."""
    nb, _ = run_with(_notebook(tmp_path), edition="instructor")
    output = nb.cells[2].outputs[0]
    output.metadata["priorlab"]["claims"][1]["relation"] = ">"
    assert len(prose_problems(nb)) == 1 and "is false" in prose_problems(nb)[0]


def test_changes_and_settings_are_checked_at_the_door(tmp_path):
    """A change that does not occur once, a notebook without a settings cell, an edition."""
    path = _notebook(tmp_path, settings="seed = 0\nseed = 0\n")
    with pytest.raises(ValueError, match="occurs 2 times"):
        run_with(path, [("seed = 0", "seed = 1")], edition="instructor")
    nb = nbformat.read(path, as_version=4)
    nb.cells[1].metadata["tags"] = []
    nbformat.write(nb, path)
    with pytest.raises(ValueError, match="0 cells tagged"):
        run_with(path, edition="instructor")
    with pytest.raises(ValueError, match="edition"):
        run_with(path, edition="teacher")
