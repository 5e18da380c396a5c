"""Experiment ``mdp``: DP versus Q-learning on the three-state MDP (Sec. 2.1-2.3, Figs. 2-4).

Dynamic programming reads the model and finds ``V*``, ``Q*`` and ``pi*`` (value iteration and
policy iteration agree). Q-learning, Eq. (1), only samples the environment and still converges
to ``Q*`` -- whether the learner picks its own actions (on-policy controller, Fig. 3) or a
static random controller acts while it watches (off-policy controller, Fig. 4), because the
problem is tabular. Notebook 02 shows what changes with function approximation.

Both controllers are written as Exploration Control Modules over two sources, the learner's
epsilon-greedy distribution (source 0) and a uniformly random static controller (source 1):
on-policy is ``Mixture([1, 0])``, off-policy ``Mixture([0, 1])``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from priorlab.ecm.mixture import Mixture
from priorlab.envs.finite import FiniteMDPEnv
from priorlab.experiments.common import ReproduceOptions, quiet, spawn_generators
from priorlab.learners.tabular import QLearner
from priorlab.mdp import (
    FiniteMDP,
    greedy_policy,
    policy_iteration,
    three_state_mdp,
    value_iteration,
)

__all__ = [
    "QLearningConfig",
    "CONTROLLERS",
    "controller_ecm",
    "run_q_learning",
    "run_controllers",
    "solve_dp",
    "summarise",
    "figure_convergence",
    "figure_convergence_runs",
    "show_q_learning",
    "reproduce",
    "report_section",
]

NAME = "mdp"

#: The two controllers of Sec. 2.3 as ECM weights on (learner, static random controller).
CONTROLLERS = {"on-policy": (1.0, 0.0), "off-policy": (0.0, 1.0)}


@dataclass(frozen=True)
class QLearningConfig:
    """Q-learning on the three-state MDP. The paper gives none of these values.

    Attributes:
        gamma: Discount factor of the MDP and the learner.
        alpha: Step size of Eq. (1) (the first update of each ``Q(s, a)``).
        alpha_decay: The ``n``-th update of ``Q(s, a)`` uses ``alpha / n ** alpha_decay``.
            0 is the paper's constant step; 0.6 lets the error shrink to zero instead of
            settling at a noise floor set by ``alpha``.
        epsilon: Exploration rate of the learner's own epsilon-greedy distribution ``p_0``.
        steps: Learning steps (actions taken) per run.
        every: Record ``max |Q - Q*|`` every this many steps.
        episode_steps: The MDP is continuing; the environment is restarted in state 0 after this
            many steps (a truncation, not a terminal state: Eq. (1) still bootstraps).
        q0: Initial ``Q`` values.
    """

    gamma: float = 0.9
    alpha: float = 1.0
    alpha_decay: float = 0.6
    epsilon: float = 0.2
    steps: int = 20_000
    every: int = 100
    episode_steps: int = 50
    q0: float = 0.0

    def __post_init__(self) -> None:
        if int(self.steps) < 1 or int(self.every) < 1 or int(self.episode_steps) < 1:
            raise ValueError("steps, every and episode_steps must be >= 1")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must lie in [0, 1]; got {self.epsilon}")


def controller_ecm(controller: str) -> Mixture:
    """The ECM of an on- or off-policy controller (Figs. 3 and 4).

    Raises:
        ValueError: If ``controller`` is not one of :data:`CONTROLLERS`.
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {list(CONTROLLERS)}; got {controller!r}")
    return Mixture(CONTROLLERS[controller])


