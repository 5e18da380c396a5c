"""Settings of the map-family study, as data: the sizes, the counts, the runs, the two axes.

The paper reports its grid-world result on one map per size and does not print the maps. The
study draws a family of random maps per size with the paper's counts
(:func:`priorlab.envs.gridworld.random_map`) and runs the grid-world protocol on each, with the
grid-world experiment's :class:`~priorlab.experiments.gridworld.GridConfig` and budgets, for
both agents alike.

**The two sensitivity axes, declared before the family's results were looked at** (issue 14),
each applied to both agents in the same way:

1. *Goal homing's temperature relative to the scale of its Q values.* At the default
   temperature 1 and gamma 0.9, GH's Q values far from G are about ``0.9 ** 30 = 0.04`` and
   differ between actions by less than that, so its Boltzmann row is nearly flat there: GH
   hardly homes. The axis sets GH's temperature per map to :data:`RELATIVE_TEMPERATURE` times
   the median over free states of ``max_a Q(s, a) - min_a Q(s, a)`` of the learned GH table,
   so that in a typical state the best action is ``e ** (1 / 0.5) = 7.4`` times as likely as
   the worst. The TRA has no skill, so its runs are the same on this axis; the SBA runs again.
2. *The convergence criterion.* Ours (the default) is exact: every later evaluation takes the
   optimal number of steps. The paper's "converges" was read off an averaged curve, so the axis
   also counts a run as converged from the first evaluation after which every evaluation takes
   at most ``(1 + TOLERANCE)`` times the optimal steps. The runs are the same; only the
   analysis differs.

**Other sizes** (``--sizes 10,25,50``; the paper asks how the advantage grows with the state
space and measures two sizes). A size ``W x H`` other than the paper's two gets a free-cell
fraction of its interior interpolated linearly in interior cells between the paper's worlds'
(10x10: 51 of 64 interior cells free, 0.80; 25x25: 406 of 529, 0.77), held at the nearer one
outside them, and a budget on the straight line through the paper's two budgets against free
cells (1,000,000 steps at 51, 3,000,000 at 406), rounded up to 100,000 steps:
:func:`size_counts`, :func:`size_budget`. Both are our choices (the paper has two sizes); the
paper's sizes keep the paper's counts; 50x50 gets 1,768 free cells and 10,700,000 steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from priorlab.checks import check_seed
from priorlab.experiments.common import MAX_MAPS, MAX_MAPS_CLUSTER

__all__ = [
    "SIZES",
    "BUDGETS",
    "MAX_MAPS",
    "RELATIVE_TEMPERATURE",
    "TOLERANCE",
    "RATIO_AROUND",
    "MIN_SIDE",
    "MAX_SIDE",
    "MAX_SIZES",
    "size_key",
    "size_counts",
    "size_budget",
    "FamilyConfig",
]

#: Size key -> ``(width, height, free_cells)``: the paper's counts (Sec. 4.2.2).
SIZES = {"10x10": (10, 10, 51), "25x25": (25, 25, 406)}
#: Learning steps per run, per size: the grid-world experiment's budgets (``PAPER_WORLDS``).
BUDGETS = {"10x10": 1_000_000, "25x25": 3_000_000}
#: The shortest and longest side of a size the study accepts (``--sizes``): 5 leaves a 3 x 3
#: interior; at 100 x 100 (7,371 free cells, a budget of 42,300,000 steps) one run takes tens of
#: seconds.
MIN_SIDE, MAX_SIDE = 5, 100
#: The most sizes one study runs.
MAX_SIZES = 8
#: Axis 1: GH's temperature as a multiple of its Q values' typical spread within a state.
RELATIVE_TEMPERATURE = 0.5
#: Axis 2: a run converged when every later evaluation is within this fraction of optimal.
TOLERANCE = 0.1
#: "~20x" in the paper (10x10) read as a ratio within a factor of 2 of it: 10 to 40.
RATIO_AROUND = 2.0


def size_key(size: object) -> str:
    """The canonical key ``"WxH"`` of a size given as ``"WxH"``, ``"N"`` or ``N`` (``N x N``).

    Raises:
        ValueError: If ``size`` is not of that form or a side is outside
            ``MIN_SIDE..MAX_SIDE``.
    """
    text = str(size).strip().lower() if isinstance(size, str | int) else ""
    if isinstance(size, bool):
        text = ""
    parts = text.split("x") if "x" in text else [text, text]
    if len(parts) != 2 or not all(p.isdigit() and p.isascii() for p in parts):
        raise ValueError(f"a size is N (for N x N) or WxH, e.g. 25 or 30x20; got {size!r}")
    width, height = (int(p) for p in parts)
    if not (MIN_SIDE <= width <= MAX_SIDE and MIN_SIDE <= height <= MAX_SIDE):
        raise ValueError(
            f"a size's sides must lie in {MIN_SIDE}..{MAX_SIDE}; got {width} x {height}"
        )
    return f"{width}x{height}"


def _paper_points() -> tuple[tuple[int, float, int, int], ...]:
    """Per paper size, in order of size: ``(interior cells, free fraction, free cells, budget)``."""
    points = [
        ((w - 2) * (h - 2), free / ((w - 2) * (h - 2)), free, BUDGETS[k])
        for k, (w, h, free) in SIZES.items()
    ]
    return tuple(sorted(points))


def size_counts(key: str) -> tuple[int, int, int]:
    """``(width, height, free_cells)`` of a size (see the module docstring).

    Args:
        key: A size (:func:`size_key`'s forms).

    Raises:
        ValueError: If ``key`` is not a size.
    """
    key = size_key(key)
    if key in SIZES:
        return SIZES[key]
    width, height = (int(p) for p in key.split("x"))
    interior = (width - 2) * (height - 2)
    (small, f_small, _, _), (large, f_large, _, _) = _paper_points()
    share = min(max((interior - small) / (large - small), 0.0), 1.0)
    fraction = f_small + share * (f_large - f_small)
    return width, height, max(2, round(fraction * interior))


def size_budget(key: str) -> int:
    """The learning steps per run of a size: the paper's, or on the line through the paper's.

    Raises:
        ValueError: If ``key`` is not a size.
    """
    key = size_key(key)
    if key in BUDGETS:
        return BUDGETS[key]
    free = size_counts(key)[2]
    (_, _, free_small, b_small), (_, _, free_large, b_large) = _paper_points()
    steps = b_small + (free - free_small) * (b_large - b_small) / (free_large - free_small)
    return max(100_000, math.ceil(steps / 100_000) * 100_000)


@dataclass(frozen=True)
class FamilyConfig:
    """One map-family study.

    Attributes:
        maps: Random maps per size (30 by default; the issue asks for at least 30).
        runs: Runs per agent per map (10).
        sizes: The sizes to study, in order: the paper's (:data:`SIZES`) or others
            (:func:`size_key`'s forms; :func:`size_counts`, :func:`size_budget`).
        block_sides: Obstacle blocks' ``(shortest, longest)`` side, in cells (our choice; the
            paper prints no maps). See :func:`priorlab.envs.gridworld.random_map`.
        placement: Where S and G go: ``"corners"`` (the paper's layout) or ``"random"``.
        n_boot: Bootstrap resamples of the intervals over maps.

    Raises:
        ValueError: If a count is not an integer in range, a size is not a size, or a size
            is given twice.
    """

    maps: int = 30
    runs: int = 10
    sizes: tuple[str, ...] = ("10x10", "25x25")
    block_sides: tuple[int, int] = (1, 5)
    placement: str = "corners"
    n_boot: int = 2000

    def __post_init__(self) -> None:
        for name, high in (("maps", MAX_MAPS_CLUSTER), ("runs", 1000), ("n_boot", 100_000)):
            value = check_seed(getattr(self, name), name)
            if not 1 <= value <= high:
                raise ValueError(f"{name} must lie in 1..{high}; got {value}")
            object.__setattr__(self, name, value)
        if not isinstance(self.sizes, tuple | list):
            raise ValueError(f"sizes must be a tuple of sizes; got {self.sizes!r}")
        sizes = tuple(size_key(size) for size in self.sizes[: MAX_SIZES + 1])
        if not sizes or len(set(sizes)) != len(sizes) or len(sizes) > MAX_SIZES:
            raise ValueError(
                f"sizes must be 1 to {MAX_SIZES} distinct sizes; got {list(self.sizes)!r}"
            )
        object.__setattr__(self, "sizes", sizes)
        object.__setattr__(self, "block_sides", tuple(self.block_sides))
