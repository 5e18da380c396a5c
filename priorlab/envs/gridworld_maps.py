"""The grid world's maps (Sec. 4.2.2, Figs. 11 and 13): the text format, its checks, the files.

A map is text, one character a cell: ``#`` obstacle or wall, ``.`` free, ``S`` the start, ``G``
the goal (both free cells). Rows are read top to bottom, so ``x`` is the column (growing East)
and ``y`` the row (growing South); North is up. Everything outside the map counts as wall, so
a map may draw its outer wall or leave it out.

The paper's maps are in ``data/maps/`` (:func:`map_path`); the homing world of a map (Fig. 13)
is the map with its interior obstacles cleared (:func:`homing_map_text`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from priorlab.paper import data_dir

__all__ = ["parse_map", "homing_map_text", "map_path"]

_MAP_CHARS = "#.SG"


def parse_map(text: str) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """Parse a map text into an obstacle grid and the start and goal cells.

    Leading and trailing blank lines and trailing spaces are ignored.

    Args:
        text: The map, one row per line, characters ``#``, ``.``, ``S``, ``G``.

    Returns:
        ``(blocked, start, goal)``: a boolean array of shape ``(height, width)`` (True where
        there is an obstacle), and the ``(x, y)`` cells of ``S`` and ``G``.

    Raises:
        ValueError: Naming the row and column of an unknown character, the first row whose
            length differs, or a missing or repeated ``S`` or ``G``.
    """
    if not isinstance(text, str):
        raise ValueError(f"a map must be text; got {type(text).__name__}")
    lines = _map_lines(text)
    if not lines:
        raise ValueError("the map is empty; expected rows of '#', '.', 'S' and 'G'")
    width = len(lines[0])
    found: dict[str, list[tuple[int, int]]] = {"S": [], "G": []}
    for y, line in enumerate(lines):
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
    """The map's rows: trailing spaces and leading/trailing blank lines removed."""
    lines = [line.rstrip() for line in text.splitlines()]
    while lines and not lines[0]:
        lines.pop(0)
    while lines and not lines[-1]:
        lines.pop()
    return lines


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
