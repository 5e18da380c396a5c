"""What every experiment of ``priorlab reproduce`` shares.

Its options (:class:`ReproduceOptions` and the caps :data:`MAX_MAPS`,
:data:`MAX_MAPS_CLUSTER`), its progress line (:class:`StderrProgress`, :func:`quiet`), the grid
worlds' seed streams (:func:`world_seeds`). The base layer holds the rest: the counts and seeds
(:func:`priorlab.checks.check_count`, :func:`~priorlab.checks.check_seed`,
:data:`~priorlab.checks.MAX_RUNS`), one generator per run
(:func:`priorlab.sampling.spawn_generators`) and the worker threads (:mod:`priorlab.threads`).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from priorlab.checks import MAX_RUNS, check_count, check_path, check_seed

__all__ = [
    "MAX_MAPS",
    "MAX_MAPS_CLUSTER",
    "ReproduceOptions",
    "Progress",
    "StderrProgress",
    "quiet",
    "world_seeds",
]

#: The most random maps per size ``priorlab reproduce mapfamily --maps`` accepts.
MAX_MAPS = 500
#: The same with ``--scheduler`` (a Dask cluster): a task per map, so time is no longer the
#: limit on a large cluster, but the command holds every run's row (30 per map and size) in
#: memory: 10,000 maps per size are about 600,000 rows, some hundreds of MB.
MAX_MAPS_CLUSTER = 10_000


@dataclass(frozen=True)
class ReproduceOptions:
    """Options of ``priorlab reproduce``; each experiment uses those that apply to it.

    Attributes:
        seed: Base seed (any integer type, >= 0); each run gets its own stream from
            ``SeedSequence(seed).spawn``.
        runs: Number of independent runs (seeds) per condition, 1 to :data:`MAX_RUNS`;
            ``None`` means the paper's.
        map_file: A user's grid-world map (``gridworld`` only).
        homing_map_file: The homing world for ``map_file`` (``gridworld`` only).
        maps: Random maps per size (``mapfamily`` only), 1 to :data:`MAX_MAPS`; ``None``
            means the study's default (30).
        sensitivity_seeds: Seeds per point of the tag sensitivity grid (``tag --sensitivity``
            only), 1 to :data:`MAX_RUNS`; ``None`` means the experiment's default (4).
        scheduler: Where the runs go: ``None`` (this process's threads), ``"local"``,
            ``"local:N"`` or a Dask scheduler's address (:mod:`priorlab.cluster`); with one,
            ``maps`` may go up to :data:`MAX_MAPS_CLUSTER`.
        sizes: The map family's sizes (``mapfamily`` only; ``None``: the paper's two), checked
            by :class:`~priorlab.experiments.mapfamily.FamilyConfig`.

    Raises:
        ValueError: If ``seed``, ``runs``, ``maps`` or ``sensitivity_seeds`` is not an integer
            in range, or a map is not a path.
    """

    seed: int = 0
    runs: int | None = None
    map_file: Path | None = None
    homing_map_file: Path | None = None
    maps: int | None = None
    sensitivity_seeds: int | None = None
    scheduler: str | None = None
    sizes: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "seed", check_seed(self.seed))
        if self.scheduler is not None:
            from priorlab.cluster import parse_scheduler

            parse_scheduler(self.scheduler)
        maps_cap = MAX_MAPS if self.scheduler is None else MAX_MAPS_CLUSTER
        limits = (
            (
                "runs",
                MAX_RUNS,
                "each run learns for up to 3,000,000 steps; {cap} already take about a day",
            ),
            (
                "maps",
                maps_cap,
                "each map is set up and run by three agents; {cap} maps per size "
                "take about ten minutes"
                if self.scheduler is None
                else "the command holds every run's row in memory; {cap} maps per size are "
                "about 600,000 rows",
            ),
            (
                "sensitivity_seeds",
                MAX_RUNS,
                "each seed learns both curricula at every point of the grid, about 2.5 s per "
                "seed and point; {cap} take hours",
            ),
        )
        for name, cap, why in limits:
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check_count(name, value, cap, why.format(cap=cap)))
        for name in ("map_file", "homing_map_file"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check_path(value, "a map file", name))


class Progress(Protocol):
    """Called with a one-line message as long work goes on."""

    def __call__(self, message: str) -> None:
        """Report progress."""


class StderrProgress:
    """Progress printed to standard error with the elapsed time."""

    def __init__(self) -> None:
        self._start = time.perf_counter()

    def __call__(self, message: str) -> None:
        """Print ``[  12.3 s] message``."""
        print(
            f"[{time.perf_counter() - self._start:7.1f} s] {message}", file=sys.stderr, flush=True
        )


def quiet(message: str) -> None:
    """A progress callback that prints nothing."""


def world_seeds(
    seed: int, world_index: int
) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    """The two seed streams of one grid world: goal homing's, and the parent of its runs'.

    ``SeedSequence([seed, world_index]).spawn(2)``: the grid-world experiment and the
    ablations draw from the same streams, so that their runs of a shared condition are the
    same runs. Spawn the second into one stream per run.

    Args:
        seed: The base seed.
        world_index: The world's index (0 for 10x10, 1 for 25x25 in the paper's order).

    Returns:
        ``(goal_homing_seed, runs_seed)``.

    Raises:
        ValueError: If ``seed`` or ``world_index`` is not an integer >= 0 (:func:`check_seed`).
    """
    seed, world_index = check_seed(seed), check_seed(world_index, "world_index")
    gh_seed, runs_seed = np.random.SeedSequence([seed, world_index]).spawn(2)
    return gh_seed, runs_seed
