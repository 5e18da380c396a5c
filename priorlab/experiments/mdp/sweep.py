"""The settings of the ``mdp`` experiment, as data: controllers, learning parameters, runs.

The paper gives no numbers for Sec. 2 (no step size, discount or run length), so every value
here is ours; :mod:`priorlab.experiments.mdp.experiment` runs them.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["NAME", "CONTROLLERS", "QLearningConfig", "RUNS"]

#: The experiment's name: ``priorlab reproduce mdp`` writes ``OUT/mdp/``.
NAME = "mdp"

#: The two controllers of Sec. 2.3 as ECM weights on (learner, static random controller).
CONTROLLERS = {"on-policy": (1.0, 0.0), "off-policy": (0.0, 1.0)}

#: Seeded runs per controller that ``priorlab reproduce mdp`` makes unless told otherwise.
RUNS = 5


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

    Raises:
        ValueError: If ``steps``, ``every`` or ``episode_steps`` is below 1, or ``epsilon``
            lies outside ``[0, 1]``.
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
