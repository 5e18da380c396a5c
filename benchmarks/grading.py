"""Benchmark what the grader's sandbox costs per notebook: bubblewrap against no sandbox.

Run ``python benchmarks/grading.py [--rounds N]``. It writes the solutions edition of the six
notebooks into a temporary folder, then grades each notebook with ``--sandbox bwrap`` and with
``--sandbox none`` in turn, ``N`` rounds (default 2), one notebook at a time, and prints for each
notebook the median seconds of each and their ratio. Both runs use the same warm numba cache
(the sandbox gets a copy of the grader's), so the difference is the sandbox's own cost: making
the namespaces, the private folder and the cache copy, and a kernel started through
bubblewrap. The numbers of one run are comparable with each other, not across machines.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path


def main() -> None:
    """Print one line per notebook: seconds with bwrap, without, and the ratio."""
    from priorlab import course
    from priorlab.course.sandbox import find_bwrap
    from priorlab.notebooks import notebook_paths

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2, help="rounds of both (default 2)")
    args = parser.parse_args()
    if find_bwrap() is None:
        raise SystemExit("benchmarks/grading.py: bubblewrap (bwrap) is not installed here")
    notebooks = notebook_paths()
    graders = {
        kind: course.Grader(notebooks, course.choose_sandbox(kind)) for kind in ("bwrap", "none")
    }
    with tempfile.TemporaryDirectory() as folder:
        written = course.write_edition("solutions", Path(folder), notebooks)
        times: dict[tuple[str, str], list[float]] = {}
        for path in written:  # a first grade of each fills the caches both share
            graders["none"].grade(path)
        for _ in range(args.rounds):
            for path in written:
                for kind, grader in graders.items():
                    start = time.perf_counter()
                    grade = grader.grade(path)
                    times.setdefault((path.name, kind), []).append(time.perf_counter() - start)
                    assert grade.total == grade.max_total, grade.lines()
        print(f"{'notebook':<34} {'bwrap s':>8} {'none s':>8} {'ratio':>6}")
        for path in written:
            box = statistics.median(times[(path.name, "bwrap")])
            plain = statistics.median(times[(path.name, "none")])
            print(f"{path.name:<34} {box:8.1f} {plain:8.1f} {box / plain:6.2f}")


if __name__ == "__main__":
    main()
