"""A finite MDP as arrays (Sec. 2.1): ``P[s, a, s']``, ``R[s, a, s']``, gamma, terminal states."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from priorlab.checks import check_discrete_space, check_real, check_real_array, is_integer

__all__ = ["FiniteMDP", "MAX_MODEL_ENTRIES", "MODEL_WRAPPERS"]

#: The largest model :meth:`FiniteMDP.from_gymnasium` builds, in entries ``S * A * S`` of one
#: dense array (``S`` counting the added end state). ``P`` and ``R`` are dense float arrays and
#: the build holds about four of them at once (80 MB each at the cap), and every DP sweep
#: touches each entry; Taxi (501 * 6 * 501, about 1.5 million) and FrozenLake 8x8
#: (65 * 4 * 65) are far below it. A larger env needs a sparse model, not this one.
MAX_MODEL_ENTRIES = 10_000_000


def _transitions(model: dict, s: int, a: int, n: int) -> list[tuple[float, int, float, bool]]:
    """The checked entries ``(p, s', r, terminated)`` of ``model[s][a]`` (states in ``0..n-1``).

    Raises:
        ValueError: Naming the state, the action and the entry, if ``s`` or ``a`` is missing
            from the model, or an entry is not ``(p, s', r, terminated)`` with ``p`` and ``r``
            finite real numbers, ``s'`` an integer in ``0..n-1`` and ``terminated`` a bool.
    """
    row = model.get(s)
    if not isinstance(row, dict):
        raise ValueError(
            f"env's model has no transitions for state {s}: unwrapped.P[{s}] is {row!r}"
        )
    entries = row.get(a)
    if not isinstance(entries, list | tuple):
        raise ValueError(
            f"env's model has no transitions for state {s}, action {a}: "
            f"unwrapped.P[{s}][{a}] is {entries!r}"
        )
    checked = []
    for i, entry in enumerate(entries):
        where = f"state {s}, action {a}: unwrapped.P[{s}][{a}][{i}]"
        if not isinstance(entry, tuple | list) or len(entry) != 4:
            raise ValueError(f"{where} must be (p, s', r, terminated); got {entry!r}")
        p, s_next, r, terminated = entry
        p = check_real(f"{where}: p", p, 0.0)
        r = check_real(f"{where}: r", r)
        if not is_integer(s_next) or not 0 <= s_next < n:
            raise ValueError(
                f"{where}: next state must be an integer in 0..{n - 1}; got {s_next!r}"
            )
        if not isinstance(terminated, bool | np.bool_):
            raise ValueError(
                f"{where}: terminated must be True or False; got {terminated!r} "
                f"({type(terminated).__name__})"
            )
        checked.append((p, int(s_next), r, bool(terminated)))
    return checked


#: The wrappers :meth:`FiniteMDP.from_gymnasium` looks through: those ``gymnasium.make`` adds,
#: which change neither the dynamics nor the rewards (``TimeLimit`` truncates episodes, which a
#: model of the MDP has no place for; its discounted values are those of the unbounded MDP).
MODEL_WRAPPERS = ("TimeLimit", "OrderEnforcing", "PassiveEnvChecker")


def _check_wrappers(env: Any) -> None:
    """Refuse a wrapper whose change the model in ``unwrapped.P`` would not show."""
    layer, seen = env, 0
    while hasattr(layer, "env") and layer is not getattr(layer, "unwrapped", layer) and seen < 100:
        kind = type(layer)
        if kind.__name__ not in MODEL_WRAPPERS or not kind.__module__.startswith("gymnasium."):
            raise ValueError(
                f"env is wrapped in {kind.__name__}, which the model cannot show: "
                "FiniteMDP.from_gymnasium reads unwrapped.P, the environment's own dynamics "
                f"and rewards, and looks only through {', '.join(MODEL_WRAPPERS)}; pass the "
                "env without it, or build the FiniteMDP from arrays"
            )
        layer, seen = layer.env, seen + 1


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
        ValueError: If ``P`` or ``R`` does not hold real numbers (bools, complex numbers and
            strings are refused), a shape is wrong, a probability is negative or not finite, a
            row of ``P`` does not sum to 1, a reward is not finite, ``gamma`` is not a real
            number in ``(0, 1]``, ``terminal`` is not a mask of bools, or a terminal state is
            not absorbing with zero reward.
    """

    P: np.ndarray
    R: np.ndarray
    gamma: float
    terminal: np.ndarray | None = None
    state_names: tuple[str, ...] = field(default=())
    action_names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        gamma = check_real("gamma", self.gamma, 0.0, 1.0, low_open=True)
        P = check_real_array("P", self.P)
        R = check_real_array("R", self.R)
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
        n_states, n_actions = P.shape[:2]
        if self.terminal is None:
            terminal = np.zeros(n_states, dtype=bool)
        else:
            terminal = np.asarray(self.terminal)
            if terminal.dtype.kind != "b":
                raise ValueError(
                    f"terminal must be a mask of bools (True, False); got dtype {terminal.dtype}"
                )
            terminal = terminal.copy()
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
            ValueError: If ``gamma`` is not a real number in ``(0, 1]``; if the env is wrapped
                in a wrapper other than those ``gymnasium.make`` adds (:data:`MODEL_WRAPPERS`),
                since the model is read from ``unwrapped.P`` and a wrapper such as
                ``TransformReward`` would be silently ignored; if the env has no tabular model,
                its spaces are not discrete or do not start at 0, or the model would hold more
                than :data:`MAX_MODEL_ENTRIES` entries ``S * A * S`` (checked before anything
                is allocated); or, naming the state and action, if a state or action is missing
                from the model or an entry is not ``(p, s', r, terminated)`` with finite real
                ``p >= 0`` and ``r``, ``s'`` an integer in ``0..n-1`` and ``terminated`` a bool.
        """
        check_real("gamma", gamma, 0.0, 1.0, low_open=True)
        _check_wrappers(env)
        inner = getattr(env, "unwrapped", env)
        model = getattr(inner, "P", None)
        if not isinstance(model, dict):
            raise ValueError(
                "env must have discrete observation and action spaces and a tabular model "
                f"unwrapped.P[s][a] = [(p, s', r, terminated), ...]; got {type(inner).__name__}"
            )
        n = check_discrete_space(getattr(env, "observation_space", None), "env.observation_space")
        n_actions = check_discrete_space(getattr(env, "action_space", None), "env.action_space")
        entries = (n + 1) * n_actions * (n + 1)
        if entries > MAX_MODEL_ENTRIES:
            raise ValueError(
                f"env's model is too large: {n + 1} states x {n_actions} actions x {n + 1} "
                f"states = {entries:,} entries, above MAX_MODEL_ENTRIES = {MAX_MODEL_ENTRIES:,} "
                "(P and R are dense float arrays, several held at once, and every DP sweep "
                "touches each entry)"
            )
        P = np.zeros((n + 1, n_actions, n + 1))
        pr = np.zeros((n + 1, n_actions, n + 1))  # sum of p * r, divided by P below
        P[n, :, n] = 1.0
        for s in range(n):
            for a in range(n_actions):
                for p, s_next, r, terminated in _transitions(model, s, a, n):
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
