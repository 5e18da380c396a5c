"""What every experiment of ``priorlab reproduce`` shares: its options and its progress line."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

__all__ = ["ReproduceOptions", "Progress", "spawn_generators"]


@dataclass(frozen=True)
class ReproduceOptions:
    """Options of ``priorlab reproduce``; each experiment uses those that apply to it.

    Attributes:
        seed: Base seed; each run gets its own stream from ``SeedSequence(seed).spawn``.
        runs: Number of independent runs (seeds) per condition; ``None`` means the paper's.
        map_file: A user's grid-world map (``gridworld`` only).
        homing_map_file: The homing world for ``map_file`` (``gridworld`` only).
    """

    seed: int = 0
    runs: int | None = None
    map_file: Path | None = None
    homing_map_file: Path | None = None

    def __post_init__(self) -> None:
        if int(self.seed) < 0:
            raise ValueError(f"seed must be >= 0; got {self.seed}")
        if self.runs is not None and int(self.runs) < 1:
            raise ValueError(f"runs must be >= 1; got {self.runs}")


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


def spawn_generators(seed: int, n: int) -> list[np.random.Generator]:
    """``n`` independent generators from one seed (``SeedSequence(seed).spawn(n)``)."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]
