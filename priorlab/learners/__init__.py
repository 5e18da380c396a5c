"""Learners: tabular Q-learning (Eq. 1) and linear function approximation (Sec. 2.4)."""

from priorlab._lazy import lazy_exports

_EXPORTS = {
    "QLearner": ".tabular",
    "q_learning_update": ".tabular",
    "greedy_distribution": ".tabular",
    "epsilon_greedy_distribution": ".tabular",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
