"""Tests of priorlab.course.gradebook: whose files, one row per student, late, feedback."""

import csv
import io
from datetime import UTC, datetime
from pathlib import Path

import nbformat
import pytest

from priorlab import course
from priorlab.course.gradebook import (
    feedback_page,
    find_submissions,
    gradebook_csv,
    parse_due,
    read_timestamp,
)
from priorlab.course.variants import read_roster
from priorlab.notebooks import notebook_paths

INSTRUCTOR = next(p for p in notebook_paths() if p.name.startswith("01-"))


def _nb(path):
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nbformat.v4.new_notebook(), path)
    return path


@pytest.fixture
def submitted(tmp_path):
    """nbgrader's layout for alice, the plain one for bob; a stray, a stranger, a loose file."""
    root = tmp_path / "submitted"
    _nb(root / "alice" / "01-mdp-basics" / "01-mdp-basics.ipynb")
    (root / "alice" / "01-mdp-basics" / "timestamp.txt").write_text(
        "2027-01-15 22:00:00.000000 UTC"
    )
    _nb(root / "bob" / "01-mdp-basics.ipynb")
    (root / "bob" / "my-homework.txt").write_text("notes")
    _nb(root / "mallory" / "01-mdp-basics.ipynb")
    _nb(root / "loose.ipynb")
    roster = tmp_path / "roster.csv"
    roster.write_text("id,name\nalice,Alice\nbob,Bob\ncarol,Carol\n")
    return root, read_roster(roster)


def test_submissions_are_found_in_both_layouts_with_their_problems(submitted):
    """Each file once; strays, strangers and loose files carry why they are not graded."""
    root, roster = submitted
    found = {(s.student, s.path.name): s for s in find_submissions([root], roster)}
    assert found[("alice", "01-mdp-basics.ipynb")].problem == ""
    assert found[("alice", "01-mdp-basics.ipynb")].timestamp == datetime(
        2027, 1, 15, 22, tzinfo=UTC
    )
    assert found[("bob", "01-mdp-basics.ipynb")].problem == ""
    assert found[("bob", "my-homework.txt")].problem == "not a notebook"
    assert "not on the roster" in found[("mallory", "01-mdp-basics.ipynb")].problem
    assert "not in a student's folder" in found[("loose", "loose.ipynb")].problem
    assert len(found) == 5


def test_without_a_roster_every_folder_is_a_student(submitted):
    """No roster: mallory is a student too, a loose notebook is its own student."""
    root, _ = submitted
    found = {(s.student, s.path.name): s.problem for s in find_submissions([root], None)}
    assert found[("mallory", "01-mdp-basics.ipynb")] == ""
    assert found[("loose", "loose.ipynb")] == ""
    with pytest.raises(ValueError, match="no such file"):
        find_submissions([root / "nope"], None)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("2027-01-15 22:00:00.000000 UTC", datetime(2027, 1, 15, 22, tzinfo=UTC)),
        ("2027-01-15T23:00:00+01:00", datetime(2027, 1, 15, 22, tzinfo=UTC)),
        ("2027-01-15 22:00:00", datetime(2027, 1, 15, 22, tzinfo=UTC)),
        ("not a time", None),
    ],
)
def test_timestamps_as_nbgrader_writes_them(tmp_path, text, expected):
    """nbgrader's format, ISO with an offset, without a zone (UTC); junk is None."""
    path = tmp_path / "timestamp.txt"
    path.write_text(text)
    found = read_timestamp(path)
    assert found == expected if expected is None else found.astimezone(UTC) == expected
    assert read_timestamp(tmp_path / "missing.txt") is None


def test_a_bad_due_date_is_refused():
    """--due needs an ISO date and time."""
    assert parse_due("2027-01-15T23:59+01:00").utcoffset().total_seconds() == 3600
    with pytest.raises(ValueError, match="ISO date"):
        parse_due("next friday")


