"""Benchmark what one slider move costs in each notebook's widget experiment.

Run ``python benchmarks/widgets.py``. For each widget it runs the library function the widget
calls on a move (the same arguments the notebook passes, with the slider moved to a few other
values), after one warm-up move (numba compiles, caches fill: notebook 03's tabula rasa baseline
is learned there, once, as in the notebook), and prints the median and the
largest time per move, in seconds, with the figure drawn (matplotlib's Agg backend) but not
shown. The course promises under a second per move on a 2-core laptop; the numbers of one run
are comparable with each other, not across machines.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from IPython.utils.capture import capture_output  # noqa: E402


def _moves_01() -> tuple[str, list[Callable[[], object]]]:
    from priorlab.widgets.mdp import show_q_learning

    return "01 Q-learning (gamma, alpha, decay)", [
        lambda g=g: show_q_learning(gamma=g, alpha=1.0, alpha_decay=0.6)
        for g in (0.9, 0.91, 0.92, 0.93, 0.94, 0.95)
    ]


def _moves_02() -> tuple[str, list[Callable[[], object]]]:
    from priorlab.widgets.divergence import show_weight_trajectories

    return "02 Baird (beta, alpha, gamma, steps)", [
        lambda b=b: show_weight_trajectories(beta=b, alpha=0.01, gamma=0.99, steps=1000)
        for b in (0.0, 0.01, 0.02, 0.5, 0.85, 0.9)
    ]


def _moves_03() -> tuple[str, list[Callable[[], object]]]:
    from priorlab.experiments import tag

    total = 4000

    def move(solo: int) -> None:
        # What "Run curriculum" does: learn and evaluate on 4 seeds of base 200, then gw.
        curriculum = tag.custom_curriculum(solo, 1900, total - solo - 1900)
        rows = tag.compare_curriculum(curriculum, 25, 4, 300, tag.EXPLORATION_BASE_SEED)
        plt.close(tag.figure_curriculum(rows, "variant"))

    return "03 curriculum (games, period; Run button)", [
        lambda n=n: move(n) for n in (100, 150, 200, 250, 300, 50)
    ]


def _moves_04() -> tuple[str, list[Callable[[], object]]]:
    import numpy as np

    from priorlab.experiments import gridworld as gw

    spec = gw.paper_world("10x10", 10, 100_000)
    setup = gw.prepare(spec.map_text, spec.homing_text, gw.GridConfig(), np.random.default_rng(0))
    base = gw.run_variant(setup, (1.0, 1.0, 1.0), 1.0, True, True, 10, 100_000, 0)

    def move(w0: float) -> None:
        variant = gw.run_variant(setup, (w0, 1.0, 1.0), 1.0, True, True, 10, 100_000, 0)
        plt.close(gw.figure_variant_curves(variant, base, "variant"))
        gw.variant_text(variant, base)

    return "04 skill mixing (weights, temperature)", [
        lambda w=w: move(w) for w in (1.0, 1.25, 1.5, 0.75, 0.5, 2.0)
    ]


def time_moves(moves: list[Callable[[], object]]) -> list[float]:
    """Seconds per move, the first (warm-up) move left out."""
    times = []
    for k, move in enumerate(moves):
        start = time.perf_counter()
        with capture_output():
            move()
        plt.close("all")
        if k > 0:
            times.append(time.perf_counter() - start)
    return times


def main() -> None:
    """Time every widget and print one line each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args()
    for make in (_moves_01, _moves_02, _moves_03, _moves_04):
        name, moves = make()
        times = time_moves(moves)
        print(
            f"{name:<42} median {statistics.median(times):6.3f} s, "
            f"max {max(times):6.3f} s per move ({len(times)} moves)"
        )


if __name__ == "__main__":
    main()
