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
"""

from __future__ import annotations

import copy
import csv
import io
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from priorlab.experiments.common import map_in_threads
from priorlab.io import ensure_dir, write_text

__all__ = [
    "BEGIN_SOLUTION",
    "END_SOLUTION",
    "BEGIN_HIDDEN",
    "END_HIDDEN",
    "STUB",
    "EDITIONS",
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
    "read_submission",
    "grade_notebook",
    "grade_notebooks",
    "grades_csv",
]

BEGIN_SOLUTION = "### BEGIN SOLUTION"
END_SOLUTION = "### END SOLUTION"
BEGIN_HIDDEN = "### BEGIN HIDDEN TESTS"
END_HIDDEN = "### END HIDDEN TESTS"

STUB = "# YOUR CODE HERE"
"""What replaces a solution region in the student edition (nbgrader's stub raises
``NotImplementedError``; ours does not, so that Run All never stops at an exercise)."""

EDITIONS = ("student", "solutions")
"""The editions :func:`write_edition` makes."""

DEFAULT_TIME_LIMIT = 300
"""Seconds a submission may run in :func:`grade_notebook` (a notebook runs in under 60)."""


def _source(cell: Any) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else source


def nbgrader_meta(cell: Any) -> dict:
    """The ``nbgrader`` metadata of a cell (``{}`` for an ordinary cell)."""
    meta = cell.get("metadata", {}).get("nbgrader", {})
    return meta if isinstance(meta, dict) else {}


def _read(notebook: Any) -> Any:
    import nbformat

    if isinstance(notebook, str | Path):
        return nbformat.read(str(notebook), as_version=4)
    return notebook


def find_cell(notebook: Any, grade_id: str) -> Any:
    """The cell of ``notebook`` (a path or a notebook node) whose ``grade_id`` is ``grade_id``.

    Raises:
        KeyError: If the notebook has no such cell.
    """
    for cell in _read(notebook).cells:
        if nbgrader_meta(cell).get("grade_id") == grade_id:
            return cell
    raise KeyError(f"no cell with grade_id {grade_id!r}")


def strip_markers(source: str) -> str:
    """``source`` with the marker lines removed (the solution and hidden tests are kept)."""
    markers = {BEGIN_SOLUTION, END_SOLUTION, BEGIN_HIDDEN, END_HIDDEN}
    return "\n".join(line for line in source.splitlines() if line.strip() not in markers)


def solution_source(notebook: Any, grade_id: str) -> str:
    """The reference solution of question ``grade_id`` (``"qK-answer"``), markers stripped.

    Args:
        notebook: The instructor notebook (a path or a notebook node).
        grade_id: The solution cell's ``grade_id``.

    Returns:
        The cell's source: the stub line, then the solution, which overrides it.
    """
    return strip_markers(_source(find_cell(notebook, grade_id)))


@dataclass(frozen=True)
class Question:
    """A graded question of an instructor notebook.

    Attributes:
        grade_id: ``"qK"``, the grade cell's id.
        points: What it is worth.
        source: The grade cell's source (hidden tests included).
    """

    grade_id: str
    points: float
    source: str


def _is_grade(cell: Any) -> bool:
    meta = nbgrader_meta(cell)
    return bool(meta.get("grade")) and not meta.get("solution") and cell.cell_type == "code"


def questions(notebook: Any) -> list[Question]:
    """The graded questions of an instructor notebook, in notebook order.

    Raises:
        ValueError: If two grade cells share a ``grade_id`` or one has no points.
    """
    found: list[Question] = []
    for cell in _read(notebook).cells:
        if not _is_grade(cell):
            continue
        meta = nbgrader_meta(cell)
        grade_id, points = meta.get("grade_id"), meta.get("points")
        if not isinstance(points, int | float) or isinstance(points, bool) or points <= 0:
            raise ValueError(f"grade cell {grade_id!r} has no positive points")
        if any(q.grade_id == grade_id for q in found):
            raise ValueError(f"two grade cells are called {grade_id!r}")
        found.append(Question(str(grade_id), float(points), _source(cell)))
    return found


def _edition(notebook: Any, edition: str, preprocessors: Sequence[Any]) -> Any:
    """A copy of ``notebook`` run through nbgrader's ``preprocessors``, marked as ``edition``."""
    nb = copy.deepcopy(_read(notebook))
    resources: dict = {}
    for preprocessor in preprocessors:
        nb, resources = preprocessor.preprocess(nb, resources)
    nb.metadata.setdefault("priorlab", {})["edition"] = edition
    return nb


