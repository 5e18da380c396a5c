"""The notebooks: re-execute them in place, run them with other settings, read their prose.

:func:`execute_notebooks` keeps the stored outputs the current code's. :func:`run_with` runs an
edition with its settings cell changed, as a student would; :func:`prose_problems` and
:func:`markdown_numbers` read what the run's words state (:mod:`priorlab.prose`): the claims
of its computed prose, checked against their numbers, and the numbers left in fixed text.
"""

from __future__ import annotations

import re
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from priorlab.course.editions import notebook_paths

__all__ = [
    "SETTINGS_TAG",
    "execute_notebooks",
    "markdown_numbers",
    "notebook_paths",
    "numbers_in",
    "prose_problems",
    "run_with",
    "shown_prose",
]


def _execute(nb: Any, path: Path, timeout: int) -> None:
    """Run ``nb`` top to bottom in a fresh kernel, with ``path``'s folder as working directory."""
    from nbclient import NotebookClient

    NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    ).execute()


def execute_notebooks(paths: list[Path] | None = None, timeout: int = 600) -> None:
    """Execute each notebook top to bottom with its own folder as working directory and save it.

    Args:
        paths: Notebooks to run (default: :func:`notebook_paths`).
        timeout: Per-cell timeout in seconds.

    Raises:
        ValueError: If a path is not a notebook file.
    """
    import nbformat

    from priorlab.io import write_text

    for path in paths or notebook_paths():
        path = Path(path)
        if path.suffix != ".ipynb" or not path.is_file():
            raise ValueError(f"{path} is not a notebook file")
        nb = nbformat.read(path, as_version=4)
        start = time.perf_counter()
        _execute(nb, path, timeout)
        write_text(path, nbformat.writes(nb) + "\n")
        print(f"{path}: executed in {time.perf_counter() - start:.1f} s", file=sys.stderr)


#: The tag of a notebook's one settings cell (its ``config``, its ``seed``): what a student
#: changes first, and what :func:`run_with` changes.
SETTINGS_TAG = "settings"

#: The line a :func:`run_with` probe cell prints its values after.
_PROBE_MARK = "__priorlab_probes__"


def run_with(
    path: Path,
    changes: Sequence[tuple[str, str]] = (),
    probes: dict[str, str] | None = None,
    edition: str = "solutions",
    timeout: int = 600,
) -> tuple[Any, dict[str, Any]]:
    """Execute an edition of a notebook with its settings changed, as a student would.

    Each change ``(old, new)`` replaces the text ``old``, which must occur exactly once in the
    cell tagged :data:`SETTINGS_TAG`, by ``new``. After the last cell, each probe's expression
    is evaluated in the notebook's namespace and its value read back through JSON.

    Args:
        path: The instructor notebook.
        changes: The replacements in its settings cell.
        probes: ``{name: Python expression}`` to read back, or ``None``.
        edition: ``"solutions"`` (the answers in, no hidden tests), ``"student"`` or
            ``"instructor"`` (the file as it is).
        timeout: Per-cell timeout in seconds.

    Returns:
        The executed notebook node, and ``{name: value}`` of the probes.

    Raises:
        ValueError: If the notebook has not exactly one settings cell, a change's ``old`` does
            not occur exactly once in it, or ``edition`` is unknown.
    """
    import json

    import nbformat

    from priorlab.course import solutions_edition, student_edition

    path = Path(path)
    makers = {"solutions": solutions_edition, "student": student_edition}
    if edition not in (*makers, "instructor"):
        raise ValueError(f"edition must be solutions, student or instructor, got {edition!r}")
    nb = makers[edition](path) if edition in makers else nbformat.read(path, as_version=4)
    settings = [c for c in nb.cells if SETTINGS_TAG in c.get("metadata", {}).get("tags", [])]
    if len(settings) != 1:
        raise ValueError(f"{path.name}: {len(settings)} cells tagged {SETTINGS_TAG!r}, not 1")
    for old, new in changes:
        count = settings[0].source.count(old)
        if count != 1:
            raise ValueError(f"{path.name}: {old!r} occurs {count} times in the settings cell")
        settings[0].source = settings[0].source.replace(old, new)
    if probes:
        code = "\n".join(
            [
                "import json as _json",
                f"print({_PROBE_MARK!r})",
                f"print(_json.dumps({{{', '.join(f'{k!r}: {v}' for k, v in probes.items())}}},"
                " default=float))",
            ]
        )
        nb.cells.append(nbformat.v4.new_code_cell(code))
    _execute(nb, path, timeout)
    values: dict[str, Any] = {}
    if probes:
        text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.get("name") == "stdout")
        values = json.loads(text.split(_PROBE_MARK, 1)[1])
        nb.cells.pop()
    return nb, values


