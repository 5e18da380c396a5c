"""Random grid-world maps with the paper's counts: a family of worlds instead of one.

The paper gives the free-cell counts of its two worlds (51 at 10 x 10, 406 at 25 x 25) but
not the maps. :func:`random_map` draws maps with exactly those counts, so that a result can be
checked across many maps rather than on the one we drew by hand (``data/maps/``):

* an outer wall of ``#`` around an interior of ``(width - 2) x (height - 2)`` cells;
* obstacles are axis-aligned rectangular blocks, each side drawn uniformly from
  ``block_sides`` (blocks may overlap and merge), placed until exactly ``free_cells`` interior
  cells are free; a block that would overshoot the count is drawn smaller;
* ``S`` and ``G`` by ``placement``: ``"corners"`` (the default, the paper's layout: S in the
  bottom-left interior corner, G in the top-right) or ``"random"`` (two distinct free cells);
* every free cell is reachable from every other (4-neighbour connectivity, which is the
  oriented world's: the agent can turn on the spot), so G is reachable and no free cell is
  sealed off. A draw that fails this is thrown away and drawn again, up to ``max_tries``.

The same generator state gives the same map; randomness comes only from the passed ``rng``.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from priorlab.checks import check_integer, is_integer
from priorlab.envs.gridworld_maps import MAX_MAP_CELLS
from priorlab.sampling import check_rng

__all__ = ["PLACEMENTS", "random_map"]

#: The rules for placing S and G (see :func:`random_map`).
PLACEMENTS = ("corners", "random")


def _connected(blocked: np.ndarray) -> bool:
    """Whether the free cells of ``blocked`` form one 4-connected region."""
    free = np.argwhere(~blocked)
    if len(free) == 0:
        return False
    seen = np.zeros_like(blocked)
    y0, x0 = free[0]
    seen[y0, x0] = True
    todo = deque([(y0, x0)])
    count = 1
    height, width = blocked.shape
    while todo:
        y, x = todo.popleft()
        for dy, dx in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            ny, nx = y + dy, x + dx
            if 0 <= ny < height and 0 <= nx < width and not blocked[ny, nx] and not seen[ny, nx]:
                seen[ny, nx] = True
                count += 1
                todo.append((ny, nx))
    return count == len(free)


def _draw_blocks(
    rng: np.random.Generator,
    inner: tuple[int, int],
    n_obstacles: int,
    sides: tuple[int, int],
    keep: list[tuple[int, int]],
) -> np.ndarray | None:
    """Blocks on an interior of ``inner = (height, width)`` until ``n_obstacles`` are blocked.

    Cells in ``keep`` (row, column) stay free. Returns ``None`` when no block can add a cell
    for many draws in a row (the interior is too full to reach the count).
    """
    height, width = inner
    blocked = np.zeros(inner, dtype=bool)
    kept = np.zeros(inner, dtype=bool)
    for y, x in keep:
        kept[y, x] = True
    left = n_obstacles
    misses = 0
    while left > 0:
        hi_w = min(sides[1], width, left)
        bw = int(rng.integers(min(sides[0], hi_w), hi_w + 1))
        hi_h = min(sides[1], height, left // bw)
        bh = int(rng.integers(min(sides[0], hi_h), hi_h + 1))
        x0 = int(rng.integers(0, width - bw + 1))
        y0 = int(rng.integers(0, height - bh + 1))
        block = np.zeros(inner, dtype=bool)
        block[y0 : y0 + bh, x0 : x0 + bw] = True
        new = block & ~blocked & ~kept
        added = int(new.sum())
        if added == 0:
            misses += 1
            if misses > 1000:
                return None
            continue
        misses = 0
        blocked |= new
        left -= added
    return blocked


def random_map(
    width: int,
    height: int,
    free_cells: int,
    rng: np.random.Generator,
    *,
    block_sides: tuple[int, int] = (1, 5),
    placement: str = "corners",
    max_tries: int = 1000,
) -> str:
    """A random map text with an outer wall and exactly ``free_cells`` free interior cells.

    Args:
        width: Columns, outer wall included (at least 3).
        height: Rows, outer wall included (at least 3).
        free_cells: Free interior cells, S and G included (the paper: 51 at 10 x 10, 406 at
            25 x 25); at most ``(width - 2) * (height - 2)``, at least 2.
        rng: The generator every choice is drawn from.
        block_sides: ``(shortest, longest)`` side of an obstacle block, in cells; each block's
            width and height are drawn uniformly from this range (smaller when fewer
            obstacle cells are left to place). A parameter, since the paper does not print its
            maps; ``(1, 5)`` gives blocks like those of ``data/maps/``.
        placement: ``"corners"`` (S bottom-left, G top-right, as in the paper's figures) or
            ``"random"`` (two distinct free cells, drawn after the obstacles).
        max_tries: Draws of the obstacles before giving up when the free cells keep coming out
            disconnected.

    Returns:
        The map text, one row per line (``#``, ``.``, ``S``, ``G``), ending in a newline.

    Raises:
        ValueError: For a size or count that is not an integer or is impossible (fewer than
            2 or more than the interior's free cells, fewer than a corner-to-corner path
            needs under ``"corners"``, more than :data:`~priorlab.envs.gridworld_maps.
            MAX_MAP_CELLS` cells), bad ``block_sides`` or ``placement``, a ``rng`` that is not
            a ``np.random.Generator``, or no connected map within ``max_tries`` draws.
    """
    width = check_integer("width", width, 3)
    height = check_integer("height", height, 3)
    free_cells = check_integer("free_cells", free_cells, 2)
    max_tries = check_integer("max_tries", max_tries, 1)
    check_rng(rng)
    if width * height > MAX_MAP_CELLS:
        raise ValueError(
            f"a {width} x {height} map has {width * height:,} cells; the limit is "
            f"MAX_MAP_CELLS = {MAX_MAP_CELLS:,}"
        )
    if placement not in PLACEMENTS:
        raise ValueError(f"placement must be one of {PLACEMENTS}; got {placement!r}")
    if (
        not isinstance(block_sides, tuple | list)
        or len(block_sides) != 2
        or not all(is_integer(v) for v in block_sides)
        or not 1 <= block_sides[0] <= block_sides[1]
    ):
        raise ValueError(
            f"block_sides must be two integers (shortest, longest) with 1 <= shortest <= "
            f"longest; got {block_sides!r}"
        )
    sides = (int(block_sides[0]), int(block_sides[1]))
    inner_h, inner_w = height - 2, width - 2
    interior = inner_h * inner_w
    if free_cells > interior:
        raise ValueError(
            f"free_cells = {free_cells} is more than the {inner_w} x {inner_h} = {interior} "
            f"interior cells of a {width} x {height} map"
        )
    keep: list[tuple[int, int]] = []
    if placement == "corners":
        path = inner_w + inner_h - 1  # the fewest free cells joining the two corners
        if free_cells < path:
            raise ValueError(
                f"free_cells = {free_cells} is fewer than the {path} cells a path from the "
                f"bottom-left to the top-right interior corner needs"
            )
        keep = [(inner_h - 1, 0), (0, inner_w - 1)]  # (row, column) of S and G
    for _ in range(max_tries):
        blocked = _draw_blocks(rng, (inner_h, inner_w), interior - free_cells, sides, keep)
        if blocked is None or not _connected(blocked):
            continue
        if placement == "corners":
            start, goal = keep
        else:
            free = np.argwhere(~blocked)
            i, j = rng.choice(len(free), size=2, replace=False)
            start, goal = tuple(free[i]), tuple(free[j])
        rows = [["#"] * width] + [["#"] + ["."] * inner_w + ["#"] for _ in range(inner_h)]
        rows += [["#"] * width]
        for y, x in np.argwhere(blocked):
            rows[y + 1][x + 1] = "#"
        rows[start[0] + 1][start[1] + 1] = "S"
        rows[goal[0] + 1][goal[1] + 1] = "G"
        return "\n".join("".join(row) for row in rows) + "\n"
    raise ValueError(
        f"no map of {width} x {height} with {free_cells} free cells whose free cells are all "
        f"connected was found in {max_tries} draws (block_sides = {sides}); allow more free "
        "cells, smaller blocks or more tries"
    )
