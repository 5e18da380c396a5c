"""Benchmark each notebook's first run (cold) and later runs (warm), as a student runs it.

Run ``python benchmarks/notebooks.py [--load N] [NN ...]``. For each notebook (default: all
six) it writes the student edition (``priorlab course student``: stubs in, no outputs) and runs
it top to bottom in a fresh kernel (nbclient, as JupyterLab's Run All does), three ways, with
``N`` busy processes beside it (default 0; 1 makes a loaded 2-core machine):

* **cold**: an empty numba cache (``NUMBA_CACHE_DIR`` a new folder): a new machine, or the
  first lesson of a class;
* **warm**: the same cache again: every later run;
* **after warm-up**: a new empty cache filled by ``priorlab warm-up`` first (its own time is
  printed), then the notebook: what a student meets after the hub image build or the Colab
  install cell ran the warm-up.

The table it prints is the one in the course guide (notebooks/README.md, "How long a notebook
takes").
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(path: Path, cache: str) -> float:
    """Seconds to run the notebook at ``path`` top to bottom with numba's cache in ``cache``."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    start = time.perf_counter()
    NotebookClient(nb, timeout=1200, resources={"metadata": {"path": str(path.parent)}}).execute(
        env=env
    )
    return time.perf_counter() - start


def _warm_up(cache: str) -> float:
    """Seconds ``priorlab warm-up`` takes to fill ``cache``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "priorlab", "warm-up"], env=env, check=True)
    return time.perf_counter() - start


def main() -> None:
    """Print, per notebook, its cold, warm and after-warm-up times."""
    from priorlab import course
    from priorlab.notebooks import notebook_paths

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", help="notebook numbers (default: all)")
    parser.add_argument("--load", type=int, default=0, help="busy processes beside (default 0)")
    args = parser.parse_args()
    paths = [p for p in notebook_paths() if not args.notebooks or p.name[:2] in args.notebooks]
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.load)]
    try:
        with tempfile.TemporaryDirectory() as folder:
            students = course.write_edition("student", Path(folder) / "student", paths)
            print(f"{os.cpu_count()} cores, {args.load} busy processes beside", flush=True)
            print(f"{'notebook':<34} {'cold':>7} {'warm':>7} {'warm-up':>8} {'then':>7}")
            for path in students:
                cold_cache = tempfile.mkdtemp(dir=folder)
                cold = _run(path, cold_cache)
                warm = _run(path, cold_cache)
                fresh = tempfile.mkdtemp(dir=folder)
                warm_up = _warm_up(fresh)
                after = _run(path, fresh)
                print(
                    f"{path.name:<34} {cold:6.1f}s {warm:6.1f}s {warm_up:7.1f}s {after:6.1f}s",
                    flush=True,
                )
    finally:
        for hog in hogs:
            hog.kill()


if __name__ == "__main__":
    main()
