"""Benchmark the Dask path: the overhead per task, and the speed-up from 1 to 2 workers.

Run ``python benchmarks/cluster.py [--maps N]`` (needs ``priorlab[cluster]``). In one run, side
by side:

* **overhead per task**: 400 trivial tasks through :func:`priorlab.cluster.map_units`, in
  threads and on a local cluster of 2 worker processes; the difference per task is what a
  unit of work must outweigh (priorlab's units are whole learning runs or whole maps);
* **the map family** (``--maps`` maps per size, default 8, 10 runs each, the study's own
  settings): in threads (the default run), on a local cluster of 1 worker and of 2; the
  ratio 1 -> 2 workers is the speed-up, and "per map" extrapolates to a 500-map family.

Each cluster is started before its clock starts (its start-up, a few seconds, is paid once per
command, not per task).
"""

from __future__ import annotations

import argparse
import os
import time


def _square(x: int) -> int:
    return x * x


def _timed(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def main() -> None:
    """Print the overhead per task and the family's times."""
    from priorlab import cluster
    from priorlab.experiments import mapfamily as mf

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=int, default=8, help="maps per size (default 8)")
    args = parser.parse_args()
    family = mf.FamilyConfig(maps=args.maps)
    n = 400
    print(f"{os.cpu_count()} cores", flush=True)
    threads = _timed(cluster.map_units, _square, range(n), 2)
    with cluster.using_scheduler("local:2"):
        cluster.map_units(_square, range(20), 2)  # the workers' first task: imports
        dask = _timed(cluster.map_units, _square, range(n), 2)
    per_task = (dask - threads) / n
    print(f"overhead per task: threads {threads / n * 1e3:.3f} ms, local:2 {dask / n * 1e3:.3f} ms"
          f" -> {per_task * 1e3:.2f} ms per task on the cluster", flush=True)  # fmt: skip
    times = {"threads": _timed(mf.run_family, family)}
    for workers in (1, 2):
        with cluster.using_scheduler(f"local:{workers}"):
            mf.run_family(mf.FamilyConfig(maps=1, runs=1))  # compile / load the kernels
            times[f"local:{workers}"] = _timed(mf.run_family, family)
    maps = args.maps * len(family.sizes)
    for name, seconds in times.items():
        per_map = seconds / args.maps
        print(f"family of {args.maps} maps per size ({maps} maps), {name}: {seconds:.1f} s, "
              f"{per_map:.2f} s per map per size -> 500 maps: about {500 * per_map / 60:.1f} min",
              flush=True)  # fmt: skip
    print(
        f"speed-up 1 -> 2 workers: {times['local:1'] / times['local:2']:.2f}x; "
        f"local:2 against threads: {times['threads'] / times['local:2']:.2f}x",
        flush=True,
    )


if __name__ == "__main__":
    main()
