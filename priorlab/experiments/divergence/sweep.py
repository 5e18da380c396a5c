"""The settings of the divergence experiment, as data: :class:`DivergenceConfig` and its grids.

None of the settings comes from the paper, which runs no divergence experiment; the defaults are
Sutton & Barto's (S&B, 2nd ed., Sec. 11.2) where they give one, and ours otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from priorlab.envs.baird import BAIRD_ALPHA, BAIRD_GAMMA

__all__ = ["NAME", "TWO_STATE_STABLE_GAMMA", "default_betas", "DivergenceConfig"]

#: The experiment's name: its folder in the output and its section of ``data/paper.json``.
NAME = "divergence"

#: The second ``gamma`` of the two-state trajectories, below the threshold 1/2: ``w`` shrinks.
TWO_STATE_STABLE_GAMMA = 0.4


def default_betas() -> tuple[float, ...]:
    """The swept ECM weights: steps of 0.05 over ``[0, 1]``, of 0.01 over ``[0.75, 0.95]``.

    Returns:
        The sorted, distinct values, rounded to 4 decimals (37 values).
    """
    coarse = np.round(np.arange(0.0, 1.0001, 0.05), 4)
    fine = np.round(np.arange(0.75, 0.9501, 0.01), 4)
    return tuple(float(b) for b in np.unique(np.r_[coarse, fine]))


@dataclass(frozen=True)
class DivergenceConfig:
    """Settings of the divergence experiment. None of them comes from the paper.

    Attributes:
        gamma: Discount factor of Baird's problem; S&B's 0.99.
        alpha: Step size of TD(0) and DP on Baird's problem; S&B's 0.01.
        figure_steps: Updates (TD steps, DP sweeps) in the Fig. 11.2 reproduction; S&B's 1000.
        on_policy_steps: Updates of the same learners on-policy (``beta = 1``): 10,000,
            several time constants ``1 / (alpha (1 - gamma) ||x(7)||^2)`` of the approach to
            the fixed point (under 1% of ``v(7)`` is left), so that the figure shows the
            weights arrive.
        sweep_steps: TD steps per run in the ``beta`` sweep; long enough (10,000) that the
            slow growth just below the threshold shows.
        record_every: Keep ``w`` every this many steps in the sweep.
        betas: The ECM weights ``beta`` on the learner swept: steps of 0.05 over ``[0, 1]``,
            and of 0.01 over ``[0.75, 0.95]`` where the threshold lies; must include 0 and 1.
        runs: Independent runs (seeds) per ``beta``.
        two_state_alpha: Step size of the two-state example (S&B give none).
        two_state_gamma: Discount of the two-state example's headline growth factor.
        two_state_steps: Updates shown for the two-state example.
        tvr_epsilons: Termination probabilities of Tsitsiklis & Van Roy's chain tried
            (``<= 1/4``, else no ``gamma <= 1`` diverges).
        gamma_grid: The ``gamma`` values at which the growth factors are tabulated.

    Raises:
        ValueError: If a setting is out of range (checked on construction).
    """

    gamma: float = BAIRD_GAMMA
    alpha: float = BAIRD_ALPHA
    figure_steps: int = 1000
    on_policy_steps: int = 10_000
    sweep_steps: int = 10_000
    record_every: int = 100
    betas: tuple[float, ...] = field(default_factory=default_betas)
    runs: int = 10
    two_state_alpha: float = 0.1
    two_state_gamma: float = 0.9
    two_state_steps: int = 50
    tvr_epsilons: tuple[float, ...] = (0.05, 0.1, 0.2)
    gamma_grid: tuple[float, ...] = tuple(float(g) for g in np.round(np.linspace(0, 1, 21), 4))

    def __post_init__(self) -> None:
        if not 0.0 < self.gamma < 1.0:
            raise ValueError(f"gamma must lie in (0, 1); got {self.gamma}")
        if not self.alpha > 0.0:
            raise ValueError(f"alpha must be > 0; got {self.alpha}")
        sizes = (self.figure_steps, self.on_policy_steps, self.sweep_steps, self.runs)
        if min(*sizes, self.record_every) < 1:
            raise ValueError(
                "figure_steps, on_policy_steps, sweep_steps, runs and record_every must be >= 1"
            )
        if self.sweep_steps % self.record_every:
            raise ValueError("sweep_steps must be a multiple of record_every")
        if not self.betas or any(not 0.0 <= b <= 1.0 for b in self.betas):
            raise ValueError(f"betas must lie in [0, 1]; got {self.betas}")
        if 0.0 not in self.betas or 1.0 not in self.betas:
            raise ValueError("betas must include 0 (off-policy, Fig. 4) and 1 (on-policy, Fig. 3)")
