"""Baird's counterexample (Baird 1995), as in Sutton & Barto, 2nd ed., Sec. 11.2, Figs. 11.1-11.2.

The paper (Sec. 2.4) cites Baird (1995) for the fact that off-policy learning with even a linear
function approximator can diverge. This module writes the counterexample down exactly as
Sutton & Barto (S&B) state it, as arrays and as a ``gymnasium.Env``:

* seven states; S&B number them 1..7, we index them 0..6 (upper states 0..5, lower state 6);
* two actions, **0 = dashed**: to one of the six upper states with equal probability, and
  **1 = solid**: to the lower state (S&B's state 7);
* reward 0 on every transition, discount ``gamma = 0.99``;
* linear values ``v(s, w) = x(s) . w`` with eight weights: upper state ``i`` is valued
  ``2 w_i + w_8`` and the lower state ``w_7 + 2 w_8`` (S&B's 1-based weight names);
* behaviour policy ``b``: dashed 6/7, solid 1/7 (so every next state is equally likely);
  target policy ``pi``: always solid;
* ``w0 = (1, 1, 1, 1, 1, 1, 10, 1)``, step size ``alpha = 0.01``; episodes start uniformly.

The true values are all zero, and ``w = 0`` represents them exactly; yet semi-gradient
off-policy TD(0) and semi-gradient DP drive the weights to infinity (Fig. 11.2).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from priorlab.envs.finite import FiniteMDPEnv
from priorlab.mdp import FiniteMDP
from priorlab.sampling import categorical

__all__ = [
    "DASHED",
    "SOLID",
    "BAIRD_GAMMA",
    "BAIRD_ALPHA",
    "BAIRD_W0",
    "BairdCounterexample",
    "baird_counterexample",
    "baird_features",
    "baird_mdp",
    "BairdEnv",
]

#: Action index of the dashed action (to a uniformly chosen upper state).
DASHED = 0
#: Action index of the solid action (to the lower state, S&B's state 7).
SOLID = 1
#: S&B's discount factor for Baird's counterexample.
BAIRD_GAMMA = 0.99
#: S&B's step size in Fig. 11.2.
BAIRD_ALPHA = 0.01
#: S&B's initial weights ``w0 = (1, 1, 1, 1, 1, 1, 10, 1)``.
BAIRD_W0 = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 10.0, 1.0)

_N_UPPER = 6
_N_STATES = 7
_N_WEIGHTS = 8


def baird_features() -> np.ndarray:
    """The feature matrix ``Phi[s, :] = x(s)`` of Fig. 11.1, shape ``(7, 8)``.

    Returns:
        Rows ``x(i) = 2 e_i + e_8`` for the upper states ``i = 0..5`` and
        ``x(6) = e_7 + 2 e_8`` for the lower state (0-based columns 0..7 are S&B's w_1..w_8).
    """
    phi = np.zeros((_N_STATES, _N_WEIGHTS))
    for i in range(_N_UPPER):
        phi[i, i] = 2.0
        phi[i, 7] = 1.0
    phi[6, 6] = 1.0
    phi[6, 7] = 2.0
    return phi


def baird_mdp(gamma: float = BAIRD_GAMMA) -> FiniteMDP:
    """Baird's seven-state MDP as arrays ``P[s, a, s']``, ``R[s, a, s'] = 0`` (Fig. 11.1).

    Args:
        gamma: Discount factor in ``(0, 1)``; S&B use 0.99.

    Returns:
        The MDP; action 0 is dashed, action 1 solid; no state is terminal.

    Raises:
        ValueError: If ``gamma`` is not in ``(0, 1)`` (with ``gamma = 1`` and no terminal
            state the values are not defined).
    """
    gamma = float(gamma)
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"gamma must lie in (0, 1) for Baird's continuing task; got {gamma}")
    P = np.zeros((_N_STATES, 2, _N_STATES))
    P[:, DASHED, :_N_UPPER] = 1.0 / _N_UPPER
    P[:, SOLID, 6] = 1.0
    return FiniteMDP(
        P,
        np.zeros_like(P),
        gamma,
        state_names=tuple(str(i) for i in range(1, _N_STATES + 1)),
        action_names=("dashed", "solid"),
    )


@dataclass(frozen=True)
class BairdCounterexample:
    """Everything that defines Baird's off-policy prediction problem (S&B Sec. 11.2).

    Attributes:
        mdp: The seven-state MDP (:func:`baird_mdp`).
        features: ``Phi``, shape ``(7, 8)`` (:func:`baird_features`).
        target: The target policy ``pi[s, a]``: always solid.
        behaviour: The behaviour policy ``b[s, a]``: dashed 6/7, solid 1/7.
        w0: Initial weights ``(1, 1, 1, 1, 1, 1, 10, 1)``.
        start: Start-state distribution: uniform over the seven states.
        alpha: S&B's step size 0.01.
    """

    mdp: FiniteMDP
    features: np.ndarray
    target: np.ndarray
    behaviour: np.ndarray
    w0: np.ndarray
    start: np.ndarray
    alpha: float

    @property
    def gamma(self) -> float:
        """The discount factor of the MDP."""
        return self.mdp.gamma


def baird_counterexample(gamma: float = BAIRD_GAMMA) -> BairdCounterexample:
    """Baird's counterexample with S&B's policies, initial weights and step size.

    Args:
        gamma: Discount factor in ``(0, 1)``; S&B use 0.99.

    Returns:
        The problem as arrays; every array is a fresh copy.

    Raises:
        ValueError: If ``gamma`` is not in ``(0, 1)``.
    """
    target = np.zeros((_N_STATES, 2))
    target[:, SOLID] = 1.0
    behaviour = np.empty((_N_STATES, 2))
    behaviour[:, DASHED] = _N_UPPER / _N_STATES
    behaviour[:, SOLID] = 1.0 / _N_STATES
    return BairdCounterexample(
        mdp=baird_mdp(gamma),
        features=baird_features(),
        target=target,
        behaviour=behaviour,
        w0=np.array(BAIRD_W0),
        start=np.full(_N_STATES, 1.0 / _N_STATES),
        alpha=BAIRD_ALPHA,
    )


class BairdEnv(FiniteMDPEnv):
    """Baird's counterexample stepped as a Gymnasium environment (S&B Fig. 11.1).

    ## Action Space
    ``Discrete(2)``: 0 = dashed (to one of the six upper states, each w.p. 1/6),
    1 = solid (to the lower state).

    ## Observation Space
    ``Discrete(7)``: the state index (0..5 upper, 6 lower; S&B's states 1..7). The linear
    features of a state are ``env.unwrapped.features[obs]`` and also ``info["features"]``.

    ## Rewards
    0 on every transition (S&B Sec. 11.2): the true values are all zero.

    ## Starting State
    Uniform over the seven states (S&B).

    ## Episode End
    A continuing task: never terminated; truncated after ``max_episode_steps`` if set.

    Args:
        gamma: Discount factor in ``(0, 1)``, recorded for learners (default 0.99).
        max_episode_steps: Truncation length, or ``None`` for none.
        render_mode: ``"ansi"`` or ``None``.

    Raises:
        ValueError: If ``gamma`` or ``max_episode_steps`` is out of range.
    """

    def __init__(
        self,
        gamma: float = BAIRD_GAMMA,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__(baird_mdp(gamma), 0, max_episode_steps, render_mode)
        self.features = baird_features()
        self._start = np.full(_N_STATES, 1.0 / _N_STATES)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        """Start an episode in a uniformly drawn state (one draw from ``np_random``)."""
        super().reset(seed=seed, options=options)
        self._state = categorical(self.np_random, self._start)
        return self._state, {"features": self.features[self._state].copy()}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        """Take ``action`` (0 dashed, 1 solid); the info holds the next state's features."""
        s_next, reward, terminated, truncated, _ = super().step(action)
        return s_next, reward, terminated, truncated, {"features": self.features[s_next].copy()}
