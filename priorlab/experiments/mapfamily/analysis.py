"""Analysis of the map-family study: per-map ratios, the family's summary, its two figures.

Per map and agent, the *censored mean* of the convergence steps (a run that did not converge
within its budget counted at its budget: :func:`priorlab.stats.censored_steps`, a floor on the
true mean); per map, the ratio TRA / SBA of those means. Over the maps of a size: the median
ratio, with a percentile bootstrap interval over maps; and the *size effect*, the 25x25 median
ratio over the 10x10 one, bootstrapped with the maps of each size resampled apart. A study of
other sizes (``--sizes``) also gets the *size trend*: the same ratio between each size and the
next larger one.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.stats import bootstrap_ci, censored_steps

from .sweep import RATIO_AROUND, SIZES, TOLERANCE, size_counts

__all__ = [
    "FEATURES",
    "per_map",
    "map_tails",
    "meets_paper",
    "size_effect",
    "size_trend",
    "summarise",
    "figure_ratios",
    "figure_features",
]

#: Map features set against the ratio (see :func:`~.experiment.map_features`).
FEATURES = {
    "optimal": "shortest S-G path (actions)",
    "excess": "path added by obstacles (actions)",
    "line_obstacles": "obstacle cells on the straight S-G line",
}


def per_map(runs: pd.DataFrame, sba: str = "SBA", tolerance: bool = False) -> pd.DataFrame:
    """One row per map: both agents' censored means, censored runs and the ratio.

    Args:
        runs: The study's runs (:func:`~priorlab.experiments.mapfamily.run_family`).
        sba: Which skill-based agent: ``"SBA"`` (GH at temperature 1) or ``"SBA-T"`` (axis 1).
        tolerance: Use the second axis's criterion (within :data:`~.sweep.TOLERANCE` of
            optimal) instead of the exact one.

    Returns:
        Columns ``size, map, tra_mean, sba_mean, tra_censored, sba_censored, ratio``.
    """
    step, converged = ("convergence_step", "converged")
    if tolerance:
        step, converged = ("convergence_step_tol", "converged_tol")
    frame = runs[runs["agent"].isin(["TRA", sba])].copy()
    criterion = pd.DataFrame({"convergence_step": frame[step], "steps_taken": frame["steps_taken"]})
    frame["steps"] = censored_steps(criterion)
    frame["censored"] = ~frame[converged]
    table = frame.groupby(["size", "map", "agent"], sort=False).agg(
        mean=("steps", "mean"), censored=("censored", "sum")
    )
    wide = table.unstack("agent")
    out = pd.DataFrame(
        {
            "tra_mean": wide[("mean", "TRA")],
            "sba_mean": wide[("mean", sba)],
            "tra_censored": wide[("censored", "TRA")].astype(int),
            "sba_censored": wide[("censored", sba)].astype(int),
        }
    ).reset_index()
    out["ratio"] = out["tra_mean"] / out["sba_mean"]
    return out


def map_tails(table: pd.DataFrame) -> dict[str, dict[str, Any]]:
    """Per size, how the agents' censored means spread over the maps, and the tails.

    Args:
        table: Output of :func:`per_map`.

    Returns:
        Per size: ``sba`` and ``tra`` (``(min, max)`` of the map means), ``spread`` (``max /
        min`` per agent), ``top`` (the map with the largest ratio), ``stuck`` (the maps on
        which some TRA run did not converge, largest ratio first: a DataFrame by map) and
        ``sba_censored`` (SBA runs that did not converge, over the maps).
    """
    out: dict[str, dict[str, Any]] = {}
    for size, g in table.groupby("size", sort=False):
        g = g.set_index("map")
        ranges = {
            k: (float(g[f"{k}_mean"].min()), float(g[f"{k}_mean"].max())) for k in ("sba", "tra")
        }
        out[size] = {
            **ranges,
            "spread": {k: hi / lo for k, (lo, hi) in ranges.items()},
            "top": int(g["ratio"].idxmax()),
            "stuck": g[g["tra_censored"] > 0].sort_values("ratio", ascending=False),
            "sba_censored": int(g["sba_censored"].sum()),
        }
    return out


def meets_paper(size: str, sba_mean: float, ratio: float, paper: dict[str, Any]) -> bool:
    """Whether one map's SBA mean and ratio both meet the paper's numbers for its size.

    A size the paper did not run has no numbers to meet (a summary gives ``None`` for it).

    The paper's relations are read as: ``<`` below the value, ``>`` above it, ``~`` within a
    factor :data:`~.sweep.RATIO_AROUND` of it (our reading of "~20x").

    Args:
        size: ``"10x10"`` or ``"25x25"``.
        sba_mean: The map's SBA censored mean.
        ratio: The map's TRA / SBA ratio.
        paper: The paper's facts (:func:`priorlab.paper.paper_facts`).
    """
    facts = paper["gridworld"]["sizes"][size]

    def holds(value: float, fact: dict[str, Any]) -> bool:
        target, relation = float(fact["value"]), fact["relation"]
        if relation == "<":
            return value < target
        if relation == ">":
            return value > target
        return target / RATIO_AROUND <= value <= target * RATIO_AROUND

    return holds(sba_mean, facts["SBA_convergence_steps"]) and holds(ratio, facts["ratio"])


def size_effect(
    small: np.ndarray, large: np.ndarray, rng: np.random.Generator, n_boot: int = 2000
) -> dict[str, Any]:
    """The large world's median ratio over the small one's, with a bootstrap interval.

    Args:
        small: Per-map ratios of the smaller size.
        large: Per-map ratios of the larger size.
        rng: Generator of the resamples (each size resampled apart, maps with replacement).
        n_boot: Resamples.

    Returns:
        ``{"ratio_of_median_ratios", "ci95"}``; a value above 1 means the skills' advantage
        grows with the state space, as the paper says.
    """
    small, large = np.asarray(small, dtype=float), np.asarray(large, dtype=float)
    point = float(np.median(large) / np.median(small))
    a = small[rng.integers(0, small.size, size=(n_boot, small.size))]
    b = large[rng.integers(0, large.size, size=(n_boot, large.size))]
    boot = np.median(b, axis=1) / np.median(a, axis=1)
    return {
        "ratio_of_median_ratios": point,
        "ci95": [float(np.quantile(boot, 0.025)), float(np.quantile(boot, 0.975))],
    }


def _sizes_entry(table: pd.DataFrame, rng: np.random.Generator, n_boot: int) -> dict[str, Any]:
    """Per size: the median ratio and its interval, the agents' median means."""
    out: dict[str, Any] = {}
    for size, g in table.groupby("size", sort=False):
        low, high = bootstrap_ci(g["ratio"], rng, n_boot, statistic=np.median)
        out[size] = {
            "ratio_median": float(g["ratio"].median()),
            "ratio_ci95": [low, high],
            "sba_mean_median": float(g["sba_mean"].median()),
            "tra_mean_median": float(g["tra_mean"].median()),
        }
    return out


