"""Re-execute the notebooks in place, so that their stored outputs are the current code's."""

from __future__ import annotations

import sys
import time
from pathlib import Path

__all__ = ["execute_notebooks", "notebook_paths"]


def notebook_paths() -> list[Path]:
    """The course notebooks ``notebooks/NN-*.ipynb``, in order (solutions excluded)."""
    root = Path(__file__).resolve().parent.parent / "notebooks"
    return sorted(root.glob("[0-9][0-9]-*.ipynb"))


def execute_notebooks(paths: list[Path] | None = None, timeout: int = 600) -> None:
    """Execute each notebook top to bottom with its own folder as working directory and save it.

    Args:
        paths: Notebooks to run (default: :func:`notebook_paths`).
        timeout: Per-cell timeout in seconds.

    Raises:
        ValueError: If a path is not a notebook file.
    """
    import nbformat
    from nbclient import NotebookClient

    from priorlab.io import write_text

    for path in paths or notebook_paths():
        path = Path(path)
        if path.suffix != ".ipynb" or not path.is_file():
            raise ValueError(f"{path} is not a notebook file")
        nb = nbformat.read(path, as_version=4)
        start = time.perf_counter()
        NotebookClient(
            nb,
            timeout=timeout,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
        ).execute()
        write_text(path, nbformat.writes(nb) + "\n")
        print(f"{path}: executed in {time.perf_counter() - start:.1f} s", file=sys.stderr)
