"""The notebook's pictures of the grid-world experiment (notebook 04, Sec. 4.2).

Skills and greedy paths drawn on a map (:func:`figure_skill`, :func:`figure_skill_likely`,
:func:`figure_paths`), every run's convergence step (:func:`figure_run_spread`) and the
widget's learning curves of an SBA variant (:func:`figure_variant_curves`). Each takes a world,
a skill or results and returns a matplotlib Figure; the map itself is drawn by
:mod:`priorlab.envs.gridworld_draw`. The paper's Fig. 14 is
:func:`priorlab.experiments.gridworld.analysis.figure_14`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.envs.gridworld import ACTIONS, ORIENTATIONS, GridWorld
from priorlab.envs.gridworld_draw import draw_heading, draw_world
from priorlab.experiments.gridworld.analysis import (
    AGENT_COLOURS,
    convergence_table,
    learning_curves,
)
from priorlab.skills.base import Skill
from priorlab.stats import censored_steps

#: Each action's colour in the skill pictures, in the order of ``ACTIONS`` (FWD, CW, CCW).
_ACTION_COLOURS = ("black", "tab:blue", "tab:orange")


def _skill_map(
    world: GridWorld, skill: Skill, orientation: str | int, extra_height: float
) -> tuple[Any, Any, int, list[tuple[int, int, tuple[int, int, int], np.ndarray]]]:
    """A map drawn on a new figure, and the skill in every cell it is drawn in.

    Returns:
        ``(fig, ax, o, cells)``: the orientation's index, and per free cell but G
        ``(x, y, after, p)``: where each action (FWD, CW, CCW) leaves the agent facing and the
        skill's distribution there, facing ``o``.
    """
    import matplotlib.pyplot as plt

    o = ORIENTATIONS.index(orientation) if isinstance(orientation, str) else int(orientation)
    after = (o, (o + 1) % 8, (o - 1) % 8)
    fig, ax = plt.subplots(figsize=(5.2, 5.2 * world.height / world.width + extra_height))
    draw_world(ax, world)
    cells = [
        (x, y, after, np.asarray(skill.probabilities(world.encode(x, y, o)), dtype=float))
        for y in range(world.height)
        for x in range(world.width)
        if not world.blocked[y, x] and (x, y) != world.goal_cell
    ]
    return fig, ax, o, cells


def figure_skill(world: GridWorld, skill: Skill, orientation: str | int = "N") -> Any:
    """A skill drawn as arrows: in every free cell, facing ``orientation``, three arrows.

    The black arrow points ahead with length ``p(FWD|s)``; the blue one 45 degrees clockwise
    with length ``p(CW|s)`` (where a CW turn would make the agent face), the orange one 45
    degrees counter-clockwise with length ``p(CCW|s)``.

    Args:
        world: The world.
        skill: A skill over the world's state index.
        orientation: The orientation the agent faces in every cell (name or index).

    Returns:
        The matplotlib Figure.
    """
    fig, ax, o, cells = _skill_map(world, skill, orientation, 0.4)
    for x, y, after, p in cells:
        for a, heading in enumerate(after):
            length = 0.8 * float(p[a])
            if length >= 0.02:
                draw_heading(ax, x, y, heading, length, _ACTION_COLOURS[a])
    ax.set_title(
        f"{skill.name} facing {ORIENTATIONS[o]}: arrows FWD (black), CW (blue), CCW (orange), "
        "length = probability",
        fontsize=8,
    )
    fig.tight_layout()
    return fig


def figure_skill_likely(world: GridWorld, skill: Skill, orientation: str | int = "N") -> Any:
    """A skill's most likely action in every free cell, facing ``orientation``: one arrow each.

    The arrow points where the action leaves the agent facing (ahead for FWD, 45 degrees
    clockwise for CW, counter-clockwise for CCW), coloured by action; tied actions get an
    arrow each. The title gives the range of that largest probability over the cells, which
    says how strong the preference is (1/3 is no preference at all). Arguments as
    :func:`figure_skill`'s.

    Args:
        world: The world.
        skill: The skill.
        orientation: Name or index of the orientation faced.

    Returns:
        The matplotlib Figure.
    """
    from matplotlib.lines import Line2D

    fig, ax, o, cells = _skill_map(world, skill, orientation, 0.6)
    for x, y, after, p in cells:
        for a in np.flatnonzero(p >= p.max() - 1e-12):
            draw_heading(ax, x, y, after[a], 0.7, _ACTION_COLOURS[a], head_width=0.18, centred=True)
    largest = [float(p.max()) for *_, p in cells]
    handles = [
        Line2D([], [], color=colour, lw=2, label=name)
        for name, colour in zip(ACTIONS, _ACTION_COLOURS, strict=True)
    ]
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=3,
        fontsize=8,
        frameon=False,
    )
    ax.set_title(
        f"{skill.name} facing {ORIENTATIONS[o]}: most likely action per cell\n"
        f"(its probability: {min(largest):.2f} to {max(largest):.2f}; 1/3 = no preference)",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


def figure_paths(world: GridWorld, paths: dict[str, tuple[list[int], bool]]) -> Any:
    """Greedy paths from S drawn over the map, one colour each, with their lengths.

    Args:
        world: The world.
        paths: Label -> ``(states, reached)`` as returned by
            :func:`~priorlab.experiments.gridworld.loop.greedy_path`.

    Returns:
        The Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5 * world.height / world.width + 0.4))
    draw_world(ax, world)
    styles = (("tab:red", 5, "-"), ("tab:blue", 3.5, "--"), ("tab:green", 2, "-"))
    for (label, (states, reached)), (colour, width, dash) in zip(
        paths.items(), styles, strict=False
    ):
        cells = [world.decode(s)[:2] for s in states]
        if reached:
            cells.append(world.goal_cell)
        xy = np.array(cells, dtype=float)
        text = f"{label}: {len(states)} actions" if reached else f"{label}: G not reached"
        ax.plot(xy[:, 0], xy[:, 1], dash, lw=width, color=colour, alpha=0.8, label=text)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def figure_run_spread(
    results: pd.DataFrame, worlds: tuple[str, ...] = ("10x10", "25x25"), seed: int = 0
) -> Any:
    """The convergence step of every run, one dot each, per world and agent (log axis).

    A run that did not converge is drawn as a cross at its budget. Per agent, a solid tick
    marks the median of the converged runs and a dashed tick the censored mean (runs that did
    not converge counted at their budget, a floor on the true mean). Dots are spread vertically
    at random (``seed``) so that equal steps do not hide each other.

    Args:
        results: Output of :func:`~priorlab.experiments.gridworld.experiment.run_experiment`.
        worlds: The worlds, one panel each.
        seed: Seed of the vertical jitter.

    Returns:
        The Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    conv = convergence_table(results)
    rng = np.random.default_rng(seed)
    fig, axes = plt.subplots(1, len(worlds), figsize=(5.4 * len(worlds), 3.0), squeeze=False)
    agents = [a for a in ("TRA", "SBA") if a in set(conv["agent"])]
    for ax, world in zip(axes[0], worlds, strict=True):
        for row, agent in enumerate(agents):
            c = conv[(conv["world"] == world) & (conv["agent"] == agent)]
            if c.empty:
                continue
            colour = AGENT_COLOURS.get(agent, "tab:gray")
            steps = censored_steps(c).to_numpy()
            y = row + rng.uniform(-0.22, 0.22, len(c))
            done = c["converged"].to_numpy()
            ax.scatter(steps[done], y[done], s=22, alpha=0.6, color=colour)
            ax.scatter(steps[~done], y[~done], s=40, marker="x", color=colour)
            median = c.loc[c["converged"], "convergence_step"].median()
            ax.vlines(median, row - 0.38, row + 0.38, color=colour, lw=2.5)
            ax.vlines(steps.mean(), row - 0.38, row + 0.38, color=colour, lw=2, ls="--")
        ax.set_xscale("log")
        ax.set_yticks(range(len(agents)), agents)
        ax.set_ylim(-0.6, len(agents) - 0.4)
        ax.set_xlabel("convergence step (log scale)")
        ax.set_title(world, fontsize=10)
    handles = [
        Line2D([], [], ls="", marker="o", color="gray", alpha=0.6, label="one run"),
        Line2D([], [], ls="", marker="x", color="gray", label="not converged (at its budget)"),
        Line2D([], [], color="gray", lw=2.5, label="median of the converged runs"),
        Line2D([], [], color="gray", lw=2, ls="--", label="censored mean"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


def figure_variant_curves(variant: pd.DataFrame, baseline: pd.DataFrame, label: str) -> Any:
    """The widget's figure: a variant's learning curve beside the default SBA and the TRA.

    Each agent has its own colour and line style (TRA red, SBA blue, the variant ``SBA*`` green
    and dashed); the legend names them and the title says what ``SBA*`` is. Lines are means over
    the runs of the greedy policy's steps to G (log axes).

    Args:
        variant: Tidy results of the variant (agent ``"SBA*"``), as
            :func:`~priorlab.experiments.gridworld.variants.run_variant`.
        baseline: Tidy results of the TRA and the default SBA on the same world.
        label: What the variant is, e.g. ``"OA + GH, w_0 1, w_OA 1, w_GH 1, GH at T = 1"``.

    Returns:
        The Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    results = pd.concat([baseline.assign(world="variant"), variant], ignore_index=True)
    curves = learning_curves(results, "variant")
    optimal = int(results["optimal"].iloc[0])
    fig, ax = plt.subplots(figsize=(7, 3.9))
    styles = {
        "TRA": ("-", 1.5, "TRA (no skill)"),
        "SBA": ("-", 1.5, "SBA (OA + GH, w = 1, 1, 1, T = 1)"),
        "SBA*": ("--", 2.5, "SBA* (your settings, in the title)"),
    }
    top = optimal
    for agent, c in curves.groupby("agent", sort=False):
        c = c[c["t"] > 0]
        dash, width, text = styles.get(agent, ("-", 1.5, agent))
        ax.plot(c["t"], c["mean"], dash, lw=width, color=AGENT_COLOURS.get(agent), label=text)
        top = max(top, float(np.nanmax(c["mean"])) if len(c) else top)
    ax.axhline(optimal, color="k", lw=0.8, ls=":", label=f"optimal ({optimal} steps)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # plain tick labels (no mathtext), a few fixed ones on the y axis, and a fixed layout: this
    # figure is redrawn on every slider move
    plain = FuncFormatter(lambda value, _: f"{value:,.0f}")
    ticks = [optimal] + [v for v in (20, 50, 100, 200, 500, 1000) if optimal * 1.3 < v <= top]
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(plain)
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("learning steps (log scale)")
    ax.set_ylabel("steps to goal (log scale)")
    runs = variant["run"].nunique()
    ax.set_title(
        f"SBA* = the SBA with your settings: {label}\n"
        f"each line: the mean over {runs} runs of the greedy policy's steps to G",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="upper right")
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.13, top=0.88)
    return fig
