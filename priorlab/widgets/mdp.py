"""Notebook 01's widget: Q-learning on the three-state MDP re-learned for a slider move."""

from __future__ import annotations

from dataclasses import replace

import pandas as pd

from priorlab.experiments.mdp import QLearningConfig, figure_convergence, run_controllers

__all__ = ["show_q_learning"]


def show_q_learning(
    gamma: float,
    alpha: float,
    alpha_decay: float,
    steps: int = 5_000,
    seed: int = 0,
    config: QLearningConfig | None = None,
) -> pd.DataFrame:
    """Re-learn one run per controller and draw it: the body of notebook 01's widget.

    Args:
        gamma: Discount factor.
        alpha: Step size of the first update of each pair.
        alpha_decay: Step-size decay exponent (0 = the paper's constant step).
        steps: Learning steps per run.
        seed: Seed of the run.
        config: The notebook's settings, whose other fields (epsilon, episode length, q0)
            the run keeps; the sliders set the four above (default ``QLearningConfig()``).

    Returns:
        The curves (also drawn with :func:`~priorlab.experiments.mdp.figure_convergence` and
        shown).
    """
    import matplotlib.pyplot as plt

    config = replace(
        config or QLearningConfig(),
        gamma=gamma,
        alpha=alpha,
        alpha_decay=alpha_decay,
        steps=steps,
        every=100,
    )
    curves = run_controllers(config, runs=1, seed=seed)
    final = curves[curves["step"] == steps].set_index("controller")["max_abs_error"]
    figure_convergence(curves, title=f"gamma={gamma:.2f}, alpha={alpha:.2f}/n^{alpha_decay:.1f}")
    plt.show()
    print("final max|Q - Q*|:", {k: round(float(v), 3) for k, v in final.items()})
    return curves
