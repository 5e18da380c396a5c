"""``priorlab reproduce gridworld``: run the experiment, write its files, its report section.

:func:`reproduce` runs the paper's two worlds (or a user's map) with :class:`GridConfig` and
writes ``OUT/gridworld/``: ``results.csv`` (every run x evaluation point), Fig. 14 and the
converged-runs figure of each world, and ``summary.json``; :func:`report_section` sets that
summary beside the paper's numbers in ``report.md``.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from priorlab.envs.gridworld import GridWorld
from priorlab.experiments.common import ReproduceOptions, quiet
from priorlab.experiments.gridworld.analysis import figure_14, figure_converged, summarise
from priorlab.experiments.gridworld.experiment import run_experiment
from priorlab.experiments.gridworld.sweep import (
    AGENTS,
    PAPER_WORLDS,
    GridConfig,
    WorldSpec,
    paper_world,
)
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.paper import format_fact

#: The experiment's name: ``priorlab reproduce NAME`` and the folder it writes.
NAME = "gridworld"


def _worlds_from_options(options: ReproduceOptions) -> tuple[WorldSpec, ...]:
    """The paper's two worlds, or the user's map (``--map``) keyed ``WxH`` with its budget."""
    if options.map_file is None:
        return tuple(
            paper_world(size, options.runs or runs, budget) for size, runs, budget in PAPER_WORLDS
        )
    world = GridWorld.from_file(options.map_file)
    homing = None
    if options.homing_map_file is not None:
        homing = GridWorld.from_file(options.homing_map_file).map_text
    key = f"{world.width}x{world.height}"
    budget = PAPER_WORLDS[0][2] if world.free_cells <= 100 else PAPER_WORLDS[1][2]
    return (WorldSpec(key, world.map_text, homing, options.runs or 20, budget),)


def reproduce(out_dir: Path, options: ReproduceOptions, progress: Any = quiet) -> dict[str, Any]:
    """Run the experiment and write ``out_dir/gridworld/``: results.csv, Fig. 14s, summary.json.

    Args:
        out_dir: The folder of every experiment's output.
        options: The seed, the runs per agent and world, a user's map and homing map.
        progress: Called with a message per world and agent.

    Returns:
        The summary, as written to ``summary.json``.
    """
    config = GridConfig()
    worlds = _worlds_from_options(options)
    results, setups = run_experiment(worlds, config, seed=options.seed, progress=progress)
    folder = ensure_dir(Path(out_dir) / NAME)
    write_csv(folder / "results.csv", results)
    figures = {}
    for spec in worlds:
        name = f"figure_14_{spec.key}.png"
        write_figure(folder / name, figure_14(results, spec.key))
        figures[f"Fig. 14, {spec.key}"] = f"{NAME}/{name}"
        tail = f"converged_{spec.key}.png"
        write_figure(folder / tail, figure_converged(results, spec.key))
        figures[f"{spec.key} runs converged"] = f"{NAME}/{tail}"
    summary = summarise(results, setups)
    summary["figures"] = figures
    summary["config"] = asdict(config)
    summary["agents"] = [asdict(a) for a in AGENTS]
    summary["budgets"] = {spec.key: spec.budget for spec in worlds}
    summary["seed"] = options.seed
    write_json(folder / "summary.json", summary)
    return summary


def _fmt(value: float | None) -> str:
    """A convergence step for the report's table."""
    return "not converged" if value is None else f"{value:,.0f}"


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for report.md: our convergence steps and ratios beside the paper's.

    Args:
        summary: The experiment's summary (:func:`reproduce`).
        paper: The paper's facts (:func:`priorlab.paper.paper_facts`) or their grid-world part.

    Returns:
        The section's Markdown.
    """
    facts = paper["gridworld"] if "gridworld" in paper else paper
    lines = [
        "## Grid world: skill mixing (Sec. 4.2, Fig. 14)",
        "",
        "A run converges at the first evaluation from which every later greedy evaluation from S "
        "takes the optimal number of steps; means and medians are over converged runs.",
        "",
        "| world | agent | runs | converged | mean steps | median steps | paper |",
        "| --- | --- | ---: | ---: | ---: | ---: | --- |",
    ]
    sizes = [k for k in summary if isinstance(summary[k], dict) and "TRA" in summary[k]]
    for key in sizes:
        entry = summary[key]
        paper_size = facts.get("sizes", {}).get(key, {})
        for agent in ("TRA", "SBA"):
            a = entry.get(agent)
            if not a:
                continue
            fact = paper_size.get(f"{agent}_convergence_steps")
            lines.append(
                f"| {key} | {agent} | {a['runs']} | {a['converged_runs']} | "
                f"{_fmt(a['convergence_steps_mean'])} | {_fmt(a['convergence_steps_median'])} | "
                f"{format_fact(fact) if fact else '-'} |"
            )
    lines += [
        "",
        "| world | TRA / SBA, means (ours) | medians (ours) | paper |",
        "| --- | ---: | ---: | --- |",
    ]
    for key in sizes:
        entry = summary[key]
        fact = facts.get("sizes", {}).get(key, {}).get("ratio")
        ratio = entry.get("ratio_mean")
        text = (
            "-"
            if ratio is None
            else f"{ratio:.1f}" + (" (lower bound)" if entry.get("ratio_is_lower_bound") else "")
        )
        median = entry.get("ratio_median")
        med = "-" if median is None else f"{median:.1f}"
        lines.append(f"| {key} | {text} | {med} | {format_fact(fact) if fact else '-'} |")
    lines.append("")
    for key, path in summary.get("figures", {}).items():
        lines.append(f"![{key}]({path})")
    lines += ["", *_differences(summary, sizes, facts)]
    return "\n".join(lines) + "\n"


def _differences(summary: dict[str, Any], sizes: list[str], facts: dict[str, Any]) -> list[str]:
    """Sentences saying where our numbers meet the paper's and where not, and why."""
    out = []
    for key in sizes:
        entry, paper_size = summary[key], facts.get("sizes", {}).get(key)
        if not paper_size:
            continue
        tra, sba = entry["TRA"], entry["SBA"]
        sba_fact, ratio_fact = paper_size["SBA_convergence_steps"], paper_size["ratio"]
        parts = []
        if sba["convergence_steps_mean"] is not None:
            within = sba["convergence_steps_mean"] < sba_fact["value"]
            parts.append(
                f"our SBA converges in {sba['convergence_steps_mean']:,.0f} steps on average, "
                + ("within" if within else "above")
                + f" the paper's {sba_fact['relation']} {sba_fact['value']:,}"
            )
        if tra["converged_runs"] < tra["runs"]:
            parts.append(
                f"{tra['runs'] - tra['converged_runs']} of {tra['runs']} TRA runs did not converge "
                f"within {tra.get('budget_steps_max', 0):,} steps, so the ratio is a lower bound"
            )
        ratio = entry.get("ratio_mean")
        if ratio is not None:
            paper_ratio = f"{ratio_fact['relation']} {ratio_fact['value']}"
            text = f"the ratio of means is {ratio:.1f} (paper {paper_ratio})"
            if entry.get("ratio_median") is not None:
                text += f" and the ratio of medians {entry['ratio_median']:.1f}"
            parts.append(text)
        out.append(f"- {key}: " + "; ".join(parts) + ".")
    out += ["", _why_we_differ(summary, sizes)]
    return out


