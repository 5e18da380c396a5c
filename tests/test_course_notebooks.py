"""The six course notebooks, end to end: both editions, graded as a class would hand them in.

The untouched student edition must run through without an error and earn nothing; the
solutions edition must earn every point. Each runs in the grader's sandbox (bubblewrap where it
works, as CI has it). Each notebook runs twice here, two at a time, which makes this the longest
test of the suite (about as long as running the notebooks).
"""

import json

import nbformat
import pytest

from priorlab import course
from priorlab.course.variants import read_roster
from priorlab.notebooks import notebook_paths

NOTEBOOKS = notebook_paths()
#: The instructor's secret of the two-student roster's variants.
SECRET = b"priorlab-test-secret-0123456789"


#: A student's first experiment: another epsilon in the notebooks that build a ``GridConfig``.
CHANGED_CONFIG = {
    "04-skill-mixing.ipynb": (
        "config = gw.GridConfig()",
        "config = gw.GridConfig(rule_epsilon=0.3)",
    ),
    "05-ablations.ipynb": ("config = gw.GridConfig()", "config = gw.GridConfig(rule_epsilon=0.3)"),
}


def _experimenting_student(base, name):
    """The student edition of ``name`` with the config changed, as a student would."""
    nb = course.student_edition(next(p for p in NOTEBOOKS if p.name == name))
    old, new = CHANGED_CONFIG[name]
    cells = [c for c in nb.cells if c.cell_type == "code" and old in c.source]
    assert len(cells) == 1, f"{name}: the cell that builds the config is gone"
    cells[0].source = cells[0].source.replace(old, new)
    folder = base / "experimenting"
    folder.mkdir(exist_ok=True)
    nbformat.write(nb, folder / name)
    return folder / name


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """``{"student"|"solutions"|"experimenting": {notebook name: Grade}}``, graded two at a time.

    ``experimenting`` is the student edition with the changes of :data:`CHANGED_CONFIG`.
    """
    base = tmp_path_factory.mktemp("course")
    paths = {
        edition: course.write_edition(edition, base / edition, NOTEBOOKS)
        for edition in course.EDITIONS
    }
    flat = [(p, None) for edition in course.EDITIONS for p in paths[edition]]
    flat += [(_experimenting_student(base, name), None) for name in CHANGED_CONFIG]
    # A two-student roster: each one's solutions under their own id, and alice's under bob's.
    roster_file = base / "roster.csv"
    roster_file.write_text("id\nalice\nbob\n")
    roster = read_roster(roster_file)
    written = course.write_edition(
        "solutions", base / "variants", NOTEBOOKS, roster=roster, secret=SECRET
    )
    for path in written:
        flat.append((path, path.parent.name))
    flat += [(p, "bob") for p in written if p.parent.name == "alice"]
    grader = course.Grader(NOTEBOOKS, course.choose_sandbox("auto"), secret=SECRET)
    grades = course.grade_notebooks(grader, flat, workers=2)
    out: dict[str, dict] = {}
    for (path, student), grade in zip(flat, grades, strict=True):
        key = path.parent.name if student is None else f"{path.parent.name} as {student}"
        out.setdefault(key, {})[path.name] = grade
    return out


def test_every_notebook_has_at_least_three_questions():
    """At least 3 graded questions per notebook, 18 or more in all."""
    counts = {p.name: len(course.questions(p)) for p in NOTEBOOKS}
    assert len(counts) == 6
    assert all(n >= 3 for n in counts.values()), counts
    assert sum(counts.values()) >= 18


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_student_edition_gives_nothing_away(notebook):
    """No solution, no hidden test, no output in the student edition."""
    nb = course.student_edition(notebook)
    text = json.dumps([c.source for c in nb.cells])
    assert course.BEGIN_SOLUTION not in text and course.BEGIN_HIDDEN not in text
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")
    # Every line that stands only in a solution (not elsewhere in the notebook) is gone.
    solution_lines, other_lines = {}, set()
    for cell in nbformat.read(notebook, as_version=4).cells:
        inside = False
        for line in cell.source.splitlines():
            if line.strip() in (course.BEGIN_SOLUTION, course.END_SOLUTION):
                inside = line.strip() == course.BEGIN_SOLUTION
            elif inside:
                solution_lines[line.strip()] = course.nbgrader_meta(cell).get("grade_id")
            else:
                other_lines.add(line.strip())
    student_lines = {line.strip() for c in nb.cells for line in c.source.splitlines()}
    leaked = [
        (grade_id, line)
        for line, grade_id in solution_lines.items()
        if line and line not in other_lines and line in student_lines
    ]
    assert not leaked, leaked[:3]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_untouched_student_edition_grades_zero(graded, notebook):
    """Run All goes through without an error; every question earns 0."""
    grade = graded["student"][notebook.name]
    assert grade.total == 0, grade.lines()
    assert grade.error == "" and grade.failed_cells == [], (grade.error, grade.failed_cells)
    assert set(grade.problems) == set(grade.max_points)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_solutions_edition_grades_full_marks(graded, notebook):
    """The completed edition earns every point, with no error anywhere."""
    grade = graded["solutions"][notebook.name]
    assert grade.total == grade.max_total > 0, grade.lines()
    assert grade.error == "", grade.error
    assert all("Correct!" in v for v in grade.verdicts.values()), grade.verdicts


@pytest.mark.parametrize("name", sorted(CHANGED_CONFIG))
def test_a_student_who_changes_the_config_meets_no_error(graded, name):
    """With another epsilon, Run All still goes through without an error."""
    grade = graded["experimenting"][name]
    assert grade.error == "" and grade.failed_cells == [], (grade.error, grade.failed_cells)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_each_students_own_solutions_earn_full_marks(graded, notebook):
    """With a roster, alice's and bob's solutions editions (their own numbers) earn every point."""
    for student in ("alice", "bob"):
        grade = graded[f"{student} as {student}"][notebook.name]
        assert grade.total == grade.max_total > 0, (student, grade.lines())


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_one_students_solutions_under_anothers_id_earn_at_most_half(graded, notebook):
    """alice's solutions handed in as bob's: at most half the notebook's points."""
    grade = graded["alice as bob"][notebook.name]
    assert grade.total <= grade.max_total / 2, grade.lines()
