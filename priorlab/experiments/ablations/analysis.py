"""Analysis of the ablations: DataFrame in, summary, table or statistic out; nothing runs here.

:func:`convergence` turns the runs' rows into one row per run (the grid-world experiment's
definition of convergence); :func:`convergence_stats` and :func:`sweep_stats` give each group's
mean, median, censored mean and bootstrap interval (:func:`priorlab.stats.bootstrap_ci`, the
censored steps of :func:`priorlab.stats.censored_steps`); :func:`speedup_table` and
:func:`with_censored_medians` set each condition beside the reference; :func:`summarise` makes
``summary.json``'s entries.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.experiments import gridworld as gw
from priorlab.stats import bootstrap_ci, censored_steps

__all__ = [
    "convergence",
    "convergence_stats",
    "convergence_stats_seeded",
    "sweep_stats",
    "sweep_stats_seeded",
    "speedup_table",
    "with_censored_medians",
    "summarise",
    "intervals_overlap",
    "saving_shares",
    "weight_sweep_facts",
]

#: The columns of :func:`convergence_stats` after ``world, condition``.
_STATS_COLUMNS = ("runs", "converged_runs", "mean", "median", "ci_low", "ci_high", "censored_mean")
#: The columns of :func:`sweep_stats` after ``world, condition`` and the swept column.
_SWEEP_COLUMNS = ("runs", "converged_runs", "censored_mean", "ci_low", "ci_high")


def _condition_column(frame: pd.DataFrame) -> str:
    """The column naming the condition: ``condition``, or the grid-world experiment's ``agent``."""
    return "condition" if "condition" in frame else "agent"


def convergence(results: pd.DataFrame) -> pd.DataFrame:
    """One row per world x condition x run: ``converged``, ``convergence_step`` (gridworld's).

    Uses :func:`priorlab.experiments.gridworld.convergence_table`, the one definition.

    Args:
        results: Rows of :func:`~priorlab.experiments.ablations.run_conditions`.

    Returns:
        Columns ``world, condition, run, converged, convergence_step, steps_taken``.
    """
    table = gw.convergence_table(results.rename(columns={"condition": "agent"}))
    return table.rename(columns={"agent": "condition"})


def _run_summary(runs: pd.DataFrame) -> dict[str, Any]:
    """The convergence of a group of runs (rows of :func:`convergence`).

    ``runs``, ``converged_runs``, ``mean`` and ``median`` of the convergence step over the
    converged runs (NaN if none converged) and ``censored_mean`` (a run that did not converge
    counted at the steps it used: a lower bound on the true mean).
    """
    converged = runs.loc[runs["converged"], "convergence_step"]
    return {
        "runs": int(len(runs)),
        "converged_runs": int(runs["converged"].sum()),
        "mean": float(converged.mean()) if len(converged) else float("nan"),
        "median": float(converged.median()) if len(converged) else float("nan"),
        "censored_mean": float(censored_steps(runs).mean()),
    }


def _bootstrap_table(
    conv: pd.DataFrame,
    by: tuple[str, ...],
    columns: tuple[str, ...],
    censored: bool,
    rng: np.random.Generator | None,
    seed: int = 0,
) -> pd.DataFrame:
    """:func:`_run_summary` and a 95% bootstrap interval per world x condition (x ``by``).

    The interval is of the mean of the censored steps (``censored``) or of the converged runs'
    steps; its resamples come from ``rng``, or, if ``rng`` is None, from a fresh
    ``default_rng(seed)`` in every group.
    """
    keys = ("world", "condition", *by)
    rows = []
    for group, runs in conv.groupby(["world", _condition_column(conv), *by], sort=False):
        sample = (
            censored_steps(runs) if censored else runs.loc[runs["converged"], "convergence_step"]
        )
        low, high = bootstrap_ci(sample, np.random.default_rng(seed) if rng is None else rng)
        row = {**dict(zip(keys, group, strict=True)), **_run_summary(runs)}
        rows.append({**row, "ci_low": low, "ci_high": high})
    return pd.DataFrame(rows, columns=[*keys, *columns])


