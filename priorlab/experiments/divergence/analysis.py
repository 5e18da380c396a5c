"""Analysing the divergence experiment: DataFrames in, tables, thresholds and figures out.

Nothing here runs an agent. The tables: :func:`final_weight_norms` and
:func:`trajectory_verdict` read a :func:`~.experiment.run_baird` table;
:func:`bounded_runs`, :func:`summarise_sweep`, :func:`measured_beta_threshold` and
:func:`per_run_beta_thresholds` read a :func:`~.experiment.run_beta_sweep` table;
:func:`expected_growth_table` tabulates the exact expected update (:mod:`.theory`) on the swept
grid. One function per figure, each returning a matplotlib Figure: :func:`figure_baird_star`
(S&B Fig. 11.1), :func:`figure_two_state`, :func:`figure_trajectories`, :func:`figure_11_2`
(S&B Fig. 11.2) and :func:`figure_beta_sweep`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from priorlab.envs.baird import baird_counterexample
from priorlab.experiments.divergence.experiment import ecm_behaviour
from priorlab.experiments.divergence.sweep import DivergenceConfig
from priorlab.experiments.divergence.theory import expected_growth_rate, expected_update_matrix

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "final_weight_norms",
    "trajectory_verdict",
    "expected_growth_table",
    "bounded_runs",
    "summarise_sweep",
    "measured_beta_threshold",
    "per_run_beta_thresholds",
    "figure_baird_star",
    "figure_two_state",
    "figure_trajectories",
    "figure_11_2",
    "figure_beta_sweep",
]

#: Subscript digits for figure labels (plain text renders much faster than mathtext).
_SUB = "₀₁₂₃₄₅₆₇₈₉"

#: Components of Baird's six upper weights ``w_1..w_6`` (S&B numbering).
_UPPER = range(1, 7)


# --- Tables ---------------------------------------------------------------------------------


def final_weight_norms(weights: pd.DataFrame) -> dict[str, float]:
    """``||w||`` at the last step of each method of a :func:`~.experiment.run_baird` table.

    Args:
        weights: Rows of :func:`~.experiment.run_baird`.

    Returns:
        Method name -> the norm of its final weight vector.
    """
    last = weights[weights["step"] == weights["step"].max()]
    return {
        str(method): float(np.linalg.norm(rows.sort_values("component")["w"].to_numpy()))
        for method, rows in last.groupby("method")
    }


def trajectory_verdict(weights: pd.DataFrame) -> str:
    """What a :func:`~.experiment.run_baird` table shows, in one line: norms and expected rate.

    Args:
        weights: Rows of :func:`~.experiment.run_baird` (one ``beta``, ``alpha`` and ``gamma``).

    Returns:
        The final ``||w||`` of each method beside ``||w0||``, and the discrete growth rate
        :func:`~.theory.expected_growth_rate` of the expected update at ``alpha`` with its verdict
        (bounded iff ``<= 0``).
    """
    beta, alpha, gamma = (float(weights[c].iloc[0]) for c in ("beta", "alpha", "gamma"))
    problem = baird_counterexample(gamma)
    rate = expected_growth_rate(problem, beta, alpha)
    norms = ", ".join(f"{m} {v:.3g}" for m, v in final_weight_norms(weights).items())
    verdict = "stays bounded" if rate <= 0.0 else "grows without bound"
    return (
        f"final ||w||: {norms} (||w0|| = {np.linalg.norm(problem.w0):.3g}). "
        f"Expected update: log max|1 + alpha lambda| = {rate:+.2e} per step, so it {verdict}."
    )


def expected_growth_table(config: DivergenceConfig) -> pd.DataFrame:
    """The expected update on Baird's problem for every ``beta``: rates and final norm.

    Args:
        config: The settings (``gamma``, ``alpha``, ``betas``, ``sweep_steps``).

    Returns:
        Rows ``beta, p_solid, rate, rate_discrete, w_norm_final``: the continuous and discrete
        growth rates of :func:`~.theory.expected_growth_rate`, and ``||w||`` after ``sweep_steps``
        expected updates ``w <- (I + alpha A(beta)) w`` from ``w0`` (the matrix form of
        :func:`priorlab.learners.expected_td_update`; here ``r = 0`` so ``b = 0``).
    """
    problem = baird_counterexample(config.gamma)
    rows = []
    for beta in config.betas:
        A = expected_update_matrix(problem, beta)
        step = np.eye(A.shape[0]) + config.alpha * A
        w_final = np.linalg.matrix_power(step, config.sweep_steps) @ problem.w0
        b = ecm_behaviour(beta, problem.target, problem.behaviour)
        rows.append(
            (
                beta,
                float(b[0, 1]),
                expected_growth_rate(problem, beta),
                expected_growth_rate(problem, beta, config.alpha),
                float(np.linalg.norm(w_final)),
            )
        )
    return pd.DataFrame(rows, columns=["beta", "p_solid", "rate", "rate_discrete", "w_norm_final"])


def bounded_runs(sweep: pd.DataFrame) -> pd.Series:
    """Whether each run of a sweep stayed bounded, indexed by ``(beta, run)``.

    A run counts as bounded when the largest value error ``||Phi w||`` of the second half of
    the run is no larger than the largest of the first half (step 0 included): the envelope
    did not grow. (A single late snapshot would mislead: near the threshold the weights
    oscillate with a period of several thousand steps.)

    Args:
        sweep: :func:`~.experiment.run_beta_sweep`'s table.

    Returns:
        ``bounded`` (bool) per ``(beta, run)``.
    """
    half = sweep["step"].max() / 2
    first = sweep[sweep["step"] <= half].groupby(["beta", "run"])["value_norm"].max()
    second = sweep[sweep["step"] > half].groupby(["beta", "run"])["value_norm"].max()
    return (second <= first).rename("bounded")


def summarise_sweep(sweep: pd.DataFrame) -> pd.DataFrame:
    """Per ``beta``: final ``||w||`` across runs and how many runs stayed bounded.

    Args:
        sweep: :func:`~.experiment.run_beta_sweep`'s table.

    Returns:
        Rows ``beta, runs, w_norm_median, w_norm_min, w_norm_max, bounded_runs, bounded``
        (:func:`bounded_runs` says what bounded means; ``bounded``: every run was).
    """
    last = sweep["step"].max()
    bounded = bounded_runs(sweep).groupby(level="beta").agg(["sum", "size"])
    final = sweep[sweep["step"] == last].groupby("beta")["w_norm"]
    out = pd.DataFrame(
        {
            "runs": bounded["size"],
            "w_norm_median": final.median(),
            "w_norm_min": final.min(),
            "w_norm_max": final.max(),
            "bounded_runs": bounded["sum"],
        }
    ).reset_index()
    out["bounded"] = out["bounded_runs"] == out["runs"]
    return out


def measured_beta_threshold(summary: pd.DataFrame) -> float:
    """The smallest swept ``beta`` from which on every run stays bounded (at it and above).

    Args:
        summary: :func:`summarise_sweep`'s table (or any table with ``beta, bounded``).

    Returns:
        That ``beta``, or ``nan`` if even the largest swept ``beta`` has an unbounded run.
    """
    s = summary.sort_values("beta")
    bounded = s["bounded"].to_numpy()
    if not bounded[-1]:
        return float("nan")
    k = len(bounded)
    while k > 0 and bounded[k - 1]:
        k -= 1
    return float(s["beta"].iloc[k])


def per_run_beta_thresholds(sweep: pd.DataFrame) -> pd.DataFrame:
    """For each run (seed), the smallest swept ``beta`` from which that run stays bounded.

    Every run uses the same generator at every ``beta``, so each run gives its own measured
    threshold; their spread shows how much the sampled threshold depends on the seed.
    :func:`measured_beta_threshold` is their maximum.

    Args:
        sweep: :func:`~.experiment.run_beta_sweep`'s table.

    Returns:
        Rows ``run, beta_threshold`` (``nan`` where the run is unbounded at the largest beta).
    """
    flags = bounded_runs(sweep).reset_index()
    rows = []
    for run, part in flags.groupby("run"):
        rows.append((run, measured_beta_threshold(part)))
    return pd.DataFrame(rows, columns=["run", "beta_threshold"])


# --- Figures --------------------------------------------------------------------------------


def figure_baird_star() -> Figure:
    """Baird's star (S&B Fig. 11.1): six upper states, the lower state, both actions.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    xs = np.linspace(-5, 5, 6)
    top, bottom = 2.0, -1.5
    labels = [f"2w{_SUB[i + 1]} + w₈" for i in range(6)]
    for x, label in zip(xs, labels, strict=True):
        ax.add_patch(plt.Circle((x, top), 0.62, fill=False, lw=1.5))
        ax.text(x, top, label, ha="center", va="center", fontsize=9)
        ax.annotate(
            "",
            xy=(0.0, bottom + 0.62),
            xytext=(x, top - 0.62),
            arrowprops={"arrowstyle": "->", "lw": 1.2, "color": "tab:blue"},
        )
    ax.add_patch(plt.Circle((0.0, bottom), 0.7, fill=False, lw=1.5))
    ax.text(0.0, bottom, "w₇ + 2w₈", ha="center", va="center", fontsize=9)
    ax.annotate(
        "",
        xy=(0.45, bottom - 0.55),
        xytext=(-0.45, bottom - 0.55),
        arrowprops={
            "arrowstyle": "->",
            "lw": 1.2,
            "color": "tab:blue",
            "connectionstyle": "arc3,rad=1.2",
        },
    )
    # Dashed: from every state to the six upper states; drawn as a bus above the upper row,
    # fed from the lower state (the upper states reach it directly).
    bus = top + 1.0
    ax.plot([xs[0], xs[-1]], [bus, bus], ls="--", lw=1.2, color="tab:orange")
    for x in xs:
        ax.annotate(
            "",
            xy=(x, top + 0.62),
            xytext=(x, bus),
            arrowprops={"arrowstyle": "->", "lw": 1.2, "ls": "--", "color": "tab:orange"},
        )
    ax.plot([5.9, 5.9, 0.75], [bus, bottom, bottom], ls="--", lw=1.2, color="tab:orange")
    ax.plot([xs[-1], 5.9], [bus, bus], ls="--", lw=1.2, color="tab:orange")
    for i, x in enumerate(xs):
        ax.text(x - 0.75, top + 0.55, str(i + 1), fontsize=8, color="grey")
    ax.text(-0.95, bottom + 0.6, "7", fontsize=8, color="grey")
    ax.text(
        0,
        bus + 0.25,
        "dashed: to one of the six upper states, each w.p. 1/6 (from every state)",
        ha="center",
        fontsize=9,
        color="tab:orange",
    )
    ax.text(
        0,
        bottom - 1.45,
        "solid: to the lower state (from every state)",
        ha="center",
        fontsize=9,
        color="tab:blue",
    )
    ax.text(
        -5.9,
        -0.3,
        "b: dashed 6/7, solid 1/7\nπ: solid always\nreward 0, γ = 0.99",
        fontsize=9,
        ha="left",
        va="top",
    )
    ax.set_xlim(-6, 6.2)
    ax.set_ylim(-3.3, bus + 0.8)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Baird's counterexample (Sutton & Barto Fig. 11.1)")
    fig.tight_layout()
    return fig


