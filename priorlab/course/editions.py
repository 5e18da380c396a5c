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


def notebook_paths() -> list[Path]:
    """The course notebooks ``notebooks/NN-*.ipynb`` of a clone, in order (``[]`` in a wheel).

    Returns:
        Their paths (the instructor edition; solutions folders excluded).
    """
    root = Path(__file__).resolve().parent.parent.parent / "notebooks"
    return sorted(root.glob("[0-9][0-9]-*.ipynb"))


SOLUTION_ONLY = "solution-only"
"""The cell tag of text that answers a question (a conclusion that answers a prediction, a
heading that names an answer): kept in the instructor and solutions editions, left out of the
student edition (:func:`drop_solution_only`)."""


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


def drop_solution_only(notebook: Any) -> Any:
    """Remove the cells tagged :data:`SOLUTION_ONLY` from ``notebook``, in place.

    Args:
        notebook: A notebook node.

    Returns:
        The same node.
    """
    notebook.cells = [
        cell
        for cell in notebook.cells
        if SOLUTION_ONLY not in cell.get("metadata", {}).get("tags", [])
    ]
    return notebook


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
    return drop_solution_only(_edition(notebook, "student", steps))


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


def check_requirement(install: str) -> str:
    """``install`` if it is one pip requirement (``priorlab``, ``priorlab @ git+https://...``).

    Args:
        install: What ``--install`` was given.

    Returns:
        It, stripped.

    Raises:
        ValueError: If it is not exactly one requirement (several, options, shell syntax).
    """
    from packaging.requirements import InvalidRequirement, Requirement

    text = str(install).strip()
    if not text or any(c in text for c in "\n\r\0"):
        raise ValueError(f"--install {install!r}: give one pip requirement")
    try:
        Requirement(text)
    except InvalidRequirement as exc:
        raise ValueError(f"--install {install!r}: not one pip requirement ({exc})") from None
    return text


def install_cell(install: str, warm_up: Sequence[str] = ()) -> Any:
    """The first cell of a hand-out for sessions without a shared install (Colab).

    It runs pip in the kernel's own Python with the requirement as one argument: no shell and
    no IPython ``%`` line (which would expand ``$`` and ``{}``) ever reads it. With
    ``warm_up``, it then runs ``priorlab warm-up`` for those experiments, so that the
    notebook's own cells do not wait for numba's compilation (:mod:`priorlab.warmup`).

    Args:
        install: One requirement (:func:`check_requirement`).
        warm_up: Names of :data:`priorlab.warmup.WARM_UPS` to compile after installing.

    Returns:
        The cell, marked so that the grader leaves it out.
    """
    import nbformat

    requirement = check_requirement(install)
    source = (
        "# Installs priorlab into this session (Colab): run once.\n"
        "import subprocess, sys\n"
        f'subprocess.check_call([sys.executable, "-m", "pip", "install", "-q", {requirement!r}])'
    )
    if warm_up:
        names = ", ".join(repr(str(n)) for n in warm_up)
        source += (
            "\n# Compiles this notebook's kernels now, so that its cells do not wait for them.\n"
            f'subprocess.check_call([sys.executable, "-m", "priorlab", "warm-up", {names}])'
        )
    cell = nbformat.v4.new_code_cell(source)
    cell.metadata["priorlab"] = {"install": True}  # the grader leaves it out
    return cell


#: The line a student's edition binds its checker with (their own numbers).
SEED_LINE = "check = check.variant({seed})  # your own numbers: keep this line"


def with_seed(nb: Any, seed: int) -> Any:
    """``nb`` with its checker bound to ``seed``: :data:`SEED_LINE` after the checker import.

    Args:
        nb: An edition of a notebook (changed in place).
        seed: The student's notebook seed.

    Returns:
        ``nb``.

    Raises:
        ValueError: If no cell imports the checker ``as check``.
    """
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        lines = cell.source.splitlines()
        for i, line in enumerate(lines):
            imports = line.startswith(("from priorlab.exercises import", "import priorlab."))
            if imports and line.rstrip().endswith(" as check"):
                lines.insert(i + 1, SEED_LINE.format(seed=seed))
                cell.source = "\n".join(lines)
                return nb
    raise ValueError("no cell imports the checker as 'check'")


