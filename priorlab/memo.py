"""Bounded, named memos of deterministic results: one object, no hidden module dictionaries.

A notebook and the checker that grades a prediction against its outcome often need the same
expensive, deterministic result (the ablations' runs of one condition, a map family): a
:class:`Memo` computes it once per session. Every memo is bounded (the least recently used
entry goes first), returns copies (so a caller that changes what it gets changes neither the
memo nor another caller's copy) and is listed in :data:`MEMOS`, so that :func:`clear_all`
empties every one of them: a checker's truth never depends on what an earlier call left behind,
since a cleared memo recomputes the same numbers (``tests/test_memo.py``).
"""

from __future__ import annotations

import copy
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any

from priorlab.checks import check_integer

__all__ = ["Memo", "MEMOS", "clear_all"]

#: Every memo made, by name.
MEMOS: dict[str, Memo] = {}


class Memo:
    """A bounded memo: ``get(key, compute)`` computes once per key, then returns copies.

    Args:
        name: Its name, unique (listed in :data:`MEMOS`).
        maxsize: The most entries kept, an integer >= 1; the least recently used goes first.
        copier: How a stored value is copied for a caller (default ``copy.deepcopy``).

    Raises:
        ValueError: If ``name`` is taken or ``maxsize`` is not an integer >= 1.
    """

    def __init__(
        self, name: str, maxsize: int, copier: Callable[[Any], Any] = copy.deepcopy
    ) -> None:
        if name in MEMOS:
            raise ValueError(f"a memo named {name!r} exists already")
        self.name = name
        self.maxsize = check_integer("maxsize", maxsize, 1)
        self._copy = copier
        self._entries: OrderedDict[Hashable, Any] = OrderedDict()
        MEMOS[name] = self

    def __contains__(self, key: Hashable) -> bool:
        return key in self._entries

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, key: Hashable, compute: Callable[[], Any]) -> Any:
        """The value of ``key``: computed by ``compute()`` the first time, a copy after.

        Args:
            key: A hashable key that determines the value.
            compute: Called with no arguments when ``key`` is not held.

        Returns:
            A copy of the stored value.
        """
        if key not in self._entries:
            self.put(key, compute())
        self._entries.move_to_end(key)
        return self._copy(self._entries[key])

    def put(self, key: Hashable, value: Any) -> None:
        """Store ``value`` under ``key``, dropping the least recently used entry when full."""
        self._entries[key] = value
        self._entries.move_to_end(key)
        while len(self._entries) > self.maxsize:
            self._entries.popitem(last=False)

    def clear(self) -> None:
        """Forget every entry."""
        self._entries.clear()


def clear_all() -> None:
    """Empty every memo of :data:`MEMOS`."""
    for memo in MEMOS.values():
        memo.clear()
