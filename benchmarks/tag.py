"""Benchmark: game steps per second of the tag-game learning loop, fast kernel vs reference.

Run ``python benchmarks/tag.py``. Both forms play the same learning games (two Runners vs the
Defender through the multiplexor, the hardest setup) from the same seed; the script checks that
they agree, then reports steps/s of each and the speed-up. It also times one whole
``priorlab reproduce tag`` run (both methods, 10 seeds, learning and evaluation).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from priorlab.envs.tag import TagConfig
from priorlab.experiments.tag import (
    N_FEATURES,
    LearningConfig,
    TagExperimentConfig,
    play_games,
    play_games_reference,
    run_experiment,
)
from priorlab.learners.linear_q import LinearQ


def _setup(seed: int) -> tuple[np.ndarray, np.ndarray]:
    prior = np.random.default_rng(seed).normal(scale=0.1, size=(1, 2, 8, N_FEATURES))
    return np.zeros((2, 8, N_FEATURES)), prior


def bench(games: int, seed: int = 0) -> dict[str, float]:
    """Time both forms on ``games`` learning games; return steps/s and wall times."""
    game, learning = TagConfig(), LearningConfig()
    w, prior = _setup(seed)
    play_games(np.random.default_rng(seed), game, w.copy(), prior, 2, learning, True)  # compile
    start = time.perf_counter()
    fast = play_games(np.random.default_rng(seed), game, w, prior, games, learning, True)
    t_fast = time.perf_counter() - start
    learners = [LinearQ(N_FEATURES, 8, learning.alpha, learning.gamma) for _ in range(2)]
    priors = [LinearQ(N_FEATURES, 8) for _ in range(2)]
    for i in range(2):
        priors[i].w = prior[0, i].copy()
    start = time.perf_counter()
    ref = play_games_reference(
        np.random.default_rng(seed), game, learners, [priors], games, learning, True
    )
    t_ref = time.perf_counter() - start
    same = np.array_equal(fast[1], ref[1]) and all(
        np.array_equal(w[i], learners[i].w) for i in range(2)
    )
    steps = int(fast[1].sum())
    return {
        "games": games,
        "steps": steps,
        "fast_steps_per_s": steps / t_fast,
        "reference_steps_per_s": steps / t_ref,
        "speedup": t_ref / t_fast,
        "same_results": same,
    }


def main() -> None:
    """Print the benchmark."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--games", type=int, default=300, help="learning games per form")
    args = parser.parse_args()
    r = bench(args.games)
    print(
        f"{r['games']} learning games, {r['steps']} game steps, same results: {r['same_results']}"
    )
    print(f"fast (numba) kernel : {r['fast_steps_per_s']:12,.0f} game steps/s")
    print(f"reference loop      : {r['reference_steps_per_s']:12,.0f} game steps/s")
    print(f"speed-up            : {r['speedup']:12,.0f}x")
    start = time.perf_counter()
    run_experiment(TagExperimentConfig())
    print(
        f"whole reproduction (2 methods x 10 seeds, 2 threads): {time.perf_counter() - start:.1f} s"
    )


if __name__ == "__main__":
    main()