def _size_effect_of(table: pd.DataFrame, rng: np.random.Generator, n_boot: int) -> Any:
    sizes = list(dict.fromkeys(table["size"]))
    if "10x10" not in sizes or "25x25" not in sizes:
        return None
    ratios = {size: table.loc[table["size"] == size, "ratio"].to_numpy() for size in sizes}
    return size_effect(ratios["10x10"], ratios["25x25"], rng, n_boot)


def size_trend(
    table: pd.DataFrame, rng: np.random.Generator, n_boot: int = 2000
) -> dict[str, Any] | None:
    """The size effect from each size to the next larger one (in interior cells).

    Args:
        table: :func:`per_map`'s rows.
        rng: Generator of the resamples.
        n_boot: Resamples per interval.

    Returns:
        ``{"SMALL->LARGE": size_effect(...)}`` per neighbouring pair, or ``None`` when the
        study has only the paper's two sizes (whose effect is ``size_effect``) or one size.
    """
    sizes = list(dict.fromkeys(table["size"]))
    if len(sizes) < 2 or set(sizes) <= set(SIZES):
        return None
    ordered = sorted(sizes, key=lambda k: (size_counts(k)[0] - 2) * (size_counts(k)[1] - 2))
    ratios = {size: table.loc[table["size"] == size, "ratio"].to_numpy() for size in sizes}
    return {
        f"{a}->{b}": size_effect(ratios[a], ratios[b], rng, n_boot)
        for a, b in zip(ordered, ordered[1:], strict=False)
    }


