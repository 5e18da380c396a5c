"""The package's worked example: a three-state, two-action MDP for the paper's Fig. 2."""

from __future__ import annotations

import numpy as np

from priorlab.mdp.model import FiniteMDP

__all__ = ["three_state_mdp"]


def three_state_mdp(
    gamma: float = 0.9, travel_success: float = 0.9, push_success: float = 0.8
) -> FiniteMDP:
    """A three-state, two-action MDP for the paper's Figure 2 -- our design, not the paper's.

    The paper shows "a three-state MDP with two actions in each state" but its figure is not in
    the text, so this one is ours. It is built to teach: it contains the paper's two worked
    examples (``p(1, 0, 2)`` and ``r(2, 1, 0)``, Sec. 2.1), stochastic transitions, and a
    delayed reward, so that the optimal policy changes with ``gamma``.

    ============  =========================  ==========================================
    state         action 0                   action 1
    ============  =========================  ==========================================
    0 "home"      "rest": stay, r = +1       "travel": to 1 w.p. ``travel_success``
                                             (else stay), r = 0
    1 "road"      "push on": to 2 w.p.       "go back": to 0, r = 0
                  ``push_success``, r = 0;
                  else slip to 0, r = -1
    2 "summit"    "linger": stay, r = +1     "cash in": to 0, r = +10
    ============  =========================  ==========================================

    With the defaults and ``gamma = 0.9`` the optimal policy is travel, push on, cash in; with a
    short enough horizon (a small ``gamma``) resting at home is optimal instead.

    Args:
        gamma: Discount factor in ``(0, 1]``.
        travel_success: Probability that "travel" reaches the road (1 makes it deterministic).
        push_success: Probability that "push on" reaches the summit (1 makes it deterministic).

    Returns:
        The MDP.

    Raises:
        ValueError: If a probability is outside ``[0, 1]`` or ``gamma`` outside ``(0, 1]``.
    """
    for name, value in (("travel_success", travel_success), ("push_success", push_success)):
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"{name} must lie in [0, 1]; got {value}")
    P = np.zeros((3, 2, 3))
    R = np.zeros((3, 2, 3))
    P[0, 0, 0] = 1.0
    R[0, 0, 0] = 1.0
    P[0, 1, 1], P[0, 1, 0] = travel_success, 1.0 - travel_success
    P[1, 0, 2], P[1, 0, 0] = push_success, 1.0 - push_success
    R[1, 0, 0] = -1.0
    P[1, 1, 0] = 1.0
    P[2, 0, 2] = 1.0
    R[2, 0, 2] = 1.0
    P[2, 1, 0] = 1.0
    R[2, 1, 0] = 10.0
    return FiniteMDP(
        P,
        R,
        gamma,
        state_names=("home", "road", "summit"),
        action_names=("rest / push on / linger", "travel / go back / cash in"),
    )
