"""The course: student and solution editions of the notebooks, and grading (nbgrader's format).

The notebooks in ``notebooks/`` are the single source, the *instructor edition*: solutions in,
hidden tests in, outputs stored, executed by nbval in CI. Their exercises use the cell format of
nbgrader (Jupyter's own grading tool, which runs on JupyterHub), so an instructor can also hand
them to ``nbgrader generate_assignment`` / ``autograde`` unchanged. Each graded question is:

* a **solution cell** (metadata ``nbgrader.solution = true``, ``grade_id = "qK-answer"``): a stub
  line the student edition keeps (``answer = None``), then the reference solution between
  ``### BEGIN SOLUTION`` and ``### END SOLUTION``;
* a **grade cell** (``nbgrader.grade = true``, ``grade_id = "qK"``, ``points``): a call of the
  notebook's checker, which prints a verdict with a hint and never raises, then the assert that
  decides the points between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS``.

The three editions (``priorlab course student|solutions DIR``, :func:`write_edition`):

* **student**: solution regions replaced by ``# YOUR CODE HERE`` (the stub line before them
  stays, so Run All goes through and every check cell prints a hint), hidden tests removed,
  **all outputs cleared** (an output below an exercise can give its answer away, and a notebook
  runs top to bottom in under a minute, so a student loses nothing), grade cells locked and
  checksummed as ``nbgrader generate_assignment`` does (nbgrader's own preprocessors do it);
* **solutions**: the completed notebooks, markers and hidden tests removed, outputs kept;
* **instructor**: ``notebooks/`` itself.

Grading (``priorlab course grade``, :func:`grade_notebook`) does what ``nbgrader autograde``
does, without its database: the instructor's grade cells (hidden tests included) replace those
of the submission, matched by ``grade_id``, so a student cannot change a test; the notebook runs
in a fresh kernel with a time limit for the whole notebook; a question earns its points when its
grade cell ran without an error. Cells that fail do not stop the run (a broken answer costs its
own question only); when the time limit is reached, the questions not yet run earn nothing and
the report names the cell.

The files: ``editions.py`` (the cell format, :func:`questions`, the editions) and
``grading.py`` (:class:`Grade`, :func:`grade_notebook`, :func:`grade_notebooks`,
:func:`grades_csv`).
"""

from __future__ import annotations

from priorlab.course.editions import (
    BEGIN_HIDDEN,
    BEGIN_SOLUTION,
    EDITIONS,
    END_HIDDEN,
    END_SOLUTION,
    SOLUTION_ONLY,
    STUB,
    Question,
    drop_solution_only,
    find_cell,
    nbgrader_meta,
    questions,
    solution_source,
    solutions_edition,
    strip_markers,
    student_edition,
    write_edition,
)
from priorlab.course.grading import (
    DEFAULT_CELL_TIME_LIMIT,
    DEFAULT_TIME_LIMIT,
    Grade,
    Grader,
    grade_notebook,
    grade_notebooks,
    grades_csv,
)
from priorlab.course.reading import read_course, read_submission
from priorlab.course.sandbox import Sandbox, choose_sandbox

__all__ = [
    "BEGIN_SOLUTION",
    "END_SOLUTION",
    "BEGIN_HIDDEN",
    "END_HIDDEN",
    "STUB",
    "SOLUTION_ONLY",
    "EDITIONS",
    "drop_solution_only",
    "DEFAULT_TIME_LIMIT",
    "DEFAULT_CELL_TIME_LIMIT",
    "nbgrader_meta",
    "find_cell",
    "strip_markers",
    "solution_source",
    "questions",
    "student_edition",
    "solutions_edition",
    "write_edition",
    "Question",
    "Grade",
    "Grader",
    "Sandbox",
    "choose_sandbox",
    "read_course",
    "read_submission",
    "grade_notebook",
    "grade_notebooks",
    "grades_csv",
]
