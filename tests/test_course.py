"""``priorlab course``: the student and solution editions, and grading, on a small notebook.

The notebook below has the course's format (nbgrader's cells): two questions, the second after a
story cell. The grading tests hand in the kinds of submission a class produces: complete,
untouched, wrong, with the test cell edited, failing midway, too slow, not a notebook.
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


def test_untouched_student_edition_grades_zero(tmp_path, instructor):
    """Run All goes through (no error), and every question earns nothing."""
    grade = course.grade_notebook(_submit(tmp_path, _student(instructor)), [instructor])
    assert grade.points == {"q1": 0.0, "q2": 0.0}
    assert grade.max_total == 3.0
    assert "AssertionError" in grade.problems["q1"]
    assert "code cell" in grade.error and "AssertionError" in grade.error


def test_solutions_grade_to_full_marks(tmp_path, instructor):
    """The completed edition earns every point."""
    grade = course.grade_notebook(
        _submit(tmp_path, course.solutions_edition(instructor)), [instructor]
    )
    assert grade.points == {"q1": 2.0, "q2": 1.0} and grade.error == ""


@pytest.mark.parametrize(
    "answer",
    ["p_best = 0.6667", "p_best = 2 / 3 + 0.01", "p_best = '0.667'", "p_best = True"],
    ids=["rounded-but-within", "near-miss", "string", "bool"],
)
def test_each_answer_scores_by_the_checker(tmp_path, instructor, answer):
    """Only an answer the checker accepts earns question 1's points; question 2 is unaffected."""
    nb = _answer(_student(instructor), "q1-answer", answer)
    nb = _answer(nb, "q2-answer", "p_other = 0.25")
    grade = course.grade_notebook(_submit(tmp_path, nb), [instructor])
    expected = 2.0 if answer == "p_best = 0.6667" else 0.0
    assert grade.points == {"q1": expected, "q2": 1.0}


def test_an_edited_test_cell_is_restored(tmp_path, instructor):
    """A student who deletes the check, or makes it pass, still faces the instructor's test."""
    nb = _student(instructor)
    course.find_cell(nb, "q1").source = "ok_1 = True"
    course.find_cell(nb, "q2").source = "pass"
    grade = course.grade_notebook(_submit(tmp_path, nb), [instructor])
    assert grade.points == {"q1": 0.0, "q2": 0.0}


def test_a_deleted_test_cell_earns_nothing(tmp_path, instructor):
    """Removing a grade cell does not skip its question."""
    nb = _answer(_student(instructor), "q2-answer", "p_other = 0.25")
    nb.cells = [c for c in nb.cells if course.nbgrader_meta(c).get("grade_id") != "q2"]
    grade = course.grade_notebook(_submit(tmp_path, nb), [instructor])
    assert grade.points["q2"] == 0.0 and "missing" in grade.problems["q2"]


def test_failure_midway_keeps_earlier_points_and_names_the_error(tmp_path, instructor):
    """A cell that raises costs what depends on it; the report names the cell and error."""
    nb = _answer(_student(instructor), "q1-answer", "p_best = (3 - 0.5 * 2) / 3")
    nb = _answer(nb, "q2-answer", "p_other = undefined_name")
    grade = course.grade_notebook(_submit(tmp_path, nb), [instructor])
    assert grade.points == {"q1": 2.0, "q2": 0.0}
    assert "NameError" in grade.error and "code cell 5" in grade.error
    assert "NameError" in grade.problems["q2"]


def test_time_limit_stops_the_run_and_keeps_earned_points(tmp_path, instructor):
    """An endless cell: the limit ends it, earlier points stay, the rest are 'not run'."""
    nb = _answer(_student(instructor), "q1-answer", "p_best = (3 - 0.5 * 2) / 3")
    nb = _answer(nb, "q2-answer", "import time\nwhile True:\n    time.sleep(0.1)")
    grade = course.grade_notebook(_submit(tmp_path, nb), [instructor], time_limit=15)
    assert grade.points == {"q1": 2.0, "q2": 0.0}
    assert grade.problems["q2"] == "not run" and "time limit" in grade.error


