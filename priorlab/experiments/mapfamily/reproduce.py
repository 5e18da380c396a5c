"""``priorlab reproduce mapfamily``: run the map-family study, write its files and report section.

Writes ``OUT/mapfamily/``: ``runs.csv`` (one row per map x agent x run), ``maps.csv`` (each map's
features, goal homing's temperatures and its text), ``per_map.csv`` (the censored means and the
ratio of each map), the two figures and ``summary.json``. The study is not one of the paper's
experiments, so ``priorlab reproduce`` without names does not run it; name it.

Our single-map result is read from ``OUT/gridworld/summary.json`` when that experiment has been
run into the same folder (its censored-mean ratio, ``ratio_mean_floor``), so the report can set
the family beside it; otherwise the report says how to get it.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import ReproduceOptions, quiet
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.paper import format_fact, paper_facts

from .analysis import figure_features, figure_ratios, per_map, summarise
from .experiment import run_family
from .sweep import (
    BUDGETS,
    RATIO_AROUND,
    RELATIVE_TEMPERATURE,
    SIZES,
    TOLERANCE,
    FamilyConfig,
    size_budget,
    size_counts,
)

__all__ = ["NAME", "reproduce", "report_section", "single_map_ratios"]

#: The experiment's name: ``priorlab reproduce NAME`` and the folder it writes.
NAME = "mapfamily"


def single_map_ratios(out_dir: Path) -> dict[str, float] | None:
    """Our one-map TRA / SBA ratio of censored means per size, from ``OUT/gridworld/``.

    Returns:
        ``{"10x10": ..., "25x25": ...}``, or ``None`` when there is no readable grid-world
        summary of the paper's two maps in ``out_dir``.
    """
    path = Path(out_dir) / "gridworld" / "summary.json"
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
        ratios = {size: float(summary[size]["ratio_mean_floor"]) for size in BUDGETS}
    except (OSError, ValueError, KeyError, TypeError, RecursionError):
        return None
    return ratios


def reproduce(
    out_dir: Path,
    options: ReproduceOptions,
    progress: Any = quiet,
    family: FamilyConfig | None = None,
) -> dict[str, Any]:
    """Run the study and write ``out_dir/mapfamily/``.

    Args:
        out_dir: The folder of every experiment's output.
        options: The seed, the runs per map (``--runs``), the maps per size (``--maps``) and
            the sizes (``--sizes``).
        progress: Called with a line per size and every fifth map.
        family: The study's settings (default :class:`FamilyConfig` with ``options``' maps,
            runs and sizes).

    Returns:
        The summary, as written to ``summary.json``.
    """
    if family is None:
        defaults = FamilyConfig()
        family = FamilyConfig(
            maps=options.maps or defaults.maps,
            runs=options.runs or defaults.runs,
            sizes=options.sizes or defaults.sizes,
        )
    config = gw.GridConfig()
    paper = paper_facts()
    runs, maps = run_family(family, config, options.seed, progress)
    folder = ensure_dir(Path(out_dir) / NAME)
    table = per_map(runs)
    write_csv(folder / "runs.csv", runs)
    write_csv(folder / "maps.csv", maps)
    write_csv(folder / "per_map.csv", table)
    single = single_map_ratios(out_dir)
    figures = {
        "ratios per size": f"{NAME}/ratios.png",
        "ratio against map features": f"{NAME}/features.png",
    }
    write_figure(folder / "ratios.png", figure_ratios(table, paper, single))
    write_figure(folder / "features.png", figure_features(table, maps))
    rng = np.random.default_rng(np.random.SeedSequence([options.seed, 14]))
    summary = summarise(runs, maps, paper, rng, family.n_boot)
    summary["single_map_ratio"] = single
    summary["figures"] = figures
    summary["family"] = asdict(family)
    summary["config"] = asdict(config)
    summary["budgets"] = {k: size_budget(k) for k in dict.fromkeys([*BUDGETS, *family.sizes])}
    others = [k for k in family.sizes if k not in SIZES]
    if others:
        summary["other_sizes"] = {
            k: dict(zip(("width", "height", "free_cells"), size_counts(k), strict=True))
            for k in others
        }
    summary["axes"] = {
        "gh_temperature_relative": RELATIVE_TEMPERATURE,
        "tolerance": TOLERANCE,
        "ratio_around": RATIO_AROUND,
    }
    summary["seed"] = options.seed
    write_json(folder / "summary.json", summary)
    return summary


def _interval(values: list[float] | None) -> str:
    return "-" if not values else f"[{values[0]:.1f}, {values[1]:.1f}]"


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for report.md: the family's ratios beside the paper's and our single map's.

    Args:
        summary: The study's summary (:func:`reproduce`).
        paper: The paper's facts (:func:`priorlab.paper.paper_facts`).

    Returns:
        The section's Markdown.
    """
    facts = paper["gridworld"]["sizes"]
    sizes = [k for k in summary.get("family", {}).get("sizes", facts) if k in summary]
    single = summary.get("single_map_ratio") or {}
    lines = [
        "## Beyond one map: the grid-world claim over a family of random maps",
        "",
        "Random maps with the paper's counts (an outer wall, rectangular obstacle blocks, S "
        "bottom-left, G top-right), each run with the grid-world protocol, budgets and "
        "`GridConfig`; per map, the ratio TRA / SBA of censored mean steps to converge (a run "
        "that did not converge counted at its budget); over maps, the median with a bootstrap "
        "95% interval.",
        "",
        "| size | maps x runs | TRA / SBA, median over maps [95%] | range | our one map | paper "
        "| SBA mean, median over maps | paper | maps meeting both of the paper's numbers | "
        "censored runs TRA / SBA |",
        "| --- | ---: | ---: | ---: | ---: | --- | ---: | --- | ---: | ---: |",
    ]
    for size in sizes:
        e = summary[size]
        fact = facts.get(size)
        one = single.get(size)
        censored = e.get("censored_runs", {})
        matching = e.get("maps_matching_paper")
        matched = "-" if matching is None else f"{matching} of {e['maps']}"
        lines.append(
            f"| {size} | {e['maps']} x {e['runs_per_map']} | {e['ratio_median']:.1f} "
            f"{_interval(e['ratio_ci95'])} | {e['ratio_range'][0]:.1f}-{e['ratio_range'][1]:.1f} "
            f"| {'-' if one is None else f'{one:.1f}'} | "
            f"{'not run' if fact is None else format_fact(fact['ratio'])} | "
            f"{e['sba_mean_median']:,.0f} | "
            f"{'not run' if fact is None else format_fact(fact['SBA_convergence_steps'])} | "
            f"{matched} | "
            f"{censored.get('TRA', 0)} / {censored.get('SBA', 0)} |"
        )
    effect = summary.get("size_effect")
    lines += ["", *_size_effect_lines(summary)]
    lines += _sensitivity_lines(summary, sizes, effect)
    if not single:
        lines += [
            "",
            "Our one-map ratios appear here when `priorlab reproduce gridworld` has run into the "
            "same folder.",
        ]
    lines.append("")
    for key, path in summary.get("figures", {}).items():
        lines.append(f"![{key}]({path})")
    return "\n".join(lines) + "\n"