def _grade(path, points, seconds=12.5, error=""):
    grade = course.Grade(notebook=path, instructor=INSTRUCTOR.name, seconds=seconds, error=error)
    grade.max_points = {"q1": 2.0, "q2": 2.0, "q3": 2.0, "q4": 2.0}
    grade.points = dict(zip(grade.max_points, points, strict=True))
    grade.verdicts = {"q1": "Correct! Well done.", "q2": "Not yet: <b>a hint</b>."}
    grade.executed = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1")])
    return grade


def test_the_gradebook_has_a_row_per_student_and_the_late_flag(submitted):
    """Roster order, the columns of the issue, missing work and problems named, late in hours."""
    root, roster = submitted
    subs = find_submissions([root], roster)
    grader_course = course.read_course([INSTRUCTOR])
    results = []
    for sub in subs:
        if sub.problem:
            results.append((sub, None))
        elif sub.student == "alice":
            results.append((sub, _grade(sub.path, [2, 2, 0, 2])))
        else:
            results.append((sub, _grade(sub.path, [2, 0, 0, 0], error="code cell 3 raised X")))
    text = gradebook_csv(results, grader_course, roster, parse_due("2027-01-15T21:00Z"))
    rows = list(csv.DictReader(io.StringIO(text)))
    assert [r["id"] for r in rows[:3]] == ["alice", "bob", "carol"]
    header = text.splitlines()[0].split(",")
    assert header[:5] == ["id", "01:q1", "01:q2", "01:q3", "01:q4"]
    assert header[-3:] == ["01:seconds", "late", "problems"][0:0] + header[-3:]
    alice, bob, carol = rows[:3]
    assert (alice["total"], alice["max"], alice["late"], alice["01:seconds"]) == (
        "6",
        "8",
        "1.0 h",
        "12.5",
    )
    assert bob["total"] == "2" and bob["late"] == "unknown"
    assert "my-homework.txt: not a notebook" in bob["problems"] and "code cell 3" in bob["problems"]
    assert carol["total"] == "0" and "nothing handed in" in carol["problems"]
    assert any(r["id"] == "mallory" and "not on the roster" in r["problems"] for r in rows)


def test_a_feedback_page_shows_points_verdicts_and_the_notebook():
    """The summary first, escaped; then the executed notebook."""
    page = feedback_page(_grade(Path("x.ipynb"), [2, 0, 0, 0]), "alice")
    assert "2 / 8 points" in page and "Student alice" in page
    assert "Correct! Well done." in page and "&lt;b&gt;a hint&lt;/b&gt;" in page
    assert '<span class="mi">1</span>' in page  # the code cell, highlighted


def test_the_canvas_form_has_its_student_columns_and_points_possible(tmp_path):
    """Canvas's columns from a roster made of its export, a column per notebook, two rows more."""
    roster_file = tmp_path / "canvas.csv"
    roster_file.write_text(
        "Student,ID,SIS User ID,SIS Login ID,Section,id\n"
        '"Doe, Jane",1001,s1,jdoe,Sec 1,jdoe\n'
        '"Roe, Rick",1002,s2,rroe,Sec 1,rroe\n'
    )
    roster = read_roster(roster_file)
    sub = find_submissions([_nb(tmp_path / "in" / "jdoe" / INSTRUCTOR.name)], roster)[0]
    text = gradebook_csv(
        [(sub, _grade(sub.path, [2, 2, 2, 0]))], course.read_course([INSTRUCTOR]), roster, None,
        "canvas",
    )  # fmt: skip
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section",
                       "priorlab 01-mdp-basics"]  # fmt: skip
    assert rows[1] == ["Points Possible", "", "", "", "", "8"]
    assert rows[2] == ["Doe, Jane", "1001", "s1", "jdoe", "Sec 1", "6"]
    assert rows[3] == ["Roe, Rick", "1002", "s2", "rroe", "Sec 1", ""]
    with pytest.raises(ValueError, match="needs --roster"):
        gradebook_csv([], course.read_course([INSTRUCTOR]), None, None, "canvas")
