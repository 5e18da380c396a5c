"""The one compile helper: a library function made fast with numba, not rewritten.

A formula of the paper is written once, as a plain Python function in the module of its
concept (the Q-learning target in :mod:`priorlab.learners.tabular`, p_ECM in
:mod:`priorlab.ecm.base`, ...). A compiled loop does not spell it out again: it calls the
compiled twin that :func:`compiled` makes from that same function, so the readable and the
fast form share their source and their arithmetic, and a test of the function on a
hand-computed case can run on both forms.
"""

from __future__ import annotations

import types
from collections.abc import Callable

from numba import njit

__all__ = ["compiled"]


def compiled(func: Callable, key: str = "", **helpers: Callable) -> Callable:
    """Compile a library function, its global helper functions swapped for compiled ones.

    Compiled code cannot call a plain Python function, so a function that calls a helper (say
    ``greedy_distribution``) is compiled as a copy of its code whose global name points at the
    helper's compiled twin: the same source, the same arithmetic. The copy gets the qualified
    name ``f"{key}_{name}"``, so that its on-disk compilation cache is not mistaken for that of
    another copy made with other helpers.

    Args:
        func: The library function (numba-compatible: arrays and scalars in, out).
        key: A name for the caller (e.g. ``"gridworld"``), used only when ``helpers`` are given.
        **helpers: Global name -> compiled function to call instead.

    Returns:
        The compiled function (``numba.njit(cache=True, nogil=True)``).
    """
    if helpers:
        name = func.__name__
        func = types.FunctionType(func.__code__, {**func.__globals__, **helpers}, name)
        func.__qualname__ = f"_{key}_kernel_{name}"
    return njit(cache=True, nogil=True)(func)
