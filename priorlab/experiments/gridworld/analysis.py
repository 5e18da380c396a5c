"""Analysis of the grid-world results: convergence, learning curves, the summary, Fig. 14.

Every function takes the tidy DataFrame of
:func:`~priorlab.experiments.gridworld.experiment.run_experiment` (or the summary made from it)
and returns a DataFrame, a dict, text or a matplotlib Figure; nothing here runs an agent.

* :func:`convergence_step` -- the one definition of *converged*; :func:`convergence_table` applies
  it to every run;
* :func:`learning_curves` -- mean steps to G per agent on a common grid, with a 95% band;
* :func:`summarise` -- the summary that ``summary.json`` holds; :func:`summary_table` and
  :func:`variant_text` set it out as tables;
* :func:`figure_14` -- the paper's Fig. 14; :func:`figure_converged` -- when each run converged.

The notebook's further pictures (skills and paths on a map, every run's convergence step, the
widget's curves) are in :mod:`priorlab.experiments.gridworld.figures`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.experiments.gridworld.loop import Setup
from priorlab.stats import censored_steps, normal_band

#: Each agent's colour in every figure; ``SBA*`` is a variant of the SBA with other weights,
#: temperature or skills (notebook 04's widget).
AGENT_COLOURS = {"TRA": "tab:red", "SBA": "tab:blue", "SBA*": "tab:green"}


def convergence_step(
    t: np.ndarray, steps: np.ndarray, optimal: int, tolerance: float = 0.0
) -> int | None:
    """The convergence step of one run: the first evaluation from which every later one is optimal.

    A run stopped at the certificate ends on an optimal evaluation, and every later one would
    be optimal too (package docstring), so its recorded series decides like a full one.

    Args:
        t: Learning steps of the evaluations, increasing.
        steps: Steps to G at those evaluations.
        optimal: The optimal path length.
        tolerance: 0 (the definition used everywhere): every later evaluation takes exactly
            ``optimal`` steps. Above 0 (the map-family study's second axis): at most
            ``floor((1 + tolerance) * optimal)`` steps.

    Returns:
        The learning step of that point, or ``None`` if the last evaluation is not optimal
        (the run did not converge within its budget).
    """
    t = np.asarray(t)
    if tolerance > 0.0:
        ok = np.asarray(steps) <= int(np.floor((1.0 + tolerance) * optimal))
    else:
        ok = np.asarray(steps) == optimal
    if ok.size == 0 or not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return int(t[0] if bad.size == 0 else t[bad[-1] + 1])


def convergence_table(results: pd.DataFrame) -> pd.DataFrame:
    """Apply :func:`convergence_step` to every run (all runs at once, tested equal to a loop).

    Args:
        results: Tidy results (columns ``world, agent, run, t, steps, optimal``).

    Returns:
        One row per world x agent x run, in the order the runs first appear:
        ``converged``, ``convergence_step`` (``NaN`` if the run did not converge) and
        ``steps_taken`` (the learning step of its last evaluation).
    """
    keys = ["world", "agent", "run"]
    group = results.groupby(keys, sort=False).ngroup().to_numpy()
    t_all = results["t"].to_numpy()
    order = np.lexsort((t_all, group))  # by run, then by learning step
    g, t = group[order], t_all[order]
    ok = results["steps"].to_numpy()[order] == results["optimal"].to_numpy()[order]
    n = len(order)
    starts = np.flatnonzero(np.r_[True, g[1:] != g[:-1]]) if n else np.zeros(0, dtype=int)
    ends = np.r_[starts[1:], n] if n else starts
    # The last evaluation that was not optimal, per run (-1 if every one was).
    last_bad = np.maximum.reduceat(np.where(ok, -1, np.arange(n)), starts) if n else starts
    converged = ok[ends - 1] if n else np.zeros(0, dtype=bool)
    first_good = np.where(last_bad < starts, starts, last_bad + 1)
    step = np.where(converged, t[np.minimum(first_good, np.maximum(ends - 1, 0))], 0)
    first_rows = results.iloc[order[starts]] if n else results.iloc[:0]
    return pd.DataFrame(
        {
            "world": first_rows["world"].to_numpy(),
            "agent": first_rows["agent"].to_numpy(),
            "run": first_rows["run"].to_numpy(),
            "converged": converged.astype(bool),
            "convergence_step": np.where(converged, step.astype(float), np.nan),
            "steps_taken": t[ends - 1].astype(int) if n else np.zeros(0, dtype=int),
        }
    )


def learning_curves(results: pd.DataFrame, world: str, every: int = 250) -> pd.DataFrame:
    """Mean steps-to-goal per agent on a common grid of learning steps, with a 95% band.

    A run stopped at the certificate counts as optimal for every later point (that is what
    the certificate proves); a run that used its whole budget ends the grid there. The band
    is the normal one, mean -+ Z95 sd / sqrt(runs) (:func:`priorlab.stats.normal_band`).

    Args:
        results: Tidy results.
        world: Which world.
        every: Learning steps between the grid's points (the evaluations' spacing).

    Returns:
        Columns ``agent, t, mean, low, high, runs``.
    """
    sub = results[results["world"] == world]
    t_max = int(sub["t"].max())
    grid = np.arange(0, t_max + every, every)
    out = []
    for agent, g in sub.groupby("agent", sort=False):
        mat = np.full((g["run"].nunique(), grid.size), np.nan)
        for i, (_, r) in enumerate(g.groupby("run")):
            idx = (r["t"].to_numpy() // every).astype(int)
            mat[i, idx] = r["steps"].to_numpy()
            last = idx.max()
            if bool(r["certified"].iloc[0]):
                mat[i, last + 1 :] = r["optimal"].iloc[0]
        n = np.sum(~np.isnan(mat), axis=0)
        mean = np.nanmean(np.where(n > 0, mat, 0.0), axis=0)
        sd = np.nanstd(np.where(n > 0, mat, 0.0), axis=0, ddof=1) if mat.shape[0] > 1 else 0.0
        low, high = normal_band(mean, sd, n)
        out.append(
            pd.DataFrame(
                {"agent": agent, "t": grid, "mean": mean, "low": low, "high": high, "runs": n}
            )
        )
    return pd.concat(out, ignore_index=True)


def summarise(results: pd.DataFrame, setups: dict[str, Setup] | None = None) -> dict[str, Any]:
    """Summary per world and agent: runs, converged runs, mean and median convergence step.

    ``ratio_mean`` is the TRA mean over the SBA mean (over converged runs); when some TRA runs
    did not converge it understates the gap (``ratio_is_lower_bound``). ``ratio_mean_floor``
    counts a run that did not converge as converging at its last step (a floor on its true
    step); ``ratio_median`` compares medians, which a few very slow runs do not dominate.

    Args:
        results: Tidy results.
        setups: The worlds' setups, to add their cell and pair counts and goal homing's
            learning steps (optional).

    Returns:
        World -> its entry: ``optimal_path_length``, one dict per agent (``runs``,
        ``converged_runs``, ``convergence_steps_mean``/``median``/``max`` over converged runs,
        the censored ``convergence_steps_mean_floor``, ``budget_steps_max``) and the ratios.
    """
    conv = convergence_table(results)
    summary: dict[str, Any] = {}
    for world, g in conv.groupby("world", sort=False):
        entry: dict[str, Any] = {
            "optimal_path_length": int(results.loc[results["world"] == world, "optimal"].iloc[0])
        }
        if setups and world in setups:
            entry["free_cells"] = setups[world].world.free_cells
            entry["reachable_pairs"] = setups[world].world.reachable_pairs()
            entry["goal_homing_learning_steps"] = setups[world].gh_steps
        for agent, a in g.groupby("agent", sort=False):
            c = a.loc[a["converged"], "convergence_step"]
            entry[agent] = {
                "runs": int(len(a)),
                "converged_runs": int(a["converged"].sum()),
                "convergence_steps_mean": None if c.empty else float(c.mean()),
                "convergence_steps_median": None if c.empty else float(c.median()),
                "convergence_steps_max": None if c.empty else float(c.max()),
                # runs that did not converge counted as converging at their last step: a floor
                "convergence_steps_mean_floor": float(censored_steps(a).mean()),
                "budget_steps_max": int(a["steps_taken"].max()),
            }
        tra, sba = entry.get("TRA"), entry.get("SBA")
        if tra and sba and tra["convergence_steps_mean"] and sba["convergence_steps_mean"]:
            entry["ratio_mean"] = tra["convergence_steps_mean"] / sba["convergence_steps_mean"]
            entry["ratio_is_lower_bound"] = tra["converged_runs"] < tra["runs"]
            entry["ratio_median"] = (
                tra["convergence_steps_median"] / sba["convergence_steps_median"]
            )
            entry["ratio_mean_floor"] = (
                tra["convergence_steps_mean_floor"] / sba["convergence_steps_mean_floor"]
            )
        summary[world] = entry
    return summary


def summary_table(summary: dict[str, Any]) -> pd.DataFrame:
    """Per world (columns): each agent's censored mean, converged runs and the ratios.

    Args:
        summary: Output of :func:`summarise`.

    Returns:
        Rows ``TRA censored mean, TRA converged, SBA censored mean, SBA converged, ratio of
        means, ratio of medians``, one column per world. The censored mean counts a run that did
        not converge at its budget; the ratio of means is over converged runs, as in
        ``summarise``.
    """
    rows: dict[str, dict[str, float]] = {}
    for world, v in summary.items():
        rows[world] = {
            "TRA censored mean": v["TRA"]["convergence_steps_mean_floor"],
            "TRA converged": v["TRA"]["converged_runs"],
            "SBA censored mean": v["SBA"]["convergence_steps_mean_floor"],
            "SBA converged": v["SBA"]["converged_runs"],
            "ratio of means": v.get("ratio_mean", np.nan),
            "ratio of medians": v.get("ratio_median", np.nan),
        }
    return pd.DataFrame(rows)


def variant_text(variant: pd.DataFrame, baseline: pd.DataFrame) -> str:
    """A small table: per agent, runs converged, median and censored mean convergence step.

    Args:
        variant: Tidy results of the variant (agent ``"SBA*"``).
        baseline: Tidy results of the TRA and the default SBA.

    Returns:
        The table as text, one line per agent (``TRA``, ``SBA``, ``SBA*``).
    """
    conv = convergence_table(
        pd.concat([baseline.assign(world="v"), variant.assign(world="v")], ignore_index=True)
    )
    lines = [f"{'agent':6s} {'converged':>10s} {'median steps':>13s} {'censored mean':>14s}"]
    for agent, c in conv.groupby("agent", sort=False):
        done = int(c["converged"].sum())
        median = c.loc[c["converged"], "convergence_step"].median()
        mean = censored_steps(c).mean()
        med = "-" if np.isnan(median) else f"{median:,.0f}"
        lines.append(f"{agent:6s} {f'{done}/{len(c)}':>10s} {med:>13s} {mean:>14,.0f}")
    lines.append("censored mean: a run that did not converge counts at its budget (a floor).")
    return "\n".join(lines)


def figure_14(results: pd.DataFrame, world: str, log: bool = True) -> Any:
    """Fig. 14: mean steps to G of the greedy policy vs learning steps, TRA and SBA, 95% band.

    Args:
        results: Output of :func:`~priorlab.experiments.gridworld.experiment.run_experiment`.
        world: Which world (``"10x10"``).
        log: Log scales on both axes (the 25x25 TRA needs them).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    curves = learning_curves(results, world)
    optimal = int(results.loc[results["world"] == world, "optimal"].iloc[0])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for agent, c in curves.groupby("agent", sort=False):
        if log:
            c = c[c["t"] > 0]  # the evaluation before any learning has no place on a log axis
        x = c["t"].to_numpy()
        colour = AGENT_COLOURS.get(agent)
        ax.plot(x, c["mean"], label=agent, color=colour)
        ax.fill_between(x, c["low"].clip(lower=optimal), c["high"], alpha=0.2, color=colour)
    ax.axhline(optimal, color="k", lw=0.8, ls="--", label=f"optimal ({optimal} steps)")
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("learning steps" + (" (log scale)" if log else ""))
    ax.set_ylabel("steps to goal of the greedy policy")
    n = results[results["world"] == world].groupby("agent")["run"].nunique().max()
    ax.set_title(f"Fig. 14 ({world}): mean over {n} runs, 95% band")
    ax.legend()
    fig.tight_layout()
    return fig


def figure_converged(results: pd.DataFrame, world: str) -> Any:
    """Fraction of runs converged (by the one definition) against learning steps, per agent.

    Shows what a mean hides: the tabula rasa agent's heavy tail of very slow runs.

    Args:
        results: Tidy results.
        world: Which world.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    conv = convergence_table(results[results["world"] == world])
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for agent, c in conv.groupby("agent", sort=False):
        steps = np.sort(c["convergence_step"].dropna().to_numpy())
        frac = np.arange(1, steps.size + 1) / len(c)
        ax.step(
            np.r_[steps, c["steps_taken"].max()],
            np.r_[frac, frac[-1] if frac.size else 0],
            where="post",
            label=f"{agent} ({steps.size}/{len(c)} converged)",
            color=AGENT_COLOURS.get(agent),
        )
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("learning steps (log scale)")
    ax.set_ylabel("fraction of runs converged")
    ax.set_title(f"{world}: when each run converged")
    ax.legend(loc="lower right")
    fig.tight_layout()
    return fig
