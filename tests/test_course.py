"""``priorlab course``'s editions (priorlab.course.editions), on a small notebook.

The notebook below has the course's format (nbgrader's cells): two questions, the second after a
story cell. Grading is tested in ``test_course_grading.py`` (on notebook 01's real checkers, in
the sandbox) and, for the six notebooks end to end, in ``test_course_notebooks.py``.
"""

import json
import subprocess
import sys

import nbformat
import pytest

from priorlab import course
from priorlab.cli import main


def _nbgrader_cell(source, grade_id, solution, **meta):
    """A code cell with nbgrader's metadata: a solution cell, or a locked grade cell."""
    cell = nbformat.v4.new_code_cell(source)
    cell.metadata["nbgrader"] = {
        "grade": not solution,
        "grade_id": grade_id,
        "locked": not solution,
        **meta,
        "schema_version": 3,
        "solution": solution,
    }
    return cell


def _solution(grade_id, stub, solution):
    source = f"{stub}\n{course.BEGIN_SOLUTION}\n{solution}\n{course.END_SOLUTION}"
    return _nbgrader_cell(source, grade_id, solution=True)


def _grade(grade_id, points, visible, hidden):
    source = f"{visible}\n{course.BEGIN_HIDDEN}\n{hidden}\n{course.END_HIDDEN}"
    return _nbgrader_cell(source, grade_id, solution=False, points=points)


def _checker(name, truth):
    return (
        f"def {name}(answer):\n"
        f"    ok = isinstance(answer, float) and abs(answer - {truth}) < 1e-3\n"
        "    print('Correct!' if ok else 'Not yet: a hint.')\n"
        "    return ok"
    )


@pytest.fixture
def instructor(tmp_path):
    """A two-question instructor notebook, ``tmp_path/src/01-demo.ipynb``, executed."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "language": "python", "display_name": "Py"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Demo\n**Question 1 (2 points).** p for N=3, eps=0.5."),
        nbformat.v4.new_code_cell(_checker("check_1", 2 / 3) + "\n" + _checker("check_2", 0.25)),
        _solution("q1-answer", "p_best = None  # your answer", "p_best = (3 - 0.5 * 2) / 3"),
        _grade("q1", 2, "ok_1 = check_1(p_best)", "assert ok_1, 'question 1'"),
        nbformat.v4.new_code_cell("story = 'the story goes on'\nprint(story)"),
        _solution("q2-answer", "p_other = None  # your answer", "p_other = 0.5 / 2"),
        _grade("q2", 1, "ok_2 = check_2(p_other)", "assert ok_2, 'question 2'"),
    ]
    src = tmp_path / "src"
    src.mkdir()
    path = src / "01-demo.ipynb"
    nbformat.write(nb, path)
    return path


def _submit(tmp_path, nb, name="01-demo.ipynb"):
    out = tmp_path / "hand-in"
    out.mkdir(exist_ok=True)
    path = out / name
    nbformat.write(nb, path)
    return path


def _student(instructor):
    return course.student_edition(instructor)


def _answer(nb, grade_id, source):
    course.find_cell(nb, grade_id).source = source
    return nb


def test_questions_read_points_in_order(instructor):
    """Two questions, worth 2 and 1, with their hidden tests."""
    asked = course.questions(instructor)
    assert [(q.grade_id, q.points) for q in asked] == [("q1", 2.0), ("q2", 1.0)]
    assert "assert ok_1" in asked[0].source


def test_student_edition_has_stubs_no_hidden_tests_no_outputs(instructor):
    """Solutions become the stub, hidden tests vanish, every output is cleared, cells locked."""
    nb = _student(instructor)
    text = json.dumps(nb)
    assert "(3 - 0.5 * 2) / 3" not in text and "0.5 / 2" not in text
    assert "assert ok_1" not in text and "HIDDEN" not in text
    answer = course.find_cell(nb, "q1-answer").source
    assert answer.splitlines() == ["p_best = None  # your answer", course.STUB]
    assert all(c.get("outputs", []) == [] for c in nb.cells if c.cell_type == "code")
    assert course.find_cell(nb, "q1").metadata["nbgrader"]["locked"] is True
    assert "checksum" in course.find_cell(nb, "q1").metadata["nbgrader"]


def test_solutions_edition_keeps_solutions_without_markers(instructor):
    """The completed edition: solution code kept, markers and hidden tests gone."""
    nb = course.solutions_edition(instructor)
    answer = course.find_cell(nb, "q1-answer").source
    assert "p_best = (3 - 0.5 * 2) / 3" in answer and "BEGIN" not in answer
    assert "assert ok_1" not in course.find_cell(nb, "q1").source


def test_solution_source_strips_markers(instructor):
    """The reference solution as the exercise tests load it."""
    source = course.solution_source(instructor, "q2-answer")
    namespace: dict = {}
    exec(source, namespace)
    assert namespace["p_other"] == 0.25


def test_a_renamed_submission_is_found_by_its_metadata(tmp_path, instructor):
    """The student edition records its notebook's name, which the grader reads first."""
    from priorlab.course.reading import read_submission

    (path,) = course.write_edition("student", tmp_path / "student", [instructor])
    renamed = path.with_name("01-demo-jane.ipynb")
    path.rename(renamed)
    nb = read_submission(renamed)
    assert nb.metadata["priorlab"]["notebook"] == instructor.name


def test_edition_refuses_the_instructor_folder(instructor):
    """Writing the student edition over the instructor notebooks is refused."""
    with pytest.raises(ValueError, match="instructor notebooks"):
        course.write_edition("student", instructor.parent, [instructor])
    with pytest.raises(ValueError, match="unknown edition"):
        course.write_edition("teacher", instructor.parent / "x", [instructor])


def test_an_existing_notebook_is_overwritten_only_with_force(tmp_path, instructor):
    """A hand-out folder that already holds the notebook: refused, unless force."""
    (path,) = course.write_edition("student", tmp_path / "out", [instructor])
    path.write_text("a student's work")
    with pytest.raises(ValueError, match="pass --force"):
        course.write_edition("student", tmp_path / "out", [instructor])
    assert path.read_text() == "a student's work"
    course.write_edition("student", tmp_path / "out", [instructor], force=True)
    assert "a student's work" not in path.read_text()


def test_cli_course_without_action_prints_help():
    """``priorlab course`` alone shows its actions and exits 2."""
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "course"], capture_output=True, text=True
    )
    assert result.returncode == 2 and "student" in result.stdout


def test_cli_missing_submission_is_one_line(tmp_path, capsys):
    """``priorlab course grade`` with a missing path: exit code 2, one line, no traceback."""
    with pytest.raises(SystemExit) as info:
        main(["course", "grade", str(tmp_path / "nope.ipynb"), "--sandbox", "none"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("priorlab: error:") and "nope.ipynb" in err[0]


def test_install_cell_for_colab(tmp_path, instructor):
    """``--install`` puts a pip cell first: the requirement a Python string, no shell."""
    (path,) = course.write_edition(
        "student", tmp_path / "colab", [instructor], install="priorlab @ git+https://x/y"
    )
    first = nbformat.read(path, as_version=4).cells[0]
    assert first.cell_type == "code" and "'priorlab @ git+https://x/y'])" in first.source
    assert first.metadata["priorlab"]["install"] is True
    assert course.find_cell(nbformat.read(path, as_version=4), "q1").source
    for bad in ("", 'a" ; rm -rf /', "a\nb", "priorlab $(touch X)", "-r x.txt", "a b"):
        with pytest.raises(ValueError, match="pip requirement"):
            course.write_edition("student", tmp_path / "bad", [instructor], install=bad)