def test_a_renamed_submission_is_found_by_its_metadata(tmp_path, instructor):
    """The student edition records its notebook's name; a renamed file still grades."""
    out = tmp_path / "student"
    (path,) = course.write_edition("student", out, [instructor])
    renamed = path.with_name("01-demo-jane.ipynb")
    path.rename(renamed)
    grade = course.grade_notebook(renamed, [instructor])
    assert set(grade.points) == {"q1", "q2"}


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: p / "missing.ipynb", "no such file"),
        (lambda p: p, "not a file"),
        (lambda p: (p / "notes.txt").write_text("x") and p / "notes.txt", "not a notebook"),
        (lambda p: (p / "x.ipynb").write_text("{not json") and p / "x.ipynb", "cannot be read"),
        (lambda p: (p / "y.ipynb").write_text("[1, 2]") and p / "y.ipynb", "not a valid"),
        (
            lambda p: (
                nbformat.write(nbformat.v4.new_notebook(), p / "99-other.ipynb")
                or p / "99-other.ipynb"
            ),
            "not a notebook of this course",
        ),
    ],
    ids=["missing", "folder", "text-file", "bad-json", "json-not-notebook", "other-notebook"],
)
def test_bad_submissions_are_one_line_errors(tmp_path, instructor, make, message):
    """Each bad path is refused before anything runs, with one line naming it."""
    path = make(tmp_path)
    with pytest.raises(ValueError, match=message):
        course.grade_notebooks([path], [instructor])


def test_edition_refuses_the_instructor_folder(instructor):
    """Writing the student edition over the instructor notebooks is refused."""
    with pytest.raises(ValueError, match="instructor notebooks"):
        course.write_edition("student", instructor.parent, [instructor])
    with pytest.raises(ValueError, match="unknown edition"):
        course.write_edition("teacher", instructor.parent / "x", [instructor])


def test_grades_csv_has_one_row_per_question_and_a_total(tmp_path, instructor):
    """The CSV an instructor loads into a spreadsheet."""
    grade = course.grade_notebook(_submit(tmp_path, _student(instructor)), [instructor])
    rows = course.grades_csv([grade]).splitlines()
    assert rows[0] == "notebook,question,points,max_points,problem"
    assert [r.split(",")[1] for r in rows[1:]] == ["q1", "q2", "total"]


def test_cli_bad_paths_exit_2_with_one_line(tmp_path, capsys):
    """``priorlab course grade`` with a bad path: exit code 2, one line, no traceback."""
    with pytest.raises(SystemExit) as info:
        main(["course", "grade", str(tmp_path / "nope.ipynb")])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("priorlab: error:") and "nope.ipynb" in err[0]


def test_cli_course_without_action_prints_help():
    """``priorlab course`` alone shows its actions and exits 2."""
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "course"], capture_output=True, text=True
    )
    assert result.returncode == 2 and "student" in result.stdout


def test_install_cell_for_colab(tmp_path, instructor):
    """``--install`` puts a pip cell first; a requirement with quotes or newlines is refused."""
    (path,) = course.write_edition(
        "student", tmp_path / "colab", [instructor], install="priorlab @ git+https://x/y"
    )
    first = nbformat.read(path, as_version=4).cells[0]
    assert first.cell_type == "code" and '%pip install -q "priorlab @ git+https://x/y"' in (
        first.source
    )
    assert course.find_cell(nbformat.read(path, as_version=4), "q1").source
    for bad in ("", 'a" ; rm -rf /', "a\nb"):
        with pytest.raises(ValueError, match="one pip requirement"):
            course.write_edition("student", tmp_path / "bad", [instructor], install=bad)


def test_grader_leaves_out_the_install_cell(tmp_path, instructor):
    """A Colab hand-out's pip cell is not run by the grader (it would install from the web)."""
    (path,) = course.write_edition(
        "solutions", tmp_path / "colab", [instructor], install="no-such-package-xyz"
    )
    grade = course.grade_notebook(path, [instructor])
    assert grade.total == 3.0 and grade.error == ""