def summarise(
    runs: pd.DataFrame,
    maps: pd.DataFrame,
    paper: dict[str, Any],
    rng: np.random.Generator,
    n_boot: int = 2000,
) -> dict[str, Any]:
    """The study's summary: per size, the size effect, both sensitivity axes, the features.

    Args:
        runs: The runs (:func:`~priorlab.experiments.mapfamily.run_family`).
        maps: The maps' rows.
        paper: The paper's facts.
        rng: Generator of every bootstrap resample.
        n_boot: Resamples per interval.

    Returns:
        Per size (``"10x10"``, ``"25x25"``): ``maps``, ``runs_per_map``, ``ratio_median``,
        ``ratio_ci95``, ``sba_mean_median``, ``tra_mean_median``, ``maps_matching_paper``,
        ``ratio_range``, ``censored_runs`` (per agent), ``feature_correlation`` (Spearman's
        rho of the ratio with each of :data:`FEATURES`) and ``features_median``; then
        ``size_effect`` (``ratio_of_median_ratios``, ``ci95``; ``None`` without both paper
        sizes), ``sensitivity``, the same per-size numbers and size effect under each axis,
        and with other sizes ``size_trend`` (:func:`size_trend`). ``maps_matching_paper`` is
        ``None`` for a size the paper did not run.
    """
    table = per_map(runs)
    summary: dict[str, Any] = _sizes_entry(table, rng, n_boot)
    features = table.merge(maps, on=["size", "map"])
    for size, entry in summary.items():
        g = features[features["size"] == size]
        r = runs[runs["size"] == size]
        entry["maps"] = int(len(g))
        entry["runs_per_map"] = int(r.groupby(["map", "agent"]).size().max())
        pairs = zip(g["sba_mean"], g["ratio"], strict=True)
        entry["maps_matching_paper"] = (
            int(sum(meets_paper(size, s, q, paper) for s, q in pairs))
            if size in paper["gridworld"]["sizes"]
            else None
        )
        entry["ratio_range"] = [float(g["ratio"].min()), float(g["ratio"].max())]
        entry["censored_runs"] = {
            agent: int((~a["converged"]).sum()) for agent, a in r.groupby("agent", sort=False)
        }
        entry["feature_correlation"] = {name: _spearman(g["ratio"], g[name]) for name in FEATURES}
        entry["features_median"] = {name: float(g[name].median()) for name in FEATURES}
        entry["gh_temperature_relative_median"] = float(g["gh_temperature_relative"].median())
    summary["size_effect"] = _size_effect_of(table, rng, n_boot)
    sensitivity: dict[str, Any] = {}
    for axis, kwargs in (
        ("gh_temperature_relative", {"sba": "SBA-T"}),
        ("tolerance", {"tolerance": True}),
    ):
        axis_table = per_map(runs, **kwargs)
        entry = _sizes_entry(axis_table, rng, n_boot)
        entry["size_effect"] = _size_effect_of(axis_table, rng, n_boot)
        sensitivity[axis] = entry
    sensitivity["tolerance"]["tolerance"] = TOLERANCE
    summary["sensitivity"] = sensitivity
    trend = size_trend(table, rng, n_boot)  # drawn last: the paper's study's numbers unchanged
    if trend is not None:
        if "10x10->25x25" in trend and summary["size_effect"] is not None:
            trend["10x10->25x25"] = summary["size_effect"]  # one interval for one quantity
        summary["size_trend"] = trend
    return summary