def run_q_learning(
    mdp: FiniteMDP,
    q_star: np.ndarray,
    controller: str,
    config: QLearningConfig,
    rng: np.random.Generator,
) -> tuple[pd.DataFrame, np.ndarray]:
    """Learn ``Q`` from samples of ``mdp`` and record ``max |Q - Q*|`` as it goes.

    The learner sees only ``(s, a, r, s')`` samples from :class:`~priorlab.envs.FiniteMDPEnv`;
    ``q_star`` is used for the record only, never for learning.

    Args:
        mdp: The MDP (its ``gamma`` is replaced by ``config.gamma``).
        q_star: ``Q*`` of the MDP at ``config.gamma``, for the error curve.
        controller: ``"on-policy"`` or ``"off-policy"``.
        config: Learning parameters.
        rng: Random generator (actions and transitions are drawn from it).

    Returns:
        One row per record (``step``, ``max_abs_error``, ``greedy_is_optimal``: every greedy
        action of ``Q-hat`` is optimal) and the final Q-table.
    """
    ecm = controller_ecm(controller)
    env = FiniteMDPEnv(mdp.with_gamma(config.gamma), max_episode_steps=config.episode_steps)
    env.np_random = rng
    learner = QLearner(
        mdp.n_states,
        mdp.n_actions,
        alpha=config.alpha,
        gamma=config.gamma,
        q0=config.q0,
        alpha_decay=config.alpha_decay,
    )
    p_sources = np.empty((2, mdp.n_actions))
    p_sources[1] = 1.0 / mdp.n_actions  # the static controller: uniformly random
    s, _ = env.reset()
    pi_star = greedy_policy(q_star).ties

    def greedy_optimal() -> bool:
        # every greedy action of Q-hat is optimal under Q*
        return bool(np.all(pi_star[greedy_policy(learner.q, tol=0.0).ties]))

    steps, errors, optimal = [0], [float(np.max(np.abs(learner.q - q_star)))], [greedy_optimal()]
    for t in range(1, config.steps + 1):
        p_sources[0] = learner.distribution(s, config.epsilon)
        a = ecm.select(rng, p_sources, t, check=False)
        s_next, r, terminated, truncated, _ = env.step(a)
        learner.update(s, a, r, s_next, terminated)
        s = s_next
        if terminated or truncated:
            learner.end_episode()
            s, _ = env.reset()
        if t % config.every == 0:
            steps.append(t)
            errors.append(float(np.max(np.abs(learner.q - q_star))))
            optimal.append(greedy_optimal())
    frame = pd.DataFrame({"step": steps, "max_abs_error": errors, "greedy_is_optimal": optimal})
    return frame, learner.q.copy()


def solve_dp(mdp: FiniteMDP) -> dict[str, Any]:
    """``V*``, ``Q*``, ``pi*`` by value iteration and by policy iteration, and whether they agree.

    Returns:
        ``{"value_iteration": DPResult, "policy_iteration": DPResult, "agree": bool}``.
    """
    vi = value_iteration(mdp)
    pi = policy_iteration(mdp)
    return {
        "value_iteration": vi,
        "policy_iteration": pi,
        "agree": bool(np.allclose(vi.v, pi.v, atol=1e-8) and np.array_equal(vi.policy, pi.policy)),
    }


def run_controllers(
    config: QLearningConfig, runs: int, seed: int, mdp: FiniteMDP | None = None
) -> pd.DataFrame:
    """Q-learning under both controllers, ``runs`` seeded runs each, as one tidy DataFrame.

    Args:
        config: Learning parameters.
        runs: Runs per controller.
        seed: Base seed (each run its own ``SeedSequence`` child, shared across controllers).
        mdp: The MDP (default: :func:`~priorlab.mdp.three_state_mdp`).

    Returns:
        Columns ``controller``, ``run``, ``step``, ``max_abs_error``, ``greedy_is_optimal``.
    """
    mdp = (mdp or three_state_mdp()).with_gamma(config.gamma)
    q_star = value_iteration(mdp).q
    frames = []
    for controller in CONTROLLERS:
        for run, rng in enumerate(spawn_generators(seed, runs)):
            frame, _ = run_q_learning(mdp, q_star, controller, config, rng)
            frames.append(frame.assign(controller=controller, run=run))
    columns = ["controller", "run", "step", "max_abs_error", "greedy_is_optimal"]
    return pd.concat(frames, ignore_index=True)[columns]


def summarise(curves: pd.DataFrame) -> pd.DataFrame:
    """Mean and spread of ``max |Q - Q*|`` over runs, per controller and step."""
    g = curves.groupby(["controller", "step"])["max_abs_error"]
    return g.agg(mean="mean", low=lambda x: x.quantile(0.05), high=lambda x: x.quantile(0.95))


