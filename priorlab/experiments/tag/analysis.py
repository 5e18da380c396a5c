"""Reading the tag experiment's rows (Sec. 4.1.3): the summary, its statistics and the figures.

Every function takes the rows of :func:`~priorlab.experiments.tag.run_experiment` (or of
:func:`~priorlab.experiments.tag.compare_curriculum`, :func:`~priorlab.experiments.tag.sensitivity`)
and runs no agent:

* :func:`summarise`: P(score) per method (mean over seeds, its t interval over seeds, the Wilson
  interval of the pooled games), the simulated learning days, and the paired difference over
  seeds with a sign test and a permutation test (all from :mod:`priorlab.stats`);
* :func:`figure_9` (P(score)) and :func:`figure_10` (simulated learning time): the paper's
  figures; :func:`figure_curriculum` (a curriculum against tabula rasa, seed by seed, notebook
  03's widget) and :func:`figure_sensitivity`, with :func:`sensitivity_table`, for the
  sensitivity grid. ``matplotlib`` is imported when a figure is drawn.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.experiments.tag.sweep import METHOD_LABELS, METHODS
from priorlab.paper import paper_facts
from priorlab.stats import (
    paired_permutation_test,
    sign_test,
    t_interval,
    t_statistic,
    wilson_interval,
)

__all__ = [
    "summarise",
    "p_text",
    "sensitivity_table",
    "figure_9",
    "figure_10",
    "figure_curriculum",
    "figure_sensitivity",
]

_COLOURS = {"tabula_rasa": "tab:gray", "incremental": "tab:blue"}


def p_text(p: float) -> str:
    """A p-value as text after "p": ``= 0.055``, or ``< 0.001`` where three decimals print 0.

    Args:
        p: The p-value.

    Returns:
        The text.
    """
    return f"= {p:.3f}" if p >= 0.0005 else "< 0.001"


def summarise(results: pd.DataFrame) -> dict[str, Any]:
    """The summary of :func:`run_experiment`'s rows (what ``summary.json`` holds).

    For each method: ``p_score`` (mean over seeds), ``ci95`` (Wilson interval of the pooled
    evaluation games, our reading of the paper's: how well the games pin down the seeds' average,
    *not* how much a new learning run would differ), ``p_score_ci95_seeds`` (Student-t 95%
    interval of the mean over seeds: the honest one), ``seeds``, ``learning_sim_days`` (mean
    over seeds) and its t interval, and the spread (``p_score_sd``, ``p_score_min``,
    ``p_score_max``, ``learning_sim_days_sd``). Then ``incremental_better_seeds`` (seeds where
    the incremental P(score) is above tabula rasa's) and ``difference``: the paired difference
    incremental - tabula rasa over seeds (``mean``, ``ci95_seeds``, ``t``, ``dof``,
    ``sign_test_p`` and ``permutation_p``, both one-sided), ``None`` entries with one seed.
    """
    out: dict[str, Any] = {}
    for method in METHODS:
        r = results[results["method"] == method]
        if r.empty:
            raise ValueError(f"results have no rows for method {method!r}")
        k, n = int(r["eval_scored"].sum()), int(r["eval_games"].sum())
        low, high = wilson_interval(k, n)
        several = len(r) > 1
        out[method] = {
            "p_score": float(r["p_score"].mean()),
            "ci95": [low, high],
            "p_score_ci95_seeds": list(t_interval(r["p_score"])[1:]) if several else None,
            "seeds": int(len(r)),
            "learning_sim_days": float(r["learning_sim_days"].mean()),
            "learning_sim_days_ci95_seeds": list(t_interval(r["learning_sim_days"])[1:])
            if several
            else None,
            "p_score_sd": float(r["p_score"].std(ddof=1)) if several else 0.0,
            "p_score_min": float(r["p_score"].min()),
            "p_score_max": float(r["p_score"].max()),
            "learning_sim_days_sd": float(r["learning_sim_days"].std(ddof=1)) if several else 0.0,
            "eval_games_pooled": n,
            "eval_tagged": int(r["eval_tagged"].sum()),
            "eval_out": int(r["eval_out"].sum()),
            "eval_draws": int(r["eval_draws"].sum()),
        }
    pivot = results.pivot(index="seed", columns="method", values="p_score")
    diff = (pivot["incremental"] - pivot["tabula_rasa"]).to_numpy()
    out["incremental_better_seeds"] = int(np.sum(diff > 0))
    out["difference"] = _paired_difference(diff)
    return out


def _paired_difference(diff: np.ndarray) -> dict[str, Any]:
    """Statistics of per-seed differences incremental - tabula rasa (see :func:`summarise`)."""
    n = int(diff.size)
    stats: dict[str, Any] = {
        "mean": float(diff.mean()),
        "ci95_seeds": None,
        "t": None,
        "dof": n - 1,
        "sign_test_p": float(sign_test(diff)),
        # exact for up to 20 seeds; above that 100,000 random sign flips from a fixed stream
        "permutation_p": float(paired_permutation_test(diff, rng=np.random.default_rng(0))),
        "better_seeds": int(np.sum(diff > 0)),
        "seeds": n,
    }
    if n > 1:
        stats["ci95_seeds"] = list(t_interval(diff)[1:])
        stats["t"] = t_statistic(diff)
    return stats


def sensitivity_table(rows: pd.DataFrame) -> pd.DataFrame:
    """Mean P(score) per point and method, and the seeds where incremental is better.

    Args:
        rows: Rows of :func:`sensitivity`.

    Returns:
        One row per ``(defender_speed, alpha)`` point.
    """
    out = []
    for (speed, alpha), r in rows.groupby(["defender_speed", "alpha"], sort=False):
        s = summarise(r)
        out.append(
            {
                "defender_speed": speed,
                "alpha": alpha,
                "tabula_rasa": s["tabula_rasa"]["p_score"],
                "incremental": s["incremental"]["p_score"],
                "incremental_better_seeds": s["incremental_better_seeds"],
                "seeds": s["incremental"]["seeds"],
            }
        )
    return pd.DataFrame(out)


def figure_9(results: pd.DataFrame, paper: dict[str, Any] | None = None):
    """Fig. 9: P(score) of each method: mean over seeds with its 95% t interval, seeds as dots.

    Each seed's two methods are joined by a thin line (the comparison is paired). The paper's
    numbers are one run with no interval given; they are drawn as red marks.

    Args:
        results: Rows of :func:`run_experiment` (their ``p_score`` is drawn).
        paper: ``paper_facts("tag")``, for the paper's P(score) (default: read it).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    paper = paper if paper is not None else paper_facts("tag")
    summary = summarise(results)
    pivot = results.pivot(index="seed", columns="method", values="p_score")
    fig, ax = plt.subplots(figsize=(5.2, 3.9))
    jitter = np.linspace(-0.12, 0.12, len(pivot))
    for j, (_, row) in enumerate(pivot.iterrows()):
        ax.plot(
            [0 + jitter[j], 1 + jitter[j]],
            [row["tabula_rasa"], row["incremental"]],
            color="0.6",
            lw=0.6,
            zorder=1,
        )
    for x, method in enumerate(METHODS):
        s = summary[method]
        mean = s["p_score"]
        ax.bar(x, mean, color=_COLOURS[method], alpha=0.6, width=0.6, zorder=0)
        ax.plot(
            x + jitter,
            pivot[method],
            "o",
            color="k",
            ms=3,
            zorder=2,
            label="one seed (lines pair seeds)" if x else None,
        )
        if s["p_score_ci95_seeds"] is not None:
            low, high = s["p_score_ci95_seeds"]
            ax.errorbar(
                x - 0.2,
                mean,
                yerr=[[mean - low], [high - mean]],
                color="k",
                capsize=5,
                lw=1.5,
                zorder=3,
                label="mean, 95% t interval over seeds" if x else None,
            )
        ax.plot(
            x + 0.38,
            paper["p_score"][method]["value"],
            "<",
            color="tab:red",
            ms=9,
            label="paper (one run, no interval given)" if x else None,
        )
    d = summary["difference"]
    note = f"incremental - tabula rasa: {d['mean']:+.3f}"
    if d["ci95_seeds"] is not None:
        note += f" [{d['ci95_seeds'][0]:+.3f}, {d['ci95_seeds'][1]:+.3f}]"
    note += f"\nbetter in {d['better_seeds']} of {d['seeds']} seeds, sign test p "
    note += p_text(d["sign_test_p"])
    ax.text(0.98, 0.97, note, transform=ax.transAxes, ha="right", va="top", fontsize=7)
    ax.set_xticks(range(len(METHODS)), [METHOD_LABELS[m] for m in METHODS])
    ax.set_ylabel("P(score), greedy evaluation games")
    ax.set_ylim(0, 1)
    ax.set_title(f"Fig. 9: probability of scoring ({len(pivot)} seeds)", fontsize=10)
    ax.legend(loc="upper left", fontsize=7, bbox_to_anchor=(0.0, 0.86))
    fig.tight_layout()
    return fig


def figure_10(results: pd.DataFrame, paper: dict[str, Any] | None = None):
    """Fig. 10: simulated learning time of the 4,000 games, and the ratio beside the paper's.

    Left: our simulated days per method (seeds as dots). Our days are game steps x our time
    step; the paper's are its simulator's, whose speeds and rate it does not give, so the days
    themselves are not comparable. Right: the ratio tabula rasa / incremental, per seed and on
    average, beside the paper's ratio, the comparable number.

    Args:
        results: Rows of :func:`run_experiment` (their ``learning_sim_days`` are drawn).
        paper: ``paper_facts("tag")``, for the paper's days (default: read it).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    paper = paper if paper is not None else paper_facts("tag")
    days = results.pivot(index="seed", columns="method", values="learning_sim_days")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(7.0, 3.5), width_ratios=(2, 1.2))
    jitter = np.linspace(-0.15, 0.15, len(days))
    for x, method in enumerate(METHODS):
        ax.bar(x, days[method].mean(), color=_COLOURS[method], alpha=0.7, width=0.6)
        ax.plot(x + jitter, days[method], "o", color="k", ms=3, label="one seed" if x else None)
    ax.set_xticks(range(len(METHODS)), [METHOD_LABELS[m] for m in METHODS])
    ax.set_ylabel("simulated days of learning (ours)")
    ax.set_title("Our simulated learning time", fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    ax.text(
        0.98,
        0.80,
        "the paper's days are in its\nsimulator's units: not comparable",
        transform=ax.transAxes,
        ha="right",
        fontsize=7,
        color="0.3",
    )
    ratio = days["tabula_rasa"] / days["incremental"]
    paper_days = paper["learning_sim_days"]
    paper_ratio = paper_days["tabula_rasa"]["value"] / paper_days["incremental"]["value"]
    bx.plot(np.zeros(len(ratio)) + jitter, ratio, "o", color="k", ms=3, label="ours, one seed")
    bx.plot(
        [-0.25, 0.25], [ratio.mean()] * 2, color="tab:blue", lw=2, label=f"ours {ratio.mean():.2f}"
    )
    bx.plot(0.4, paper_ratio, "<", color="tab:red", ms=9, label=f"paper {paper_ratio:.2f}")
    bx.set_xlim(-0.5, 0.6)
    bx.set_ylim(0, max(float(ratio.max()), paper_ratio) * 1.3)
    bx.set_xticks([])
    bx.set_ylabel("days tabula rasa / days incremental")
    bx.set_title("The comparable number", fontsize=9)
    bx.legend(loc="lower center", fontsize=7)
    fig.suptitle("Fig. 10: simulated learning time of the 4,000 games", fontsize=10)
    fig.tight_layout()
    return fig


def figure_curriculum(rows: pd.DataFrame, title: str | None = None):
    """A curriculum against tabula rasa, seed by seed (the widget's figure).

    Left: P(score) of each method, one dot per seed, each seed's two methods joined by a line,
    and the mean with its 95% t interval over seeds. Right: the paired differences curriculum -
    tabula rasa, one dot per seed, with their mean and 95% t interval: the comparison to read.

    Args:
        rows: Rows of :func:`compare_curriculum` (or :func:`run_experiment`), two seeds or more.
        title: The figure's title.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    summary = summarise(rows)
    pivot = rows.pivot(index="seed", columns="method", values="p_score")
    labels = {"tabula_rasa": "tabula rasa", "incremental": "curriculum"}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(7.0, 3.0), width_ratios=(1.6, 1.0))
    jitter = np.linspace(-0.1, 0.1, len(pivot))
    for j, (_, row) in enumerate(pivot.iterrows()):
        ax.plot([jitter[j], 1 + jitter[j]], row[list(METHODS)], color="0.6", lw=0.6)
    for x, method in enumerate(METHODS):
        s = summary[method]
        ax.bar(x, s["p_score"], color=_COLOURS[method], alpha=0.5, width=0.6)
        ax.plot(x + jitter, pivot[method], "o", color="k", ms=3)
        if s["p_score_ci95_seeds"] is not None:
            low, high = s["p_score_ci95_seeds"]
            ax.errorbar(
                x + 0.2,
                s["p_score"],
                [[s["p_score"] - low], [high - s["p_score"]]],
                color="k",
                capsize=4,
            )
    ax.set_xticks(range(len(METHODS)), [labels[m] for m in METHODS])
    ax.set_ylim(0, 1)
    ax.set_ylabel("P(score)")
    d = summary["difference"]
    diff = (pivot["incremental"] - pivot["tabula_rasa"]).to_numpy()
    bx.axhline(0.0, color="0.4", lw=0.8)
    bx.plot(np.linspace(-0.1, 0.1, len(diff)), diff, "o", color="k", ms=3, label="one seed")
    if d["ci95_seeds"] is not None:
        low, high = d["ci95_seeds"]
        colour = "tab:blue" if low > 0 else "tab:red" if high < 0 else "0.3"
        bx.errorbar(
            0.3,
            d["mean"],
            [[d["mean"] - low], [high - d["mean"]]],
            fmt="s",
            color=colour,
            capsize=4,
            label="mean, 95% t interval",
        )
    bx.set_xlim(-0.5, 0.8)
    bx.set_ylim(-1, 1)
    bx.set_xticks([])
    bx.set_ylabel("curriculum - tabula rasa")
    heading = f"better in {d['better_seeds']} of {d['seeds']} seeds"
    if d["ci95_seeds"] is not None:
        heading += f"\n95% t interval [{d['ci95_seeds'][0]:+.2f}, {d['ci95_seeds'][1]:+.2f}]"
    bx.set_title(heading, fontsize=9)
    bx.legend(loc="lower right", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def figure_sensitivity(rows: pd.DataFrame):
    """P(score) of both methods at each (Defender speed, alpha) point of :func:`sensitivity`.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    table = sensitivity_table(rows)
    fig, ax = plt.subplots(figsize=(6.0, 3.4))
    x = np.arange(len(table))
    for k, method in enumerate(METHODS):
        ax.bar(
            x + (k - 0.5) * 0.38,
            table[method],
            width=0.38,
            color=_COLOURS[method],
            label=METHOD_LABELS[method],
        )
    labels = [f"D {r.defender_speed:g} m/s\nalpha {r.alpha:g}" for r in table.itertuples()]
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("P(score), mean over seeds")
    ax.set_ylim(0, 1)
    ax.set_title("How much hangs on the Defender's speed and the step size", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