def write_edition(
    edition: str,
    out_dir: Path,
    notebooks: Sequence[Path],
    install: str | None = None,
    force: bool = False,
    roster: Any = None,
    secret: bytes | None = None,
) -> list[Path]:
    """Write the ``edition`` (``"student"`` or ``"solutions"``) of ``notebooks`` into ``out_dir``.

    Each notebook keeps its file name and records it in ``metadata.priorlab.notebook``, so that
    the grader finds its instructor version even after a student renames the file. Every
    target is checked before anything is written: a notebook already there (a student's work,
    perhaps) is overwritten only with ``force``.

    Args:
        edition: One of :data:`EDITIONS`.
        out_dir: The folder to write (created if missing); it must not hold the notebooks
            themselves.
        notebooks: The instructor notebooks.
        install: A pip requirement (e.g. ``"priorlab @ git+https://..."``) for a first cell
            that installs it, for sessions without a shared install (Colab); ``None`` for none.
        force: Overwrite notebooks already in ``out_dir``.
        roster: A :class:`~priorlab.course.variants.Roster`: one edition per student, in
            ``out_dir/<id>/``, each bound to the student's own numbers (:func:`with_seed`).
            Its solutions editions have no outputs (the stored ones are the published
            numbers'). ``None``: one edition for everyone.
        secret: The instructor's secret (with ``roster``).

    Returns:
        The files written.

    Raises:
        ValueError: For an unknown edition, an ``out_dir`` that holds the instructor notebooks
            or is not a writable folder, a notebook already there (without ``force``), or an
            ``install`` that is not one requirement.
    """
    import nbformat

    from priorlab.io import check_output_file, check_output_folder

    if edition not in EDITIONS:
        raise ValueError(f"unknown edition {edition!r}; expected one of {', '.join(EDITIONS)}")
    out_dir = check_output_folder(Path(out_dir), edition)
    sources = {Path(p).resolve().parent for p in notebooks}
    if out_dir.exists() and out_dir.resolve() in sources:
        raise ValueError(f"{out_dir} holds the instructor notebooks; choose another folder")
    if install is not None:
        check_requirement(install)
    if (roster is None) != (secret is None):
        raise ValueError("a roster and a secret go together")
    students = list(roster.ids) if roster is not None else [None]
    jobs = [
        (sid, Path(p), (out_dir / sid if sid else out_dir) / Path(p).name)
        for sid in students
        for p in notebooks
    ]
    targets = [target for _, _, target in jobs]
    for target in targets:
        if target.exists() and not force:
            raise ValueError(
                f"{target} exists (a student's work may be in it); pass --force to overwrite"
            )
    for target in targets:
        ensure_dir(target.parent)
        check_output_file(target, edition)
    make = student_edition if edition == "student" else solutions_edition
    editions = {Path(p): make(Path(p)) for p in notebooks}
    written = []
    for sid, path, target in jobs:
        nb = copy.deepcopy(editions[path])
        nb.metadata.setdefault("priorlab", {})["notebook"] = path.name
        if sid is not None:
            from priorlab.course.variants import notebook_seed

            with_seed(nb, notebook_seed(secret, sid, path.name[:2]))  # type: ignore[arg-type]
            for cell in nb.cells:
                if cell.cell_type == "code":
                    cell.outputs, cell.execution_count = [], None
        if install is not None:
            from priorlab.warmup import NOTEBOOK_WARM_UPS

            warm = NOTEBOOK_WARM_UPS.get(path.name[:2], ())
            nb.cells.insert(0, install_cell(install, warm))
        written.append(write_text(target, nbformat.writes(nb) + "\n"))
    return written
