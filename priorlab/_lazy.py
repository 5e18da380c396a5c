"""Lazy re-exports, so that ``import priorlab`` stays fast and free of side effects."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, exports: dict[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """Build a module ``__getattr__`` and ``__dir__`` that import names on first use.

    Args:
        package: The package's ``__name__``.
        exports: Public name -> module (relative to ``package``, e.g. ``".mixture"``).

    Returns:
        The ``__getattr__`` and ``__dir__`` functions for the package module.
    """

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(exports[name], package)
        return getattr(module, name)

    def __dir__() -> list[str]:
        return sorted(exports)

    return __getattr__, __dir__
