"""``priorlab reproduce tag``: the files of Sec. 4.1 and its section of ``report.md``.

* :func:`reproduce` runs both methods on the reported seeds and writes ``tag/results.csv``,
  ``tag/figure_9.png``, ``tag/figure_10.png`` and ``tag/summary.json``;
* :func:`reproduce_sensitivity` runs the sensitivity grid and writes ``tag_sensitivity/``;
* :func:`report_section` sets our numbers beside the paper's, in Markdown.
"""

from __future__ import annotations

import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import pandas as pd

from priorlab.experiments.common import Progress, ReproduceOptions, quiet
from priorlab.experiments.tag.analysis import (
    figure_9,
    figure_10,
    figure_sensitivity,
    p_text,
    sensitivity_table,
    summarise,
)
from priorlab.experiments.tag.experiment import run_experiment
from priorlab.experiments.tag.supplement import read_supplement, supplement_paragraphs
from priorlab.experiments.tag.sweep import (
    EVALUATION_BASE_SEED,
    METHOD_LABELS,
    METHODS,
    SENSITIVITY_BASE_SEED,
    SENSITIVITY_POINTS,
    SENSITIVITY_SEEDS,
    TUNING_BASE_SEED,
    TagExperimentConfig,
)
from priorlab.experiments.tag.variants import sensitivity
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.paper import paper_facts

__all__ = ["reproduce", "reproduce_sensitivity", "report_section"]

#: Fields of :class:`TagExperimentConfig` left out of ``summary.json``'s ``"config"`` (each
#: method's summary counts its ``"seeds"``; the evaluation setup is the target task's).
_NOT_IN_SUMMARY_CONFIG = ("eval_setup", "seeds")


def reproduce(
    out_dir: Path, options: ReproduceOptions, progress: Progress = quiet
) -> dict[str, Any]:
    """Run Sec. 4.1 (both methods, ``options.runs`` seeds, default 10) and write ``tag/``.

    Writes ``tag/results.csv`` (one row per method x seed), ``tag/figure_9.png``,
    ``tag/figure_10.png`` and ``tag/summary.json``. The base seed is
    ``EVALUATION_BASE_SEED + options.seed`` (default 100), so the default run's seeds are not
    the ones the open parameters were tuned on. The sensitivity grid (other Defender speeds
    and step sizes) is a separate run, :func:`reproduce_sensitivity` (``priorlab reproduce tag
    --sensitivity``), so that ``priorlab reproduce tag`` stays short.

    Returns:
        The summary (see :func:`summarise`) and the configuration. Wall time goes to
        ``progress`` only, so that the files are the same for the same seed.
    """
    config = TagExperimentConfig()
    if options.runs is not None:
        config = replace(config, seeds=int(options.runs))
    base_seed = EVALUATION_BASE_SEED + int(options.seed)
    start = time.perf_counter()
    results = run_experiment(config, seed=base_seed, progress=progress)
    progress(f"tag: {config.seeds} seeds in {time.perf_counter() - start:.1f} s")
    folder = ensure_dir(Path(out_dir) / "tag")
    paper = paper_facts("tag")
    summary = summarise(results)
    summary["base_seed"] = base_seed
    summary["tuning_base_seed"] = TUNING_BASE_SEED
    summary["config"] = {k: v for k, v in asdict(config).items() if k not in _NOT_IN_SUMMARY_CONFIG}
    write_csv(folder / "results.csv", results)
    write_figure(folder / "figure_9.png", figure_9(results, paper))
    write_figure(folder / "figure_10.png", figure_10(results, paper))
    write_json(folder / "summary.json", summary)
    return summary


def reproduce_sensitivity(
    out_dir: Path,
    seeds: int = SENSITIVITY_SEEDS,
    seed: int = SENSITIVITY_BASE_SEED,
    progress: Progress = quiet,
) -> pd.DataFrame:
    """The sensitivity grid (:data:`SENSITIVITY_POINTS`), written to ``tag_sensitivity/``.

    Writes ``sensitivity.csv``, ``table.csv`` and ``figure_sensitivity.png``. About 10 s per
    point with 4 seeds on an idle 2-core machine.

    Args:
        out_dir: Output folder (``tag_sensitivity/`` is made in it).
        seeds: Seeds per point (default :data:`SENSITIVITY_SEEDS`).
        seed: Base seed (default :data:`SENSITIVITY_BASE_SEED`: neither the tuning nor the
            reported seeds).
        progress: Called once per point.

    Returns:
        The rows of :func:`sensitivity`.
    """
    rows = sensitivity(SENSITIVITY_POINTS, seeds=seeds, seed=seed, progress=progress)
    folder = ensure_dir(Path(out_dir) / "tag_sensitivity")
    write_csv(folder / "sensitivity.csv", rows)
    write_csv(folder / "table.csv", sensitivity_table(rows))
    write_figure(folder / "figure_sensitivity.png", figure_sensitivity(rows))
    return rows


