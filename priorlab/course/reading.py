"""What the grader reads: the instructor's questions (once, first) and a submission (checked).

The instructor notebooks are read before any student code runs (:func:`read_course`): each
graded question's cell, the checker it calls (``ok_1 = check.q1(v_lazy)``: the checker module
bound to ``check`` by the notebook's import, the function ``q1``, the answer variables
``v_lazy``) and that checker's rules (:class:`~priorlab.exercises.questions.Question`). The
checker modules are imported then, so nothing a submission does later can change them.

A submission is read with every door checked (:func:`read_submission`); what the grader runs is
a new notebook made from it (:func:`execution_notebook`): the submission's cells with their
outputs cleared, each grade cell's source replaced by the instructor's check call (its hidden
tests left out: they decide nothing here), and after it a *capture cell* that sends the
question's answer values out of the kernel as data
(:func:`~priorlab.exercises.sending.emit`). A question whose grade cell the student deleted is
captured at the end of the notebook.
"""

from __future__ import annotations

import ast
import copy
import importlib
import json
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from priorlab.course.editions import BEGIN_HIDDEN, END_HIDDEN, questions
from priorlab.exercises.questions import Question

__all__ = [
    "MAX_SUBMISSION_BYTES",
    "CAPTURE_KEY",
    "Asked",
    "InstructorNotebook",
    "read_course",
    "read_submission",
    "instructor_for",
    "grade_cell_id",
    "execution_notebook",
    "visible_source",
]

#: The largest notebook file the grader reads (the course's notebooks with outputs are ~2 MB).
MAX_SUBMISSION_BYTES = 50 * 1024**2
#: The metadata key that marks a capture cell (its value: the question's key).
CAPTURE_KEY = "capture"


@dataclass(frozen=True)
class Asked:
    """One graded question of an instructor notebook, as the grader reads it.

    Attributes:
        key: ``"NN:qK"`` (notebook number and grade id).
        grade_id: The grade cell's ``grade_id`` (``"qK"``).
        points: What it is worth.
        check_source: The grade cell's visible source (hidden tests left out).
        names: The variables the checker call passes, in order (``["p_fwd", "config"]``).
        question: The checker's rules (its answers are the first ``question.answers`` names).
    """

    key: str
    grade_id: str
    points: float
    check_source: str
    names: tuple[str, ...]
    question: Question

    @property
    def answer_names(self) -> tuple[str, ...]:
        """The variables that hold the answer."""
        return self.names[: self.question.answers]


@dataclass(frozen=True)
class InstructorNotebook:
    """An instructor notebook's graded questions, read once.

    Attributes:
        path: The file.
        number: Its number, ``"01"`` for ``01-mdp-basics.ipynb``.
        module: The checker module's name (bound to ``check`` in the notebook).
        asked: Its questions, in notebook order.
    """

    path: Path
    number: str
    module: str
    asked: tuple[Asked, ...]

    @property
    def name(self) -> str:
        """The file's name."""
        return self.path.name


def visible_source(source: str) -> str:
    """A grade cell's source without its hidden tests (the lines from BEGIN to END)."""
    kept, hidden = [], False
    for line in source.splitlines():
        if line.strip() == BEGIN_HIDDEN:
            hidden = True
        elif line.strip() == END_HIDDEN:
            hidden = False
        elif not hidden:
            kept.append(line)
    return "\n".join(kept).rstrip()


def _checker_module(nb: Any, path: Path) -> str:
    """The checker module the notebook binds to ``check`` (``import ... as check``).

    Raises:
        ValueError: If it binds none.
    """
    from IPython.core.inputtransformer2 import TransformerManager

    python = TransformerManager()
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        try:  # a cell with %magic lines is Python once IPython has turned them into calls
            tree = ast.parse(python.transform_cell(cell.source))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and not node.level:
                for alias in node.names:
                    if alias.asname == "check":
                        return f"{node.module}.{alias.name}"
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.asname == "check":
                        return alias.name
    raise ValueError(f"{path}: no 'import ... as check' of a checker module")


