"""The ablations' figures: a DataFrame in, a matplotlib Figure out (Sec. 6 has no figure).

:func:`figure_convergence` draws each condition's convergence steps per run (with
``censored=True`` every run, an unconverged one at its budget); :func:`figure_sweep_ci` and
:func:`figure_stats_ci` the censored mean against a swept setting, with 95% bootstrap
intervals; :func:`figure_weight_heatmap` the weight sweep; :func:`figure_cliff` the
CliffWalking runs. matplotlib is imported inside each function, so that running the
experiments does not need a display.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.stats import censored_steps

from .analysis import _condition_column, sweep_stats

__all__ = [
    "figure_convergence",
    "figure_convergence_censored",
    "figure_sweep_ci",
    "figure_stats_ci",
    "figure_weight_heatmap",
    "figure_weight_heatmap_censored",
    "figure_cliff",
]


def figure_convergence(
    conv: pd.DataFrame, world: str, conditions: list[str] | None = None, censored: bool = False
) -> Any:
    """Strip plot (and box) of the convergence steps of each condition in one world.

    By default each box spans the converged runs, and runs that did not converge are drawn as
    red crosses at the top, at the budget. With ``censored`` each box spans all runs of its
    condition, an unconverged run counted at the learning steps it used (the distribution
    whose mean is the censored mean; a condition that rarely converges cannot look fast), the
    crosses sit at those steps, and each label says how many runs converged (``"TRA 4/10"``).

    Args:
        conv: Output of :func:`~priorlab.experiments.ablations.convergence`.
        world: Which world.
        conditions: Which conditions, in order (default all in the table).
        censored: Count every run, an unconverged one at its budget.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    key = _condition_column(conv)
    sub = conv[conv["world"] == world]
    names = conditions or list(dict.fromkeys(sub[key]))
    top = float(sub["steps_taken"].max())
    fig, ax = plt.subplots(figsize=(max(5.0, 0.75 * len(names) + 2.0), 4.2 if censored else 4.0))
    jitter = np.random.default_rng(0)
    converged_style = {"s": 10, "alpha": 0.6, "color": "tab:blue"}
    failed_style = {"s": 18, "marker": "x", "color": "tab:red"}
    failed_label = "not converged (at its budget)" if censored else "not converged (at the budget)"
    boxes, labels, drawn = [], [], set()
    for i, name in enumerate(names):
        g = sub[sub[key] == name]
        ok = g["converged"].to_numpy(dtype=bool)
        steps = censored_steps(g).to_numpy(float)
        boxes.append(steps if censored else steps[ok])
        labels.append(f"{name} {int(ok.sum())}/{len(g)}" if censored else name)
        for failed, mask in ((False, ok), (True, ~ok)):
            if not mask.any():
                continue
            x = i + jitter.uniform(-0.15, 0.15, int(mask.sum()))
            y = np.full(x.size, top) if failed and not censored else steps[mask]
            label = failed_label if failed else ("converged" if censored else None)
            style = failed_style if failed else converged_style
            ax.scatter(x, y, label=None if label in drawn else label, **style)
            drawn.add(label)
    ax.boxplot(boxes, positions=range(len(names)), widths=0.5, showfliers=False)
    ax.set_xticks(range(len(names)), labels, rotation=45, ha="right")
    ax.set_yscale("log")
    if censored:
        ax.set_ylabel("convergence step, or budget (log)")
        ax.set_title(f"{world}: every run (label: converged / runs)")
    else:
        ax.set_ylabel("convergence step (learning steps, log)")
        ax.set_title(f"{world}: convergence steps per run")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right", **({"fontsize": 8} if censored else {}))
    fig.tight_layout()
    return fig


def figure_convergence_censored(
    conv: pd.DataFrame, world: str, conditions: list[str] | None = None
) -> Any:
    """:func:`figure_convergence` of every run, a run that did not converge at its budget.

    Args:
        conv: Output of :func:`~priorlab.experiments.ablations.convergence`.
        world: Which world.
        conditions: Which conditions, in order (default all in the table).

    Returns:
        The matplotlib Figure.
    """
    return figure_convergence(conv, world, conditions, censored=True)


def _sweep_axes(fig: Any, ax: Any, x: str, title: str, log_x: bool, ticks: Any = None) -> Any:
    """Finish a figure of censored means against the swept column ``x`` (log y axis)."""
    if log_x:
        ax.set_xscale("log")
    if ticks is not None:
        ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
    ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel("mean convergence step (censored)")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure_sweep_ci(
    table: pd.DataFrame,
    x: str,
    title: str = "",
    log_x: bool = True,
    rng: np.random.Generator | None = None,
) -> Any:
    """Censored mean convergence step against a swept setting, with 95% bootstrap intervals.

    One line per world x condition, a bar on every censored mean; lines are shifted a little
    along ``x`` so that their bars do not hide each other.

    Args:
        table: A convergence table with a column ``x`` (e.g. from
            :func:`~priorlab.experiments.ablations.temperature_sweep`).
        x: The swept column (``"temperature"``).
        title: Figure title.
        log_x: Log scale on the x axis.
        rng: Generator of the bootstrap (default ``default_rng(0)``).

    Returns:
        The matplotlib Figure.
    """
    stats = sweep_stats(table, x, np.random.default_rng(0) if rng is None else rng)
    return figure_stats_ci(stats, x, title, log_x)