def figure_two_state(two_state: pd.DataFrame, tvr: pd.DataFrame) -> Figure:
    """Growth factor per update against ``gamma``: measured (points) and closed form (lines).

    Args:
        two_state: :func:`~.experiment.run_two_state`'s table.
        tvr: :func:`~.experiment.run_tsitsiklis_van_roy`'s table.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4))
    g = two_state[two_state["kind"] == "growth"]
    alpha = g["alpha"].iloc[0]
    ax.plot(g["gamma"], g["closed_form"], color="k", lw=1)
    ax.plot(
        g["gamma"],
        g["w"],
        "o",
        color="k",
        ms=4,
        label=f"w → 2w, TD(0), α = {alpha:g}: 1 + α(2γ − 1)",
    )
    for eps, rows in tvr.groupby("epsilon"):
        line = ax.plot(rows["gamma"], rows["closed_form"], lw=1)[0]
        ax.plot(
            rows["gamma"],
            rows["growth"],
            "s",
            ms=3.5,
            color=line.get_color(),
            label=f"T&VR, LS-DP, ε = {eps:g}: (6 − 4ε)γ/5",
        )
    ax.axhline(1.0, color="grey", ls=":")
    ax.set_xlabel("γ")
    ax.set_ylabel("w(k+1) / w(k)")
    ax.set_title("Growth per update (above 1: divergence)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure_trajectories(weights: pd.DataFrame, title: str | None = None) -> Figure:
    """The components ``w_1..w_8`` against steps, one panel per method (S&B Fig. 11.2 style).

    Where the six upper weights ``w_1..w_6`` are equal all the way, up to round-off (the
    expected update treats the upper states alike; on-policy they are never updated), they are
    drawn as one line, labelled so. Each component keeps its colour across panels, and each
    panel has a legend.

    Args:
        weights: Rows of :func:`~.experiment.run_baird` (one ``beta``).
        title: Figure title (default: the ``beta``).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    methods = list(dict.fromkeys(weights["method"]))
    fig, axes = plt.subplots(1, len(methods), figsize=(5.2 * len(methods), 4.0), squeeze=False)
    for ax, method in zip(axes[0], methods, strict=True):
        table = weights[weights["method"] == method].pivot(
            index="step", columns="component", values="w"
        )
        upper = table[list(_UPPER)].to_numpy()
        if np.allclose(upper, upper[:, :1], rtol=1e-9, atol=1e-12):  # equal up to round-off
            ax.plot(table.index, upper[:, 0], lw=1.2, color="C0", label="w₁ … w₆ (all equal)")
            shown = [c for c in table.columns if c not in _UPPER]
        else:
            shown = list(table.columns)
        for comp in shown:
            ax.plot(table.index, table[comp], lw=1.2, color=f"C{comp - 1}", label=f"w{_SUB[comp]}")
        ax.set_title(method)
        ax.set_xlabel("steps" if "TD" in method else "sweeps")
        ax.axhline(0.0, color="grey", lw=0.5)
        # Below the panel: with eight curves no corner inside is free.
        ax.legend(fontsize=8, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    axes[0][0].set_ylabel("weight")
    beta = weights["beta"].iloc[0]
    fig.suptitle(title or f"Baird's counterexample, ECM weight on the learner beta = {beta:g}")
    # A fixed layout, not tight_layout: that would cost a second full draw on every widget re-run.
    fig.subplots_adjust(left=0.075, right=0.985, top=0.85, bottom=0.26, wspace=0.2)
    return fig


def figure_11_2(weights: pd.DataFrame) -> Figure:
    """S&B Fig. 11.2: off-policy semi-gradient TD(0) and semi-gradient DP diverge (``beta = 0``).

    Args:
        weights: :func:`~.experiment.run_baird` rows at ``beta = 0``.

    Returns:
        The matplotlib Figure.
    """
    return figure_trajectories(
        weights, "Sutton & Barto Fig. 11.2 reproduced: beta = 0, the plain off-policy controller"
    )


def figure_beta_sweep(
    sweep: pd.DataFrame,
    expected: pd.DataFrame,
    measured_threshold: float,
    exact_threshold: float,
) -> Figure:
    """``||w||`` after the sweep's steps against the ECM weight ``beta``, and the exact rates.

    Args:
        sweep: :func:`~.experiment.run_beta_sweep`'s table.
        expected: :func:`expected_growth_table`'s table.
        measured_threshold: :func:`measured_beta_threshold` of the sweep.
        exact_threshold: :func:`~.theory.beta_threshold_from_eigenvalues` (continuous time).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    last = sweep["step"].max()
    final = sweep[sweep["step"] == last]
    med = final.groupby("beta")["w_norm"].median()
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(7, 6.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]}
    )
    ax.semilogy(
        final["beta"],
        final["w_norm"],
        ".",
        color="tab:blue",
        alpha=0.4,
        ms=5,
        label=f"sampled TD(0), each of {final['run'].nunique()} runs",
    )
    ax.semilogy(med.index, med.to_numpy(), "-", color="tab:blue", label="median")
    ax.semilogy(
        expected["beta"], expected["w_norm_final"], "--", color="k", lw=1, label="expected update"
    )
    w0_norm = float(np.linalg.norm(baird_counterexample().w0))
    ax.axhline(w0_norm, color="grey", ls=":", label="‖w₀‖")
    for a in (ax, ax2):
        a.axvline(exact_threshold, color="k", lw=0.8)
        if np.isfinite(measured_threshold):
            a.axvline(measured_threshold, color="tab:red", lw=0.8, ls="--")
    # Labels in axes coordinates (y), right-aligned against the threshold lines: inside the
    # axes whatever the data limits.
    ax.text(
        exact_threshold,
        0.55,
        f"exact {exact_threshold:.3f} ",
        ha="right",
        va="center",
        fontsize=8,
        transform=ax.get_xaxis_transform(),
    )
    if np.isfinite(measured_threshold):
        ax.text(
            measured_threshold,
            0.45,
            f" measured {measured_threshold:.2f}",
            ha="left",
            va="center",
            color="tab:red",
            fontsize=8,
            transform=ax.get_xaxis_transform(),
        )
    ax.set_ylabel(f"‖w‖ after {last:,} steps")
    ax.set_title("ECM behaviour Mixture([beta, 1 - beta]) over (target, static controller)")
    ax.legend(fontsize=8, loc="lower left")
    ax2.plot(expected["beta"], expected["rate"], "k-", lw=1)
    ax2.axhline(0.0, color="grey", lw=0.5)
    ax2.set_ylabel("max Re λ(A(β))")
    ax2.set_xlabel("beta: ECM weight on the learner (0 = off-policy, 1 = on-policy)")
    fig.tight_layout()
    return fig