def student_edition(notebook: Any) -> Any:
    """The student edition of an instructor notebook (see the module docstring).

    Args:
        notebook: The instructor notebook (a path or a notebook node; a node is not changed).

    Returns:
        A new notebook node.
    """
    from nbgrader.preprocessors import (
        CheckCellMetadata,
        ClearHiddenTests,
        ClearOutput,
        ClearSolutions,
        ComputeChecksums,
        LockCells,
    )

    steps = (
        CheckCellMetadata(),  # nbgrader's own check of the cells' metadata (ids, points, ...)
        ClearSolutions(code_stub={"python": STUB}),
        ClearHiddenTests(),
        ClearOutput(),
        LockCells(),
        ComputeChecksums(),
    )
    return _edition(notebook, "student", steps)


def solutions_edition(notebook: Any) -> Any:
    """The completed edition: solutions in without their markers, no hidden tests, outputs kept.

    Args:
        notebook: The instructor notebook (a path or a notebook node; a node is not changed).

    Returns:
        A new notebook node.
    """
    from nbgrader.preprocessors import ClearHiddenTests

    nb = _edition(notebook, "solutions", (ClearHiddenTests(),))
    for cell in nb.cells:
        if BEGIN_SOLUTION in cell.source:
            cell.source = strip_markers(cell.source)
    return nb


def write_edition(
    edition: str, out_dir: Path, notebooks: Sequence[Path], install: str | None = None
) -> list[Path]:
    """Write the ``edition`` (``"student"`` or ``"solutions"``) of ``notebooks`` into ``out_dir``.

    Each notebook keeps its file name and records it in ``metadata.priorlab.notebook``, so that
    :func:`grade_notebook` finds its instructor version even after a student renames the file.

    Args:
        edition: One of :data:`EDITIONS`.
        out_dir: The folder to write (created if missing); it must not hold the notebooks
            themselves.
        notebooks: The instructor notebooks.
        install: A pip requirement (e.g. ``"priorlab @ git+https://..."``) for a first cell
            ``%pip install -q ...``, for sessions without a shared install (Colab); ``None``
            for none.

    Returns:
        The files written.

    Raises:
        ValueError: For an unknown edition or an ``out_dir`` that holds the instructor notebooks.
    """
    import nbformat

    if edition not in EDITIONS:
        raise ValueError(f"unknown edition {edition!r}; expected one of {', '.join(EDITIONS)}")
    out_dir = Path(out_dir)
    sources = {Path(p).resolve().parent for p in notebooks}
    if out_dir.exists() and out_dir.resolve() in sources:
        raise ValueError(f"{out_dir} holds the instructor notebooks; choose another folder")
    if install is not None and (not install.strip() or any(c in install for c in '\n\r"')):
        raise ValueError(f"--install {install!r}: give one pip requirement, without quotes")
    make = student_edition if edition == "student" else solutions_edition
    ensure_dir(out_dir)
    written = []
    for path in notebooks:
        nb = make(Path(path))
        nb.metadata.setdefault("priorlab", {})["notebook"] = Path(path).name
        if install is not None:
            cell = nbformat.v4.new_code_cell(
                "# Installs priorlab into this session (Colab): run once.\n"
                f'%pip install -q "{install}"'
            )
            cell.metadata["priorlab"] = {"install": True}  # the grader leaves it out
            nb.cells.insert(0, cell)
        written.append(write_text(out_dir / Path(path).name, nbformat.writes(nb) + "\n"))
    return written