def _size_effect_lines(summary: dict[str, Any]) -> list[str]:
    """The report's size effect (10x10 -> 25x25) and, with other sizes, the size trend."""
    lines: list[str] = []
    effect = summary.get("size_effect")
    if effect:
        grows = (
            "grows"
            if effect["ci95"][0] > 1
            else ("shrinks" if effect["ci95"][1] < 1 else "neither clearly grows nor shrinks")
        )
        lines.append(
            f"**Size effect** (25x25 median ratio over 10x10's): "
            f"{effect['ratio_of_median_ratios']:.2f} {_interval(effect['ci95'])}: the skills' "
            f"advantage {grows} with the state space over this family (the paper: it grows, "
            "from ~20x to more than 75x)."
        )
    trend = summary.get("size_trend")
    if trend:
        others = summary.get("other_sizes", {})
        counted = ", ".join(
            f"{k}: {v['free_cells']:,} free cells, {summary['budgets'][k]:,} steps"
            for k, v in others.items()
        )
        steps = "; ".join(
            f"{pair.replace('->', ' to ')}: {e['ratio_of_median_ratios']:.2f} "
            f"{_interval(e['ci95'])}"
            for pair, e in trend.items()
        )
        lines += [
            "",
            f"**Size trend** (each size's median ratio over the next smaller one's): {steps}. "
            f"Sizes the paper did not run ({counted}) take a free-cell fraction and a budget "
            "interpolated from the paper's two worlds (our choice; "
            "`priorlab.experiments.mapfamily.size_counts`, `size_budget`).",
        ]
    return lines


def _sensitivity_lines(
    summary: dict[str, Any], sizes: list[str], effect: dict[str, Any] | None
) -> list[str]:
    """The report's table of the two sensitivity axes beside the study as run."""
    lines: list[str] = []
    axes = summary.get("axes", {})
    sens = summary.get("sensitivity", {})
    labels = {
        "gh_temperature_relative": (
            f"GH's temperature at {axes.get('gh_temperature_relative', '-')} x the median "
            "spread of its Q values in a state (SBA only; the TRA has no skill)"
        ),
        "tolerance": (
            f"converged when every later evaluation is within {axes.get('tolerance', 0):.0%} "
            "of optimal (both agents)"
        ),
    }
    if sens:
        lines += [
            "",
            "Two sensitivity axes, declared before the family's results were seen:",
            "",
            "| axis | " + " | ".join(f"{s} median ratio [95%]" for s in sizes) + " | size effect |",
            "| --- | " + " | ".join("---:" for _ in sizes) + " | ---: |",
        ]
        base = {s: summary[s] for s in sizes}
        rows = [("as above (T = 1, exact)", base, effect)]
        rows += [(labels[k], v, v.get("size_effect")) for k, v in sens.items() if k in labels]
        for label, entries, eff in rows:
            cells = [
                f"{entries[s]['ratio_median']:.1f} {_interval(entries[s]['ratio_ci95'])}"
                for s in sizes
                if s in entries
            ]
            eff_text = (
                "-" if not eff else f"{eff['ratio_of_median_ratios']:.2f} {_interval(eff['ci95'])}"
            )
            lines.append(f"| {label} | " + " | ".join(cells) + f" | {eff_text} |")
    return lines