def figure_stats_ci(stats: pd.DataFrame, x: str, title: str = "", log_x: bool = True) -> Any:
    """The figure of :func:`figure_sweep_ci` drawn from a table of censored means and intervals.

    Args:
        stats: Output of :func:`~priorlab.experiments.ablations.sweep_stats` or
            :func:`~priorlab.experiments.ablations.sweep_stats_seeded` (the figure shows
            exactly the numbers of that table).
        x: The swept column (``"temperature"``).
        title: Figure title.
        log_x: Log scale on the x axis.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    groups = list(stats.groupby(["world", "condition"], sort=False))
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    for k, ((world, cond), g) in enumerate(groups):
        shift = 1.0 + 0.04 * (k - (len(groups) - 1) / 2)
        xs = g[x].to_numpy(float) * shift if log_x else g[x].to_numpy(float) + (shift - 1.0)
        mean = g["censored_mean"].to_numpy()
        err = np.vstack([mean - g["ci_low"].to_numpy(), g["ci_high"].to_numpy() - mean])
        ax.errorbar(xs, mean, yerr=err, marker="o", capsize=3, label=f"{world} {cond}")
    ticks = sorted(float(v) for v in stats[x].unique())
    title = title or f"convergence vs {x}, 95% bootstrap intervals"
    return _sweep_axes(fig, ax, x, title, log_x, ticks)


def figure_weight_heatmap(sweep: pd.DataFrame, title: str = "", censored: bool = False) -> Any:
    """Heat map of the mean convergence step over ``w_OA x w_GH`` (log colour scale).

    Args:
        sweep: Output of :func:`~priorlab.experiments.ablations.weight_sweep`.
        title: Figure title.
        censored: Show the censored mean (a run not converged counted at its budget) instead
            of the mean over converged runs.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    what = "censored mean convergence step" if censored else "mean convergence step"
    column = "censored_mean" if censored else "mean"
    table = sweep.pivot(index="w_oa", columns="w_gh", values=column)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    im = ax.imshow(table.to_numpy(), origin="lower", cmap="viridis_r", norm=LogNorm())
    ax.set_xticks(range(table.shape[1]), [f"{v:g}" for v in table.columns])
    ax.set_yticks(range(table.shape[0]), [f"{v:g}" for v in table.index])
    ax.set_xlabel("w_GH")
    ax.set_ylabel("w_OA")
    values = table.to_numpy()
    middle = float(np.exp(np.nanmean(np.log(values)))) if np.any(values > 0) else 0.0
    for i in range(table.shape[0]):
        for j in range(table.shape[1]):
            v = values[i, j]
            ax.text(
                j,
                i,
                "-" if np.isnan(v) else f"{v:,.0f}",
                ha="center",
                va="center",
                fontsize=7,
                color="w" if v > middle else "k",
            )
    fig.colorbar(im, ax=ax, label=what)
    ax.set_title(title or f"{what} (w_0 = 1)")
    fig.tight_layout()
    return fig


def figure_weight_heatmap_censored(sweep: pd.DataFrame, title: str = "") -> Any:
    """:func:`figure_weight_heatmap` of the censored mean (a run not converged at its budget).

    Args:
        sweep: Output of :func:`~priorlab.experiments.ablations.weight_sweep`.
        title: Figure title.

    Returns:
        The matplotlib Figure.
    """
    return figure_weight_heatmap(sweep, title, censored=True)


def figure_cliff(
    frame: pd.DataFrame, window: int = 5, ylim: tuple[float, float] = (-900.0, 0.0)
) -> Any:
    """Return per learning episode (mean over seeds, moving average over ``window``), per agent.

    Each agent gets its own line style, so that lines lying on top of each other stay visible.

    Args:
        frame: Rows of the CliffWalking runs (``agent``, ``episode``, ``return``).
        window: Moving-average window in episodes.
        ylim: Range of the return axis (the default shows the early falls off the cliff).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    styles = ["-", "--", ":", "-."]
    for k, (name, g) in enumerate(frame.groupby("agent", sort=False)):
        mean = g.groupby("episode")["return"].mean()
        ax.plot(
            mean.index,
            mean.rolling(window, min_periods=1).mean(),
            label=name,
            linestyle=styles[k % len(styles)],
            linewidth=2.0,
        )
    ax.set_xlabel("learning episode")
    ax.set_ylabel(f"return (mean over seeds, {window}-episode average)")
    ax.set_ylim(*ylim)
    ax.set_title("CliffWalking-v1: a plain-function skill mixed by the ECM")
    ax.legend()
    fig.tight_layout()
    return fig