def _why_we_differ(summary: dict[str, Any], sizes: list[str]) -> str:
    """The explanation of the gap to the paper, its one measured claim filled from the runs.

    The claim is the tabula rasa agent's heavy tail: its slowest converged run against its
    median, per world; where the slowest is not at least ten times the median, the sentence
    says so instead.
    """
    tails = []
    for key in sizes:
        tra = summary[key]["TRA"]
        slowest, median = tra.get("convergence_steps_max"), tra.get("convergence_steps_median")
        if slowest and median:
            tails.append((key, slowest, median))
    heavy = bool(tails) and all(slowest >= 10 * median for _, slowest, median in tails)
    numbers = "; ".join(
        f"at {key} its slowest converged run took {slowest:,.0f} steps, its median {median:,.0f}"
        for key, slowest, median in tails
    )
    if heavy:
        tail = (
            "The tabula rasa agent's convergence times are therefore heavy-tailed "
            f"({numbers}), and the slow runs dominate every mean."
        )
    elif tails:
        tail = (
            "In this run the tabula rasa agent's convergence times are not heavy-tailed "
            f"({numbers})."
        )
    else:
        tail = "No tabula rasa run converged, so its convergence times cannot be compared."
    return (
        "Why we differ: from q0 = 0, with a reward only at G, both agents soon find a path a "
        "few steps too long; alternatives tried once keep stale low values that the greedy "
        "policy never revisits (the exploration trap studied by Koenig & Simmons, 1993, cited "
        f"by the paper). {tail} And at the paper's temperature 1 the goal-homing skill's "
        "probabilities differ by a few hundredths, so under epsilon-greedy selection on p_ECM "
        "it mostly breaks ties of obstacle avoidance, whose 0/1 preferences decide. The "
        "choices behind these numbers are listed in notebooks/04-skill-mixing.ipynb and in "
        "GridConfig."
    )