def _interval(v: list[float] | None, digits: int = 3) -> str:
    return "n/a" if v is None else f"[{v[0]:.{digits}f}, {v[1]:.{digits}f}]"


def _half(v: list[float] | None) -> float:
    return float("nan") if v is None else (v[1] - v[0]) / 2


def _p_value(p: float | None) -> str:
    return "n/a" if p is None else f"{p:.4f}"


def _overlap(a: list[float] | None, b: list[float] | None) -> bool | None:
    if a is None or b is None:
        return None
    return not (a[0] > b[1] or b[0] > a[1])


def _direction(ratio: float, paper_ratio: float) -> str:
    """Whether our run keeps the paper's direction, and how its size compares."""
    if ratio <= 1:
        return (
            f"The direction of the paper's result does not hold here (ratio {ratio:.2f}, "
            f"paper {paper_ratio:.2f})."
        )
    size = "smaller than" if ratio < paper_ratio else "at least"
    return (
        f"The direction of the paper's result holds; its size ({ratio:.2f}x) is {size} the "
        f"paper's ({paper_ratio:.2f}x), and less certain than a single run suggests."
    )


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for ``report.md``: our Figs. 9 and 10 numbers beside the paper's (Sec. 4.1.3)."""
    tag = paper["tag"] if "tag" in paper else paper
    ratio, paper_ratio = _score_ratios(summary, tag)
    lines = [
        *_method_table(summary, tag),
        *_result_lines(summary, tag),
        *_choices_lines(summary),
        "**Where ours differ and why.** "
        + _direction(ratio, paper_ratio)
        + " Absolute P(score) and days depend on the game, which the paper does not give. "
        "The paper reports one run.",
        "",
        *(p + "\n" for p in supplement_paragraphs(summary, read_supplement())),
        "![Fig. 9](tag/figure_9.png) ![Fig. 10](tag/figure_10.png)",
        "",
    ]
    return "\n".join(lines)


def _score_ratios(summary: dict[str, Any], tag: dict[str, Any]) -> tuple[float, float]:
    """Incremental P(score) over tabula rasa's, ours and the paper's (ours ``inf`` at 0)."""
    tr, inc = summary["tabula_rasa"], summary["incremental"]
    ratio = inc["p_score"] / tr["p_score"] if tr["p_score"] > 0 else float("inf")
    paper = tag["p_score"]["incremental"]["value"] / tag["p_score"]["tabula_rasa"]["value"]
    return ratio, paper


