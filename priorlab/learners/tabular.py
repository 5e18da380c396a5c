"""Tabular Q-learning, Eq. (1) of the paper, with the paper's experience replay (Sec. 4.2.2).

Each formula is one plain function over arrays and scalars: the readable reference form, and,
compiled by :func:`priorlab.jit.compiled`, the form the fast loops of
:mod:`priorlab.experiments` run (the grid world's, the MDP experiment's and the tag game's
kernels), so both compute exactly the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from priorlab.checks import check_integer, check_real, is_integer
from priorlab.sampling import categorical, check_rng

__all__ = [
    "q_learning_target",
    "q_learning_update",
    "greedy_distribution",
    "epsilon_greedy_distribution",
    "MAX_TABLE_ENTRIES",
    "QLearner",
]

#: The most entries ``n_states * n_actions`` a :class:`QLearner`'s table may have: the table and
#: its visit counts take 16 bytes an entry (160 MB at the cap); the largest grid world
#: (``MAX_MAP_CELLS`` cells x 8 orientations x 3 actions) needs 600,000.
MAX_TABLE_ENTRIES = 10_000_000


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


def _check_terminal(terminal: object) -> bool:
    """``terminal`` as a bool: a bool, a numpy bool or the integer 0 or 1."""
    if isinstance(terminal, bool | np.bool_):
        return bool(terminal)
    if is_integer(terminal) and terminal in (0, 1):
        return bool(terminal)
    raise ValueError(f"terminal must be a bool; got {terminal!r} ({type(terminal).__name__})")


@dataclass
class QLearner:
    """A tabular Q-learner (Eq. 1) with the paper's whole-episode reverse replay (Sec. 4.2.2).

    The learner updates after every step; if ``replay`` is on, at the end of each episode it
    replays every transition of that episode again, last first. Replay in reverse carries a
    reward found at the goal back along the whole path in one pass. A replayed update is an
    update like any other: it counts in ``visits`` and uses the decayed step size.

    Every argument is checked at the door (the constructor and each method): hyper-parameters
    must be real numbers in their ranges, states and actions integers in range (numpy's
    integers included; a bool, a float or a negative index is refused), rewards finite.

    Attributes:
        n_states: Number of states.
        n_actions: Number of actions.
        alpha: Step size of Eq. (1), in ``(0, 1]``. The paper does not give it.
        gamma: Discount factor, in ``(0, 1]``. The paper does not give it.
        q0: Initial value of every ``Q(s, a)``. The paper does not give it.
        alpha_decay: Step-size decay ``omega``: the ``n``-th update of ``Q(s, a)`` (online or
            replayed) uses ``alpha / n ** omega``. 0 (the default) is the paper's constant
            ``alpha``, exactly; a value in ``(0.5, 1]`` meets the Robbins-Monro conditions under
            which Q-learning converges exactly in a stochastic MDP (a constant step leaves a
            noise floor).
        replay: Replay the whole last episode in reverse order when it ends.
        q: The Q-table, shape ``(n_states, n_actions)``.
        visits: Updates made so far of each ``Q(s, a)``, online and replayed.

    Raises:
        ValueError: Naming the argument that is not a number of the right kind or in range,
            or if the table would have more than :data:`MAX_TABLE_ENTRIES` entries (checked
            before anything is allocated).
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
        """Check every argument, then make the Q-table and the visit counts."""
        self.n_states = check_integer("n_states", self.n_states, low=1)
        self.n_actions = check_integer("n_actions", self.n_actions, low=1)
        if self.n_states * self.n_actions > MAX_TABLE_ENTRIES:
            raise ValueError(
                f"a Q-table of n_states={self.n_states:,} x n_actions={self.n_actions:,} "
                f"entries is above MAX_TABLE_ENTRIES = {MAX_TABLE_ENTRIES:,} (16 bytes an "
                "entry with its visit counts); use a smaller state space or a linear learner"
            )
        self.alpha = check_real("alpha", self.alpha, 0.0, 1.0, low_open=True)
        self.gamma = check_real("gamma", self.gamma, 0.0, 1.0, low_open=True)
        self.q0 = check_real("q0", self.q0)
        self.alpha_decay = check_real("alpha_decay", self.alpha_decay, 0.0, 1.0)
        if not isinstance(self.replay, bool | np.bool_):
            raise ValueError(f"replay must be a bool; got {self.replay!r}")
        self.replay = bool(self.replay)
        self.q = np.full((self.n_states, self.n_actions), self.q0)
        self.visits = np.zeros((self.n_states, self.n_actions), dtype=np.int64)

    def step_size(self, s: int, a: int) -> float:
        """The step size of the next update of ``Q(s, a)``: ``alpha / n ** alpha_decay``.

        ``n`` is the update's number, ``visits[s, a] + 1``; with ``alpha_decay = 0`` it is
        ``alpha`` itself, with no arithmetic. Compiled as it stands by the ``mdp`` kernel, so
        ``s`` and ``a`` are not checked here (the methods that call it check them).

        The power is ``math.pow``, the C library's scalar ``pow``, which the compiled form
        calls too (numba lowers a float power to it). numpy's ``**`` on an ``np.int64`` count
        would go through the ``np.power`` ufunc instead, which on a CPU with AVX-512 runs
        numpy's own SIMD code (SVML) and can round the last bit differently: the two forms
        then drifted apart by about ``1e-15`` on such a machine only.

        Args:
            s: State.
            a: Action.

        Returns:
            The step size.
        """
        if self.alpha_decay == 0.0:
            return self.alpha
        return self.alpha / math.pow(self.visits[s, a] + 1, self.alpha_decay)

    def _state(self, name: str, s: object) -> int:
        """``s`` checked as a state index."""
        if type(s) is int and 0 <= s < self.n_states:
            return s
        return check_integer(name, s, 0, self.n_states)

    def _learn(self, s: int, a: int, r: float, s_next: int, terminal: bool) -> None:
        """One update of Eq. (1) with the step size of its number, counted in ``visits``.

        An update whose new value is not finite (finite rewards near ``1.8e308`` add up to
        ``inf``, then ``inf - inf = nan``) is undone and refused, so ``Q`` stays finite.
        """
        old = self.q[s, a]
        new = q_learning_update(self.q, s, a, r, s_next, terminal, self.step_size(s, a), self.gamma)
        if not math.isfinite(new):
            self.q[s, a] = old
            raise ValueError(
                f"the update of Q(s={s}, a={a}) with r={r!r} gives {float(new)}, not a finite "
                f"number (Q(s, a) was {float(old)!r}, max Q(s_next={s_next}, .) is "
                f"{float(self.q[s_next].max())!r}); Q must stay finite: rescale the rewards"
            )
        self.visits[s, a] += 1

    def update(self, s: int, a: int, r: float, s_next: int, terminal: bool) -> None:
        """Learn from one transition (Eq. 1) and remember it for replay.

        Args:
            s: State the action was taken in, in ``0..n_states - 1``.
            a: Action taken, in ``0..n_actions - 1``.
            r: Reward received, a finite real number.
            s_next: Resulting state, in ``0..n_states - 1``.
            terminal: Whether the episode ended on this transition.

        Raises:
            ValueError: If a state or the action is not an integer in range, the reward is
                not finite, ``terminal`` is not a bool, or the new ``Q(s, a)`` would not be
                finite (then ``Q`` is left as it was and the transition is not remembered).
        """
        s = self._state("s", s)
        s_next = self._state("s_next", s_next)
        if not (type(a) is int and 0 <= a < self.n_actions):
            a = check_integer("a", a, 0, self.n_actions)
        r = check_real("r", r)
        terminal = _check_terminal(terminal)
        self._learn(s, a, r, s_next, terminal)
        if self.replay:
            self._episode.append((s, a, r, s_next, terminal))

    def end_episode(self) -> None:
        """End the episode: replay it in reverse order if ``replay`` is on, then forget it.

        Each replayed transition is one more update of its ``Q(s, a)``: it uses the step size
        of its number (:meth:`step_size`) and counts in ``visits``.

        Raises:
            ValueError: If a replayed update would make its ``Q(s, a)`` not finite (that
                entry is left as it was; the episode is forgotten all the same).
        """
        try:
            for s, a, r, s_next, terminal in reversed(self._episode):
                self._learn(s, a, r, s_next, terminal)
        finally:
            self._episode.clear()

    def distribution(self, s: int, epsilon: float = 0.0) -> np.ndarray:
        """The learner's own action distribution ``p_0(.|s)``: epsilon-greedy on ``Q(s, .)``.

        Args:
            s: State, in ``0..n_states - 1``.
            epsilon: Exploration rate, a real number in ``[0, 1]``.

        Returns:
            ``p_0(.|s)``, shape ``(n_actions,)``.

        Raises:
            ValueError: If ``s`` is not a state index or ``epsilon`` not in ``[0, 1]``.
        """
        s = self._state("s", s)
        if not (type(epsilon) is float and 0.0 <= epsilon <= 1.0):
            epsilon = check_real("epsilon", epsilon, 0.0, 1.0)
        return epsilon_greedy_distribution(self.q[s], epsilon)

    def act(self, rng: np.random.Generator, s: int, epsilon: float = 0.0) -> int:
        """Sample an action from :meth:`distribution`.

        Args:
            rng: Random generator (one draw).
            s: State, in ``0..n_states - 1``.
            epsilon: Exploration rate, in ``[0, 1]``.

        Returns:
            The action index.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator``, or as :meth:`distribution`.
        """
        check_rng(rng)
        return categorical(rng, self.distribution(s, epsilon))
