"""Pictures and the widget experiment of the grid world (notebook 04, Sec. 4.2).

Drawing is kept apart from the dynamics (:mod:`priorlab.envs.gridworld`) and from the runner
(:mod:`priorlab.experiments.gridworld`): every function here takes a world, a skill or a
DataFrame and returns a matplotlib Figure (or, for the widget, an ipywidgets box).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from priorlab.envs.gridworld import HEADINGS, ORIENTATIONS, GridWorld
from priorlab.experiments import gridworld as gw
from priorlab.skills.base import Skill

__all__ = [
    "draw_world",
    "figure_worlds",
    "figure_skill",
    "figure_paths",
    "run_variant",
    "figure_variant",
    "skill_mixing_widget",
]

_COLOURS = {"FWD": "black", "CW": "tab:blue", "CCW": "tab:orange"}


def draw_world(ax: Any, world: GridWorld, title: str | None = None) -> None:
    """Draw the map on ``ax``: obstacles grey, S blue, G green; cell (x, y) centred at (x, y)."""
    img = world.render_rgb(None, cell=1)
    ax.imshow(img, extent=(-0.5, world.width - 0.5, world.height - 0.5, -0.5))
    ax.set_xticks([])
    ax.set_yticks([])
    for (x, y), label in ((world.start_cell, "S"), (world.goal_cell, "G")):
        ax.text(x, y, label, ha="center", va="center", fontsize=8, weight="bold")
    if title:
        ax.set_title(title, fontsize=10)


def figure_worlds(worlds: dict[str, GridWorld]) -> Any:
    """The worlds side by side (Figs. 11 and 13), with their counts in the titles."""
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


def figure_skill(world: GridWorld, skill: Skill, orientation: str | int = "N") -> Any:
    """A skill drawn as arrows: in every free cell, facing ``orientation``, three arrows.

    The black arrow points ahead with length ``p(FWD|s)``; the blue one 45 degrees clockwise
    with length ``p(CW|s)`` (where a CW turn would make the agent face), the orange one 45
    degrees counter-clockwise with length ``p(CCW|s)``.
    """
    import matplotlib.pyplot as plt

    o = ORIENTATIONS.index(orientation) if isinstance(orientation, str) else int(orientation)
    fig, ax = plt.subplots(figsize=(5.2, 5.2 * world.height / world.width + 0.4))
    draw_world(ax, world)
    for y in range(world.height):
        for x in range(world.width):
            if world.blocked[y, x] or (x, y) == world.goal_cell:
                continue
            p = skill.probabilities(world.encode(x, y, o))
            for action, heading in (("FWD", o), ("CW", (o + 1) % 8), ("CCW", (o - 1) % 8)):
                length = 0.8 * float(p[["FWD", "CW", "CCW"].index(action)])
                if length < 0.02:
                    continue
                dx, dy = HEADINGS[heading]
                norm = np.hypot(dx, dy)
                ax.arrow(
                    x,
                    y,
                    length * dx / norm,
                    length * dy / norm,
                    head_width=0.12,
                    length_includes_head=True,
                    color=_COLOURS[action],
                )
    ax.set_title(
        f"{skill.name} facing {ORIENTATIONS[o]}: arrows FWD (black), CW (blue), CCW (orange), "
        "length = probability",
        fontsize=8,
    )
    fig.tight_layout()
    return fig


def figure_paths(world: GridWorld, paths: dict[str, tuple[list[int], bool]]) -> Any:
    """Greedy paths from S drawn over the map, one colour each, with their lengths.

    Args:
        world: The world.
        paths: Label -> ``(states, reached)`` as returned by
            :func:`priorlab.experiments.gridworld.greedy_path`.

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


