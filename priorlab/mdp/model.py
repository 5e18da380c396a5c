"""A finite MDP as arrays (Sec. 2.1): ``P[s, a, s']``, ``R[s, a, s']``, gamma, terminal states."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["FiniteMDP"]


@dataclass(frozen=True)
class FiniteMDP:
    """A finite MDP given by arrays (Sec. 2.1).

    Attributes:
        P: Transition probabilities ``P[s, a, s'] = p(s, a, s')``, shape ``(S, A, S)``; each row
            ``P[s, a, :]`` is a distribution.
        R: Rewards ``R[s, a, s'] = r(s, a, s')``, shape ``(S, A, S)``.
        gamma: Discount factor in ``(0, 1]``.
        terminal: Boolean mask of shape ``(S,)``: states where an episode ends. A terminal state
            must be absorbing with zero reward, so that the infinite-horizon sums stay finite.
        state_names: Optional display names, one per state.
        action_names: Optional display names, one per action.

    Raises:
        ValueError: If a shape is wrong, a probability is negative or not finite, a row of ``P``
            does not sum to 1, a reward is not finite, ``gamma`` is outside ``(0, 1]``, or a
            terminal state is not absorbing with zero reward.
    """

    P: np.ndarray
    R: np.ndarray
    gamma: float
    terminal: np.ndarray | None = None
    state_names: tuple[str, ...] = field(default=())
    action_names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        P = np.asarray(self.P, dtype=float)
        R = np.asarray(self.R, dtype=float)
        if P.ndim != 3 or P.shape[0] != P.shape[2] or P.shape[0] == 0 or P.shape[1] == 0:
            raise ValueError(f"P must have shape (S, A, S) with S, A >= 1; got shape {P.shape}")
        if R.shape != P.shape:
            raise ValueError(f"R must have the same shape as P {P.shape}; got shape {R.shape}")
        if not np.all(np.isfinite(P)) or np.any(P < 0):
            s, a, s2 = np.argwhere(~np.isfinite(P) | (P < 0))[0]
            raise ValueError(
                f"P[{s}, {a}, {s2}] = {P[s, a, s2]} is not a probability (must be finite and >= 0)"
            )
        sums = P.sum(axis=2)
        bad = np.argwhere(np.abs(sums - 1.0) > 1e-8)
        if bad.size:
            s, a = bad[0]
            raise ValueError(f"row P[{s}, {a}, :] sums to {sums[s, a]:.6g}, expected 1")
        if not np.all(np.isfinite(R)):
            s, a, s2 = np.argwhere(~np.isfinite(R))[0]
            raise ValueError(f"R[{s}, {a}, {s2}] = {R[s, a, s2]} is not finite")
        gamma = float(self.gamma)
        if not (0.0 < gamma <= 1.0):
            raise ValueError(f"gamma must lie in (0, 1]; got {self.gamma}")
        n_states, n_actions = P.shape[:2]
        if self.terminal is None:
            terminal = np.zeros(n_states, dtype=bool)
        else:
            terminal = np.asarray(self.terminal, dtype=bool)
            if terminal.shape != (n_states,):
                raise ValueError(
                    f"terminal must have shape ({n_states},); got {np.shape(self.terminal)}"
                )
        for s in np.flatnonzero(terminal):
            if not np.allclose(P[s, :, s], 1.0) or np.any(R[s] != 0):
                raise ValueError(f"terminal state {s} must be absorbing with zero reward")
        for name, names, n in (
            ("state_names", self.state_names, n_states),
            ("action_names", self.action_names, n_actions),
        ):
            if names and len(names) != n:
                raise ValueError(f"{name} must have {n} entries; got {len(names)}")
        P.setflags(write=False)
        R.setflags(write=False)
        terminal.setflags(write=False)
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "gamma", gamma)
        object.__setattr__(self, "terminal", terminal)
        object.__setattr__(self, "state_names", tuple(self.state_names))
        object.__setattr__(self, "action_names", tuple(self.action_names))

    @classmethod
    def from_gymnasium(cls, env: Any, gamma: float) -> FiniteMDP:
        """The model of a Gymnasium toy-text environment (FrozenLake, CliffWalking, Taxi, ...).

        Such an env publishes its model as ``env.unwrapped.P[s][a] = [(p, s', r, terminated),
        ...]``. States ``0 .. n-1`` (``n = env.observation_space.n``) are the env's; one state
        ``n`` is added, absorbing with zero reward and marked terminal, and every transition
        with ``terminated`` leads there (with its reward). So value iteration sees the end of
        an episode, which the env's own terminal states (holes, the goal), whose ``P`` entries
        loop with ``terminated`` set, do not show. Several entries to the same ``s'`` are merged:
        their probabilities add and ``R[s, a, s']`` is their probability-weighted mean reward,
        which keeps every expected reward (all that dynamic programming uses).

        Args:
            env: A Gymnasium env (or wrapper) with a discrete observation and action space and
                a tabular model ``unwrapped.P``.
            gamma: Discount factor in ``(0, 1]``.

        Returns:
            The MDP, ``n + 1`` states; ``state_names`` are ``"0" .. "n-1"`` and ``"end"``.

        Raises:
            ValueError: If the env has no tabular model or its spaces are not discrete.
        """
        inner = getattr(env, "unwrapped", env)
        model = getattr(inner, "P", None)
        n = getattr(getattr(env, "observation_space", None), "n", None)
        n_actions = getattr(getattr(env, "action_space", None), "n", None)
        if not isinstance(model, dict) or n is None or n_actions is None:
            raise ValueError(
                "env must have discrete observation and action spaces and a tabular model "
                f"unwrapped.P[s][a] = [(p, s', r, terminated), ...]; got {type(inner).__name__}"
            )
        n, n_actions = int(n), int(n_actions)
        P = np.zeros((n + 1, n_actions, n + 1))
        pr = np.zeros((n + 1, n_actions, n + 1))  # sum of p * r, divided by P below
        P[n, :, n] = 1.0
        for s in range(n):
            for a in range(n_actions):
                for p, s_next, r, terminated in model[s][a]:
                    target = n if terminated else int(s_next)
                    P[s, a, target] += p
                    pr[s, a, target] += p * r
        R = np.divide(pr, P, out=np.zeros_like(pr), where=P > 0)
        terminal = np.zeros(n + 1, dtype=bool)
        terminal[n] = True
        names = tuple(str(s) for s in range(n)) + ("end",)
        return cls(P, R, gamma, terminal, state_names=names)

    @property
    def n_states(self) -> int:
        """Number of states ``|S|``."""
        return self.P.shape[0]

    @property
    def n_actions(self) -> int:
        """Number of actions ``|A|``."""
        return self.P.shape[1]

    @property
    def expected_reward(self) -> np.ndarray:
        """Expected one-step reward ``sum_s' p(s, a, s') r(s, a, s')``, shape ``(S, A)``."""
        return np.einsum("ijk,ijk->ij", self.P, self.R)

    def with_gamma(self, gamma: float) -> FiniteMDP:
        """Return the same MDP with another discount factor."""
        return FiniteMDP(self.P, self.R, gamma, self.terminal, self.state_names, self.action_names)
