"""Notebook 02's widget body: Baird's weight trajectories, re-run for a slider's beta, alpha, gamma.

:func:`show_weight_trajectories` is what ``widgets.interactive_output`` calls on every slider
move: it runs :func:`priorlab.experiments.divergence.run_baird`, draws the result with
:func:`~priorlab.experiments.divergence.figure_trajectories` and prints
:func:`~priorlab.experiments.divergence.trajectory_verdict`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from priorlab.experiments.divergence import figure_trajectories, run_baird, trajectory_verdict

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["show_weight_trajectories"]


def show_weight_trajectories(
    beta: float, alpha: float, gamma: float, steps: int = 1000, seed: int = 0
) -> tuple[Figure, str]:
    """Re-run both learners on Baird's problem, draw and judge them: notebook 02's widget.

    :func:`~priorlab.experiments.divergence.run_baird` from ``np.random.default_rng(seed)``,
    drawn with :func:`~priorlab.experiments.divergence.figure_trajectories` (and shown), and
    :func:`~priorlab.experiments.divergence.trajectory_verdict` printed. The drawing is most of
    the time of a move.

    Args:
        beta: ECM weight on the learner, in ``[0, 1]``.
        alpha: Step size, ``> 0``.
        gamma: Discount factor in ``(0, 1)``.
        steps: TD steps and DP sweeps.
        seed: Seed of the sampled TD(0) run.

    Returns:
        The Figure and the verdict text.

    Raises:
        ValueError: If an argument is out of range.
    """
    import matplotlib.pyplot as plt

    weights = run_baird(np.random.default_rng(seed), beta, alpha, gamma, steps)
    fig = figure_trajectories(
        weights, f"beta = {beta:.2f}, alpha = {alpha:.3g}, gamma = {gamma:.3f}"
    )
    plt.show()
    verdict = trajectory_verdict(weights)
    print(verdict)
    return fig, verdict
