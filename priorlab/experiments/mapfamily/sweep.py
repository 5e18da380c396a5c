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
"""

from __future__ import annotations

from dataclasses import dataclass

from priorlab.experiments.common import MAX_MAPS, MAX_MAPS_CLUSTER, check_seed

__all__ = [
    "SIZES",
    "BUDGETS",
    "MAX_MAPS",
    "RELATIVE_TEMPERATURE",
    "TOLERANCE",
    "RATIO_AROUND",
    "FamilyConfig",
]

#: Size key -> ``(width, height, free_cells)``: the paper's counts (Sec. 4.2.2).
SIZES = {"10x10": (10, 10, 51), "25x25": (25, 25, 406)}
#: Learning steps per run, per size: the grid-world experiment's budgets (``PAPER_WORLDS``).
BUDGETS = {"10x10": 1_000_000, "25x25": 3_000_000}
#: Axis 1: GH's temperature as a multiple of its Q values' typical spread within a state.
RELATIVE_TEMPERATURE = 0.5
#: Axis 2: a run converged when every later evaluation is within this fraction of optimal.
TOLERANCE = 0.1
#: "~20x" in the paper (10x10) read as a ratio within a factor of 2 of it: 10 to 40.
RATIO_AROUND = 2.0


@dataclass(frozen=True)
class FamilyConfig:
    """One map-family study.

    Attributes:
        maps: Random maps per size (30 by default; the issue asks for at least 30).
        runs: Runs per agent per map (10).
        sizes: Which of :data:`SIZES` to study.
        block_sides: Obstacle blocks' ``(shortest, longest)`` side, in cells (our choice; the
            paper prints no maps). See :func:`priorlab.envs.gridworld.random_map`.
        placement: Where S and G go: ``"corners"`` (the paper's layout) or ``"random"``.
        n_boot: Bootstrap resamples of the intervals over maps.

    Raises:
        ValueError: If a count is not an integer in range or a size is unknown.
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
        sizes = tuple(self.sizes)
        if not sizes or any(size not in SIZES for size in sizes) or len(set(sizes)) != len(sizes):
            raise ValueError(f"sizes must be distinct keys of {list(SIZES)}; got {self.sizes!r}")
        object.__setattr__(self, "sizes", sizes)
        object.__setattr__(self, "block_sides", tuple(self.block_sides))
