"""Grading submissions: each in its sandbox, every verdict decided in the grader's process.

For each submission (:func:`grade_notebook`):

1. it is read with every door checked, and its instructor notebook found
   (:mod:`priorlab.course.reading`; the instructor notebooks and their checkers were read
   before any student code ran, :func:`~priorlab.course.reading.read_course`);
2. the grader draws the inputs it will ask each function answer (from its own generator, so no
   table of known inputs passes), and makes the notebook to run: the student's cells, the
   instructor's check calls, and a capture cell after each;
3. the notebook runs in a fresh kernel inside the submission's sandbox
   (:mod:`priorlab.course.sandbox`, :mod:`priorlab.course.running`), with the notebook's and
   each cell's time limits;
4. each question is decided here, by its checker, from the answer *values* its capture cell
   sent (:meth:`~priorlab.exercises.questions.Question.grade`). Nothing else the kernel did
   counts: not an error or its absence, not a printed verdict, not a variable ``ok_1``, not a
   patched checker or an IPython hook, not the student's edits to grade cells. A question
   whose capture never came (the kernel died or was stopped before it) earns nothing, and the
   grade says so; the others keep what they earned.
"""

from __future__ import annotations

import csv
import io
import tempfile
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from priorlab.course.reading import (
    CAPTURE_KEY,
    InstructorNotebook,
    execution_notebook,
    instructor_for,
    read_course,
    read_submission,
)
from priorlab.course.running import Run
from priorlab.course.sandbox import Sandbox
from priorlab.course.variants import notebook_seed
from priorlab.exercises.data import ANSWER_MIME
from priorlab.exercises.predictions import MODES
from priorlab.exercises.variants import question_variant, takes_variant
from priorlab.threads import map_in_threads

__all__ = [
    "DEFAULT_TIME_LIMIT",
    "DEFAULT_CELL_TIME_LIMIT",
    "MAX_TIME_LIMIT",
    "MAX_JOBS",
    "Grade",
    "Grader",
    "grade_notebook",
    "grade_notebooks",
    "grades_csv",
]

#: Seconds a whole submission may run (the slowest notebook runs in about a minute).
DEFAULT_TIME_LIMIT = 600.0
#: Seconds one cell may run.
DEFAULT_CELL_TIME_LIMIT = 240.0
#: The longest time limit accepted (a day: more is a typo).
MAX_TIME_LIMIT = 86_400.0
#: The most submissions graded at once.
MAX_JOBS = 32


@dataclass
class Grade:
    """The grade of one submitted notebook.

    Attributes:
        notebook: The submission.
        points: ``grade_id -> points earned``, in notebook order.
        max_points: ``grade_id -> points it is worth``.
        problems: ``grade_id -> why it earned nothing`` ("not answered: the kernel died at
            code cell 12", the checker's hint, ...).
        verdicts: ``grade_id -> the checker's verdict`` (``Correct! ...`` or ``Not yet: ...``).
        error: Why the run failed or stopped early (``""`` if every cell ran cleanly).
        failed_cells: Every code cell that raised: ``(number, grade_id or "", error)``, the
            number counting the submission's code cells from 1.
        seconds: How long the run took.
        executed: The notebook as it ran, the capture cells left out (for feedback).
        instructor: The instructor notebook's file name (``""`` if none was found).
    """

    notebook: Path
    points: dict[str, float] = field(default_factory=dict)
    max_points: dict[str, float] = field(default_factory=dict)
    problems: dict[str, str] = field(default_factory=dict)
    verdicts: dict[str, str] = field(default_factory=dict)
    error: str = ""
    failed_cells: list[tuple[int, str, str]] = field(default_factory=list)
    seconds: float = 0.0
    executed: Any = None
    instructor: str = ""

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


def _error_text(cell: Any) -> str:
    """``Name: first line of the message`` of the error a cell raised, ``""`` if none."""
    for output in cell.get("outputs", []):
        if output.get("output_type") == "error":
            value = str(output.get("evalue", "")).strip().splitlines()
            return f"{output.get('ename', 'Error')}: {value[0] if value else ''}".rstrip(": ")[:300]
    return ""


def _captured(cell: Any, key: str) -> tuple[list[Any] | None, str]:
    """The answer data a capture cell sent, or why there is none."""
    for output in cell.get("outputs", []):
        data = output.get("data", {}) if output.get("output_type") == "display_data" else {}
        sent = data.get(ANSWER_MIME)
        if isinstance(sent, dict) and sent.get("question") == key:
            if "toolarge" in sent:
                return None, "the answer was too large to grade"
            answers = sent.get("answers")
            if isinstance(answers, list):
                return answers, ""
            return None, "the answer came in a form the grader cannot read"
    error = _error_text(cell)
    if error:
        return None, f"the answer could not be read ({error})"
    return None, "no answer was sent"


