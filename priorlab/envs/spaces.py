"""The one rule for a discrete action, shared by every environment's ``step``.

An action of a ``Discrete(n)`` space is accepted when it is a Python ``int``, a numpy integer
scalar (``np.int64(2)``, what ``Discrete.sample()`` returns) or a 0-d integer array
(``np.array(2)``), with a value in ``0..n-1``. Everything else is refused with a
``ValueError`` naming the value and the range: ``bool`` and ``np.bool_`` (``True`` is not an
action, even though Python counts it as 1), floats (even ``1.0``), strings, ``None``, arrays of
any other shape, and out-of-range integers. A ``MultiDiscrete`` action (one per Runner of the
tag game) follows the same rule element by element (:func:`check_actions`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from priorlab.checks import is_integer

__all__ = ["check_action", "check_actions"]


def _range_text(n: int, names: tuple[str, ...] | None) -> str:
    """``0..n-1``, or ``0 (FWD), 1 (CW) or 2 (CCW)`` when the actions have names."""
    if names:
        parts = [f"{i} ({name})" for i, name in enumerate(names)]
        return ", ".join(parts[:-1]) + f" or {parts[-1]}" if len(parts) > 1 else parts[0]
    return f"an integer in 0..{n - 1}"


def _integer_or_none(action: Any) -> int | None:
    """The action as an ``int`` if its type is an allowed integer type, else ``None``."""
    if is_integer(action):
        return int(action)
    if (
        isinstance(action, np.ndarray)
        and action.shape == ()
        and np.issubdtype(action.dtype, np.integer)
    ):
        return int(action)
    return None


def check_action(action: Any, n: int, names: tuple[str, ...] | None = None) -> int:
    """Check one action of a ``Discrete(n)`` space and return it as an ``int``.

    Args:
        action: The action: a Python ``int``, a numpy integer scalar or a 0-d integer array.
        n: The number of actions; valid actions are ``0..n-1``.
        names: The actions' names in order (e.g. ``("FWD", "CW", "CCW")``), for the message.

    Returns:
        The action as a Python ``int``.

    Raises:
        ValueError: Naming the value and the range, for a bool, a float, a string, ``None``,
            an array that is not 0-d integer, or an integer outside ``0..n-1``.
    """
    value = _integer_or_none(action)
    if value is None or not 0 <= value < n:
        if value is not None:
            why = ""
        elif isinstance(action, np.ndarray):
            why = f" (an array of shape {action.shape} and dtype {action.dtype}; only a 0-d"
            why += " integer array is one action)"
        else:
            why = f" ({type(action).__name__} is not an integer type)"
        raise ValueError(f"action must be {_range_text(n, names)}; got {action!r}{why}")
    return value


def check_actions(action: Any, n: int, count: int) -> np.ndarray:
    """Check one action per agent of a ``MultiDiscrete([n] * count)`` space.

    Accepted: a list or tuple of ``count`` actions, each allowed by :func:`check_action`; an
    integer (not bool) array of shape ``(count,)``; and, when ``count`` is 1, a single action.

    Args:
        action: The actions.
        n: The number of actions of each agent; valid actions are ``0..n-1``.
        count: The number of agents.

    Returns:
        The actions as an int64 array of shape ``(count,)``.

    Raises:
        ValueError: For the wrong number of actions ("expected 2 action(s), one per Runner"),
            or an action that is not an integer in ``0..n-1`` (naming it and the range).
    """
    if isinstance(action, list | tuple):
        if len(action) != count:
            raise ValueError(f"expected {count} action(s), one per Runner; got {action!r}")
        try:
            return np.array([check_action(a, n) for a in action], dtype=np.int64)
        except ValueError as exc:
            raise ValueError(f"actions must be integers in 0..{n - 1}; got {action!r}") from exc
    if isinstance(action, np.ndarray) and action.shape != ():
        if action.shape != (count,):
            raise ValueError(f"expected {count} action(s), one per Runner; got {action!r}")
        integer = np.issubdtype(action.dtype, np.integer)
        if not integer or np.any((action < 0) | (action >= n)):
            raise ValueError(f"actions must be integers in 0..{n - 1}; got {action!r}")
        return action.astype(np.int64)
    if count != 1:
        raise ValueError(f"expected {count} action(s), one per Runner; got {action!r}")
    try:
        return np.array([check_action(action, n)], dtype=np.int64)
    except ValueError as exc:
        raise ValueError(f"actions must be integers in 0..{n - 1}; got {action!r}") from exc