def run_variant(
    setup: gw.Setup,
    weights: tuple[float, float, float],
    temperature: float = 1.0,
    use_oa: bool = True,
    use_gh: bool = True,
    runs: int = 10,
    budget: int = 100_000,
    seed: int = 0,
    config: gw.GridConfig | None = None,
) -> pd.DataFrame:
    """Run an SBA variant on a prepared world: chosen weights, GH temperature, skills on or off.

    Args:
        setup: A world prepared by :func:`priorlab.experiments.gridworld.prepare`.
        weights: ``(w_0, w_OA, w_GH)``; the weight of a skill switched off is dropped.
        temperature: GH temperature (the table is recomputed, GH is not retrained).
        use_oa: Mix obstacle avoidance in.
        use_gh: Mix goal homing in.
        runs: Number of runs.
        budget: Learning steps per run.
        seed: Base seed (run ``r`` uses the ``r``-th spawned stream).
        config: Shared settings (default ``GridConfig()``).

    Returns:
        Tidy results as :func:`priorlab.experiments.gridworld.run_experiment` (agent ``"SBA*"``).

    Raises:
        ValueError: If the remaining weights are all zero or negative.
    """
    config = gw.GridConfig() if config is None else config
    skills = tuple(n for n, on in (("OA", use_oa), ("GH", use_gh)) if on)
    w = (weights[0],) + tuple(weights[1 + i] for i, on in enumerate((use_oa, use_gh)) if on)
    agent = gw.AgentSpec("SBA*", skills, tuple(float(x) for x in w))
    gh = setup.skills["GH"]
    tables = dict(setup.tables)
    tables["GH"] = np.ascontiguousarray(gh.with_temperature(temperature).table())
    variant = replace(setup, tables=tables)
    frames = []
    for r, ss in enumerate(np.random.SeedSequence(seed).spawn(runs)):
        t, steps, _, taken = gw.run_fast(variant, agent, config, np.random.default_rng(ss), budget)
        frames.append(
            pd.DataFrame(
                {
                    "world": "variant",
                    "agent": agent.name,
                    "run": r,
                    "t": t,
                    "steps": steps,
                    "optimal": setup.optimal,
                    "certified": bool(taken < budget),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def figure_variant(variant: pd.DataFrame, baseline: pd.DataFrame | None = None) -> Any:
    """Learning curve of a variant beside a baseline (both tidy results of one world)."""
    frames = [variant] if baseline is None else [baseline.assign(world="variant"), variant]
    return gw.figure_14(pd.concat(frames, ignore_index=True), "variant")


def skill_mixing_widget(
    setup: gw.Setup, runs: int = 10, budget: int = 100_000, seed: int = 0
) -> Any:
    """Sliders for the three ECM weights and the GH temperature, a toggle per skill.

    Every change reruns the SBA variant (:func:`run_variant`) and redraws its learning curve
    beside the default SBA (weights 1, 1, 1; temperature 1) and the TRA, run once.

    Returns:
        The ipywidgets box to display.
    """
    import ipywidgets as widgets
    import matplotlib.pyplot as plt
    from IPython.display import display

    base = pd.concat(
        [
            run_variant(setup, (1.0, 1.0, 1.0), 1.0, False, False, runs, budget, seed).assign(
                agent="TRA"
            ),
            run_variant(setup, (1.0, 1.0, 1.0), 1.0, True, True, runs, budget, seed).assign(
                agent="SBA"
            ),
        ],
        ignore_index=True,
    )
    style = {"description_width": "150px"}
    controls = {
        "w0": widgets.FloatSlider(
            1.0, min=0, max=3, step=0.25, description="w_0 (learner)", style=style
        ),
        "w_oa": widgets.FloatSlider(1.0, min=0, max=3, step=0.25, description="w_OA", style=style),
        "w_gh": widgets.FloatSlider(1.0, min=0, max=3, step=0.25, description="w_GH", style=style),
        "temperature": widgets.FloatLogSlider(
            1.0, base=10, min=-2, max=1, step=0.25, description="GH temperature", style=style
        ),
        "use_oa": widgets.Checkbox(True, description="obstacle avoidance (OA)"),
        "use_gh": widgets.Checkbox(True, description="goal homing (GH)"),
    }
    for c in controls.values():
        c.continuous_update = False

    def show(w0, w_oa, w_gh, temperature, use_oa, use_gh):
        try:
            variant = run_variant(
                setup, (w0, w_oa, w_gh), temperature, use_oa, use_gh, runs, budget, seed
            )
        except ValueError as exc:
            print(f"cannot run this mixture: {exc}")
            return
        fig = figure_variant(variant, base)
        display(fig)
        plt.close(fig)
        table = gw.convergence_table(pd.concat([base.assign(world="v"), variant.assign(world="v")]))
        print(
            table.groupby("agent", sort=False)
            .agg(converged=("converged", "sum"), mean_steps=("convergence_step", "mean"))
            .round(0)
            .to_string()
        )

    out = widgets.interactive_output(show, controls)
    return widgets.VBox(
        [
            widgets.HBox(
                [
                    widgets.VBox(list(controls.values())[:4]),
                    widgets.VBox(list(controls.values())[4:]),
                ]
            ),
            out,
        ]
    )
