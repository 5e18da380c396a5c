"""Analysis of the ``mdp`` experiment: tables, the summary and the convergence figure.

Everything here reads what :mod:`priorlab.experiments.mdp.experiment` returned (the DP results
and the tidy curves of :func:`~priorlab.experiments.mdp.experiment.run_controllers`); nothing
runs an agent. The paper's Figs. 2-4 are diagrams (the MDP and the two controllers), not
results, so the one figure is named for what it shows: :func:`figure_convergence`.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import pandas as pd

from priorlab.experiments.mdp.sweep import QLearningConfig

__all__ = [
    "summarise",
    "dp_table",
    "summary_dict",
    "figure_convergence",
    "figure_convergence_runs",
]


def summarise(curves: pd.DataFrame) -> pd.DataFrame:
    """Mean and spread of ``max |Q - Q*|`` over runs, per controller and step.

    Args:
        curves: The output of :func:`~priorlab.experiments.mdp.experiment.run_controllers`.

    Returns:
        Columns ``mean``, ``low`` (5% quantile of the runs) and ``high`` (95%), indexed by
        ``(controller, step)``.
    """
    error = curves.set_index(["controller", "step", "run"])["max_abs_error"]
    by_run = error.unstack("run")  # one row per (controller, step), one column per run
    return pd.DataFrame(
        {
            "mean": error.groupby(["controller", "step"]).mean(),
            "low": by_run.quantile(0.05, axis=1),
            "high": by_run.quantile(0.95, axis=1),
        }
    )


def dp_table(dp: dict[str, Any]) -> pd.DataFrame:
    """``Q*``, ``V*`` and ``pi*`` of both DP methods, one row per state and action.

    Args:
        dp: The output of :func:`~priorlab.experiments.mdp.experiment.solve_dp`.

    Returns:
        Columns ``state``, ``action``, ``q_star_value_iteration``, ``q_star_policy_iteration``,
        ``v_star``, ``pi_star``.
    """
    vi, pi = dp["value_iteration"], dp["policy_iteration"]
    n_states, n_actions = vi.q.shape
    rows = [
        {
            "state": s,
            "action": a,
            "q_star_value_iteration": vi.q[s, a],
            "q_star_policy_iteration": pi.q[s, a],
            "v_star": vi.v[s],
            "pi_star": int(vi.policy[s]),
        }
        for s in range(n_states)
        for a in range(n_actions)
    ]
    return pd.DataFrame(rows)


def summary_dict(
    dp: dict[str, Any], curves: pd.DataFrame, config: QLearningConfig
) -> dict[str, Any]:
    """The experiment's summary: the DP solution and where Q-learning ended, per controller.

    Args:
        dp: The output of :func:`~priorlab.experiments.mdp.experiment.solve_dp`.
        curves: The output of :func:`~priorlab.experiments.mdp.experiment.run_controllers`.
        config: The learning parameters that made ``curves``.

    Returns:
        A JSON-ready dict (``summary.json``).
    """
    vi, pi = dp["value_iteration"], dp["policy_iteration"]
    final = curves[curves["step"] == curves["step"].max()]
    runs = int(curves["run"].nunique())
    return {
        "gamma": config.gamma,
        "v_star": vi.v.round(10).tolist(),
        "q_star": vi.q.round(10).tolist(),
        "pi_star": vi.policy.tolist(),
        "value_iteration_sweeps": vi.iterations,
        "policy_iteration_steps": pi.iterations,
        "dp_methods_agree": dp["agree"],
        "q_learning": {
            controller: {
                "runs": runs,
                "steps": config.steps,
                "final_max_abs_error_mean": float(part["max_abs_error"].mean()),
                "final_max_abs_error_max": float(part["max_abs_error"].max()),
                "final_greedy_is_optimal_runs": int(part["greedy_is_optimal"].sum()),
            }
            for controller, part in final.groupby("controller", sort=False)
        },
        "config": asdict(config),
    }


def _draw_band(ax: Any, curves: pd.DataFrame, runs: int) -> None:
    """Each controller's mean over runs, and the 5-95% band of the runs if there are several."""
    stats = summarise(curves).reset_index()
    stats = stats[stats["step"] > 0]
    for controller, part in stats.groupby("controller", sort=False):
        ax.plot(part["step"], part["mean"], label=f"{controller} controller (mean of {runs})")
        if runs > 1:
            ax.fill_between(
                part["step"], part["low"], part["high"], alpha=0.2, label="5-95% of runs"
            )


def _draw_each_run(ax: Any, curves: pd.DataFrame, runs: int) -> None:
    """Every run as a thin line, each controller's mean over runs bold."""
    curves = curves[curves["step"] > 0]
    for i, (controller, part) in enumerate(curves.groupby("controller", sort=False)):
        color = f"C{i}"
        for _, run in part.groupby("run"):
            ax.plot(run["step"], run["max_abs_error"], color=color, lw=0.7, alpha=0.4)
        mean = part.groupby("step")["max_abs_error"].mean()
        ax.plot(mean.index, mean.to_numpy(), color=color, lw=2.2, label=f"{controller}: mean")
    ax.plot([], [], color="grey", lw=0.7, alpha=0.6, label=f"thin: each of the {runs} runs")


def figure_convergence(curves: pd.DataFrame, title: str | None = None, each_run: bool = False):
    """Q-learning approaching ``Q*`` under both controllers, on log-log axes.

    Lines are the mean of ``max |Q - Q*|`` over runs. Around them, either a shaded band spans
    the 5-95% range of the runs (drawn only when there is more than one run), or, with
    ``each_run``, every run is drawn as a thin line: for a handful of runs, where a percentile
    band would claim more than the runs can show. The first record (step 0) is left out so
    that the step axis can be logarithmic.

    Args:
        curves: The output of :func:`~priorlab.experiments.mdp.experiment.run_controllers`.
        title: Figure title (a default is used if ``None``).
        each_run: Draw every run (thin) instead of the 5-95% band.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    runs = curves["run"].nunique()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    (_draw_each_run if each_run else _draw_band)(ax, curves, runs)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("learning steps")
    ax.set_ylabel("max |Q - Q*|")
    ax.set_title(title or "Q-learning on the three-state MDP converges to Q*")
    ax.legend()
    fig.tight_layout()
    return fig


def figure_convergence_runs(curves: pd.DataFrame, title: str | None = None):
    """Q-learning approaching ``Q*``: every run as a thin line, the mean of the runs bold.

    :func:`figure_convergence` with ``each_run=True`` (notebook 01 runs 4 per controller).

    Args:
        curves: The output of :func:`~priorlab.experiments.mdp.experiment.run_controllers`.
        title: Figure title (a default is used if ``None``).

    Returns:
        The matplotlib Figure.
    """
    return figure_convergence(curves, title, each_run=True)
