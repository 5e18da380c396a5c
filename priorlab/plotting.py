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
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
    else:
        fig = ax.figure
    n = mdp.n_states
    angles = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    xy = np.c_[np.cos(angles), np.sin(angles)] * 1.6
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for s in range(n):
        ax.add_patch(Circle(xy[s], 0.3, fill=True, fc="#f4f4f4", ec="black", zorder=3))
        name = mdp.state_names[s] if mdp.state_names else ""
        ax.text(*xy[s], f"{s}\n{name}", ha="center", va="center", zorder=4, fontsize=9)
    for s in range(n):
        for a in range(mdp.n_actions):
            chosen = policy is None or int(policy[s]) == a
            for s2 in np.flatnonzero(mdp.P[s, a] > 0):
                p, r = mdp.P[s, a, s2], mdp.R[s, a, s2]
                label = f"a{a}: p={p:g}, r={r:g}"
                style = {"color": colors[a % len(colors)], "alpha": 1.0 if chosen else 0.25}
                lw = 2.2 if (policy is not None and chosen) else 1.2
                if s2 == s:
                    turn = (a - (mdp.n_actions - 1) / 2) * 0.9
                    radial = xy[s] / np.linalg.norm(xy[s])
                    c, si = np.cos(turn), np.sin(turn)
                    direction = np.array(
                        [c * radial[0] - si * radial[1], si * radial[0] + c * radial[1]]
                    )
                    ax.add_patch(
                        Circle(
                            xy[s] + direction * 0.5,
                            0.2,
                            fill=False,
                            lw=lw,
                            ec=style["color"],
                            alpha=style["alpha"],
                        )
                    )
                    sign = 1.0 if radial[1] >= 0 else -1.0
                    where = xy[s] + radial * 1.0 + np.array([0.0, sign * 0.25 * a])
                    ax.text(*where, label, ha="center", va="center", fontsize=7.5, **style)
                    continue
                rad = 0.25 + 0.2 * a
                arrow = FancyArrowPatch(
                    xy[s],
                    xy[s2],
                    connectionstyle=f"arc3,rad={rad}",
                    arrowstyle="-|>",
                    mutation_scale=14,
                    lw=lw,
                    shrinkA=22,
                    shrinkB=22,
                    **style,
                )
                ax.add_patch(arrow)
                mid = (xy[s] + xy[s2]) / 2
                normal = np.array([xy[s2][1] - xy[s][1], xy[s][0] - xy[s2][0]])
                normal /= np.linalg.norm(normal)
                ax.text(
                    *(mid + normal * (rad * 1.1)),
                    label,
                    ha="center",
                    va="center",
                    fontsize=7.5,
                    **style,
                )
    ax.set_xlim(-3.2, 3.2)
    ax.set_ylim(-2.9, 3.1)
    ax.set_aspect("equal")
    ax.axis("off")
    names = mdp.action_names or [f"action {a}" for a in range(mdp.n_actions)]
    for a, name in enumerate(names):
        ax.plot([], [], color=colors[a % len(colors)], label=f"a{a}: {name}")
    ax.legend(loc="lower center", fontsize=8, frameon=False, ncol=1)
    return fig
