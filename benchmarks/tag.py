"""Benchmark: game steps per second of the tag-game learning loop, fast kernel vs reference.

Run ``python benchmarks/tag.py``. Both forms play the same learning games of the paper's third
increment (two fresh learners vs the Defender, the multiplexor alternating them with the
controller learned in the first two increments) from the same seed; the script checks that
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
    paper_curriculum,
    play_games,
    play_games_reference,
    run_curriculum,
    run_experiment,
)
from priorlab.learners.linear_q import LinearQ


def _setup(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A fresh learner pair and, as prior, the controller of the paper's first two increments."""
    w, _ = run_curriculum(
        np.random.default_rng(seed), paper_curriculum()[:2], TagConfig(), LearningConfig()
    )
    return np.zeros((2, 8, N_FEATURES)), np.stack([w[0], w[0]])[None]


def bench(games: int, seed: int = 0, fast_factor: int = 20) -> dict[str, float]:
    """Time both forms; check they agree on ``games`` games; time the fast form on more games.

    Args:
        games: Learning games played by both forms (compared bit for bit).
        seed: Seed.
        fast_factor: The fast form is also timed on ``fast_factor * games`` games, since on a
            few games it takes too little time to measure.

    Returns:
        Steps/s of each form, the speed-up and whether the results agree.
    """
    game, learning = TagConfig(), LearningConfig()
    w, prior = _setup(seed)
    learners = [LinearQ(N_FEATURES, 8, learning.alpha, learning.gamma) for _ in range(2)]
    priors = [LinearQ(N_FEATURES, 8) for _ in range(2)]
    for i in range(2):
        priors[i].w = prior[0, i].copy()
    start = time.perf_counter()
    ref = play_games_reference(
        np.random.default_rng(seed), game, learners, [priors], games, learning, True
    )
    t_ref = time.perf_counter() - start
    w_check = w.copy()
    fast = play_games(np.random.default_rng(seed), game, w_check, prior, games, learning, True)
    same = np.array_equal(fast[0], ref[0]) and np.array_equal(fast[1], ref[1])
    same = same and all(np.array_equal(w_check[i], learners[i].w) for i in range(2))
    start = time.perf_counter()
    many = play_games(
        np.random.default_rng(seed), game, w.copy(), prior, games * fast_factor, learning, True
    )
    t_fast = time.perf_counter() - start
    fast_steps_per_s = many[1].sum() / t_fast
    ref_steps_per_s = ref[1].sum() / t_ref
    return {
        "games": games,
        "steps": int(ref[1].sum()),
        "fast_games": games * fast_factor,
        "fast_steps": int(many[1].sum()),
        "fast_steps_per_s": fast_steps_per_s,
        "reference_steps_per_s": ref_steps_per_s,
        "speedup": fast_steps_per_s / ref_steps_per_s,
        "same_results": same,
    }


def main() -> None:
    """Print the benchmark."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--games", type=int, default=100, help="learning games per form")
    args = parser.parse_args()
    r = bench(args.games)
    print(
        f"both forms: {r['games']} learning games, {r['steps']} game steps, "
        f"same results: {r['same_results']}"
    )
    print(
        f"fast (numba) kernel : {r['fast_steps_per_s']:12,.0f} game steps/s "
        f"(timed on {r['fast_games']} games, {r['fast_steps']} steps)"
    )
    print(f"reference loop      : {r['reference_steps_per_s']:12,.0f} game steps/s")
    print(f"speed-up            : {r['speedup']:12,.0f}x")
    start = time.perf_counter()
    run_experiment(TagExperimentConfig())
    wall = time.perf_counter() - start
    print(f"main experiment (2 methods x 10 seeds, learning + evaluation, 2 threads): {wall:.1f} s")


if __name__ == "__main__":
    main()
