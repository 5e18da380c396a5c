"""Drawing the tag game: the arena (Fig. 7), the Runner's sensor (Fig. 8), games as animations.

Kept apart from the rules in :mod:`priorlab.envs.tag_rules`: these functions only read positions
and the game's parameters. :meth:`priorlab.envs.tag.TagGame.render` draws with
:func:`draw_arena`; notebook 03 draws the figures and animates recorded games
(:func:`priorlab.experiments.tag.record_games`). ``matplotlib`` is imported when a figure is
drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from priorlab.envs.tag_rules import TagConfig, object_code

__all__ = ["draw_arena", "draw_sensor", "animate_games"]

_RUNNER_COLOURS = ("tab:blue", "tab:green")


def _arena(ax, config: TagConfig, scale_bar: float = 5.0) -> None:
    """The boundary, the goal and a scale bar of ``scale_bar`` metres (bottom left)."""
    from matplotlib.patches import Circle

    r = config.out_radius
    ax.add_patch(
        Circle((0, 0), r, fill=False, ls="--", color="0.5", lw=1, label=f"{r:g} m boundary")
    )
    ax.add_patch(
        Circle(
            (0, 0),
            config.goal_radius,
            color="gold",
            alpha=0.8,
            label=f"goal (radius {config.goal_radius:g} m)",
        )
    )
    y = -r - 0.4
    ax.plot([-r, -r + scale_bar], [y, y], color="k", lw=2)
    ax.text(-r + scale_bar / 2, y + 0.3, f"{scale_bar:g} m", ha="center", va="bottom", fontsize=7)
    ax.set_xlim(-r - 1, r + 1)
    ax.set_ylim(-r - 1, r + 1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def draw_arena(
    config: TagConfig,
    runners: np.ndarray,
    defender: np.ndarray | None,
    ax=None,
    trails: np.ndarray | None = None,
    title: str | None = None,
    legend: bool = False,
):
    """Draw the game (Fig. 7): the 10 m boundary, the goal, the Runners and the Defender.

    A 5 m scale bar sits at the bottom left.

    Args:
        config: The game.
        runners: Runner positions ``(n_runners, 2)``.
        defender: Defender position ``(2,)`` or ``None``.
        ax: Axes to draw in (default: a new figure).
        trails: Optional past positions ``(steps, n_objects, 2)`` drawn as lines.
        title: Axes title, if any.
        legend: Add a legend naming every element (the goal, the boundary, the tag disc).

    Returns:
        The Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    if ax is None:
        fig, ax = plt.subplots(figsize=(5.4, 3.6) if legend else (3.6, 3.6))
    else:
        fig = ax.figure
    _arena(ax, config)
    runners = np.asarray(runners, dtype=float).reshape(-1, 2)
    if trails is not None:
        for j in range(trails.shape[1]):
            colour = _RUNNER_COLOURS[j] if j < len(runners) else "tab:red"
            ax.plot(trails[:, j, 0], trails[:, j, 1], color=colour, lw=1, alpha=0.5)
    for i, (x, y) in enumerate(runners):
        ax.plot(x, y, "o", color=_RUNNER_COLOURS[i], ms=7, label=f"Runner {i + 1}")
    if defender is not None:
        ax.add_patch(
            Circle(
                tuple(defender),
                config.tag_radius,
                color="tab:red",
                alpha=0.25,
                label=f"tag disc (radius {config.tag_radius:g} m)",
            )
        )
        ax.plot(*defender, "s", color="tab:red", ms=7, label="Defender")
    if title is not None:
        ax.set_title(title, fontsize=9)
    if legend:
        ax.legend(loc="upper left", fontsize=6, bbox_to_anchor=(1.0, 1.0))
        fig.tight_layout()
    return fig