def _is_capture(cell: Any) -> bool:
    meta = cell.get("metadata", {}).get("priorlab")
    return isinstance(meta, dict) and CAPTURE_KEY in meta


class Grader:
    """Grades submissions of one course (the instructor notebooks read once, first).

    Args:
        instructors: The instructor notebooks.
        sandbox: Where each submission's kernel runs.
        time_limit: Seconds a whole submission may run.
        cell_time_limit: Seconds one cell may run.
        rng: The generator of the inputs function answers are asked (default: fresh entropy,
            so that a student cannot know them).
        scratch: Where the private folders are made (default: the system's temp folder).
        secret: The instructor's secret (:func:`~priorlab.course.variants.read_secret`): with
            it, each student's questions are their own variant, from their id; ``None``: the
            published questions for everyone.
        predictions: How predictions score, ``"recorded"`` (right or wrong) or ``"made"``
            (:data:`~priorlab.exercises.predictions.MODES`).

    Attributes:
        course: The instructor notebooks as read, by file name.
        stopping: Set once :meth:`stop` has been called.
        finished: The results :func:`grade_notebooks` has finished, by position.

    Raises:
        ValueError: If an instructor notebook is not of the course's form, or a limit is out
            of range.
    """

    def __init__(
        self,
        instructors: Sequence[Path],
        sandbox: Sandbox,
        time_limit: float = DEFAULT_TIME_LIMIT,
        cell_time_limit: float = DEFAULT_CELL_TIME_LIMIT,
        rng: np.random.Generator | None = None,
        scratch: Path | None = None,
        secret: bytes | None = None,
        predictions: str = "recorded",
    ) -> None:
        if predictions not in MODES:
            raise ValueError(f"predictions must be one of {', '.join(MODES)}; got {predictions!r}")
        self.secret = secret
        self.predictions = predictions
        self.course: dict[str, InstructorNotebook] = read_course(instructors)
        self.sandbox = sandbox
        self.time_limit = check_seconds("time limit", time_limit)
        self.cell_time_limit = check_seconds("cell time limit", cell_time_limit)
        self._rng = rng if rng is not None else np.random.default_rng()
        self._rng_lock = threading.Lock()
        self.scratch = Path(scratch) if scratch is not None else None
        self._runs: set[Run] = set()
        self._runs_lock = threading.Lock()
        self.stopping = threading.Event()
        self.finished: dict[int, Grade | ValueError] = {}

    def stop(self) -> None:
        """Stop grading: kill every running kernel; grades not finished say so."""
        self.stopping.set()
        with self._runs_lock:
            runs = list(self._runs)
        for run in runs:
            run.kill("grading was stopped")

    def variants(self, instructor: InstructorNotebook, student: str | None) -> dict[str, Any]:
        """Each question's variant for ``student`` (``None`` for all without a secret)."""
        seed = None
        if self.secret is not None and student is not None:
            seed = notebook_seed(self.secret, student, instructor.number)
        return {a.grade_id: question_variant(seed, a.grade_id) for a in instructor.asked}

    def grade(self, path: Path, student: str | None = None) -> Grade:
        """Grade one submission (see the module docstring).

        Args:
            path: The submission.
            student: Whose it is (with a secret, their variant is graded).

        Returns:
            The grade.

        Raises:
            ValueError: If ``path`` is not a notebook of the course (one line naming why).
        """
        path = Path(path)
        submission = read_submission(path)
        instructor = instructor_for(submission, path, self.course)
        grade = Grade(
            notebook=path,
            max_points={a.grade_id: a.points for a in instructor.asked},
            instructor=instructor.name,
        )
        variants = self.variants(instructor, student)
        with self._rng_lock:
            probes = {
                a.key: a.question.probe_data(self._rng, variants[a.grade_id])
                for a in instructor.asked
            }
        nb, missing = execution_notebook(submission, instructor, probes)
        if self.stopping.is_set():
            grade.error = "grading was stopped"
            return _unanswered(grade, instructor, "grading was stopped before it ran")
        private = Path(tempfile.mkdtemp(prefix="priorlab-grade-", dir=self.scratch))
        run = Run(self.sandbox, private, private / "work")
        with self._runs_lock:
            self._runs.add(run)
        try:
            self.sandbox.prepare(private, path)
            result = run.execute(nb, self.time_limit, self.cell_time_limit)
        finally:
            with self._runs_lock:
                self._runs.discard(run)
            self.sandbox.release(private)
        grade.seconds = result.seconds
        self._decide(grade, instructor, result.notebook, probes, missing, result.stopped, variants)
        return grade

    def _decide(
        self,
        grade: Grade,
        instructor: InstructorNotebook,
        nb: Any,
        probes: dict[str, list[Any]],
        missing: list[str],
        stopped: str,
        variants: dict[str, Any],
    ) -> None:
        """Fill ``grade`` from the run: each question by its checker, on its captured data."""
        captures = {c.metadata["priorlab"][CAPTURE_KEY]: c for c in nb.cells if _is_capture(c)}
        code = [c for c in nb.cells if c.cell_type == "code" and not _is_capture(c)]
        for number, cell in enumerate(code, start=1):
            text = _error_text(cell)
            if text:
                grade_id = cell.get("metadata", {}).get("nbgrader", {})
                grade_id = grade_id.get("grade_id", "") if isinstance(grade_id, dict) else ""
                grade.failed_cells.append((number, str(grade_id)[:60], text))
        last_run = max((i for i, c in enumerate(code, 1) if c.get("execution_count")), default=0)
        if stopped:
            grade.error = f"{stopped} (after code cell {last_run})"
        elif grade.failed_cells:
            number, _, text = grade.failed_cells[0]
            grade.error = f"code cell {number} raised {text}"
        for asked in instructor.asked:
            cell = captures.get(asked.key)
            answers, why = (None, "not run") if cell is None else _captured(cell, asked.key)
            if answers is None and cell is not None and cell.get("execution_count") is None:
                why = f"not answered: {stopped or 'the run stopped'} before its check"
            if answers is None or self.stopping.is_set():
                grade.points[asked.grade_id] = 0.0
                grade.problems[asked.grade_id] = why if answers is None else "grading was stopped"
                continue
            context = {}
            if variants[asked.grade_id] is not None and takes_variant(asked.question.check):
                context["variant"] = variants[asked.grade_id]
            right, verdict = asked.question.grade(
                answers, probes[asked.key], self.predictions, **context
            )
            grade.verdicts[asked.grade_id] = verdict
            grade.points[asked.grade_id] = asked.points if right else 0.0
            notes = []
            if asked.key in missing:
                notes.append("its grade cell is missing: the answer was read at the end")
            if not right:
                notes.append(verdict.splitlines()[-1] if verdict else "not right")
            if notes:
                grade.problems[asked.grade_id] = "; ".join(notes)
        executed = nb.copy()
        executed.cells = [c for c in nb.cells if not _is_capture(c)]
        grade.executed = executed


