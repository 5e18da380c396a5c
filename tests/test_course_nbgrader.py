"""``priorlab course nbgrader``, then nbgrader's own pipeline on two notebooks (issue 22 E).

The course folder it writes is used as it comes: ``nbgrader generate_assignment``, a correct and
an untouched submission in nbgrader's ``submitted/`` layout, ``nbgrader autograde``, ``nbgrader
export`` and ``nbgrader validate``: the correct one earns every point and validates, the
untouched release earns 0 and fails validation.
"""

import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from priorlab import course
from priorlab.course.nbgrader import CELL_TIMEOUT, CONFIG, write_course
from priorlab.notebooks import notebook_paths

pytest.importorskip("nbgrader")

#: Two of the six: the quickest, one with a prediction.
NOTEBOOKS = [p for p in notebook_paths() if p.name[:2] in ("01", "02")]


def _nbgrader(root, *args):
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    return subprocess.run(
        [sys.executable, "-m", "nbgrader", *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )


def test_the_config_sets_the_timeout_and_the_stub():
    """The cell timeout above the slowest cell measured, and the stub that lets Run All go on."""
    assert f"c.Execute.timeout = {CELL_TIMEOUT}" in CONFIG
    assert "# YOUR CODE HERE" in CONFIG and CELL_TIMEOUT >= 120
    compile(CONFIG, "nbgrader_config.py", "exec")


def test_a_course_is_laid_out_once_unless_forced(tmp_path):
    """source/NN-name/NN-name.ipynb and the config; a second run needs --force."""
    written = write_course(tmp_path / "c", NOTEBOOKS)
    assert (tmp_path / "c" / "nbgrader_config.py") in written
    for nb in NOTEBOOKS:
        assert (tmp_path / "c" / "source" / nb.stem / nb.name).is_file()
    with pytest.raises(ValueError, match="--force"):
        write_course(tmp_path / "c", NOTEBOOKS)
    write_course(tmp_path / "c", NOTEBOOKS, force=True)


#: The text of a cell tagged solution-only that the test adds to notebook 01.
ANSWERING = "The answer to question 1 is in this cell (solution-only)."


def _with_a_solution_only_cell(folder):
    """The two notebooks, 01 with a cell tagged ``solution-only`` appended."""
    folder.mkdir()
    out = []
    for nb in NOTEBOOKS:
        node = nbformat.read(nb, as_version=4)
        if nb == NOTEBOOKS[0]:
            cell = nbformat.v4.new_markdown_cell(ANSWERING)
            cell.metadata["tags"] = [course.SOLUTION_ONLY]
            node.cells.append(cell)
        nbformat.write(node, folder / nb.name)
        out.append(folder / nb.name)
    return out


def test_nbgraders_own_pipeline_grades_right_and_untouched(tmp_path):
    """generate_assignment, autograde, export: alice full marks, bob 0; validate agrees.

    The release leaves out the cell tagged solution-only, as the student edition does.
    """
    root = tmp_path / "course"
    instructors = _with_a_solution_only_cell(tmp_path / "instructor")
    write_course(root, instructors)
    assert ANSWERING in (root / "source" / NOTEBOOKS[0].stem / NOTEBOOKS[0].name).read_text()
    assert ANSWERING not in nbformat.writes(course.student_edition(instructors[0]))
    solutions = course.write_edition("solutions", tmp_path / "answers", NOTEBOOKS)
    for nb in NOTEBOOKS:
        result = _nbgrader(root, "generate_assignment", nb.stem, "--force")
        assert result.returncode == 0, result.stderr[-2000:]
        release = root / "release" / nb.stem / nb.name
        text = release.read_text()
        assert "NotImplementedError" not in text and "# YOUR CODE HERE" in text
        assert ANSWERING not in text
        for student, source in (("alice", solutions[NOTEBOOKS.index(nb)]), ("bob", release)):
            folder = root / "submitted" / student / nb.stem
            folder.mkdir(parents=True)
            shutil.copyfile(source, folder / nb.name)
            (folder / "timestamp.txt").write_text("2027-01-15 22:00:00.000000 UTC")
    for nb in NOTEBOOKS:
        result = _nbgrader(root, "autograde", nb.stem, "--force")
        assert result.returncode == 0, result.stderr[-2000:]
    result = _nbgrader(root, "export")
    assert result.returncode == 0, result.stderr[-2000:]
    rows = list(csv.DictReader((root / "grades.csv").open()))
    scores = {
        (r["student_id"], r["assignment"]): (float(r["score"]), float(r["max_score"])) for r in rows
    }
    for nb in NOTEBOOKS:
        earned, worth = scores[("alice", nb.stem)]
        assert earned == worth > 0, (nb.stem, earned, worth)
        assert scores[("bob", nb.stem)][0] == 0
    alice = root / "submitted" / "alice" / NOTEBOOKS[0].stem / NOTEBOOKS[0].name
    bob = root / "submitted" / "bob" / NOTEBOOKS[0].stem / NOTEBOOKS[0].name
    assert "Success!" in _nbgrader(root, "validate", str(alice)).stdout
    untouched = _nbgrader(root, "validate", str(bob))
    assert "Success!" not in untouched.stdout and "AssertionError" in untouched.stdout
