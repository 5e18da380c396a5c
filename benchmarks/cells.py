"""Benchmark each notebook's slowest cells, the measure behind the grader's cell time limit.

Run ``python benchmarks/cells.py [--load N] [--cold]``. It runs each instructor notebook top to
bottom in a fresh kernel (nbclient, as the grader does), with ``N`` busy processes beside it
(default 1: a loaded 2-core machine), and prints for each notebook its total time and its three
slowest cells. ``--cold`` gives the kernels an empty numba cache (the first run on a new
machine). ``priorlab course grade``'s default ``--cell-time-limit`` must stay well above the
slowest cell seen here, and ``--time-limit`` above the slowest notebook.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from datetime import datetime


def _seconds(cell) -> float:
    timing = cell.get("metadata", {}).get("execution", {})
    start, end = timing.get("iopub.execute_input"), timing.get("shell.execute_reply")
    if not start or not end:
        return 0.0
    parse = lambda s: datetime.fromisoformat(s.replace("Z", "+00:00"))  # noqa: E731
    return (parse(end) - parse(start)).total_seconds()


def main() -> None:
    """Print each notebook's total and its slowest cells."""
    import nbformat
    from nbclient import NotebookClient

    from priorlab.notebooks import notebook_paths

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--load", type=int, default=1, help="busy processes beside (default 1)")
    parser.add_argument("--cold", action="store_true", help="an empty numba cache per kernel")
    args = parser.parse_args()
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.load)]
    try:
        for path in notebook_paths():
            nb = nbformat.read(path, as_version=4)
            env = dict(os.environ)
            with tempfile.TemporaryDirectory() as cache:
                if args.cold:
                    env["NUMBA_CACHE_DIR"] = cache
                start = time.perf_counter()
                NotebookClient(
                    nb, timeout=1200, record_timing=True, resources={"metadata": {"path": "."}}
                ).execute(env=env)
                total = time.perf_counter() - start
            slow = sorted(
                ((_seconds(c), i) for i, c in enumerate(nb.cells) if c.cell_type == "code"),
                reverse=True,
            )[:3]
            shown = ", ".join(f"cell {i} {s:.1f} s" for s, i in slow)
            print(f"{path.name:<34} {total:6.1f} s in all; slowest: {shown}", flush=True)
    finally:
        for hog in hogs:
            hog.kill()


if __name__ == "__main__":
    main()