def _call(source: str, grade_id: str, path: Path) -> tuple[str, tuple[str, ...]]:
    """The checker call of a grade cell: ``ok = check.qK(name, ...)`` -> ``("qK", names)``."""
    for node in ast.walk(ast.parse(source)):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and isinstance(node.func.value, ast.Name)
            and node.func.value.id == "check"
        ):
            if not all(isinstance(a, ast.Name) for a in node.args) or node.keywords:
                break
            return node.func.attr, tuple(a.id for a in node.args)  # type: ignore[attr-defined]
    raise ValueError(
        f"{path}: grade cell {grade_id!r} does not call check.<question>(name, ...) with plain "
        "variable names"
    )


def _read_instructor(path: Path) -> InstructorNotebook:
    import nbformat

    nb = nbformat.read(str(path), as_version=4)
    number = path.name[:2]
    if not number.isdigit():
        raise ValueError(f"{path}: an instructor notebook's name starts with its number (01-...)")
    module_name = _checker_module(nb, path)
    if not module_name.startswith("priorlab.exercises."):
        raise ValueError(f"{path}: its checker module {module_name!r} is not priorlab's")
    module = importlib.import_module(module_name)
    asked = []
    for q in questions(nb):
        source = visible_source(q.source)
        function, names = _call(source, q.grade_id, path)
        checker = getattr(module, function, None)
        question = getattr(checker, "question", None)
        if not isinstance(question, Question):
            raise ValueError(f"{path}: {module_name}.{function} is not a graded checker")
        if len(names) < question.answers:
            raise ValueError(f"{path}: grade cell {q.grade_id!r} passes too few answers")
        asked.append(Asked(f"{number}:{q.grade_id}", q.grade_id, q.points, source, names, question))
    return InstructorNotebook(path, number, module_name, tuple(asked))


def read_course(instructors: Sequence[Path]) -> dict[str, InstructorNotebook]:
    """Read the instructor notebooks (and import their checkers), by file name.

    Args:
        instructors: The instructor notebooks.

    Returns:
        ``{file name: InstructorNotebook}``.

    Raises:
        ValueError: If a notebook is not of the course's form (see the messages).
    """
    return {Path(p).name: _read_instructor(Path(p)) for p in instructors}


def grade_cell_id(cell: Any) -> str | None:
    """A submitted cell's ``nbgrader.grade_id`` if it is a string, else ``None``."""
    meta = cell.get("metadata")
    meta = meta.get("nbgrader") if isinstance(meta, dict) else None
    grade_id = meta.get("grade_id") if isinstance(meta, dict) else None
    return grade_id if isinstance(grade_id, str) else None


def _with_ids(data: dict) -> dict:
    """The notebook JSON with an id on every cell (nbformat warns, at length, without)."""
    for i, cell in enumerate(data.get("cells", [])):
        if isinstance(cell, dict) and not isinstance(cell.get("id"), str):
            cell["id"] = f"cell-{i}"
    if data.get("nbformat") == 4 and data.get("nbformat_minor", 0) < 5:
        data["nbformat_minor"] = 5
    return data


