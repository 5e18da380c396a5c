"""The settings of the ``mdp`` experiment, as data: controllers, learning parameters, runs.

The paper gives no numbers for Sec. 2 (no step size, discount or run length), so every value
here is ours; :mod:`priorlab.experiments.mdp.experiment` runs them.
"""

from __future__ import annotations

from dataclasses import dataclass

from priorlab.checks import check_integer, check_real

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
        ValueError: Naming the field that is not a number of its kind (a finite real number,
            or an integer where a count is meant; never a bool, a string or ``None``) or is out
            of range: ``gamma`` and ``alpha`` in ``(0, 1]``, ``alpha_decay`` and ``epsilon`` in
            ``[0, 1]``, ``steps``, ``every`` and ``episode_steps`` >= 1.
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
        """Check every field at construction, not mid-run (the values are kept as given)."""
        check_real("gamma", self.gamma, 0.0, 1.0, low_open=True)
        check_real("alpha", self.alpha, 0.0, 1.0, low_open=True)
        check_real("alpha_decay", self.alpha_decay, 0.0, 1.0)
        check_real("epsilon", self.epsilon, 0.0, 1.0)
        check_real("q0", self.q0)
        for name in ("steps", "every", "episode_steps"):
            check_integer(name, getattr(self, name), low=1)
