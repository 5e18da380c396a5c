"""The notebooks' nbgrader cells, and the student and solution editions made from them.

A graded question is a solution cell (``grade_id = "qK-answer"``: a stub line, then the reference
solution between :data:`BEGIN_SOLUTION` and :data:`END_SOLUTION`) and a grade cell (``grade_id =
"qK"``, ``points``: the checker's call, then the hidden tests between :data:`BEGIN_HIDDEN` and
:data:`END_HIDDEN`); see :mod:`priorlab.course`. :func:`write_edition` writes an edition of the
instructor notebooks with nbgrader's own preprocessors.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from priorlab.io import ensure_dir, write_text

BEGIN_SOLUTION = "### BEGIN SOLUTION"
END_SOLUTION = "### END SOLUTION"
BEGIN_HIDDEN = "### BEGIN HIDDEN TESTS"
END_HIDDEN = "### END HIDDEN TESTS"

STUB = "# YOUR CODE HERE"
"""What replaces a solution region in the student edition (nbgrader's stub raises
``NotImplementedError``; ours does not, so that Run All never stops at an exercise)."""

EDITIONS = ("student", "solutions")
"""The editions :func:`write_edition` makes."""


def _source(cell: Any) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else source


def nbgrader_meta(cell: Any) -> dict:
    """The ``nbgrader`` metadata of a cell.

    Args:
        cell: A notebook cell.

    Returns:
        Its ``metadata.nbgrader`` dict; ``{}`` for an ordinary cell.
    """
    meta = cell.get("metadata", {}).get("nbgrader", {})
    return meta if isinstance(meta, dict) else {}


def _read(notebook: Any) -> Any:
    """The notebook node of ``notebook``, a path (read) or a node (as it is)."""
    import nbformat

    if isinstance(notebook, str | Path):
        return nbformat.read(str(notebook), as_version=4)
    return notebook


def find_cell(notebook: Any, grade_id: str) -> Any:
    """The cell of ``notebook`` whose ``grade_id`` is ``grade_id``.

    Args:
        notebook: A notebook (a path or a notebook node).
        grade_id: The cell's ``grade_id`` (``"qK"``, ``"qK-answer"``).

    Returns:
        The cell (a node of ``notebook``, when a node is given).

    Raises:
        KeyError: If the notebook has no such cell.
    """
    for cell in _read(notebook).cells:
        if nbgrader_meta(cell).get("grade_id") == grade_id:
            return cell
    raise KeyError(f"no cell with grade_id {grade_id!r}")


def strip_markers(source: str) -> str:
    """``source`` with the marker lines removed (the solution and hidden tests are kept).

    Args:
        source: A cell's source.

    Returns:
        The source without the lines that are a marker (:data:`BEGIN_SOLUTION`, ...).
    """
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

    Args:
        notebook: The instructor notebook (a path or a notebook node).

    Returns:
        One :class:`Question` per grade cell.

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
    :func:`~priorlab.course.grading.grade_notebook` finds its instructor version even after a
    student renames the file.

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
