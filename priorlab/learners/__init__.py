"""Learners: tabular Q-learning (Eq. 1) and linear function approximation (Sec. 2.4)."""

from priorlab._lazy import lazy_exports

_EXPORTS = {
    "QLearner": ".tabular",
    "q_learning_update": ".tabular",
    "greedy_distribution": ".tabular",
    "epsilon_greedy_distribution": ".tabular",
    "LinearQ": ".linear_q",
    "semi_gradient_td_update": ".linear",
    "td_error": ".linear",
    "importance_ratio": ".linear",
    "expected_td_update": ".linear",
    "expected_td_matrix": ".linear",
    "least_squares_dp_step": ".linear",
    "stationary_distribution": "priorlab.mdp",
    "policy_chain": "priorlab.mdp",
    "run_off_policy_td": ".linear",
    "run_expected_td": ".linear",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