def _method_table(summary: dict[str, Any], tag: dict[str, Any]) -> list[str]:
    """The report's table: P(score) and simulated days per method, ours beside the paper's."""
    lines = [
        "## Sec. 4.1: incremental learning with the multiplexor (robot tag, Figs. 9-10)",
        "",
        "| method | P(score), ours (mean over seeds) | 95% t interval over seeds | "
        "95% Wilson CI (pooled games) | seed range | P(score), paper | sim. days, ours | "
        "sim. days, paper |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for method in METHODS:
        s = summary[method]
        lines.append(
            f"| {METHOD_LABELS[method]} | {s['p_score']:.4f} "
            f"| {_interval(s.get('p_score_ci95_seeds'))} "
            f"| {_interval(s['ci95'], 4)} "
            f"| {s.get('p_score_min', float('nan')):.3f}-{s.get('p_score_max', float('nan')):.3f} "
            f"| {tag['p_score'][method]['value']} | {s['learning_sim_days']:.2f} "
            f"| {tag['learning_sim_days'][method]['value']} |"
        )
    return lines


def _result_lines(summary: dict[str, Any], tag: dict[str, Any]) -> list[str]:
    """The report's paragraphs on the paired difference, the two intervals and the days."""
    tr, inc = summary["tabula_rasa"], summary["incremental"]
    seeds = inc["seeds"]
    ratio, paper_ratio = _score_ratios(summary, tag)
    days_ratio = tr["learning_sim_days"] / inc["learning_sim_days"]
    paper_days = tag["learning_sim_days"]
    paper_days_ratio = paper_days["tabula_rasa"]["value"] / paper_days["incremental"]["value"]
    d = summary.get("difference", {})
    seeds_overlap = _overlap(inc.get("p_score_ci95_seeds"), tr.get("p_score_ci95_seeds"))
    diff_ci = d.get("ci95_seeds")
    if diff_ci is None:
        verdict = "With one seed there is no statement over seeds to make."
    elif diff_ci[0] > 0:
        verdict = (
            "The paired difference's 95% interval excludes zero: over these seeds the "
            "incremental Runners are better, though by how much is uncertain"
            + (" and the two methods' own intervals over seeds overlap." if seeds_overlap else ".")
        )
    else:
        verdict = (
            "The paired difference's 95% interval includes zero: these seeds do not show "
            "that the incremental Runners are better; the direction is suggestive only."
        )
    return [
        "",
        f"Base seed {summary.get('base_seed', 'n/a')} ({seeds} seeds); the open parameters were "
        f"tuned on other seeds (base {summary.get('tuning_base_seed', TUNING_BASE_SEED)}).",
        "",
        f"Incremental P(score) is {ratio:.2f}x tabula rasa's (paper: {paper_ratio:.2f}x). "
        f"**Paired difference** incremental - tabula rasa over seeds: {d.get('mean', 0.0):+.3f}, "
        f"95% t interval {_interval(diff_ci)} (t = "
        + (f"{d['t']:.2f}" if d.get("t") is not None else "n/a")
        + f", {d.get('dof', 0)} dof); incremental better in "
        f"{summary['incremental_better_seeds']} of {seeds} seeds (one-sided sign test "
        f"p {p_text(d['sign_test_p'])}, sign-flip permutation test "
        f"p = {_p_value(d.get('permutation_p'))}). "
        f"{verdict}",
        "",
        "**Two kinds of interval.** The Wilson interval pools all evaluation games of all seeds "
        f"into one Bernoulli trial; it is narrow (half-width about {_half(inc['ci95']):.3f}) "
        "because it only measures how well the games pin down the average of *these* learned "
        "policies. A new learning run gives a different policy and single seeds range widely "
        "(table), so the interval over seeds (half-width about "
        f"{_half(inc.get('p_score_ci95_seeds')):.3f}) is the one that says whether the result "
        "would hold again; the two methods' intervals over seeds "
        + {True: "overlap", False: "do not overlap", None: "need at least 2 seeds"}[seeds_overlap]
        + " here.",
        "",
        f"Learning took {inc['learning_sim_days']:.2f} vs {tr['learning_sim_days']:.2f} "
        f"simulated days (paper: {paper_days['incremental']['value']} vs "
        f"{paper_days['tabula_rasa']['value']}). Our days are game steps x our 1 s time step; the "
        "paper's are its simulator's, so only the ratio is comparable: "
        f"{days_ratio:.2f}x ours, {paper_days_ratio:.2f}x the paper's.",
        "",
    ]


def _choices_lines(summary: dict[str, Any]) -> list[str]:
    """The report's paragraph on how the open parameters were chosen."""
    return [
        "**How we chose what the paper leaves open, honestly.** The paper stresses that its "
        "decisions were made before results; ours were not all. The game's speeds started "
        "from the game alone (hand-written Runners: one running straight at the goal never "
        "scores against the Defender, a simple dodger nearly always does; "
        "`priorlab.experiments.tag.scripted`), but were then revised after learning runs that "
        "are not kept: the Defender's speed was lowered from 0.8 to 0.6 m/s, because at 0.8 "
        "neither method's Runners learned to score, and the Runners' speed raised from 0.5 to "
        "1 m/s, because at 0.5 the solo games were too few to learn to go for the goal. The "
        "shared step size alpha was chosen among 0.05, 0.1, 0.2 and 0.4 *for tabula rasa*; "
        "the multiplexor period, which only the incremental method has, among 1, 5, 10, 25 "
        "and 100 *for it* -- a tuning that favours the incremental method. All of this tuning "
        f"used 4 seeds from base seed {TUNING_BASE_SEED}; the numbers above are from other "
        f"seeds (base {summary.get('base_seed', EVALUATION_BASE_SEED)}). How the advantage "
        "depends on the Defender's speed and the step size is what the sensitivity grid "
        "measures (`priorlab reproduce tag --sensitivity` prints its table).",
        "",
    ]
