"""Drawing actions from distributions, one uniform number at a time.

Every random choice in priorlab is made from ``rng.random()`` draws through these functions, so
that a compiled fast form (which sees the same generator) can reproduce a reference run bit for
bit: inverse-CDF sampling with one uniform draw, and uniform tie-breaking with one draw. All
three are plain loops over arrays, so a compiled loop calls their compiled twins
(:func:`priorlab.jit.compiled`) rather than a rewritten copy.
"""

from __future__ import annotations

import numpy as np

from priorlab.checks import MAX_RUNS, check_count, check_seed, is_integer

__all__ = ["categorical", "uniform_argmax", "index_from_uniform", "check_rng", "spawn_generators"]


def check_rng(rng: object, name: str = "rng") -> np.random.Generator:
    """Check at the door that ``rng`` is a ``np.random.Generator``; return it.

    Randomness comes only through a passed generator, so an int (a seed), ``None`` (fresh
    entropy: a different result every run) or a bare bit generator such as ``PCG64`` is refused
    with a message saying what to pass, instead of an ``AttributeError`` deep inside a run.

    Args:
        rng: The value given.
        name: Its name, for the message.

    Returns:
        ``rng``, unchanged.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    if isinstance(rng, np.random.Generator):
        return rng
    hint = f"np.random.default_rng({rng!r})" if is_integer(rng) else "np.random.default_rng(seed)"
    raise ValueError(
        f"{name} must be a np.random.Generator (for example {hint}); got {type(rng).__name__}"
    )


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

    The ``k``-th of the ``n`` tied indices (in index order) is taken, ``k = int(u n)``. Written
    with plain loops so that compiled loops use this very function (``priorlab.jit.compiled``).

    Args:
        rng: The random generator (drawn from only when there is a tie).
        values: A 1-D array.

    Returns:
        The chosen index.
    """
    best = values[0]
    for i in range(1, values.shape[0]):
        if values[i] > best:
            best = values[i]
    n_ties = 0
    first = 0
    for i in range(values.shape[0]):
        if values[i] == best:
            if n_ties == 0:
                first = i
            n_ties += 1
    if n_ties == 1:
        return first
    k = int(rng.random() * n_ties)
    for i in range(values.shape[0]):
        if values[i] == best:
            if k == 0:
                return i
            k -= 1
    return first


def spawn_generators(seed: int, n: int) -> list[np.random.Generator]:
    """``n`` independent generators from one seed (``SeedSequence(seed).spawn(n)``).

    Raises:
        ValueError: If ``seed`` is not an integer >= 0 (``None`` would mean fresh entropy: a
            different result every time), or ``n`` is not an integer in ``0..MAX_RUNS`` (one
            generator per run).
    """
    seed = check_seed(seed)
    why = f"one generator per run, at most MAX_RUNS = {MAX_RUNS}; more is a typo, not an experiment"
    n = check_count("n", n, MAX_RUNS, why, low=0)
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]
