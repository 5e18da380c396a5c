"""Grading a class's submissions as ``nbgrader autograde`` does, without its database.

The instructor's grade cells (hidden tests included) replace those of the submission, matched by
``grade_id``; the notebook runs in a fresh kernel with a time limit for the whole notebook; a
question earns its points when its grade cell ran without an error (see :mod:`priorlab.course`).
"""

from __future__ import annotations

import csv
import io
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from priorlab.course.editions import nbgrader_meta, questions
from priorlab.threads import map_in_threads

DEFAULT_TIME_LIMIT = 300
"""Seconds a submission may run in :func:`grade_notebook` (a notebook runs in under 60)."""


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
        """The grade as the console command prints it.

        Returns:
            The lines: the total, one per question (with why it earned nothing), the error.
        """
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

    Args:
        path: The submitted file.

    Returns:
        The notebook node.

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
    """``Name: first line of the message`` of the error a cell raised, ``""`` if none."""
    for output in cell.get("outputs", []):
        if output.get("output_type") == "error":
            value = str(output.get("evalue", "")).strip().splitlines()
            return f"{output.get('ename', 'Error')}: {value[0] if value else ''}".rstrip(": ")
    return ""


def instructor_for(submission: Any, path: Path, instructors: Sequence[Path]) -> Path:
    """The instructor notebook of a submission: by ``metadata.priorlab.notebook``, else name.

    Args:
        submission: The submitted notebook node.
        path: Its file (its name is the fallback, for a notebook made without the editions).
        instructors: The instructor notebooks.

    Returns:
        The instructor notebook's path.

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

    Args:
        paths: The submissions.
        instructors: The instructor notebooks.
        time_limit: Seconds each notebook may run.
        workers: Notebooks graded at a time (each in its own kernel).
        on_grade: Called with each grade as it is ready (for progress lines), or ``None``.

    Returns:
        The grades, in the order of ``paths``.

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

    Args:
        grades: The grades.

    Returns:
        The CSV text, columns ``notebook, question, points, max_points, problem`` (the
        ``problem`` of a ``total`` row is the run's error).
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
