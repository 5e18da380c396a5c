"""The grid world's maps (Sec. 4.2.2, Figs. 11 and 13): the text format, its checks, the files.

A map is text, one character a cell: ``#`` obstacle or wall, ``.`` free, ``S`` the start, ``G``
the goal (both free cells). Rows are read top to bottom, so ``x`` is the column (growing East)
and ``y`` the row (growing South); North is up. Everything outside the map counts as wall, so
a map may draw its outer wall or leave it out.

A UTF-8 byte-order mark at the very start of the text is ignored (some editors write one); a
tab, or a byte-order mark anywhere else, is refused with its row and column, since a map has
exactly one character per cell. Rows end at a newline (LF, CRLF or CR) only: a form feed, a
vertical tab, NEL, U+2028 or another character Python counts as a line break is refused
inside a row, with its row and column, never taken for the end of one.

The paper's maps are in ``data/maps/`` (:func:`map_path`); the homing world of a map (Fig. 13)
is the map with its interior obstacles cleared (:func:`homing_map_text`). A map file is read by
:func:`read_map_file`.

Two caps keep a wrong or huge input from running for minutes with no word: building the tabular
model of a world (8 states and 3 actions per cell, plus the shortest-path search) costs about
50 microseconds and a few kilobytes per cell, so 1,000 x 1,000 cells take ~40 s and 1.5 GB.

* :data:`MAX_MAP_CELLS` (25,000 cells, e.g. 158 x 158; the paper's maps are 10 x 10 and
  25 x 25): a world at the cap builds in about 1.0-1.5 s (``GridWorld(map_text=...)`` and
  ``GridWorld.from_file``). It applies to every map text, from a file or not. It bounds the
  build only: learning goal homing on a world that large usually needs more than the default
  ``GridConfig.gh_max_steps`` (open rooms converged reliably up to about 110 x 110, with S
  and G in opposite corners), and the experiment says so when it happens.
* :data:`MAX_MAP_BYTES` (256 KiB): a map file's size, checked before the file is read; a map
  at the cell cap is about 25 kB, and the rest is room for CRLF line ends, trailing spaces and
  blank lines.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from priorlab.checks import check_path
from priorlab.io import input_problem
from priorlab.paper import data_dir

__all__ = [
    "MAX_MAP_BYTES",
    "MAX_MAP_CELLS",
    "parse_map",
    "homing_map_text",
    "map_path",
    "read_map_file",
    "check_map_path",
]

#: The most cells (width x height, the widest row counted) a map may have.
MAX_MAP_CELLS = 25_000
#: The largest map file, in bytes, that :func:`read_map_file` reads.
MAX_MAP_BYTES = 256 * 1024

_MAP_CHARS = "#.SG"
_BOM = "\ufeff"
#: Characters refused inside a row, each with its name: a tab and the characters other than
#: LF and CR that :meth:`str.splitlines` would take for a line end.
_SPACING = {
    "\t": "a tab",
    "\x0b": "a vertical tab (U+000B)",
    "\x0c": "a form feed (U+000C)",
    "\x1c": "a file separator (U+001C)",
    "\x1d": "a group separator (U+001D)",
    "\x1e": "a record separator (U+001E)",
    "\x85": "a next-line character NEL (U+0085)",
    "\u2028": "a line separator (U+2028)",
    "\u2029": "a paragraph separator (U+2029)",
}


def parse_map(text: str) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """Parse a map text into an obstacle grid and the start and goal cells.

    Leading and trailing blank lines and trailing spaces are ignored, and so is a byte-order
    mark at the very start.

    Args:
        text: The map, one row per line, characters ``#``, ``.``, ``S``, ``G``.

    Returns:
        ``(blocked, start, goal)``: a boolean array of shape ``(height, width)`` (True where
        there is an obstacle), and the ``(x, y)`` cells of ``S`` and ``G``.

    Raises:
        ValueError: For a map of more than :data:`MAX_MAP_CELLS` cells; naming the row and
            column of a tab, a form feed, a vertical tab, NEL, U+2028 (or another line-break
            character other than LF and CR), a byte-order mark or an unknown character, the
            first row whose length differs, or a missing or repeated ``S`` or ``G``.
    """
    if not isinstance(text, str):
        raise ValueError(f"a map must be text; got {type(text).__name__}")
    lines = _map_lines(text)
    if not lines:
        raise ValueError("the map is empty; expected rows of '#', '.', 'S' and 'G'")
    _check_size(lines)
    width = len(lines[0])
    found: dict[str, list[tuple[int, int]]] = {"S": [], "G": []}
    for y, line in enumerate(lines):
        _check_no_tab_or_bom(line, y)
        if len(line) != width:
            raise ValueError(
                f"map row {y} has {len(line)} characters, expected {width} like row 0 "
                "(rows must all have the same length)"
            )
        for x, ch in enumerate(line):
            if ch not in _MAP_CHARS:
                raise ValueError(
                    f"unknown character {ch!r} at row {y}, column {x}; expected one of "
                    "'#' (obstacle), '.' (free), 'S' (start), 'G' (goal)"
                )
            if ch in found:
                found[ch].append((x, y))
    for ch, name in (("S", "start"), ("G", "goal")):
        cells = found[ch]
        if len(cells) != 1:
            where = ", ".join(f"row {y} column {x}" for x, y in cells) or "none"
            raise ValueError(
                f"the map needs exactly one {ch} ({name}); found {len(cells)}: {where}"
            )
    blocked = np.array([[ch == "#" for ch in line] for line in lines], dtype=bool)
    start, goal = found["S"][0], found["G"][0]
    return blocked, start, goal


def _map_lines(text: str) -> list[str]:
    """The map's rows: a leading BOM, trailing spaces, leading/trailing blank lines removed.

    Rows are split at LF, CRLF and CR only (not :meth:`str.splitlines`, which also splits at a
    form feed or U+2028), so such a character stays in its row and is named there.
    """
    text = text.removeprefix(_BOM).replace("\r\n", "\n").replace("\r", "\n")
    lines = [line.rstrip() for line in text.split("\n")]
    first = next((i for i, line in enumerate(lines) if line), len(lines))
    last = next((i for i in range(len(lines) - 1, -1, -1) if lines[i]), -1)
    return lines[first : last + 1]


def _check_size(lines: list[str]) -> None:
    """Refuse a map of more than :data:`MAX_MAP_CELLS` cells, before anything is built."""
    height, width = len(lines), max(len(line) for line in lines)
    if width * height > MAX_MAP_CELLS:
        raise ValueError(
            f"the map is {width} x {height} = {width * height:,} cells; the limit is "
            f"MAX_MAP_CELLS = {MAX_MAP_CELLS:,} cells (e.g. 158 x 158), since a larger world "
            "takes more than a few seconds and much memory to build (the paper's maps are "
            "10 x 10 and 25 x 25)"
        )


def _check_no_tab_or_bom(line: str, y: int) -> None:
    """Refuse a tab, a line-break character or a byte-order mark in row ``y``, naming its column."""
    for x, ch in enumerate(line):
        if ch in _SPACING:
            what = _SPACING[ch]
            if ch == "\t":
                advice = "write every cell out instead of a tab"
            else:
                advice = "end a row with a newline only"
            raise ValueError(
                f"row {y}, column {x}: {what}; maps use one character per cell "
                f"('#', '.', 'S' or 'G'), so {advice}"
            )
    bom = line.find(_BOM)
    if bom >= 0:
        raise ValueError(
            f"row {y}, column {bom}: a byte-order mark (U+FEFF); it is allowed only as the "
            "very first character of a map"
        )


def read_map_file(path: str | Path) -> str:
    """The text of a map file, read only after checking what the path is and its size.

    A folder, a FIFO, a device, a dangling symbolic link or a link loop is named as such
    (:func:`priorlab.io.input_problem`) and never opened; a file of more than
    :data:`MAX_MAP_BYTES` bytes is refused before it is read. Line ends (CRLF, CR) become
    newlines, as in :meth:`pathlib.Path.read_text`; the text is not parsed (see :func:`parse_map`).

    Args:
        path: The map file.

    Returns:
        The file's text.

    Raises:
        ValueError: If ``path`` is not a path (``None``, a number, bytes) or is empty; naming
            the file, if it does not exist, is not a readable regular file, is larger than
            :data:`MAX_MAP_BYTES`, or is not UTF-8 text.
    """
    path = check_map_path(path)
    problem = input_problem(path)
    if problem == "no such file":
        raise ValueError(f"map file {path} does not exist")
    if problem:
        raise ValueError(f"map file {path}: {problem}")
    size = os.stat(path).st_size
    if size > MAX_MAP_BYTES:
        raise ValueError(_too_big(path, size))
    try:
        with open(path, "rb") as stream:
            data = stream.read(MAX_MAP_BYTES + 1)
    except OSError as exc:
        raise ValueError(f"map file {path}: {exc.strerror or exc}") from exc
    if len(data) > MAX_MAP_BYTES:  # it grew after the check
        raise ValueError(_too_big(path, len(data)))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"map file {path} is not UTF-8 text (byte {exc.start} is {data[exc.start]:#04x})"
        ) from exc
    return text.replace("\r\n", "\n").replace("\r", "\n")


def check_map_path(path: object) -> Path:
    """``path`` as a :class:`~pathlib.Path` (:func:`priorlab.checks.check_path`, for a map file)."""
    return check_path(path, "a map file")


def _too_big(path: Path, size: int) -> str:
    """The message for a map file over :data:`MAX_MAP_BYTES`."""
    return (
        f"map file {path} is {size:,} bytes; the limit is MAX_MAP_BYTES = {MAX_MAP_BYTES:,} "
        f"bytes, since a map may have at most MAX_MAP_CELLS = {MAX_MAP_CELLS:,} cells (one "
        "byte each); is this a map file?"
    )


def homing_map_text(text: str) -> str:
    """The homing world of a map (Fig. 13): same size, S and G; interior obstacles cleared.

    The outer ring of cells is kept as it is (a drawn outer wall stays a wall); every obstacle
    inside it becomes free.

    Args:
        text: A valid map text.

    Returns:
        The homing world's map text.

    Raises:
        ValueError: If ``text`` is not a valid map (see :func:`parse_map`).
    """
    blocked, _, _ = parse_map(text)
    height, width = blocked.shape
    out = []
    for y, row in enumerate(_map_lines(text)):
        chars = list(row)
        for x, ch in enumerate(chars):
            inner = 0 < x < width - 1 and 0 < y < height - 1
            if ch == "#" and inner:
                chars[x] = "."
        out.append("".join(chars))
    return "\n".join(out) + "\n"


def map_path(name: str) -> Path:
    """Path of the map ``name`` (without ``.txt``) in ``data/maps/``.

    Args:
        name: The map's name, e.g. ``"gridworld-10x10"`` or ``"homing-25x25"``.

    Returns:
        The path of its file.

    Raises:
        ValueError: If there is no such map (a name is one of the shipped maps' names, never a
            path: ``"../../x"`` cannot reach a file outside ``data/maps/``).
    """
    known = sorted(p.stem for p in (data_dir() / "maps").glob("*.txt"))
    if not isinstance(name, str) or name not in known:
        raise ValueError(
            f"unknown map {name!r}; expected one of {known} (for a map file of your own, pass "
            "its text as map_text)"
        )
    return data_dir() / "maps" / f"{name}.txt"
