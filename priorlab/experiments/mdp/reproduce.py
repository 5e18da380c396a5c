"""``priorlab reproduce mdp``: the experiment's files and its section of ``report.md``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from priorlab.experiments.common import Progress, ReproduceOptions, quiet
from priorlab.experiments.mdp.analysis import dp_table, figure_convergence, summary_dict
from priorlab.experiments.mdp.experiment import run_controllers, solve_dp
from priorlab.experiments.mdp.sweep import NAME, RUNS, QLearningConfig
from priorlab.io import write_csv, write_figure, write_json
from priorlab.mdp import three_state_mdp

__all__ = ["reproduce", "report_section"]


def reproduce(
    out_dir: Path, options: ReproduceOptions, progress: Progress = quiet
) -> dict[str, Any]:
    """Write ``out_dir/mdp/``: DP tables, Q-learning curves, the figure and ``summary.json``.

    Args:
        out_dir: The folder ``priorlab reproduce`` writes to.
        options: Seed and runs per controller (default :data:`~.sweep.RUNS`).
        progress: Called with a line as the work goes on.

    Returns:
        The summary (as written to ``summary.json``).
    """
    config = QLearningConfig()
    runs = options.runs or RUNS
    mdp = three_state_mdp(config.gamma)
    dp = solve_dp(mdp)
    progress(f"mdp: Q-learning, 2 controllers x {runs} runs x {config.steps:,} steps")
    curves = run_controllers(config, runs, options.seed, mdp)
    folder = Path(out_dir) / NAME
    write_csv(folder / "dp.csv", dp_table(dp))
    write_csv(folder / "q_learning.csv", curves)
    write_figure(folder / "q_learning.png", figure_convergence(curves))
    summary = summary_dict(dp, curves, config)
    write_json(folder / "summary.json", summary)
    return summary


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """The ``mdp`` section of ``report.md``.

    Args:
        summary: The output of :func:`reproduce` (or ``summary.json``).
        paper: :func:`priorlab.paper.paper_facts`.

    Returns:
        The section, in Markdown.
    """
    fig2 = paper["mdp"]["figure_2"]
    v = ", ".join(f"{x:.3f}" for x in summary["v_star"])
    lines = [
        "## mdp: DP and Q-learning on a three-state MDP (Sec. 2, Figs. 2-4)",
        "",
        f"The paper's Figure 2 is a {fig2['states']}-state MDP with {fig2['actions']} actions per "
        "state, but the figure is not in the text; ours is our own design "
        "(`priorlab.mdp.three_state_mdp`). The paper reports no numbers for it, so this section "
        "checks its claims qualitatively: DP finds the optimum from the model; Q-learning finds "
        "it from samples, under an on-policy and an off-policy controller alike.",
        "",
        "| quantity | ours | paper |",
        "| --- | --- | --- |",
        f"| V* (gamma = {summary['gamma']}) | {v} | (no numbers) |",
        f"| pi* | {summary['pi_star']} | (no numbers) |",
        f"| value iteration = policy iteration | {summary['dp_methods_agree']} "
        "| claimed (Sec. 2.2) |",
    ]
    for controller, stats in summary["q_learning"].items():
        lines.append(
            f"| Q-learning, {controller}: max abs(Q - Q*) after {stats['steps']:,} steps "
            f"(mean of {stats['runs']} runs) | {stats['final_max_abs_error_mean']:.4f} | "
            "converges (Sec. 2.2) |"
        )
    lines += ["", "![Q-learning convergence](mdp/q_learning.png)", ""]
    return "\n".join(lines)
