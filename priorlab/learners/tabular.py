"""Tabular Q-learning, Eq. (1) of the paper, with the paper's experience replay (Sec. 4.2.2).

Each formula is one plain function over arrays and scalars: the readable reference form, and,
compiled by :func:`priorlab.jit.compiled`, the form the fast loops of
:mod:`priorlab.experiments` run (the grid world's, the MDP experiment's and the tag game's
kernels), so both compute exactly the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from priorlab.sampling import categorical

__all__ = [
    "q_learning_target",
    "q_learning_update",
    "greedy_distribution",
    "epsilon_greedy_distribution",
    "QLearner",
]


def q_learning_target(r: float, q_next_max: float, terminal: bool, gamma: float) -> float:
    """The target of Eq. (1): ``rho + gamma max_a' Q(s~, a')``, or ``rho`` on a terminal step.

    Shared by every Q-learner in priorlab (tabular here, linear in
    :mod:`priorlab.learners.linear_q`, and their compiled forms).

    Args:
        r: Reward received (the paper's ``rho``).
        q_next_max: ``max_a' Q(s~, a')`` of the resulting state.
        terminal: Whether the episode ended on this transition (then there is no future).
        gamma: Discount factor.

    Returns:
        The target.
    """
    if terminal:
        return r
    return r + gamma * q_next_max


def q_learning_update(
    q: np.ndarray,
    s: int,
    a: int,
    r: float,
    s_next: int,
    terminal: bool,
    alpha: float,
    gamma: float,
) -> float:
    """Apply Eq. (1) in place: ``Q(s,a) <- (1 - alpha) Q(s,a) + alpha (r + gamma max_a' Q(s',a'))``.

    The paper's ``rho`` is ``r`` and its ``s~`` is ``s_next``. On a terminal transition there is
    no future, so the target is ``r`` alone. ``max_a' Q(s~, a')`` is taken by a loop: the
    compiled grid-world loop runs this very function, and a compiled ``q[s_next].max()`` costs
    several times the rest of the update.

    Args:
        q: Q-table, shape ``(S, A)``, updated in place.
        s: State the action was taken in.
        a: Action taken.
        r: Reward received (the paper's ``rho``).
        s_next: Resulting state.
        terminal: Whether the episode ended on this transition.
        alpha: Step size in ``(0, 1]``.
        gamma: Discount factor.

    Returns:
        The new value ``Q(s, a)``.
    """
    q_next_max = q[s_next, 0]
    for a_next in range(1, q.shape[1]):
        if q[s_next, a_next] > q_next_max:
            q_next_max = q[s_next, a_next]
    target = q_learning_target(r, q_next_max, terminal, gamma)
    q[s, a] = (1.0 - alpha) * q[s, a] + alpha * target
    return q[s, a]


def greedy_distribution(q_row: np.ndarray, out: np.ndarray | None = None) -> np.ndarray | None:
    """The learner's greedy distribution: uniform over the actions of highest value.

    ``p(a|s) = 1 / n`` for each of the ``n`` actions tied at ``max_a' Q(s, a')``, else 0.

    Args:
        q_row: ``Q(s, .)``, shape ``(A,)``.
        out: Array of shape ``(A,)`` to write into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for a new array.

    Returns:
        ``p(a|s)``, shape ``(A,)``; ``None`` when written into ``out``.
    """
    p = np.empty(q_row.shape[0]) if out is None else out
    best = q_row[0]
    for i in range(1, q_row.shape[0]):
        if q_row[i] > best:
            best = q_row[i]
    n_best = 0
    for i in range(q_row.shape[0]):
        if q_row[i] == best:
            n_best += 1
    for i in range(q_row.shape[0]):
        p[i] = 1.0 / n_best if q_row[i] == best else 0.0
    if out is None:
        return p
    return None


def epsilon_greedy_distribution(
    q_row: np.ndarray, epsilon: float, out: np.ndarray | None = None
) -> np.ndarray | None:
    """Epsilon-greedy: the greedy distribution w.p. ``1 - epsilon``, uniform w.p. ``epsilon``.

    ``p(a|s) = (1 - epsilon) g(a|s) + epsilon / A`` with ``g`` the :func:`greedy_distribution`.
    The same formula gives the exact probabilities of the ECM's epsilon-greedy selection rule on
    ``p_ECM`` (Sec. 4.2.1; :func:`priorlab.ecm.mixture.selection_probabilities`).

    Args:
        q_row: ``Q(s, .)``, shape ``(A,)``.
        epsilon: Exploration rate in ``[0, 1]``.
        out: Array of shape ``(A,)`` to write into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for a new array.

    Returns:
        ``p(a|s)``, shape ``(A,)``; ``None`` when written into ``out``.
    """
    p = np.empty(q_row.shape[0]) if out is None else out
    greedy_distribution(q_row, p)
    n = q_row.shape[0]
    for i in range(n):
        p[i] = (1.0 - epsilon) * p[i] + epsilon / n
    if out is None:
        return p
    return None


def _check_unit(name: str, value: float, low_open: bool) -> float:
    value = float(value)
    ok = (0.0 < value <= 1.0) if low_open else (0.0 <= value <= 1.0)
    if not ok:
        interval = "(0, 1]" if low_open else "[0, 1]"
        raise ValueError(f"{name} must lie in {interval}; got {value}")
    return value


@dataclass
class QLearner:
    """A tabular Q-learner (Eq. 1) with the paper's whole-episode reverse replay (Sec. 4.2.2).

    The learner updates after every step; if ``replay`` is on, at the end of each episode it
    replays every transition of that episode again, last first. Replay in reverse carries a
    reward found at the goal back along the whole path in one pass.

    Attributes:
        n_states: Number of states.
        n_actions: Number of actions.
        alpha: Step size of Eq. (1), in ``(0, 1]``. The paper does not give it.
        gamma: Discount factor, in ``(0, 1]``. The paper does not give it.
        q0: Initial value of every ``Q(s, a)``. The paper does not give it.
        alpha_decay: Step-size decay ``omega``: the ``n``-th update of ``Q(s, a)`` uses
            ``alpha / n ** omega``. 0 (the default) is the paper's constant ``alpha``; a value in
            ``(0.5, 1]`` meets the Robbins-Monro conditions under which Q-learning converges
            exactly in a stochastic MDP (a constant step leaves a noise floor).
        replay: Replay the whole last episode in reverse order when it ends.
        q: The Q-table, shape ``(n_states, n_actions)``.
    """

    n_states: int
    n_actions: int
    alpha: float = 0.5
    gamma: float = 0.9
    q0: float = 0.0
    alpha_decay: float = 0.0
    replay: bool = False
    q: np.ndarray = field(init=False, repr=False)
    visits: np.ndarray = field(init=False, repr=False)
    _episode: list[tuple[int, int, float, int, bool]] = field(
        init=False, repr=False, default_factory=list
    )

    def __post_init__(self) -> None:
        if int(self.n_states) < 1 or int(self.n_actions) < 1:
            raise ValueError(
                f"n_states and n_actions must be >= 1; got {self.n_states}, {self.n_actions}"
            )
        self.alpha = _check_unit("alpha", self.alpha, low_open=True)
        self.gamma = _check_unit("gamma", self.gamma, low_open=True)
        if not np.isfinite(self.q0):
            raise ValueError(f"q0 must be finite; got {self.q0}")
        if not 0.0 <= float(self.alpha_decay) <= 1.0:
            raise ValueError(f"alpha_decay must lie in [0, 1]; got {self.alpha_decay}")
        self.q = np.full((int(self.n_states), int(self.n_actions)), float(self.q0))
        self.visits = np.zeros((int(self.n_states), int(self.n_actions)), dtype=np.int64)

    def step_size(self, s: int, a: int) -> float:
        """The step size of the next update of ``Q(s, a)``: ``alpha / n ** alpha_decay``."""
        if self.alpha_decay == 0.0:
            return self.alpha
        return self.alpha / (self.visits[s, a] + 1) ** self.alpha_decay

    def update(self, s: int, a: int, r: float, s_next: int, terminal: bool) -> None:
        """Learn from one transition (Eq. 1) and remember it for replay."""
        q_learning_update(self.q, s, a, r, s_next, terminal, self.step_size(s, a), self.gamma)
        self.visits[s, a] += 1
        if self.replay:
            self._episode.append((s, a, r, s_next, terminal))

    def end_episode(self) -> None:
        """End the episode: replay it in reverse order if ``replay`` is on, then forget it."""
        for s, a, r, s_next, terminal in reversed(self._episode):
            q_learning_update(self.q, s, a, r, s_next, terminal, self.alpha, self.gamma)
        self._episode.clear()

    def distribution(self, s: int, epsilon: float = 0.0) -> np.ndarray:
        """The learner's own action distribution ``p_0(.|s)``: epsilon-greedy on ``Q(s, .)``."""
        return epsilon_greedy_distribution(self.q[s], epsilon)

    def act(self, rng: np.random.Generator, s: int, epsilon: float = 0.0) -> int:
        """Sample an action from :meth:`distribution`."""
        return categorical(rng, self.distribution(s, epsilon))