def figure_convergence(curves: pd.DataFrame, title: str | None = None):
    """Q-learning approaching ``Q*`` under both controllers, on log-log axes.

    Lines are the mean of ``max |Q - Q*|`` over runs; shaded bands span the 5-95% range of the
    runs (drawn only when there is more than one run). The first record (step 0) is left out
    so that the step axis can be logarithmic.

    Args:
        curves: The output of :func:`run_controllers`.
        title: Figure title (a default is used if ``None``).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    stats = summarise(curves).reset_index()
    stats = stats[stats["step"] > 0]
    runs = curves["run"].nunique()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for controller, part in stats.groupby("controller", sort=False):
        ax.plot(part["step"], part["mean"], label=f"{controller} controller (mean of {runs})")
        if runs > 1:
            ax.fill_between(
                part["step"], part["low"], part["high"], alpha=0.2, label="5-95% of runs"
            )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("learning steps")
    ax.set_ylabel("max |Q - Q*|")
    ax.set_title(title or "Q-learning on the three-state MDP converges to Q*")
    ax.legend()
    fig.tight_layout()
    return fig


def figure_convergence_runs(curves: pd.DataFrame, title: str | None = None):
    """Q-learning approaching ``Q*``: every run as a thin line, the mean of the runs bold.

    For a handful of runs, where a percentile band would claim more than the runs can show
    (notebook 01 runs 4 per controller). Log-log axes; the first record (step 0) is left out so
    that the step axis can be logarithmic.

    Args:
        curves: The output of :func:`run_controllers`.
        title: Figure title (a default is used if ``None``).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    curves = curves[curves["step"] > 0]
    runs = curves["run"].nunique()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for i, (controller, part) in enumerate(curves.groupby("controller", sort=False)):
        color = f"C{i}"
        for _, run in part.groupby("run"):
            ax.plot(run["step"], run["max_abs_error"], color=color, lw=0.7, alpha=0.4)
        mean = part.groupby("step")["max_abs_error"].mean()
        ax.plot(mean.index, mean.to_numpy(), color=color, lw=2.2, label=f"{controller}: mean")
    ax.plot([], [], color="grey", lw=0.7, alpha=0.6, label=f"thin: each of the {runs} runs")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("learning steps")
    ax.set_ylabel("max |Q - Q*|")
    ax.set_title(title or "Q-learning on the three-state MDP converges to Q*")
    ax.legend()
    fig.tight_layout()
    return fig


def show_q_learning(
    gamma: float, alpha: float, alpha_decay: float, steps: int = 5_000, seed: int = 0
) -> pd.DataFrame:
    """Re-learn one run per controller and draw it: the body of notebook 01's widget.

    Args:
        gamma: Discount factor.
        alpha: Step size of the first update of each pair.
        alpha_decay: Step-size decay exponent (0 = the paper's constant step).
        steps: Learning steps per run.
        seed: Seed of the run.

    Returns:
        The curves (also drawn with :func:`figure_convergence` and shown).
    """
    import matplotlib.pyplot as plt

    config = QLearningConfig(
        gamma=gamma, alpha=alpha, alpha_decay=alpha_decay, steps=steps, every=100
    )
    curves = run_controllers(config, runs=1, seed=seed)
    final = curves[curves["step"] == steps].set_index("controller")["max_abs_error"]
    figure_convergence(curves, title=f"gamma={gamma:.2f}, alpha={alpha:.2f}/n^{alpha_decay:.1f}")
    plt.show()
    print("final max|Q - Q*|:", {k: round(float(v), 3) for k, v in final.items()})
    return curves


def reproduce(out_dir: Path, options: ReproduceOptions, progress=quiet) -> dict[str, Any]:
    """Write ``out_dir/mdp/``: DP tables, Q-learning curves, the figure and ``summary.json``."""
    from priorlab.io import write_csv, write_figure, write_json

    config = QLearningConfig()
    runs = options.runs or 5
    mdp = three_state_mdp(config.gamma)
    dp = solve_dp(mdp)
    vi, pi = dp["value_iteration"], dp["policy_iteration"]
    progress(f"mdp: Q-learning, 2 controllers x {runs} runs x {config.steps:,} steps")
    curves = run_controllers(replace(config), runs, options.seed, mdp)
    folder = Path(out_dir) / NAME
    rows = [
        {
            "state": s,
            "action": a,
            "q_star_value_iteration": vi.q[s, a],
            "q_star_policy_iteration": pi.q[s, a],
            "v_star": vi.v[s],
            "pi_star": int(vi.policy[s]),
        }
        for s in range(mdp.n_states)
        for a in range(mdp.n_actions)
    ]
    write_csv(folder / "dp.csv", pd.DataFrame(rows))
    write_csv(folder / "q_learning.csv", curves)
    write_figure(folder / "q_learning.png", figure_convergence(curves))
    final = curves[curves["step"] == curves["step"].max()]
    summary = {
        "gamma": config.gamma,
        "v_star": vi.v.round(10).tolist(),
        "q_star": vi.q.round(10).tolist(),
        "pi_star": vi.policy.tolist(),
        "value_iteration_sweeps": vi.iterations,
        "policy_iteration_steps": pi.iterations,
        "dp_methods_agree": dp["agree"],
        "q_learning": {
            controller: {
                "runs": runs,
                "steps": config.steps,
                "final_max_abs_error_mean": float(part["max_abs_error"].mean()),
                "final_max_abs_error_max": float(part["max_abs_error"].max()),
                "final_greedy_is_optimal_runs": int(part["greedy_is_optimal"].sum()),
            }
            for controller, part in final.groupby("controller", sort=False)
        },
        "config": asdict(config),
    }
    write_json(folder / "summary.json", summary)
    return summary


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """The ``mdp`` section of ``report.md``."""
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
