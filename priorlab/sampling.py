"""Drawing actions from distributions, one uniform number at a time.

Every random choice in priorlab is made from ``rng.random()`` draws through these two functions,
so that a compiled fast form (which sees the same generator) can reproduce a reference run bit
for bit: inverse-CDF sampling with one uniform draw, and uniform tie-breaking with one draw.
"""

from __future__ import annotations

import numpy as np

__all__ = ["categorical", "uniform_argmax", "index_from_uniform"]


def index_from_uniform(p: np.ndarray, u: float) -> int:
    """Return the index ``i`` with ``cumsum(p)[i-1] <= u < cumsum(p)[i]`` (inverse CDF).

    Args:
        p: A distribution over ``n`` outcomes (non-negative, summing to 1).
        u: A number in ``[0, 1)``.

    Returns:
        The sampled index; a ``u`` past the last cumulative value (rounding) gives the last
        outcome with positive probability.
    """
    c = 0.0
    last = 0
    for i in range(len(p)):
        if p[i] > 0.0:
            last = i
            c += p[i]
            if u < c:
                return i
    return last


def categorical(rng: np.random.Generator, p: np.ndarray) -> int:
    """Sample an index from the distribution ``p`` with one ``rng.random()`` draw.

    Args:
        rng: The random generator.
        p: A distribution (non-negative, summing to 1). Not checked: callers check at the door.

    Returns:
        The sampled index.
    """
    return index_from_uniform(p, rng.random())


def uniform_argmax(rng: np.random.Generator, values: np.ndarray) -> int:
    """Return an index of the largest value, ties broken uniformly with one ``rng.random()`` draw.

    Args:
        rng: The random generator (drawn from only when there is a tie).
        values: A 1-D array.

    Returns:
        The chosen index.
    """
    best = values.max()
    ties = np.flatnonzero(values == best)
    if len(ties) == 1:
        return int(ties[0])
    return int(ties[int(rng.random() * len(ties))])