def convergence_stats(conv: pd.DataFrame, rng: np.random.Generator) -> pd.DataFrame:
    """Mean, median and 95% bootstrap interval of the convergence step per world x condition.

    Args:
        conv: Output of :func:`convergence` (a ``condition`` or ``agent`` column).
        rng: Generator of the bootstrap.

    Returns:
        Columns ``world, condition, runs, converged_runs, mean, median, ci_low, ci_high``
        (over converged runs) and ``censored_mean`` (a run that did not converge counted at the
        steps it used: a lower bound on the true mean).
    """
    return _bootstrap_table(conv, (), _STATS_COLUMNS, False, rng)


def convergence_stats_seeded(conv: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """:func:`convergence_stats` with each group's bootstrap drawn from a fresh generator.

    Every world x condition gets its own ``default_rng(seed)``, so the interval of a group
    depends only on its runs, not on which groups come before it in the table: the same runs
    get the same interval in every table (e.g. :func:`sweep_stats_seeded` of a sweep that
    repeats a condition, where every run converged).

    Args:
        conv: Output of :func:`convergence` (a ``condition`` or ``agent`` column).
        seed: Seed of every group's generator.

    Returns:
        The columns of :func:`convergence_stats`.
    """
    return _bootstrap_table(conv, (), _STATS_COLUMNS, False, None, seed)


def sweep_stats(table: pd.DataFrame, x: str, rng: np.random.Generator) -> pd.DataFrame:
    """Censored mean and its 95% bootstrap interval per world x condition x swept value.

    The censored mean counts a run that did not converge at the steps it used (its budget), as
    in :func:`convergence_stats`; the interval is :func:`~priorlab.stats.bootstrap_ci` of those
    per-run values.

    Args:
        table: A convergence table with a column ``x`` (e.g. from
            :func:`~priorlab.experiments.ablations.temperature_sweep`).
        x: The swept column (``"temperature"``).
        rng: Generator of the bootstrap.

    Returns:
        Columns ``world, condition, x, runs, converged_runs, censored_mean, ci_low, ci_high``.
    """
    return _bootstrap_table(table, (x,), _SWEEP_COLUMNS, True, rng)


def sweep_stats_seeded(table: pd.DataFrame, x: str, seed: int = 0) -> pd.DataFrame:
    """:func:`sweep_stats` with each group's bootstrap drawn from a fresh ``default_rng(seed)``.

    The interval of a world x condition x swept value then depends only on its runs, as in
    :func:`convergence_stats_seeded`: the same runs get the same interval in both tables.

    Args:
        table: A convergence table with a column ``x`` (e.g. from
            :func:`~priorlab.experiments.ablations.temperature_sweep`).
        x: The swept column (``"temperature"``, ``"rule"``).
        seed: Seed of every group's generator.

    Returns:
        The columns of :func:`sweep_stats`.
    """
    return _bootstrap_table(table, (x,), _SWEEP_COLUMNS, True, None, seed)


def speedup_table(stats: pd.DataFrame, worlds: Any, reference: str = "TRA") -> pd.DataFrame:
    """:func:`convergence_stats` with each world's budget and each condition's speed-up.

    ``speedup = censored_mean(reference) / censored_mean(condition)`` in the same world: how
    many times fewer learning steps than the reference a condition needs (> 1 faster, < 1
    slower). Means over converged runs depend on the budget (a larger one lets slow runs
    converge and enter the mean), hence the ``budget`` column beside them. Where the reference
    did not always converge its censored mean is a lower bound, and so is the speed-up of a
    condition that always converged.

    Args:
        stats: Output of :func:`convergence_stats`.
        worlds: The worlds run (``WorldSpec`` s, for their budgets).
        reference: The condition to compare with (default TRA).

    Returns:
        Columns ``world, budget, condition, runs, converged_runs, mean, median,
        censored_mean, speedup`` (``speedup`` NaN where the world lacks the reference).
    """
    budgets = {spec.key: int(spec.budget) for spec in worlds}
    ref = stats[stats["condition"] == reference].set_index("world")["censored_mean"]
    out = stats.assign(
        budget=stats["world"].map(budgets),
        speedup=stats["world"].map(ref) / stats["censored_mean"],
    )
    cols = ["world", "budget", "condition", "runs", "converged_runs", "mean", "median"]
    return out[[*cols, "censored_mean", "speedup"]].reset_index(drop=True)


def with_censored_medians(
    table: pd.DataFrame, conv: pd.DataFrame, reference: str = "TRA"
) -> pd.DataFrame:
    """:func:`speedup_table` with each condition's censored median and the speed-up by it.

    The censored median is the median over all runs of a condition, a run that did not converge
    counted at the learning steps it used (its budget), as in the censored mean. Unlike a mean,
    it is the true median whenever more than half of the runs converged: the unconverged runs
    lie above it whatever their true convergence steps, so it does not depend on the budget
    (``median_exact``). Otherwise it is only a lower bound on the true median.
    ``speedup_median = censored_median(reference) / censored_median(condition)`` in the same
    world: > 1 faster than the reference in a typical run, < 1 slower. It is a lower bound
    where only the reference's median is a bound, an upper bound where only the condition's
    is, and NaN where both are (the reference's own row stays 1).

    Args:
        table: Output of :func:`speedup_table` (or :func:`convergence_stats`).
        conv: Output of :func:`convergence` for the same runs.
        reference: The condition to compare with (default TRA).

    Returns:
        ``table`` with the columns ``censored_median``, ``median_exact`` and
        ``speedup_median`` appended (``speedup_median`` NaN where the world lacks the
        reference).
    """
    key = _condition_column(conv)
    grouped = conv.assign(_steps=censored_steps(conv)).groupby(["world", key], sort=False)
    medians = grouped["_steps"].median()
    exact = grouped["converged"].sum() > grouped["converged"].size() / 2
    pairs = list(zip(table["world"], table["condition"], strict=True))
    median = pd.Series([float(medians[p]) for p in pairs], index=table.index)
    ref = {w: medians.get((w, reference), np.nan) for w in table["world"].unique()}
    ref_exact = {w: bool(exact.get((w, reference), False)) for w in ref}
    is_exact = pd.Series([bool(exact[p]) for p in pairs], index=table.index)
    speedup = table["world"].map(ref) / median
    unknown = ~is_exact & ~table["world"].map(ref_exact) & (table["condition"] != reference)
    return table.assign(
        censored_median=median,
        median_exact=is_exact,
        speedup_median=speedup.mask(unknown),
    )


def summarise(results: pd.DataFrame) -> dict[str, Any]:
    """Per world and condition: ``convergence_steps_mean``, ``converged_runs``, ``runs``, ...

    Means and medians are over converged runs (``None`` if none converged).
    ``convergence_steps_censored_mean`` counts a run that did not converge at the steps it used
    (its budget): a lower bound on the true mean, fair to compare across conditions.

    Args:
        results: Rows of :func:`~priorlab.experiments.ablations.run_conditions`.

    Returns:
        ``{world: {"optimal_path_length": ..., condition: {...}}}``, the entries of
        ``summary.json``.
    """
    conv = convergence(results)
    out: dict[str, Any] = {}
    for world, g in conv.groupby("world", sort=False):
        entry: dict[str, Any] = {
            "optimal_path_length": int(results.loc[results["world"] == world, "optimal"].iloc[0])
        }
        for cond, runs in g.groupby("condition", sort=False):
            summary = _run_summary(runs)
            none = summary["converged_runs"] == 0
            entry[cond] = {
                "convergence_steps_mean": None if none else summary["mean"],
                "convergence_steps_censored_mean": summary["censored_mean"],
                "convergence_steps_median": None if none else summary["median"],
                "converged_runs": summary["converged_runs"],
                "runs": summary["runs"],
                "budget_steps_max": int(runs["steps_taken"].max()),
            }
        out[world] = entry
    return out


def intervals_overlap(a: Any, b: Any) -> bool:
    """Whether two rows' 95% intervals (``ci_low``, ``ci_high``) overlap.

    Args:
        a: A row of a statistics table (a Series or a mapping).
        b: Another.

    Returns:
        ``True`` if they share a point; ``False`` if they do not, or if one has no interval.
    """
    return bool(a["ci_low"] <= b["ci_high"] and b["ci_low"] <= a["ci_high"])


def saving_shares(
    stats: pd.DataFrame, pair: str = "OA+GH", singles: tuple[str, ...] = ("OA", "GH")
) -> dict[str, dict[str, float] | None]:
    """Per world, each single skill's share of the learning steps the pair saves over TRA.

    ``(censored_mean(TRA) - censored_mean(single)) / (censored_mean(TRA) - censored_mean(pair))``.

    Args:
        stats: Output of :func:`convergence_stats` (with ``TRA``, ``pair`` and ``singles``).
        pair: The condition with both skills.
        singles: The single-skill conditions.

    Returns:
        ``{world: {single: share}}``; ``None`` for a world where the pair saves nothing.
    """
    c = stats.set_index(["world", "condition"])["censored_mean"]
    out: dict[str, dict[str, float] | None] = {}
    for world in dict.fromkeys(stats["world"]):
        saved = c[world, "TRA"] - c[world, pair]
        out[world] = (
            {k: float((c[world, "TRA"] - c[world, k]) / saved) for k in singles}
            if saved > 0
            else None
        )
    return out


def weight_sweep_facts(sweep: pd.DataFrame) -> dict[str, Any]:
    """What a weight sweep's heat map shows, as data (``w_0 = 1``, a full grid).

    Args:
        sweep: Output of :func:`~priorlab.experiments.ablations.weight_sweep`.

    Returns:
        ``best`` (the lowest censored mean) and ``ties`` (its ``(w_oa, w_gh)`` cells, in grid
        order), ``equal`` (the censored mean at ``(1, 1)``), ``worst_raise`` (the step up of one
        weight already above 0, to the next in the grid, that raises the censored mean most in
        proportion: ``(from_cell, to_cell)``, or ``None`` if none raises it), ``gh_alone``
        (the row ``w_oa = 0`` without its ``w_gh = 0`` cell, a Series by ``w_gh``) and
        ``gh_not_helping`` (the ``w_oa`` whose cell without GH is not slower than every cell of
        its row with GH).
    """
    m = sweep.set_index(["w_oa", "w_gh"])["censored_mean"]
    oas, ghs = sorted(set(sweep["w_oa"])), sorted(set(sweep["w_gh"]))
    steps_gh = [(b1, b2) for b1, b2 in zip(ghs, ghs[1:], strict=False) if b1 > 0]
    steps_oa = [(a1, a2) for a1, a2 in zip(oas, oas[1:], strict=False) if a1 > 0]
    raises = [((a, b1), (a, b2)) for a in oas for b1, b2 in steps_gh]
    raises += [((a1, b), (a2, b)) for b in ghs for a1, a2 in steps_oa]
    worse = [(m[hi] / m[lo], lo, hi) for lo, hi in raises if m[hi] > m[lo]]
    return {
        "best": float(m.min()),
        "ties": [k for k, v in m.items() if v == m.min()],
        "equal": float(m[1.0, 1.0]),
        "worst_raise": max(worse)[1:] if worse else None,
        "gh_alone": m[0.0].drop(0.0),
        "gh_not_helping": [a for a in oas if not (m[a, 0.0] > m[a].drop(0.0)).all()],
    }
