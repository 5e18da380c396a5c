"""Atomic output: every file is written to a temporary name beside it, then renamed.

An interrupted ``priorlab reproduce`` therefore never leaves a half-written CSV, JSON or PNG
that a notebook would read as complete: a file either has its old content or its new one.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

__all__ = ["atomic_write", "write_text", "write_json", "write_csv", "write_figure", "ensure_dir"]


def ensure_dir(path: Path) -> Path:
    """Create ``path`` (and parents) as a folder.

    Raises:
        ValueError: If ``path`` or a parent exists and is not a folder.
    """
    path = Path(path)
    for parent in [path, *path.parents]:
        if parent.exists() and not parent.is_dir():
            raise ValueError(f"output folder {path} cannot be made: {parent} is a file")
    path.mkdir(parents=True, exist_ok=True)
    return path


def atomic_write(path: Path, write: Callable[[IO[Any]], None], binary: bool = False) -> Path:
    """Write a file atomically: ``write(f)`` into a temporary file, then rename it to ``path``.

    Args:
        path: Destination.
        write: Function that writes the content to the open file object it is given.
        binary: Open the temporary file in binary mode.

    Returns:
        ``path``.
    """
    path = Path(path)
    ensure_dir(path.parent)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(
            fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})
        ) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path: Path, text: str) -> Path:
    """Write text atomically."""
    return atomic_write(path, lambda f: f.write(text))


def write_json(path: Path, data: Any) -> Path:
    """Write JSON atomically (indented, keys in the order given, trailing newline)."""
    return write_text(path, json.dumps(data, indent=2) + "\n")


def write_csv(path: Path, frame: Any) -> Path:
    """Write a pandas DataFrame as CSV atomically (without the index)."""
    return atomic_write(path, lambda f: frame.to_csv(f, index=False, lineterminator="\n"))


def write_figure(path: Path, fig: Any, dpi: int = 120) -> Path:
    """Save a matplotlib Figure as PNG atomically, then close it."""
    import matplotlib.pyplot as plt

    try:
        return atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=dpi), binary=True)
    finally:
        plt.close(fig)
