"""Drawings shared by the notebooks: an MDP as a graph (Fig. 2)."""

from __future__ import annotations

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
    from matplotlib.patches import Circle, FancyArrowPatch

    if ax is None:
        fig, ax = plt.subplots(figsize=(8.0, 6.4))
    else:
        fig = ax.figure
    n = mdp.n_states
    angles = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    xy = np.c_[np.cos(angles), np.sin(angles)] * 2.0
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    line = 0.24  # vertical spacing of stacked labels

    def style(s: int, a: int) -> dict:
        chosen = policy is None or int(policy[s]) == a
        return {
            "color": colors[a % len(colors)],
            "alpha": 1.0 if chosen else 0.3,
            "lw": 2.4 if (policy is not None and chosen) else 1.3,
        }

    def stacked(where: np.ndarray, items: list[tuple[int, str]], s: int) -> None:
        top = where[1] + line * (len(items) - 1) / 2
        for k, (a, text) in enumerate(items):
            st = style(s, a)
            ax.text(
                where[0],
                top - k * line,
                text,
                ha="center",
                va="center",
                fontsize=8,
                color=st["color"],
                alpha=st["alpha"],
                zorder=5,
                bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 0.5},
            )

    for s in range(n):
        ax.add_patch(Circle(xy[s], 0.36, fill=True, fc="#f4f4f4", ec="black", zorder=3))
        name = mdp.state_names[s] if mdp.state_names else ""
        ax.text(*xy[s], f"{s}\n{name}", ha="center", va="center", zorder=4, fontsize=9)
        radial = xy[s] / np.linalg.norm(xy[s])
        loops = [a for a in range(mdp.n_actions) if mdp.P[s, a, s] > 0]
        for k, a in enumerate(loops):
            turn = (k - (len(loops) - 1) / 2) * 0.8
            c, si = np.cos(turn), np.sin(turn)
            direction = np.array([c * radial[0] - si * radial[1], si * radial[0] + c * radial[1]])
            st = style(s, a)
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
            stacked(xy[s] + radial * (1.05 + line * len(loops) / 2), items, s)
        for s2 in range(n):
            if s2 == s:
                continue
            acts = [a for a in range(mdp.n_actions) if mdp.P[s, a, s2] > 0]
            if not acts:
                continue
            d = xy[s2] - xy[s]
            normal = np.array([d[1], -d[0]]) / np.linalg.norm(d)
            rads = [0.15 + 0.2 * k for k in range(len(acts))]
            for a, rad in zip(acts, rads, strict=True):
                st = style(s, a)
                ax.add_patch(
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
            where = (xy[s] + xy[s2]) / 2 + normal * (bend + 0.12 + line * len(acts) / 2)
            items = [(a, f"a{a}: p={mdp.P[s, a, s2]:g}, r={mdp.R[s, a, s2]:g}") for a in acts]
            stacked(where, items, s)
    ax.set_xlim(-3.4, 3.4)
    ax.set_ylim(-2.6, 3.4)
    ax.set_aspect("equal")
    ax.axis("off")
    names = mdp.action_names or [f"action {a}" for a in range(mdp.n_actions)]
    for a, name in enumerate(names):
        ax.plot([], [], color=colors[a % len(colors)], label=f"a{a}: {name}")
    ax.legend(loc="lower center", fontsize=8, frameon=False, ncol=len(names))
    return fig