def draw_sensor(
    config: TagConfig,
    runner: Sequence[float],
    objects: dict[str, Sequence[float]] | None = None,
    ax=None,
):
    """Draw the Runner's sensor (Fig. 8): 8 distance rings and 8 bearing wedges around it.

    Each object is marked, and the legend gives its bin (ring, wedge) as the sensor reports it;
    the axes are in metres.

    Args:
        config: The game (ring edges, wedges).
        runner: The sensing Runner's position.
        objects: Name -> position of sensed objects (default: the goal at the origin).
        ax: Axes to draw in (default: a new figure).

    Returns:
        The Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.6, 4.4))
    else:
        fig = ax.figure
    x0, y0 = float(runner[0]), float(runner[1])
    objects = objects if objects is not None else {"goal": (0.0, 0.0)}
    edges = config.edges_array()
    reach = edges[-1] + 2.0
    for e in edges:
        ax.add_patch(Circle((x0, y0), e, fill=False, color="0.6", lw=0.8))
    width = 2 * math.pi / config.n_wedges
    for k in range(config.n_wedges):
        b = (k + 0.5) * width
        ax.plot([x0, x0 + reach * math.cos(b)], [y0, y0 + reach * math.sin(b)], color="0.6", lw=0.8)
        c = k * width
        ax.text(
            x0 + (reach + 0.6) * math.cos(c),
            y0 + (reach + 0.6) * math.sin(c),
            f"w{k}",
            ha="center",
            va="center",
            fontsize=7,
            color="0.4",
        )
    ax.plot(x0, y0, "o", color="tab:blue", ms=8, label="the sensing Runner")
    colours = {"goal": "goldenrod", "defender": "tab:red", "other_runner": "tab:green"}
    markers = {"goal": "*", "defender": "s", "other_runner": "o"}
    for name, (x, y) in objects.items():
        code = object_code(x - x0, y - y0, edges, config.n_wedges)
        ring, wedge = divmod(int(code), config.n_wedges)
        ax.plot(
            x,
            y,
            markers.get(name, "*"),
            color=colours.get(name, "k"),
            ms=10,
            mec="k",
            mew=0.5,
            ls="none",
            label=f"{name.replace('_', ' ')}: ring {ring}, wedge {wedge}",
        )
    ax.set_xlim(x0 - reach - 1.5, x0 + reach + 1.5)
    ax.set_ylim(y0 - reach - 1.5, y0 + reach + 1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7)
    ax.set_title("Fig. 8: 8 rings x 8 wedges per object", fontsize=9)
    fig.tight_layout()
    return fig


def animate_games(
    game: TagConfig,
    games: Sequence[np.ndarray],
    titles: Sequence[str],
    max_frames: int = 40,
    interval: int = 150,
    dpi: int = 60,
):
    """Animate several games side by side (one panel each), as a matplotlib animation.

    Args:
        game: The game (for the arena and the players).
        games: Per panel, positions ``(steps + 1, n_objects, 2)``
            (:func:`priorlab.experiments.tag.record_games`).
        titles: Panel titles.
        max_frames: Frames at most (longer games are shown every k-th step).
        interval: Milliseconds per frame.
        dpi: Resolution (small keeps an embedded animation small).

    Returns:
        A ``matplotlib.animation.FuncAnimation`` (``HTML(anim.to_jshtml())`` shows it inline).
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    longest = max(len(g) for g in games)
    stride = max(1, math.ceil(longest / max_frames))
    frames = list(range(0, longest, stride))
    if frames[-1] != longest - 1:
        frames.append(longest - 1)
    fig, axes = plt.subplots(1, len(games), figsize=(2.4 * len(games), 2.6), squeeze=False, dpi=dpi)
    axes = axes[0]

    def draw(f: int) -> None:
        for ax, g, title in zip(axes, games, titles, strict=True):
            ax.clear()
            k = min(f, len(g) - 1)
            n_r = game.n_runners
            defender = g[k, n_r] if game.defender else None
            draw_arena(game, g[k, :n_r], defender, ax=ax, trails=g[: k + 1])
            ax.set_title(f"{title}\nt = {k * game.dt:.0f} s", fontsize=8)

    fig.tight_layout()
    anim = FuncAnimation(fig, draw, frames=frames, interval=interval)
    plt.close(fig)
    return anim
