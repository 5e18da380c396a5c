"""Drawings shared by the notebooks: an MDP as a graph (Fig. 2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.mdp import FiniteMDP

__all__ = ["draw_mdp"]


def draw_mdp(mdp: FiniteMDP, policy: np.ndarray | None = None, ax=None):
    """Draw an MDP as a graph: states as circles, each ``(s, a, s')`` with ``p > 0`` as an arrow.

    Arrows are coloured by action and labelled ``a: p, r``. States sit on a circle. If a
    deterministic ``policy`` is given, its arrows are drawn bold and the others faint.

    Args:
        mdp: The MDP (small: the labels are meant for a handful of states).
        policy: Optional action per state to highlight.
        ax: Axes to draw in (a new figure if ``None``).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(8.0, 6.4))
    else:
        fig = ax.figure
    drawing = _MdpDrawing(mdp, policy, ax, plt.rcParams["axes.prop_cycle"].by_key()["color"])
    for s in range(mdp.n_states):
        drawing.state(s)
        for s2 in range(mdp.n_states):
            if s2 != s:
                drawing.arrows(s, s2)
    ax.set_xlim(-3.4, 3.4)
    ax.set_ylim(-2.6, 3.4)
    ax.set_aspect("equal")
    ax.axis("off")
    names = mdp.action_names or [f"action {a}" for a in range(mdp.n_actions)]
    for a, name in enumerate(names):
        ax.plot([], [], color=drawing.colors[a % len(drawing.colors)], label=f"a{a}: {name}")
    ax.legend(loc="lower center", fontsize=8, frameon=False, ncol=len(names))
    return fig


class _MdpDrawing:
    """The pieces of :func:`draw_mdp`: a state with its self-loops, the arrows between two."""

    #: Vertical spacing of stacked labels.
    LINE = 0.24

    def __init__(self, mdp: FiniteMDP, policy: np.ndarray | None, ax: Any, colors: list) -> None:
        self.mdp, self.policy, self.ax, self.colors = mdp, policy, ax, colors
        n = mdp.n_states
        angles = np.pi / 2 + 2 * np.pi * np.arange(n) / n
        self.xy = np.c_[np.cos(angles), np.sin(angles)] * 2.0

    def style(self, s: int, a: int) -> dict:
        """Colour, opacity and width of action ``a``'s arrows from ``s``."""
        chosen = self.policy is None or int(self.policy[s]) == a
        return {
            "color": self.colors[a % len(self.colors)],
            "alpha": 1.0 if chosen else 0.3,
            "lw": 2.4 if (self.policy is not None and chosen) else 1.3,
        }

    def stacked(self, where: np.ndarray, items: list[tuple[int, str]], s: int) -> None:
        """Labels ``(action, text)`` stacked around ``where``, each in its action's style."""
        top = where[1] + self.LINE * (len(items) - 1) / 2
        for k, (a, text) in enumerate(items):
            st = self.style(s, a)
            self.ax.text(
                where[0],
                top - k * self.LINE,
                text,
                ha="center",
                va="center",
                fontsize=8,
                color=st["color"],
                alpha=st["alpha"],
                zorder=5,
                bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 0.5},
            )

    def state(self, s: int) -> None:
        """State ``s``'s circle and name, and its self-loops with their labels."""
        from matplotlib.patches import Circle

        mdp, xy, ax = self.mdp, self.xy, self.ax
        ax.add_patch(Circle(xy[s], 0.36, fill=True, fc="#f4f4f4", ec="black", zorder=3))
        name = mdp.state_names[s] if mdp.state_names else ""
        ax.text(*xy[s], f"{s}\n{name}", ha="center", va="center", zorder=4, fontsize=9)
        radial = xy[s] / np.linalg.norm(xy[s])
        loops = [a for a in range(mdp.n_actions) if mdp.P[s, a, s] > 0]
        for k, a in enumerate(loops):
            turn = (k - (len(loops) - 1) / 2) * 0.8
            c, si = np.cos(turn), np.sin(turn)
            direction = np.array([c * radial[0] - si * radial[1], si * radial[0] + c * radial[1]])
            st = self.style(s, a)
            ax.add_patch(
                Circle(
                    xy[s] + direction * 0.62,
                    0.24,
                    fill=False,
                    lw=st["lw"],
                    ec=st["color"],
                    alpha=st["alpha"],
                    zorder=2,
                )
            )
        if loops:
            items = [(a, f"a{a}: p={mdp.P[s, a, s]:g}, r={mdp.R[s, a, s]:g}") for a in loops]
            self.stacked(xy[s] + radial * (1.05 + self.LINE * len(loops) / 2), items, s)

    def arrows(self, s: int, s2: int) -> None:
        """The arrows from ``s`` to another state ``s2``, one per action, and their labels."""
        from matplotlib.patches import FancyArrowPatch

        mdp, xy = self.mdp, self.xy
        acts = [a for a in range(mdp.n_actions) if mdp.P[s, a, s2] > 0]
        if not acts:
            return
        d = xy[s2] - xy[s]
        normal = np.array([d[1], -d[0]]) / np.linalg.norm(d)
        rads = [0.15 + 0.2 * k for k in range(len(acts))]
        for a, rad in zip(acts, rads, strict=True):
            st = self.style(s, a)
            self.ax.add_patch(
                FancyArrowPatch(
                    xy[s],
                    xy[s2],
                    connectionstyle=f"arc3,rad={rad}",
                    arrowstyle="-|>",
                    mutation_scale=15,
                    lw=st["lw"],
                    color=st["color"],
                    alpha=st["alpha"],
                    shrinkA=26,
                    shrinkB=26,
                )
            )
        bend = 0.5 * rads[-1] * np.linalg.norm(d)
        where = (xy[s] + xy[s2]) / 2 + normal * (bend + 0.12 + self.LINE * len(acts) / 2)
        items = [(a, f"a{a}: p={mdp.P[s, a, s2]:g}, r={mdp.R[s, a, s2]:g}") for a in acts]
        self.stacked(where, items, s)
