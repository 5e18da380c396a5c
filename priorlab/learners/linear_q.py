"""Q-learning with a single-layer perceptron for Q (Sec. 4.1.2): Eq. (1) as a semi-gradient step.

The tag game's Runners see the world through one-hot bins (:mod:`priorlab.envs.tag`): 64 bins
per object, three objects, so the input ``x(s)`` has 192 entries of which at most three are 1.
The paper's "single-layer perceptron" for Q is read as a linear unit per action, no hidden
layer, no bias, identity output:

    Q(s, a) = w_a . x(s),

and Eq. (1) becomes the semi-gradient update (its tabular form is the case of one-hot ``x``
over all states):

    w_a <- w_a + alpha (r + gamma max_a' Q(s', a') - Q(s, a)) x(s),

with target ``r`` alone when the game ended on the transition. Because ``x(s)`` is one-hot,
``w_a . x(s)`` is the sum of the weights of the active bins, and the update adds the same
``alpha * delta`` to each of them. An absent object contributes no active bin.

Each formula is one plain function over arrays and scalars, numba-compilable:
:func:`fill_active_bins` (the active inputs of ``x(s)``), :func:`q_values` (``Q(s, .) = W x(s)``)
and :func:`linear_q_update` (the semi-gradient step). :class:`LinearQ`, the readable reference
learner, calls them; the fast tag-game loop calls their compiled twins, made by
:func:`priorlab.jit.compiled` (:data:`q_values_jit` and :data:`update_jit` here), so the two
forms share their arithmetic and agree bit for bit (tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from priorlab.jit import compiled
from priorlab.learners.tabular import epsilon_greedy_distribution, q_learning_target
from priorlab.sampling import categorical, check_rng

__all__ = [
    "LinearQ",
    "active_bins",
    "fill_active_bins",
    "q_values",
    "linear_q_update",
    "q_values_jit",
    "update_jit",
]


def fill_active_bins(codes: np.ndarray, out: np.ndarray, bins_per_object: int = 64) -> int:
    """Write the indices of the 1-entries of ``x(s)`` into ``out``; return how many there are.

    Object ``j`` (goal, other Runner, Defender) owns inputs ``j * 64 .. j * 64 + 63``; an absent
    object (code ``bins_per_object``) has no active input.

    Args:
        codes: One Runner's observation row of object codes (an integer array; see
            :class:`priorlab.envs.tag.TagGame`).
        out: Integer array with room for one index per object; its first ``n`` entries are
            written, increasing.
        bins_per_object: Bins per object (64).

    Returns:
        ``n``, the number of active inputs.
    """
    n = 0
    for j in range(codes.shape[0]):
        if 0 <= codes[j] < bins_per_object:
            out[n] = j * bins_per_object + codes[j]
            n += 1
    return n


def active_bins(codes: np.ndarray, bins_per_object: int = 64) -> np.ndarray:
    """Indices of the 1-entries of ``x(s)`` for an observation row: :func:`fill_active_bins`.

    Args:
        codes: One Runner's observation row (see :class:`priorlab.envs.tag.TagGame`).
        bins_per_object: Bins per object (64).

    Returns:
        The active input indices, increasing.
    """
    codes = np.asarray(codes, dtype=np.int64).ravel()
    out = np.empty(codes.size, dtype=np.int64)
    n = fill_active_bins(codes, out, int(bins_per_object))
    return out[:n].copy()


def q_values(w: np.ndarray, active: np.ndarray, n_active: int, out: np.ndarray) -> None:
    """``Q(s, .) = W x(s)`` into ``out``: the sum of the weight columns of the active bins.

    ``x(s)`` is one-hot, so ``w_a . x(s)`` is the sum of ``w[a, i]`` over the active inputs
    ``i``, added in the order given.

    Args:
        w: Weights ``(n_actions, n_features)``; row ``a`` is ``w_a``.
        active: Active input indices (the first ``n_active`` are used).
        n_active: How many are active.
        out: ``Q(s, .)``, shape ``(n_actions,)``, written.
    """
    for a in range(w.shape[0]):
        out[a] = 0.0
    for k in range(n_active):
        i = active[k]
        for a in range(w.shape[0]):
            out[a] += w[a, i]


def linear_q_update(
    w: np.ndarray,
    active: np.ndarray,
    n_active: int,
    a: int,
    r: float,
    active_next: np.ndarray,
    n_active_next: int,
    terminal: bool,
    alpha: float,
    gamma: float,
    scratch: np.ndarray,
) -> float:
    """Eq. (1) as a semi-gradient step, in place: ``w_a += alpha (target - Q(s, a)) x(s)``.

    The target is :func:`priorlab.learners.tabular.q_learning_target`, ``r + gamma max_a'
    Q(s', a')`` or ``r`` when the game ended; both Q-values are taken before the update.
    ``x(s)`` is one-hot, so each active weight of ``w_a`` gets the same ``alpha * delta``.

    Args:
        w: Weights ``(n_actions, n_features)``, updated in place.
        active: Active bins of ``s`` (the first ``n_active``).
        n_active: How many.
        a: Action taken.
        r: Reward received.
        active_next: Active bins of ``s'`` (the first ``n_active_next``).
        n_active_next: How many.
        terminal: Whether the game ended on this transition.
        alpha: Step size.
        gamma: Discount factor.
        scratch: Work array of length ``n_actions`` (overwritten).

    Returns:
        The TD error ``delta``.
    """
    q_values(w, active_next, n_active_next, scratch)
    q_next_max = scratch.max()
    q_values(w, active, n_active, scratch)
    delta = q_learning_target(r, q_next_max, terminal, gamma) - scratch[a]
    for k in range(n_active):
        w[a, active[k]] += alpha * delta
    return delta


#: The compiled twins (:func:`priorlab.jit.compiled`) of :func:`q_values` and
#: :func:`linear_q_update`, the ones the fast tag-game loop calls.
q_values_jit = compiled(q_values)
update_jit = compiled(
    linear_q_update, q_values=q_values_jit, q_learning_target=compiled(q_learning_target)
)


@dataclass
class LinearQ:
    """A linear Q-learner over one-hot inputs, Eq. (1) as a semi-gradient step (reference form).

    Attributes:
        n_features: Length of ``x(s)`` (192 for the tag game: 3 objects x 64 bins).
        n_actions: Number of actions (8 headings).
        alpha: Step size. Each active bin gets ``alpha * delta``, so ``Q(s, a)`` itself moves by
            ``k * alpha * delta`` with ``k`` active bins (1 to 3). The paper does not give it.
        gamma: Discount factor per time step. The paper does not give it.
        w0: Initial value of every weight. The paper does not give it.
        w: The weights, shape ``(n_actions, n_features)``: row ``a`` is ``w_a``.
    """

    n_features: int
    n_actions: int
    alpha: float = 0.05
    gamma: float = 0.95
    w0: float = 0.0
    w: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if int(self.n_features) < 1 or int(self.n_actions) < 1:
            raise ValueError(
                f"n_features and n_actions must be >= 1; got {self.n_features}, {self.n_actions}"
            )
        if not 0.0 < float(self.alpha) <= 1.0:
            raise ValueError(f"alpha must lie in (0, 1]; got {self.alpha}")
        if not 0.0 < float(self.gamma) <= 1.0:
            raise ValueError(f"gamma must lie in (0, 1]; got {self.gamma}")
        if not np.isfinite(self.w0):
            raise ValueError(f"w0 must be finite; got {self.w0}")
        self.alpha = float(self.alpha)
        self.gamma = float(self.gamma)
        self.w = np.full((int(self.n_actions), int(self.n_features)), float(self.w0))

    def _check(self, active: np.ndarray) -> np.ndarray:
        active = np.asarray(active, dtype=np.int64)
        if active.ndim != 1 or np.any((active < 0) | (active >= self.n_features)):
            raise ValueError(
                f"active must be a 1-D array of input indices in 0..{self.n_features - 1}; "
                f"got {active.tolist()}"
            )
        return active

    def q_values(self, active: np.ndarray) -> np.ndarray:
        """``Q(s, .) = W x(s)``: :func:`q_values` on the learner's weights.

        Args:
            active: Indices of the 1-entries of ``x(s)`` (:func:`active_bins`).

        Returns:
            ``Q(s, a)`` for every action.
        """
        active = self._check(active)
        q = np.empty(self.n_actions)
        q_values(self.w, active, active.size, q)
        return q

    def update(
        self, active: np.ndarray, a: int, r: float, active_next: np.ndarray, terminal: bool
    ) -> float:
        """Learn from one transition by :func:`linear_q_update` (Eq. (1)).

        Args:
            active: Active bins of ``s``.
            a: Action taken.
            r: Reward received.
            active_next: Active bins of ``s'``.
            terminal: Whether the game ended on this transition (then the target is ``r``).

        Returns:
            The TD error ``delta``.
        """
        active = self._check(active)
        if not 0 <= int(a) < self.n_actions:
            raise ValueError(f"action must lie in 0..{self.n_actions - 1}; got {a}")
        active_next = self._check(active_next)
        delta = linear_q_update(
            self.w,
            active,
            active.size,
            int(a),
            float(r),
            active_next,
            active_next.size,
            bool(terminal),
            self.alpha,
            self.gamma,
            np.empty(self.n_actions),
        )
        return float(delta)

    def distribution(self, active: np.ndarray, epsilon: float = 0.0) -> np.ndarray:
        """The learner's own ``p_0(.|s)``: epsilon-greedy on ``Q(s, .)``, greedy ties shared."""
        return epsilon_greedy_distribution(self.q_values(active), epsilon)

    def act(self, rng: np.random.Generator, active: np.ndarray, epsilon: float = 0.0) -> int:
        """Sample an action from :meth:`distribution` (one ``rng.random()`` draw).

        Args:
            rng: Random generator.
            active: Active bins of ``s``.
            epsilon: Exploration rate of the epsilon-greedy distribution.

        Returns:
            The action.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator`` or ``active`` is malformed.
        """
        return categorical(check_rng(rng), self.distribution(active, epsilon))
