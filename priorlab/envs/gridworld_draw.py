"""Pictures of the grid world on matplotlib axes (Figs. 11-13): the map and headings.

The world's own Gymnasium renders (``ansi`` text and ``rgb_array`` images, the agent drawn as an
arrow or a wedge) are :meth:`~priorlab.envs.gridworld.GridWorld.render`; this module puts that
image on an axis with S and G marked, sets worlds side by side, and draws an arrow along one of
the eight headings of Fig. 12, from which the experiments draw skills and paths on a map. The
axes come from the caller; :func:`figure_worlds` imports matplotlib when it is called.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.envs.gridworld import HEADINGS, GridWorld

__all__ = ["draw_world", "draw_heading", "figure_worlds"]


def draw_world(ax: Any, world: GridWorld, title: str | None = None) -> None:
    """Draw the map on ``ax``: obstacles grey, S blue, G green; cell (x, y) centred at (x, y).

    Args:
        ax: A matplotlib Axes.
        world: The world.
        title: The axis title, or ``None`` for none.
    """
    img = world.render_rgb(None, cell=1)
    ax.imshow(img, extent=(-0.5, world.width - 0.5, world.height - 0.5, -0.5))
    ax.set_xticks([])
    ax.set_yticks([])
    for (x, y), label in ((world.start_cell, "S"), (world.goal_cell, "G")):
        ax.text(x, y, label, ha="center", va="center", fontsize=8, weight="bold")
    if title:
        ax.set_title(title, fontsize=10)


def draw_heading(
    ax: Any,
    x: float,
    y: float,
    heading: int,
    length: float,
    colour: str,
    head_width: float = 0.12,
    centred: bool = False,
) -> None:
    """Draw an arrow of ``length`` cells from cell ``(x, y)`` along orientation ``heading``.

    Args:
        ax: A matplotlib Axes showing a map drawn by :func:`draw_world`.
        x: The cell's column.
        y: The cell's row.
        heading: Orientation index 0..7 (0 = N, then clockwise, Fig. 12).
        length: Arrow length in cells (a diagonal arrow is as long as a straight one).
        colour: The arrow's colour.
        head_width: Width of the arrow head in cells.
        centred: Centre the arrow on the cell (else it starts at the cell's centre).
    """
    dx, dy = HEADINGS[heading]
    ux, uy = dx / np.hypot(dx, dy), dy / np.hypot(dx, dy)
    x0, y0 = (x - 0.5 * length * ux, y - 0.5 * length * uy) if centred else (x, y)
    ax.arrow(
        x0,
        y0,
        length * ux,
        length * uy,
        head_width=head_width,
        length_includes_head=True,
        color=colour,
    )


def figure_worlds(worlds: dict[str, GridWorld]) -> Any:
    """The worlds side by side (Figs. 11 and 13), with their counts in the titles.

    Args:
        worlds: Title -> world.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(worlds), figsize=(3.2 * len(worlds), 3.4))
    for ax, (name, world) in zip(np.atleast_1d(axes), worlds.items(), strict=True):
        draw_world(
            ax,
            world,
            f"{name}\n{world.free_cells} free cells, {world.reachable_pairs():,} pairs",
        )
    fig.tight_layout()
    return fig
