"""ECM 1: the multiplexor, which hands control to one source at a time (Sec. 3.2, Sec. 4.1).

"The exploration control module used is a multiplexor that alternates between one of the two
controllers for a fixed number of learning steps." Here the sources take turns in a fixed
cycle: source ``start`` acts for ``periods[start]`` learning steps, then the next source for its
period, and so on round the cycle, with any number of sources (the paper's remark in Sec.
4.2.1 that "the multiplexor method could be extended to incorporate multiple knowledge
sources"). Source 0 is the learner, as for every :class:`~priorlab.ecm.base.ECM`.

In the weights language shared with :class:`~priorlab.ecm.mixture.Mixture`, a multiplexor is a
mixture whose weights are one-hot on the active source and switch over time.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from priorlab.checks import is_integer, is_real
from priorlab.ecm.base import ECM, check_step
from priorlab.sampling import categorical, check_rng

__all__ = ["MAX_CYCLE", "Multiplexor", "active_source"]

#: The periods' sum (one cycle) must be below this (``2 ** 62``): with a learning step below
#: :data:`~priorlab.ecm.base.MAX_STEP` (also ``2 ** 62``) the switching rule's sums and
#: remainders stay within 64-bit integers, in the readable and the compiled form alike.
MAX_CYCLE = 2**62


def _period(v: object) -> int:
    """One period as an int: an integer, or a float with an integer value (``3.0``)."""
    if is_integer(v):
        return int(v)
    if is_real(v) and math.isfinite(v) and float(v) == int(v):
        return int(v)
    raise TypeError(v)


def active_source(t: int, periods: np.ndarray, start: int) -> int:
    """The source in control at learning step ``t`` (the multiplexor's switching rule).

    The cycle is ``start, start + 1, ..., n - 1, 0, ..., start - 1`` (indices mod ``n``); source
    ``j`` holds control for ``periods[j]`` consecutive steps. Written with plain loops so that
    the compiled tag-game kernel uses this very function (``priorlab.jit.compiled(active_source)``).

    Args:
        t: Learning step, ``>= 0``.
        periods: Steps each source holds control, all ``>= 1``.
        start: Source in control at ``t = 0``.

    Returns:
        The index of the active source.
    """
    n = len(periods)
    cycle = 0
    for j in range(n):
        cycle += periods[j]
    pos = t % cycle
    j = start
    for _ in range(n):
        if pos < periods[j]:
            return j
        pos -= periods[j]
        j = (j + 1) % n
    return j


class Multiplexor(ECM):
    """The paper's multiplexing ECM (Sec. 3.2, Sec. 4.1.2), for two or more sources.

    Args:
        periods: Learning steps each source holds control, one per source, source 0 (the
            learner) first. An int means two sources (the learner and one prior controller)
            with that period each -- the paper's case. The paper does not give the period.
        start: The source in control at step 0. Default: 1, the first prior controller, so
            that early exploration follows the prior knowledge (Sec. 3.2's first objective).
            With a single source it must be 0.

    Raises:
        ValueError: If a period is not a positive integer, the periods' sum is not below
            :data:`MAX_CYCLE` (``2 ** 62``), there are no sources, or ``start`` is not a source
            index.

    Example:
        >>> mux = Multiplexor(periods=(2, 3))  # learner 2 steps, prior 3 steps, prior first
        >>> [mux.active(t) for t in range(7)]
        [1, 1, 1, 0, 0, 1, 1]
    """

    def __init__(self, periods: int | Sequence[int], start: int | None = None) -> None:
        if is_integer(periods):
            periods = (periods, periods)
        if isinstance(periods, str | bytes):
            raise ValueError(
                f"periods must be an int or a sequence of ints, one per source; got {periods!r}"
            )
        try:
            p = [_period(v) for v in periods]
        except TypeError:
            raise ValueError(
                f"periods must be an int or a sequence of ints, one per source; got {periods!r}"
            ) from None
        if len(p) == 0:
            raise ValueError("periods must name at least one source (the learner)")
        if any(v < 1 for v in p):
            raise ValueError(f"every period must be >= 1 learning step; got {p}")
        if sum(p) >= MAX_CYCLE:
            raise ValueError(
                f"the periods' sum (the cycle) must be below MAX_CYCLE = 2**62 learning steps, "
                f"so that the switching rule's 64-bit arithmetic cannot overflow; got {sum(p)}"
            )
        self.periods = np.asarray(p, dtype=np.int64)
        self.periods.setflags(write=False)
        self.n_sources = len(p)
        if start is None:
            start = 1 if self.n_sources > 1 else 0
        if not is_integer(start) or not 0 <= start < self.n_sources:
            raise ValueError(
                f"start must be a source index in 0..{self.n_sources - 1}; got {start!r}"
            )
        self.start = int(start)

    @property
    def cycle(self) -> int:
        """Length of one full cycle through all sources, in learning steps (below 2**62)."""
        return int(self.periods.sum())

    def active(self, t: int) -> int:
        """The source in control at learning step ``t`` (see :func:`active_source`).

        Args:
            t: Learning step, an integer in ``[0, MAX_STEP)``
                (:func:`~priorlab.ecm.base.check_step`; numpy's integers pass).

        Returns:
            The index of the active source.

        Raises:
            ValueError: If ``t`` is not an integer, is negative, or is not below ``MAX_STEP``.
        """
        return active_source(check_step(t), self.periods, self.start)

    def weights_at(self, t: int) -> np.ndarray:
        """One-hot weights on the source in control at step ``t``."""
        w = np.zeros(self.n_sources)
        w[self.active(t)] = 1.0
        return w

    def select(
        self, rng: np.random.Generator, p_sources: np.ndarray, t: int = 0, check: bool = True
    ) -> int:
        """Sample the executed action from the active source's distribution (one draw).

        Args:
            rng: Random generator.
            p_sources: Shape ``(n_sources, n_actions)``: the learner's ``p_0(.|s)``, then each
                prior controller's.
            t: Learning step.
            check: Check ``p_sources`` first (see :meth:`ECM.distribution`).

        Returns:
            The action index.

        Raises:
            ValueError: If ``rng`` is not a ``np.random.Generator``, ``t`` not a learning step
                (:meth:`active`) or ``p_sources`` not a stack of distributions.
        """
        check_rng(rng)
        return categorical(rng, self.distribution(p_sources, t, check))

    def __repr__(self) -> str:
        return f"Multiplexor(periods={self.periods.tolist()}, start={self.start})"
