"""``priorlab reproduce ablations``: run every condition, write the files, the report's section.

:func:`reproduce` writes ``results.csv``, ``convergence.csv``, a figure per world and
``summary.json`` into ``out_dir/ablations/`` (atomically, with :mod:`priorlab.io`);
:func:`report_section` turns the summary into the section of ``report.md``.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import ReproduceOptions, quiet
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.paper import format_fact

from .analysis import convergence, summarise
from .experiment import run_conditions
from .figures import figure_convergence
from .sweep import ABLATION_WORLDS, CONDITIONS, paper_worlds

__all__ = ["NAME", "reproduce", "report_section"]

NAME = "ablations"


def reproduce(
    out_dir: Path,
    options: ReproduceOptions,
    progress: Any = quiet,
    sizes: tuple[tuple[str, int, int], ...] | None = None,
) -> dict[str, Any]:
    """Run every condition on both worlds; write ``out_dir/ablations/``.

    Writes ``results.csv`` (run x evaluation), ``convergence.csv`` (one row per run), one
    strip-plot figure per world and ``summary.json`` (per world and condition:
    ``convergence_steps_mean``, ``converged_runs``, ``runs``). Runs and budgets are
    :data:`~priorlab.experiments.ablations.ABLATION_WORLDS` (30 runs of 300k steps on 10x10,
    10 of 1M on 25x25); ``options.runs`` sets the runs of both worlds.

    Args:
        out_dir: The output folder (``ablations/`` is made inside it).
        options: Seed and runs.
        progress: Progress callback.
        sizes: ``(size, runs, budget)`` per world (default
            :data:`~priorlab.experiments.ablations.ABLATION_WORLDS`).

    Returns:
        The summary.
    """
    config = gw.GridConfig()
    worlds = paper_worlds(options.runs, sizes or ABLATION_WORLDS)
    results, _ = run_conditions(worlds, CONDITIONS, config, options.seed, progress)
    folder = ensure_dir(Path(out_dir) / NAME)
    conv = convergence(results)
    write_csv(folder / "results.csv", results)
    write_csv(folder / "convergence.csv", conv)
    summary = summarise(results)
    figures = {}
    for spec in worlds:
        name = f"convergence_{spec.key}.png"
        write_figure(folder / name, figure_convergence(conv, spec.key))
        figures[spec.key] = f"{NAME}/{name}"
    summary["figures"] = figures
    summary["conditions"] = [asdict(c) for c in CONDITIONS]
    summary["config"] = asdict(config)
    summary["budgets"] = {spec.key: spec.budget for spec in worlds}
    summary["seed"] = options.seed
    write_json(folder / "summary.json", summary)
    return summary


def _fmt(entry: dict[str, Any] | None) -> str:
    if not entry:
        return "-"
    mean = entry["convergence_steps_mean"]
    text = "never" if mean is None else f"{mean:,.0f}"
    censored = entry["convergence_steps_censored_mean"]
    return f"{text} ({entry['converged_runs']}/{entry['runs']}; >= {censored:,.0f})"


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for report.md: each condition's mean convergence step, both worlds, a reading.

    Args:
        summary: The summary :func:`reproduce` returned (or read back from ``summary.json``).
        paper: The paper's numbers (:func:`priorlab.paper.paper_facts`).

    Returns:
        The section's Markdown.
    """
    sizes = [k for k in ("10x10", "25x25") if k in summary]
    names = [c["name"] for c in summary.get("conditions", [])] or [
        k for k in summary[sizes[0]] if isinstance(summary[sizes[0]][k], dict)
    ]
    descr = {c["name"]: c.get("description", "") for c in summary.get("conditions", [])}
    lines = [
        "## Ablations and beyond the paper (Sec. 6)",
        "",
        "Same protocol, settings and seeds as the grid-world experiment. Each cell: mean "
        "convergence step over converged runs (converged runs / runs; censored mean, counting "
        "a run that did not converge at its budget, a lower bound); 'never' if no run "
        "converged within the budget.",
        "",
        "| condition | what | " + " | ".join(sizes) + " |",
        "| --- | --- | " + " | ".join("---:" for _ in sizes) + " |",
    ]
    for name in names:
        cells = " | ".join(_fmt(summary[s].get(name)) for s in sizes)
        lines.append(f"| {name} | {descr.get(name, '')} | {cells} |")
    lines.append("")
    for key, path in summary.get("figures", {}).items():
        lines.append(f"![convergence steps, {key}]({path})")
    lines += ["", _reading(summary, sizes), "", _beside_the_paper(summary, paper, sizes), ""]
    return "\n".join(lines)


def _beside_the_paper(summary: dict[str, Any], paper: dict[str, Any], sizes: list[str]) -> str:
    """The paper's only comparable numbers (the pair's speed-up), beside ours."""
    facts = paper.get("gridworld", paper).get("sizes", {}) if isinstance(paper, dict) else {}
    bits = []
    for size in sizes:
        fact = facts.get(size, {}).get("ratio")
        tra, both = _mean(summary, size, "TRA"), _mean(summary, size, "OA+GH")
        if fact and tra and both:
            bits.append(f"{size}: paper {format_fact(fact)}, ours >= {tra / both:.1f}")
    budgets = summary.get("budgets", {})
    budget_text = ", ".join(f"{k}: {v:,} steps" for k, v in budgets.items())
    return (
        "The paper reports only the pair's speed-up over TRA ("
        + ("; ".join(bits) if bits else "see the grid-world section")
        + "), and no single-skill, bad-advice, adaptive or rival numbers: everything else in "
        "this table is new. Our budgets here are the ablations' own, smaller than the "
        f"grid-world experiment's ({budget_text or 'see summary.json'}), so TRA is censored more "
        "often and its ratios are looser lower bounds; our pair is slower in absolute steps "
        "than the paper's (see the grid-world section for why)."
    )


def _mean(summary: dict[str, Any], size: str, name: str) -> float | None:
    entry = summary.get(size, {}).get(name)
    return None if not entry else entry["convergence_steps_censored_mean"]


def _reading(summary: dict[str, Any], sizes: list[str]) -> str:
    """An honest sentence per world, computed from the censored means (lower bounds)."""
    parts = []
    for size in sizes:
        tra, both = _mean(summary, size, "TRA"), _mean(summary, size, "OA+GH")
        if not (tra and both):
            continue
        bits = [f"{size}: TRA / OA+GH = {tra / both:.1f}"]
        for name in ("OA", "GH", "ADAPT:OA+GH", "WALL", "ADAPT:WALL", "AVOID", "ADAPT:AVOID"):
            v = _mean(summary, size, name)
            if v:
                bits.append(f"TRA / {name} = {tra / v:.1f}")
        parts.append(", ".join(bits) + ".")
    return (
        "Speed-ups below use the censored means (a run that did not converge counts at its "
        "budget, so TRA's mean, and every ratio to it, is a lower bound). "
        + " ".join(parts)
        + " See notebooks/05-ablations.ipynb and notebooks/06-beyond-the-paper.ipynb for the "
        "distributions and the reading."
    )