@dataclass
class Grade:
    """The grade of one submitted notebook.

    Attributes:
        notebook: The submission.
        points: ``grade_id -> points earned``, in notebook order.
        max_points: ``grade_id -> points it is worth``.
        problems: ``grade_id -> why it earned nothing`` (the error of its cell, "not run", ...).
        error: The first error of the run: a cell that raised, the time limit, a dead kernel;
            ``""`` if every cell ran cleanly.
        failed_cells: Every code cell that raised: ``(number, grade_id or "", error)``, the
            number counting code cells from 1.
        seconds: How long the run took.
    """

    notebook: Path
    points: dict[str, float] = field(default_factory=dict)
    max_points: dict[str, float] = field(default_factory=dict)
    problems: dict[str, str] = field(default_factory=dict)
    error: str = ""
    failed_cells: list[tuple[int, str, str]] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def total(self) -> float:
        """Points earned."""
        return sum(self.points.values())

    @property
    def max_total(self) -> float:
        """Points the notebook is worth."""
        return sum(self.max_points.values())

    def lines(self) -> list[str]:
        """The grade as the console command prints it."""
        out = [f"{self.notebook}: {self.total:g} / {self.max_total:g} points"]
        for grade_id, worth in self.max_points.items():
            earned = self.points.get(grade_id, 0.0)
            why = f"  ({self.problems[grade_id]})" if grade_id in self.problems else ""
            out.append(f"  {grade_id:<6} {earned:g} / {worth:g}{why}")
        if self.error:
            out.append(f"  stopped early or failed: {self.error}")
        return out


def read_submission(path: Path) -> Any:
    """Read a submitted notebook, checking that it is one.

    Raises:
        ValueError: One line naming the file and the problem (missing, a folder, not a
            notebook, unreadable).
    """
    import nbformat

    path = Path(path)
    if not path.exists():
        raise ValueError(f"{path}: no such file")
    if not path.is_file():
        raise ValueError(f"{path}: not a file")
    if path.suffix != ".ipynb":
        raise ValueError(f"{path}: not a notebook (expected a .ipynb file)")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise ValueError(f"{path}: cannot be read as a notebook ({exc})") from None
    if not isinstance(data, dict) or not isinstance(data.get("cells"), list):
        raise ValueError(f"{path}: not a valid notebook (no list of cells)")
    try:
        return nbformat.reads(json.dumps(data), as_version=4)
    except Exception as exc:  # nbformat's validation errors have no common base class
        raise ValueError(f"{path}: not a valid notebook ({type(exc).__name__})") from None


def _error_text(cell: Any) -> str:
    for output in cell.get("outputs", []):
        if output.get("output_type") == "error":
            value = str(output.get("evalue", "")).strip().splitlines()
            return f"{output.get('ename', 'Error')}: {value[0] if value else ''}".rstrip(": ")
    return ""


def instructor_for(submission: Any, path: Path, instructors: Sequence[Path]) -> Path:
    """The instructor notebook of a submission: by ``metadata.priorlab.notebook``, else name.

    Raises:
        ValueError: If none matches.
    """
    by_name = {Path(p).name: Path(p) for p in instructors}
    recorded = submission.metadata.get("priorlab", {}).get("notebook")
    for name in (recorded, Path(path).name):
        if isinstance(name, str) and name in by_name:
            return by_name[name]
    raise ValueError(
        f"{path}: not a notebook of this course (expected one of {', '.join(sorted(by_name))})"
    )


