"""Reproducing the divergence experiment: files in ``out/divergence/`` and its report section.

:func:`reproduce` runs everything (:mod:`.experiment`), summarises it (:mod:`.analysis`,
:mod:`.theory`) and writes the CSVs, the PNGs and ``summary.json`` atomically
(:mod:`priorlab.io`); :func:`report_section` turns the summary into the Markdown of
``report.md``.
"""

from __future__ import annotations

import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import pandas as pd

from priorlab.envs.baird import baird_counterexample
from priorlab.envs.counterexamples import (
    tsitsiklis_van_roy_gamma_threshold,
    two_state_gamma_threshold,
    two_state_growth_factor,
)
from priorlab.experiments.common import Progress, ReproduceOptions, quiet
from priorlab.experiments.divergence import analysis, experiment, theory
from priorlab.experiments.divergence.sweep import NAME, DivergenceConfig
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.sampling import spawn_generators

__all__ = ["reproduce", "report_section"]


def reproduce(
    out_dir: Path,
    options: ReproduceOptions,
    progress: Progress = quiet,
    config: DivergenceConfig | None = None,
) -> dict[str, Any]:
    """Run the divergence experiment and write ``out_dir/divergence/``.

    Args:
        out_dir: Output folder.
        options: ``seed`` and ``runs`` (runs per ``beta``; default ``config.runs``).
        progress: Progress callback.
        config: Settings (default :class:`DivergenceConfig`).

    Returns:
        The summary dict (also written to ``summary.json``).
    """
    start = time.perf_counter()
    config = config or DivergenceConfig()
    if options.runs is not None:
        config = replace(config, runs=int(options.runs))
    folder = ensure_dir(Path(out_dir) / NAME)
    problem = baird_counterexample(config.gamma)

    two_state = experiment.run_two_state(config)
    tvr = experiment.run_tsitsiklis_van_roy(config)
    progress("divergence: two-state and Tsitsiklis-Van Roy examples done")

    rng_fig, rng_on = spawn_generators(options.seed, 2)
    fig_off = experiment.run_baird(rng_fig, 0.0, config.alpha, config.gamma, config.figure_steps)
    fig_on = experiment.run_baird(rng_on, 1.0, config.alpha, config.gamma, config.on_policy_steps)
    progress("divergence: Fig. 11.2 runs done")

    sweep = experiment.run_beta_sweep(config, options.seed)
    expected = analysis.expected_growth_table(config)
    table = analysis.summarise_sweep(sweep)
    measured = analysis.measured_beta_threshold(table)
    per_run = analysis.per_run_beta_thresholds(sweep)
    exact = theory.beta_threshold_from_eigenvalues(problem)
    exact_discrete = theory.beta_threshold_from_eigenvalues(problem, config.alpha)
    progress(f"divergence: beta sweep done ({len(config.betas)} betas x {config.runs} runs)")

    norms_off, norms_on = analysis.final_weight_norms(fig_off), analysis.final_weight_norms(fig_on)
    last = sweep["step"].max()
    at = table.set_index("beta")
    eps = config.tvr_epsilons[len(config.tvr_epsilons) // 2]
    summary: dict[str, Any] = {
        **_examples_summary(config, eps),
        "gamma": config.gamma,
        "alpha": config.alpha,
        "figure_steps": config.figure_steps,
        "baird_td_norm_fig_11_2": norms_off["semi-gradient TD(0)"],
        "baird_dp_norm_fig_11_2": norms_off["semi-gradient DP"],
        "on_policy_steps": config.on_policy_steps,
        "baird_onpolicy_td_norm": norms_on["semi-gradient TD(0)"],
        "baird_onpolicy_fixed_point": theory.on_policy_fixed_point(problem).tolist(),
        "baird_onpolicy_fixed_point_error": theory.on_policy_fixed_point_error(
            problem, config.alpha, 10 * config.sweep_steps
        ),
        "baird_onpolicy_fixed_point_updates": 10 * config.sweep_steps,
        "sweep_steps": int(last),
        "runs": config.runs,
        "seed": options.seed,
        "baird_td_final_norm": float(at.loc[0.0, "w_norm_median"]),
        "baird_onpolicy_final_norm": float(at.loc[1.0, "w_norm_median"]),
        "beta_threshold": measured,
        "beta_threshold_per_run_min": float(per_run["beta_threshold"].min()),
        "beta_threshold_per_run_median": float(per_run["beta_threshold"].median()),
        "beta_threshold_per_run_max": float(per_run["beta_threshold"].max()),
        "beta_threshold_exact": exact,
        "beta_threshold_exact_discrete_alpha": exact_discrete,
        "beta_threshold_closed_form": theory.beta_threshold_closed_form(config.gamma),
        "betas": list(config.betas),
        "config": {k: v for k, v in asdict(config).items() if k not in ("betas", "gamma_grid")},
    }
    _write_files(folder, two_state, tvr, fig_off, fig_on, sweep, table, expected, measured, exact)
    progress(f"divergence: written in {time.perf_counter() - start:.1f} s")
    write_json(folder / "summary.json", summary)
    return summary


def _examples_summary(config: DivergenceConfig, eps: float) -> dict[str, Any]:
    """The summary's entries of the two-state and Tsitsiklis-Van Roy examples."""
    return {
        "two_state_alpha": config.two_state_alpha,
        "two_state_gamma": config.two_state_gamma,
        "two_state_growth_factor": experiment.two_state_measured_growth(
            config.two_state_alpha, config.two_state_gamma
        ),
        "two_state_growth_factor_closed_form": two_state_growth_factor(
            config.two_state_alpha, config.two_state_gamma
        ),
        "two_state_gamma_threshold_measured": experiment.measured_gamma_threshold(
            "two_state", config.two_state_alpha
        ),
        "two_state_gamma_threshold_closed_form": two_state_gamma_threshold(),
        "tvr_epsilon": eps,
        "tvr_gamma_threshold_measured": experiment.measured_gamma_threshold(
            "tsitsiklis_van_roy", epsilon=eps
        ),
        "tvr_gamma_threshold_closed_form": tsitsiklis_van_roy_gamma_threshold(eps),
    }


def _write_files(
    folder: Path,
    two_state: pd.DataFrame,
    tvr: pd.DataFrame,
    fig_off: pd.DataFrame,
    fig_on: pd.DataFrame,
    sweep: pd.DataFrame,
    table: pd.DataFrame,
    expected: pd.DataFrame,
    measured: Any,
    exact: Any,
) -> None:
    """Write the experiment's CSVs and figures into ``folder``."""
    write_csv(folder / "two_state.csv", two_state)
    write_csv(folder / "tsitsiklis_van_roy.csv", tvr)
    write_csv(folder / "figure_11_2.csv", pd.concat([fig_off, fig_on], ignore_index=True))
    write_csv(folder / "beta_sweep.csv", sweep)
    write_csv(folder / "beta_sweep_summary.csv", table)
    write_csv(folder / "expected_update.csv", expected)
    write_figure(folder / "baird_star.png", analysis.figure_baird_star())
    write_figure(folder / "two_state.png", analysis.figure_two_state(two_state, tvr))
    write_figure(folder / "figure_11_2.png", analysis.figure_11_2(fig_off))
    write_figure(
        folder / "on_policy.png",
        analysis.figure_trajectories(fig_on, "The same learners on-policy: beta = 1"),
    )
    write_figure(
        folder / "beta_sweep.png", analysis.figure_beta_sweep(sweep, expected, measured, exact)
    )


def _quantity_rows(s: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The report table's rows: quantity, ours, the closed form or Sutton & Barto's."""
    fig_n, sweep_n = f"{s['figure_steps']:,}", f"{s['sweep_steps']:,}"
    return [
        (
            f"w -> 2w: growth per update (alpha {s['two_state_alpha']:g}, "
            f"gamma {s['two_state_gamma']:g})",
            f"{s['two_state_growth_factor']:.6g}",
            f"{s['two_state_growth_factor_closed_form']:.6g}",
        ),
        (
            "w -> 2w: diverges above gamma",
            f"{s['two_state_gamma_threshold_measured']:.6f}",
            f"{s['two_state_gamma_threshold_closed_form']:g}",
        ),
        (
            f"Tsitsiklis & Van Roy (epsilon {s['tvr_epsilon']:g}): diverges above gamma",
            f"{s['tvr_gamma_threshold_measured']:.6f}",
            f"{s['tvr_gamma_threshold_closed_form']:.6f}",
        ),
        (
            f"Baird, off-policy TD(0): ||w|| after {fig_n} steps",
            f"{s['baird_td_norm_fig_11_2']:.4g}",
            "grows without bound (Fig. 11.2)",
        ),
        (
            f"Baird, semi-gradient DP: ||w|| after {fig_n} sweeps",
            f"{s['baird_dp_norm_fig_11_2']:.4g}",
            "grows without bound (Fig. 11.2)",
        ),
        (
            f"Baird, beta = 0 (off-policy): median ||w|| after {sweep_n} steps",
            f"{s['baird_td_final_norm']:.4g}",
            "--",
        ),
        (
            f"Baird, beta = 1 (on-policy): median ||w|| after {sweep_n} steps",
            f"{s['baird_onpolicy_final_norm']:.4g}",
            "bounded",
        ),
        (
            f"smallest beta keeping w bounded, sampled TD(0), {s['runs']} runs",
            f"{s['beta_threshold']:.3g}",
            "--",
        ),
        (
            "the same, run by run (each run its own seed): min / median / max",
            f"{s['beta_threshold_per_run_min']:.3g} / {s['beta_threshold_per_run_median']:.3g} / "
            f"{s['beta_threshold_per_run_max']:.3g}",
            "--",
        ),
        (
            f"the same from the eigenvalues of A(beta) (continuous / alpha = {s['alpha']:g})",
            f"{s['beta_threshold_exact']:.4f} / {s['beta_threshold_exact_discrete_alpha']:.4f}",
            f"{s['beta_threshold_closed_form']:.4f} (worked by hand)",
        ),
    ]


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """The Markdown section of ``report.md`` for this experiment.

    Args:
        summary: :func:`reproduce`'s summary.
        paper: :func:`priorlab.paper.paper_facts` (the ``divergence`` section holds the claim).

    Returns:
        Markdown text.
    """
    facts = paper.get(NAME, {})
    claim = facts.get("claim", "the ECM alleviates the divergence of strict off-policy controllers")
    section = facts.get("section", "2.4, 3.2")
    s = summary
    gap = s["beta_threshold"] - s["beta_threshold_exact"]
    relation = f"{gap:+.3f} from"
    sweep_n = f"{s['sweep_steps']:,}"
    table = "\n".join(f"| {a} | {b} | {c} |" for a, b, c in _quantity_rows(s))
    return f"""## Off-policy divergence and the ECM (Sec. {section})

The paper claims, without an experiment: "{claim}". We show it on the standard examples of
Sutton & Barto (2nd ed., Sec. 11.2); the paper gives no numbers to compare with.

| quantity | ours | closed form / S&B |
| --- | --- | --- |
{table}

![Baird's star](divergence/baird_star.png)
![Fig. 11.2 reproduced](divergence/figure_11_2.png)
![On-policy](divergence/on_policy.png)
![beta sweep](divergence/beta_sweep.png)
![growth factors](divergence/two_state.png)

**What this shows.** Off-policy linear TD(0) and DP diverge on Baird's problem, as the paper's
Sec. 2.4 says, and the cause is the state distribution: the same updates weighted by the
on-policy distribution converge (after {s["baird_onpolicy_fixed_point_updates"]:,} expected
on-policy updates the weights are {s["baird_onpolicy_fixed_point_error"]:.2g} from the
closed-form fixed point, ``w0`` minus its projection on ``x(7)``). Mixing the learner's target
policy into the behaviour with the ECM weight beta moves the behaviour's state distribution
toward the learner's, and from beta = {s["beta_threshold"]:.3g} on (sampled;
{s["beta_threshold_exact"]:.3f} for the expected update) the weights stay bounded: on this
problem the ECM does remove the divergence, as Sec. 3.2 claims.

**What it does not show.** That the ECM removes divergence in general, or in the paper's own
experiments. The bound is problem-specific (on Baird's problem it depends on gamma and falls to
0 for gamma <= 45/51); beta must be large, so the behaviour follows the learner most of the
time -- the opposite of strong guidance by the prior controller; and the target policy here is
fixed, whereas the paper's learner is a Q-learner whose greedy target changes as it learns.
The sampled threshold is measured on a grid of {len(s["betas"])} values of beta (step 0.01 near
the threshold) over {sweep_n} steps and {s["runs"]} runs, so it is known only to that
resolution; it lies {relation} the expected-update threshold. It also depends on the seeds:
run by run the threshold ranges from {s["beta_threshold_per_run_min"]:.3g} to
{s["beta_threshold_per_run_max"]:.3g}, and the all-runs threshold is the largest of these, so
more runs can only raise it. The paper's own experiments
(Sec. 4) are tabular or use a multiplexor, where the question does not arise in this form.
"""
