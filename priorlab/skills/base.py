"""Skills: anything that gives an action distribution ``p(a|s)`` (Sec. 3.1, Sec. 4.2).

"Any controller that maps states to actions can be used as a prior knowledge source." A skill
here is an object with ``n_actions`` and ``probabilities(state) -> p`` (shape ``(n_actions,)``).
Its state need not be the learner's: a skill may read whatever the environment offers.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from priorlab.checks import check_integer, check_real_array, is_integer, is_real

__all__ = [
    "check_skill_states",
    "Skill",
    "FunctionSkill",
    "TabularSkill",
    "UniformSkill",
    "MAX_ACTIONS",
    "check_distribution",
    "tabulate",
]

#: The most actions a :class:`UniformSkill` may have: its row is allocated at once (8 MB at
#: the cap); the paper's worlds have 3 actions, the tag game 5.
MAX_ACTIONS = 1_000_000


def check_distribution(p: Any, n_actions: int, what: str = "distribution") -> np.ndarray:
    """Check that ``p`` is a distribution over ``n_actions`` actions and return it as floats.

    Args:
        p: Candidate probabilities.
        n_actions: Expected length.
        what: Name used in the error message.

    Returns:
        ``p`` as a float array.

    Raises:
        ValueError: If an entry is not a real number (a bool, a string, a complex number,
            ``None``), the shape is wrong, an entry is NaN, infinite or negative, or the entries
            do not sum to 1.
    """
    arr = check_real_array(what, p, copy=False)
    if arr.shape != (n_actions,):
        raise ValueError(f"{what} must have shape ({n_actions},); got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"{what} must be finite and non-negative; got {arr.tolist()}")
    if abs(arr.sum() - 1.0) > 1e-8:
        raise ValueError(f"{what} must sum to 1; got sum {arr.sum():.6g}")
    return arr


class Skill:
    """Base class of skills: a controller given as ``p(a|s)``.

    Subclasses set ``n_actions`` and implement :meth:`probabilities`; a skill made for one world
    (a table, a learned Q table, a world's sensor) also sets ``n_states``, so that it cannot be
    used on a world of another size by mistake.

    Attributes:
        n_actions: Number of actions the skill chooses among.
        n_states: Number of states the skill is defined over, or ``None`` if it takes any state.
        name: A short display name.
    """

    n_actions: int
    n_states: int | None = None
    name: str = "skill"

    def probabilities(self, state: Any) -> np.ndarray:
        """Return ``p(.|state)``, shape ``(n_actions,)``."""
        raise NotImplementedError

    def __call__(self, state: Any) -> np.ndarray:
        """Shorthand for :meth:`probabilities`."""
        return self.probabilities(state)


class FunctionSkill(Skill):
    """Wrap a plain Python function as a skill.

    The function takes the state (whatever the environment's observation is) and returns either
    an action index (a deterministic controller) or a distribution over the actions.

    Args:
        fn: The controller.
        n_actions: Number of actions.
        name: Display name (defaults to the function's name).

    Raises:
        ValueError: If ``n_actions`` is not an integer >= 1 (a bool, a float or a string is
            refused) or ``fn`` is not callable; later, if ``fn`` returns an action out of range,
            or something that is neither an action index nor a distribution (``None``, a
            string, a bool, a complex number).
    """

    def __init__(self, fn: Callable[[Any], Any], n_actions: int, name: str | None = None) -> None:
        if not callable(fn):
            raise ValueError(f"fn must be callable; got {type(fn).__name__}")
        self.n_actions = check_integer("n_actions", n_actions, low=1)
        self.fn = fn
        self.name = name or getattr(fn, "__name__", "function")

    def probabilities(self, state: Any) -> np.ndarray:
        """Call the function and turn its answer into ``p(.|state)``.

        Args:
            state: The state, passed to the function as it is.

        Returns:
            ``p(.|state)``: one-hot on a returned action index (an integer, or a float with an
            integer value), or the returned distribution.

        Raises:
            ValueError: If the function returns an action out of range, or something that is
                neither an action index nor a distribution over ``n_actions`` actions.
        """
        out = self.fn(state)
        if isinstance(out, np.ndarray) and out.ndim == 0:
            out = out.item()
        if np.ndim(out) == 0:  # None, a string, a number: must be an action index
            if not (is_integer(out) or (is_real(out) and float(out).is_integer())):
                raise ValueError(
                    f"skill {self.name!r} returned {out!r} ({type(out).__name__}), not an action "
                    f"index (an integer in 0..{self.n_actions - 1}) or a distribution"
                )
            a = int(out)
            if not 0 <= a < self.n_actions:
                raise ValueError(
                    f"skill {self.name!r} returned action {a}, outside 0..{self.n_actions - 1}"
                )
            p = np.zeros(self.n_actions)
            p[a] = 1.0
            return p
        return check_distribution(out, self.n_actions, f"the output of skill {self.name!r}")


class TabularSkill(Skill):
    """A skill over a finite state space given as a table ``p[s, a]``.

    Args:
        p: Table of shape ``(S, A)``; each row a distribution.
        name: Display name.

    Raises:
        ValueError: If ``p`` is not a 2-D array of real numbers or a row is not a
            distribution.
    """

    def __init__(self, p: Any, name: str = "table") -> None:
        arr = check_real_array("p", p)
        if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
            raise ValueError(f"p must have shape (S, A); got {arr.shape}")
        bad = ~np.isfinite(arr) | (arr < 0)
        if bad.any():
            s = int(np.argwhere(bad)[0][0])
            raise ValueError(f"row p[{s}] must be finite and non-negative; got {arr[s].tolist()}")
        sums = arr.sum(axis=1)
        if np.any(np.abs(sums - 1.0) > 1e-8):
            s = int(np.argmax(np.abs(sums - 1.0)))
            raise ValueError(f"row p[{s}] sums to {sums[s]:.6g}, expected 1")
        arr.setflags(write=False)
        self.p = arr
        self.n_actions = arr.shape[1]
        self.n_states = arr.shape[0]
        self.name = name

    def probabilities(self, state: Any) -> np.ndarray:
        """Return row ``p[state]``.

        Args:
            state: A state index in ``0..n_states - 1`` (an integer: a bool, a float or a
                negative index is refused, so ``-1`` cannot silently mean the last row).

        Returns:
            ``p(.|state)``, shape ``(n_actions,)`` (read-only).

        Raises:
            ValueError: If ``state`` is not an integer in ``0..n_states - 1``.
        """
        return self.p[check_integer("state", state, 0, self.n_states)]


class UniformSkill(Skill):
    """The random controller: every action equally likely.

    Args:
        n_actions: Number of actions, an integer in ``1..MAX_ACTIONS``.

    Raises:
        ValueError: If ``n_actions`` is not an integer in ``1..MAX_ACTIONS`` (a bool, a float
            or a string is refused).
    """

    def __init__(self, n_actions: int) -> None:
        self.n_actions = check_integer("n_actions", n_actions, 1, MAX_ACTIONS + 1)
        self.name = "uniform"
        self._p = np.full(self.n_actions, 1.0 / self.n_actions)

    def probabilities(self, state: Any) -> np.ndarray:
        """Return the uniform distribution."""
        return self._p


def tabulate(skill: Skill, states: Any) -> np.ndarray:
    """Tabulate a skill over a list of states: ``p[i, a] = skill.probabilities(states[i])[a]``.

    Args:
        skill: Any skill.
        states: The states to evaluate it in (for a finite env, ``range(n_states)``).

    Returns:
        The table, shape ``(len(states), n_actions)``.
    """
    return np.array([skill.probabilities(s) for s in states], dtype=float)


def check_skill_states(skill: Skill, n_states: int, where: str) -> None:
    """Refuse a skill made for a world with another number of states.

    Args:
        skill: The skill (``skill.n_states`` is ``None`` for one that takes any state).
        n_states: The number of states of the world or learner it is used with.
        where: What it is used with, for the message.

    Raises:
        ValueError: If the skill is defined over another number of states.
    """
    own = getattr(skill, "n_states", None)
    if own is not None and int(own) != int(n_states):
        raise ValueError(
            f"skill {skill.name!r} is defined over {own} states but {where} has {n_states}: "
            "it was made for another world (a 25x25 skill on a 10x10 world?)"
        )
