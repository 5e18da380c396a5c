"""The Exploration Control Module interface (Sec. 3.2, Fig. 6).

An ECM picks the executed action from several sources: source 0 is always the learner's own
distribution ``p_0^t(.|s)``, sources 1..N are prior-knowledge controllers. Every ECM exposes the
weights it puts on the sources at learning step ``t``, the resulting action distribution, and a
selection rule. The multiplexor (Sec. 3.2, 4.1) is the case of one-hot weights that switch over
time; the mixture (Sec. 4.2.1) is the case of fixed (or scheduled) weights.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.checks import is_integer

__all__ = [
    "ECM",
    "MAX_STEP",
    "begin_nothing",
    "check_source_distributions",
    "check_step",
    "mixture_distribution",
    "no_table",
]

#: One past the largest learning step ``t`` an ECM accepts (``2 ** 62``): far beyond any run,
#: and small enough that the compiled kernels' 64-bit step arithmetic cannot overflow.
MAX_STEP = 2**62


def check_step(t: object) -> int:
    """Check at the door that a learning step ``t`` is an integer in ``[0, MAX_STEP)``.

    Args:
        t: The value given (Python's and numpy's integers pass; a bool or a float does not).

    Returns:
        ``t`` as an int.

    Raises:
        ValueError: If ``t`` is not an integer, is negative, or is not below :data:`MAX_STEP`.
    """
    if type(t) is not int:
        if not is_integer(t):
            raise ValueError(
                f"learning step t must be a non-negative integer; got {t!r} ({type(t).__name__})"
            )
        t = int(t)
    if not 0 <= t < MAX_STEP:
        raise ValueError(f"learning step t must be >= 0 and below MAX_STEP = 2**62; got {t}")
    return t


def mixture_distribution(
    weights: np.ndarray, p_sources: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray | None:
    """The paper's mixing formula ``p_ECM(.|s) = w^T p / sum_j w_j`` (Sec. 4.2.1).

    The one place of the formula: every ECM's :meth:`ECM.distribution` (the multiplexor is the
    case of one-hot weights), the skills' mixture of the rivals, and, compiled
    (:func:`priorlab.jit.compiled`), the grid-world and ablation kernels. Both sums run over the
    sources in order, ``((w_0 p_0 + w_1 p_1) + w_2 p_2) + ...``, so the compiled form gives the
    same bits (numpy's ``w @ p`` may add in another order from four sources on).

    Args:
        weights: ``w_0..w_N``, non-negative, not all zero (not checked here: see
            :func:`priorlab.ecm.mixture.check_weights`).
        p_sources: Shape ``(N + 1, A)``; row ``j`` is ``p_j(.|s)``. Any number of columns is
            mixed column by column (e.g. whole tables, reshaped to ``(N + 1, S * A)``).
        out: Array of shape ``(A,)`` to write into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for a new array.

    Returns:
        ``p_ECM``, shape ``(A,)``; ``None`` when written into ``out``.
    """
    p_ecm = np.empty(p_sources.shape[1]) if out is None else out
    w_sum = 0.0
    for j in range(weights.shape[0]):
        w_sum += weights[j]
    for a in range(p_sources.shape[1]):
        acc = 0.0
        for j in range(weights.shape[0]):
            acc += weights[j] * p_sources[j, a]
        p_ecm[a] = acc / w_sum
    if out is None:
        return p_ecm
    return None


def check_source_distributions(p_sources: np.ndarray, n_sources: int) -> np.ndarray:
    """Check the stacked source distributions ``p[j, a]`` handed to an ECM.

    Args:
        p_sources: Array of shape ``(n_sources, n_actions)``; row ``j`` is ``p_j(.|s)``.
        n_sources: How many sources the ECM was built for.

    Returns:
        ``p_sources`` as a float array.

    Raises:
        ValueError: If the shape does not match or a row is not a distribution.
    """
    p = np.asarray(p_sources, dtype=float)
    if p.ndim != 2 or p.shape[0] != n_sources or p.shape[1] < 1:
        raise ValueError(
            f"source distributions must have shape ({n_sources}, n_actions); got {p.shape}"
        )
    if not np.all(np.isfinite(p)) or np.any(p < 0):
        raise ValueError("source distributions must be finite and non-negative")
    sums = p.sum(axis=1)
    if np.any(np.abs(sums - 1.0) > 1e-8):
        j = int(np.argmax(np.abs(sums - 1.0)))
        raise ValueError(f"source distribution {j} sums to {sums[j]:.6g}, expected 1")
    return p


def begin_nothing(params: np.ndarray, table: np.ndarray, t: int) -> None:
    """The compiled ``kernel_begin`` of an ECM that does nothing when an episode begins."""


def no_table() -> np.ndarray:
    """The ``table`` of a compiled form that keeps none: a 1 x 1 array."""
    return np.zeros((1, 1))


class ECM:
    """Base class of Exploration Control Modules.

    Subclasses implement :meth:`weights_at`; :meth:`distribution` and :meth:`select` follow.

    Attributes:
        n_sources: Number of sources, the learner (index 0) included.
    """

    n_sources: int

    def weights_at(self, t: int) -> np.ndarray:
        """The non-negative weights ``w_j`` on the sources at learning step ``t``."""
        raise NotImplementedError

    def distribution(self, p_sources: np.ndarray, t: int = 0, check: bool = True) -> np.ndarray:
        """``p_ECM(.|s) = w^T p / sum_j w_j`` at learning step ``t`` (Sec. 4.2.1).

        The weights of step ``t`` in the paper's mixing formula, :func:`mixture_distribution`;
        the multiplexor is the case of one-hot weights.

        Args:
            p_sources: Shape ``(n_sources, n_actions)``: ``p_0^t(.|s)`` then each skill's.
            t: Learning step (for time-varying weights).
            check: Check ``p_sources`` first (inner loops that build it themselves pass False).

        Returns:
            ``p_ECM(.|s)``, shape ``(n_actions,)``.

        Raises:
            ValueError: If ``check`` and ``p_sources`` is not a stack of distributions.
        """
        p = check_source_distributions(p_sources, self.n_sources) if check else p_sources
        return mixture_distribution(self.weights_at(t), p)

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Pick the action to execute from the sources' distributions at learning step ``t``."""
        raise NotImplementedError

    # -- the hooks an agent loop calls, the same for every ECM ----------------------------------

    def begin_episode(self, t: int) -> None:
        """Called at the first step of each episode, at learning step ``t`` (default: nothing)."""

    def observe(self, state: int, q_row: np.ndarray, p_sources: np.ndarray) -> None:
        """Called before each :meth:`select` with ``s``, the learner's ``Q(s, .)`` and the sources.

        The default does nothing; an ECM that learns from that evidence overrides it.
        """

    # -- the compiled form ----------------------------------------------------------------------

    #: The compiled form's hooks, plain functions that the kernels compile
    #: (:func:`priorlab.jit.compiled`): ``kernel_begin(params, table, t)`` at each episode's
    #: first step, and ``kernel_choose(gen, s, q_row, p_sources, params, table, rule, epsilon,
    #: p_ecm) -> action`` at every step: the run's generator, the state, the learner's
    #: ``Q(s, .)``, the sources' rows ``(N + 1, A)``, the ECM's arrays (:meth:`kernel_arrays`,
    #: updated in place), the selection rule's code and epsilon, and room for ``p_ECM``.
    kernel_begin: Any = staticmethod(begin_nothing)
    kernel_choose: Any = None

    def kernel_arrays(self, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
        """The compiled form's state: ``(params, table)``, float arrays its hooks read and write.

        Args:
            n_actions: Actions of the task (room for scratch rows).

        Raises:
            ValueError: If this ECM has no compiled form.
        """
        raise ValueError(f"{type(self).__name__} has no compiled form")