def _spearman(x: pd.Series, y: pd.Series) -> float | None:
    """Spearman's rank correlation, ``None`` when either side is constant."""
    if x.nunique() < 2 or y.nunique() < 2:
        return None
    return float(x.rank().corr(y.rank()))


def figure_ratios(
    table: pd.DataFrame, paper: dict[str, Any], single: dict[str, float] | None = None
) -> Any:
    """The distribution of the per-map ratios per size, beside the paper's and our one map's.

    Args:
        table: :func:`per_map`'s rows.
        paper: The paper's facts (its ratio per size is drawn as a line).
        single: Our single-map ratio per size (``priorlab reproduce gridworld``), if known.

    Returns:
        The matplotlib figure.
    """
    import matplotlib.pyplot as plt

    sizes = list(dict.fromkeys(table["size"]))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, size in enumerate(sizes):
        ratios = np.sort(table.loc[table["size"] == size, "ratio"].to_numpy())
        offsets = np.linspace(-0.18, 0.18, ratios.size) if ratios.size > 1 else np.zeros(1)
        ax.scatter(k + offsets, ratios, s=14, color="tab:blue", alpha=0.7, zorder=3)
        ax.hlines(np.median(ratios), k - 0.28, k + 0.28, color="black", lw=2, zorder=4)
        fact = paper["gridworld"]["sizes"].get(size, {}).get("ratio")
        if fact is not None:
            ax.hlines(fact["value"], k - 0.4, k + 0.4, color="tab:red", ls="--", lw=1.5, zorder=2)
            ax.annotate(
                f"paper {fact['relation']}{fact['value']:g}x",
                (k + 0.42, fact["value"]),
                color="tab:red",
                va="center",
                fontsize=8,
            )
        if single and size in single and single[size] is not None:
            ax.scatter([k], [single[size]], marker="*", s=160, color="tab:orange", zorder=5)
    ax.set_xticks(range(len(sizes)), [f"{s}\n({(table['size'] == s).sum()} maps)" for s in sizes])
    ax.set_xlim(-0.6, len(sizes) - 0.1)
    ax.set_yscale("log")
    ax.set_ylabel("TRA / SBA, censored mean steps to converge")
    star = ", our one map (star)" if single else ""
    ax.set_title(f"Per-map ratio (dots), median (black), paper (red){star}", fontsize=10)
    fig.tight_layout()
    return fig


def figure_features(table: pd.DataFrame, maps: pd.DataFrame) -> Any:
    """The per-map ratio against each of :data:`FEATURES`, one panel each, sizes in colour.

    Args:
        table: :func:`per_map`'s rows.
        maps: The maps' rows (their features).

    Returns:
        The matplotlib figure.
    """
    import matplotlib.pyplot as plt

    data = table.merge(maps, on=["size", "map"])
    fig, axes = plt.subplots(1, len(FEATURES), figsize=(11, 3.6), sharey=True)
    colours = {"10x10": "tab:green", "25x25": "tab:purple"}
    for ax, (name, label) in zip(axes, FEATURES.items(), strict=True):
        for size, g in data.groupby("size", sort=False):
            ax.scatter(g[name], g["ratio"], s=14, color=colours.get(size), label=size, alpha=0.8)
        ax.set_xlabel(label)
        ax.set_yscale("log")
    axes[0].set_ylabel("TRA / SBA ratio")
    axes[0].legend(fontsize=8)
    fig.suptitle("What a map's ratio depends on")
    fig.tight_layout()
    return fig