def shown_prose(nb: Any) -> list[tuple[int, str, list[Any]]]:
    """The computed prose a run displayed: ``(cell index, Markdown, claims)`` per paragraph.

    Args:
        nb: An executed notebook node.

    Returns:
        Each output that carries claims (:meth:`priorlab.prose.Prose.show`), in order.
    """
    from priorlab.prose import METADATA_KEY, claims_from_metadata

    out = []
    for index, cell in enumerate(nb.cells):
        for output in cell.get("outputs", []):
            meta = output.get("metadata", {})
            if METADATA_KEY in meta:
                out.append((index, output["data"]["text/markdown"], claims_from_metadata(meta)))
    return out


#: A number as prose writes it: ``1,433``, ``0.505``, ``-13``, ``43x``, ``95%``.
_NUMBER = re.compile(r"(?<![\w.$])[-−]?(?:\d{1,3}(?:,\d{3})+|\d+)(?:\.\d+)?")
#: What is not a run's number: math, code, links' targets, section and figure references,
#: grid sizes, notebook numbers, list and heading numbers.
_NOT_A_RESULT = re.compile(
    r"\$\$.*?\$\$|\$[^$]*\$|`[^`]*`|\]\([^)]*\)|<[^>]*>"
    r"|\b(?:Sec|Secs|Fig|Figs|Eq|Eqs|Table|Tables|Algorithm|Question|Questions|notebook|notebooks"
    r"|Notebook|Notebooks|Sections?|Figures?|Equations?|question|step|Step|conclusion)s?\.?\s*"
    r"\(?\d+(?:\.\d+)*\)?(?:\s*(?:[-–,]|and|to)\s*\(?\d+(?:\.\d+)*\)?)*"
    r"|\(\d+ points?\)|\b\d+\s*[×x]\s*\d+\b|^\s*#+\s*\d+|^\s*\d+\.\s|\b\d{2}-[a-z]",
    flags=re.S | re.M,
)


def numbers_in(text: str) -> list[str]:
    """The numbers a piece of Markdown states, outside math, code and references.

    Args:
        text: Markdown.

    Returns:
        The number tokens, in order (``"1,433"``, ``"0.505"``).
    """
    return _NUMBER.findall(_NOT_A_RESULT.sub(" ", text))


def prose_problems(nb: Any, tolerance: float = 0.0) -> list[str]:
    """What is wrong with a run's computed prose: claims that do not hold, numbers typed in.

    A comparison whose printed word is not the one its two values call for is a problem; so
    is a number in the paragraph that no claim of it printed (a number typed into the
    template, which would not follow the run).

    Args:
        nb: An executed notebook node.
        tolerance: Passed to :meth:`priorlab.prose.Claim.holds`.

    Returns:
        One line per problem (``[]``: none).
    """
    problems = []
    for index, text, claims in shown_prose(nb):
        printed = {c.words for c in claims}
        stated = {n for words in printed for n in numbers_in(words)}
        for claim in claims:
            if not claim.holds(tolerance):
                problems.append(
                    f"cell {index}: {claim.what or claim.words!r} says {claim.words!r} but "
                    f"{claim.left} {claim.relation} {claim.right} is false"
                )
        for token in numbers_in(text):
            if token not in stated:
                problems.append(f"cell {index}: the number {token} is typed into the template")
    return problems


def markdown_numbers(nb: Any) -> list[tuple[int, str]]:
    """The numbers the notebook's fixed Markdown cells state: ``(cell index, number)``.

    Args:
        nb: A notebook node.

    Returns:
        Each number of :func:`numbers_in` in a Markdown cell, in order.
    """
    return [
        (index, token)
        for index, cell in enumerate(nb.cells)
        if cell.cell_type == "markdown"
        for token in numbers_in(cell.source)
    ]