def _unanswered(grade: Grade, instructor: InstructorNotebook, why: str) -> Grade:
    for asked in instructor.asked:
        grade.points[asked.grade_id] = 0.0
        grade.problems[asked.grade_id] = why
    return grade


def check_seconds(name: str, value: Any) -> float:
    """A time limit in seconds: a finite number in ``(0, MAX_TIME_LIMIT]``.

    Raises:
        ValueError: Naming the limit, if it is not a number, not finite or out of range.
    """
    from priorlab.checks import check_real

    return check_real(name, value, 0.0, MAX_TIME_LIMIT, low_open=True)


def grade_notebook(
    path: Path,
    instructors: Sequence[Path],
    sandbox: Sandbox,
    time_limit: float = DEFAULT_TIME_LIMIT,
    cell_time_limit: float = DEFAULT_CELL_TIME_LIMIT,
) -> Grade:
    """Grade one submission with a :class:`Grader` of ``instructors``.

    Returns:
        The grade.

    Raises:
        ValueError: If ``path`` is not a notebook of the course.
    """
    return Grader(instructors, sandbox, time_limit, cell_time_limit).grade(path)


def grade_notebooks(
    grader: Grader,
    paths: Sequence[Path | tuple[Path, str | None]],
    workers: int = 1,
    on_grade: Callable[[Grade], None] | None = None,
) -> list[Grade | ValueError]:
    """Grade several submissions, ``workers`` kernels at a time, in the order given.

    A submission that is not a notebook of the course is its own result, the
    ``ValueError`` that says why; the others are graded. If the calling thread is
    interrupted, every kernel is killed (:meth:`Grader.stop`) and the interruption raised once
    the running submissions have ended (within seconds); the grades finished by then are in
    ``grader.finished``.

    Args:
        grader: The grader.
        paths: The submissions, each a path or ``(path, student id)``.
        workers: Submissions graded at a time (each in its own kernel).
        on_grade: Called with each grade as it is ready (for progress lines), or ``None``.

    Returns:
        One grade (or refusal) per path, in order.
    """
    finished = grader.finished
    finished.clear()

    def one(item: tuple[int, tuple[Path, str | None]]) -> Grade | ValueError:
        index, (path, student) = item
        try:
            result: Grade | ValueError = grader.grade(path, student)
        except ValueError as exc:
            result = exc
        finished[index] = result
        return result

    jobs = [(Path(p), None) if not isinstance(p, tuple) else (Path(p[0]), p[1]) for p in paths]
    return map_in_threads(
        one,
        list(enumerate(jobs)),
        workers,
        on_result=None if on_grade is None else lambda _, g: on_grade(g),
        on_abort=grader.stop,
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