def read_submission(path: Path) -> Any:
    """Read a submitted notebook, checking that it is one.

    Args:
        path: The submitted file.

    Returns:
        The notebook node.

    Raises:
        ValueError: One line naming the file and the problem (missing, a folder or a device,
            too large, not a notebook, unreadable, not nbformat 4).
    """
    import nbformat

    path = Path(path)
    if not path.exists():
        raise ValueError(f"{path}: no such file")
    if not path.is_file():
        raise ValueError(f"{path}: not a regular file")
    if path.suffix != ".ipynb":
        raise ValueError(f"{path}: not a notebook (expected a .ipynb file)")
    size = path.stat().st_size
    if size > MAX_SUBMISSION_BYTES:
        raise ValueError(
            f"{path}: {size:,} bytes, over the {MAX_SUBMISSION_BYTES:,} a notebook may have"
        )
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise ValueError(f"{path}: cannot be read as a notebook ({type(exc).__name__})") from None
    if not isinstance(data, dict) or not isinstance(data.get("cells"), list):
        raise ValueError(f"{path}: not a valid notebook (no list of cells)")
    if data.get("nbformat") != 4:
        raise ValueError(f"{path}: nbformat {data.get('nbformat')!r}; the course's are nbformat 4")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            nb = nbformat.reads(json.dumps(_with_ids(data)), as_version=4)
            nbformat.validate(nb)
    except Exception as exc:  # nbformat's validation errors have no common base class
        raise ValueError(f"{path}: not a valid notebook ({type(exc).__name__})") from None
    return nb


def instructor_for(
    submission: Any, path: Path, course: dict[str, InstructorNotebook]
) -> InstructorNotebook:
    """The instructor notebook of a submission: by ``metadata.priorlab.notebook``, else name.

    Args:
        submission: The submitted notebook node.
        path: Its file (its name is the fallback, for a notebook made without the editions).
        course: :func:`read_course`'s notebooks.

    Returns:
        The instructor notebook.

    Raises:
        ValueError: If none matches.
    """
    meta = submission.metadata.get("priorlab")
    recorded = meta.get("notebook") if isinstance(meta, dict) else None
    for name in (recorded, Path(path).name):
        if isinstance(name, str) and name in course:
            return course[name]
    raise ValueError(
        f"{path}: not a notebook of this course (expected one of {', '.join(sorted(course))})"
    )


def _capture_cell(asked: Asked, probes: list[dict[str, Any] | None]) -> Any:
    import nbformat

    names = list(asked.answer_names)
    by_name = {n: p for n, p in zip(names, probes, strict=True) if p is not None}
    source = (
        '__import__("priorlab.exercises.sending", fromlist=["emit"]).emit('
        f"{asked.key!r}, {names!r}, globals(), {by_name!r})"
    )
    cell = nbformat.v4.new_code_cell(source)
    cell.metadata["priorlab"] = {CAPTURE_KEY: asked.key}
    return cell


def execution_notebook(
    submission: Any,
    instructor: InstructorNotebook,
    probes: dict[str, list[dict[str, Any] | None]],
) -> tuple[Any, list[str]]:
    """The notebook the grader runs for ``submission`` (see the module docstring).

    Args:
        submission: The submitted notebook (not changed).
        instructor: Its instructor notebook.
        probes: ``question key -> probes`` the grader drew (:meth:`Question.probe_data`).

    Returns:
        ``(notebook, missing)``: the notebook to run, and the keys of the questions whose grade
        cell is missing (captured at the end instead).
    """
    nb = copy.deepcopy(submission)
    by_id = {a.grade_id: a for a in instructor.asked}
    cells, placed = [], set()
    for cell in nb.cells:
        meta = cell.get("metadata", {})
        priorlab_meta = meta.get("priorlab") if isinstance(meta, dict) else None
        if isinstance(priorlab_meta, dict) and priorlab_meta.get("install"):
            continue  # the install cell of a Colab hand-out: the grader has priorlab
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
        grade_id = grade_cell_id(cell)
        cells.append(cell)
        if grade_id in by_id and grade_id not in placed:
            asked = by_id[grade_id]
            cell.cell_type = "code"
            cell.source = asked.check_source
            cell.setdefault("outputs", [])
            cell.setdefault("execution_count", None)
            cells.append(_capture_cell(asked, probes[asked.key]))
            placed.add(grade_id)
    missing = [a.key for a in instructor.asked if a.grade_id not in placed]
    for asked in instructor.asked:
        if asked.grade_id not in placed:
            cells.append(_capture_cell(asked, probes[asked.key]))
    nb.cells = cells
    return nb, missing