def grade_notebook(
    path: Path,
    instructors: Sequence[Path],
    time_limit: float = DEFAULT_TIME_LIMIT,
) -> Grade:
    """Grade one submitted notebook (see the module docstring for the rules).

    Args:
        path: The submission.
        instructors: The instructor notebooks; the submission's is found by
            :func:`instructor_for`.
        time_limit: Seconds the whole notebook may run.

    Returns:
        The grade.

    Raises:
        ValueError: If ``path`` is not a notebook of the course.
    """
    from nbclient import NotebookClient
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    path = Path(path)
    submission = read_submission(path)
    instructor = instructor_for(submission, path, instructors)
    asked = questions(instructor)
    grade = Grade(notebook=path, max_points={q.grade_id: q.points for q in asked})
    by_id = {q.grade_id: q for q in asked}
    graded_cells: dict[str, Any] = {}
    for cell in submission.cells:
        grade_id = nbgrader_meta(cell).get("grade_id")
        if grade_id in by_id and grade_id not in graded_cells:
            # The instructor's cell, hidden tests included, whatever the student made of it.
            cell.cell_type = "code"
            cell.source = by_id[grade_id].source
            cell.setdefault("outputs", [])
            cell.setdefault("execution_count", None)
            cell.metadata["nbgrader"] = dict(nbgrader_meta(cell), grade=True, solution=False)
            graded_cells[grade_id] = cell
    submission.cells = [  # the install cell of a Colab hand-out: the grader has priorlab
        c for c in submission.cells if not c.get("metadata", {}).get("priorlab", {}).get("install")
    ]
    for cell in submission.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    start = time.monotonic()
    client = NotebookClient(
        submission,
        kernel_name="python3",
        allow_errors=True,
        timeout_func=lambda cell: max(1, int(time_limit - (time.monotonic() - start))),
        resources={"metadata": {"path": str(path.parent.resolve())}},
    )
    try:
        client.execute()
    except CellTimeoutError:
        grade.error = f"the time limit of {time_limit:g} s was reached"
    except DeadKernelError:
        grade.error = "the kernel died (out of memory, or the code ended Python)"
    grade.seconds = time.monotonic() - start
    code_cells = [c for c in submission.cells if c.cell_type == "code"]
    for index, cell in enumerate(code_cells):
        if _error_text(cell):
            grade_id = str(nbgrader_meta(cell).get("grade_id", ""))
            grade.failed_cells.append((index + 1, grade_id, _error_text(cell)))
    if not grade.error and grade.failed_cells:
        number, _, text = grade.failed_cells[0]
        grade.error = f"code cell {number} raised {text}"
    for grade_id in grade.max_points:
        cell = graded_cells.get(grade_id)
        if cell is None:
            grade.points[grade_id], grade.problems[grade_id] = 0.0, "its grade cell is missing"
        elif cell.execution_count is None:
            grade.points[grade_id], grade.problems[grade_id] = 0.0, "not run"
        elif _error_text(cell):
            grade.points[grade_id], grade.problems[grade_id] = 0.0, _error_text(cell)
        else:
            grade.points[grade_id] = grade.max_points[grade_id]
    return grade


def grade_notebooks(
    paths: Sequence[Path],
    instructors: Sequence[Path],
    time_limit: float = DEFAULT_TIME_LIMIT,
    workers: int = 1,
    on_grade: Callable[[Grade], None] | None = None,
) -> list[Grade]:
    """Grade several submissions, ``workers`` kernels at a time, in the order given.

    Every path is checked first (:func:`read_submission`, :func:`instructor_for`), so a bad one
    stops the command before any notebook runs.

    Raises:
        ValueError: For the first path that is not a notebook of the course.
    """
    for path in paths:
        instructor_for(read_submission(Path(path)), Path(path), instructors)
    return map_in_threads(
        lambda path: grade_notebook(path, instructors, time_limit),
        [Path(p) for p in paths],
        max(1, int(workers)),
        on_result=None if on_grade is None else lambda _, grade: on_grade(grade),
    )


def grades_csv(grades: Sequence[Grade]) -> str:
    """The grades as CSV: one row per notebook x question, then one ``total`` row per notebook.

    Columns: ``notebook, question, points, max_points, problem``.
    """
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["notebook", "question", "points", "max_points", "problem"])
    for grade in grades:
        for grade_id, worth in grade.max_points.items():
            writer.writerow(
                [
                    str(grade.notebook),
                    grade_id,
                    f"{grade.points.get(grade_id, 0.0):g}",
                    f"{worth:g}",
                    grade.problems.get(grade_id, ""),
                ]
            )
        writer.writerow(
            [str(grade.notebook), "total", f"{grade.total:g}", f"{grade.max_total:g}", grade.error]
        )
    return buffer.getvalue()
