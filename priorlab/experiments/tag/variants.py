"""The tag experiment with other curricula and settings: notebook 03's runs, the sensitivity grid.

* :func:`compare_curriculum` sets a curriculum against tabula rasa with as many games, on the
  reported seeds, each method's rows cached (notebook 03 and its curriculum widget);
* :func:`sensitivity` runs both methods at other Defender speeds and step sizes.

All return the rows of :func:`~priorlab.experiments.tag.run_experiment`; they run agents and
draw nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from functools import lru_cache

import pandas as pd

from priorlab.checks import MAX_RUNS, check_count, check_integer, check_seed
from priorlab.envs.tag import TagConfig
from priorlab.experiments.common import Progress, quiet
from priorlab.experiments.tag.experiment import run_experiment, run_method
from priorlab.experiments.tag.sweep import (
    EVALUATION_BASE_SEED,
    SENSITIVITY_BASE_SEED,
    SENSITIVITY_POINTS,
    SENSITIVITY_SEEDS,
    Increment,
    LearningConfig,
    TagExperimentConfig,
    check_seeds,
)
from priorlab.paper import paper_facts

__all__ = ["compare_curriculum", "sensitivity"]


@lru_cache(maxsize=128)
def _cached_method(
    increments: tuple[Increment, ...],
    method: str,
    game: TagConfig,
    learning: LearningConfig,
    seeds: int,
    eval_games: int,
    seed: int,
) -> pd.DataFrame:
    """:func:`run_method` on ``game``, cached (callers must not modify the rows)."""
    config = TagExperimentConfig(game=game, learning=learning, eval_games=eval_games, seeds=seeds)
    return run_method(increments, method, config, seed)


def compare_curriculum(
    curriculum: Sequence[Increment],
    period: int | None = None,
    seeds: int = 10,
    eval_games: int | None = None,
    seed: int = EVALUATION_BASE_SEED,
    game: TagConfig | None = None,
    learning: LearningConfig | None = None,
) -> pd.DataFrame:
    """``curriculum`` against tabula rasa with as many games: the notebook's experiment, rows.

    :func:`run_experiment` with :class:`TagExperimentConfig`'s defaults (our game and learners,
    2,500 evaluation games, 10 seeds of :data:`EVALUATION_BASE_SEED`) or the ``game`` and
    ``learning`` given, except that ``curriculum`` is the incremental method and
    ``Increment(2, True, games)`` is tabula rasa, ``games`` being the curriculum's total. Each
    method's rows are cached (in this process, per curriculum, game, learners, period, seeds,
    evaluation games and base seed): asking again costs nothing, and tabula rasa runs once for
    every curriculum of the same total (the period does not change it: with no prior the
    multiplexor has the learner alone).

    Args:
        curriculum: The incremental method's increments (the last one two Runners).
        period: Multiplexor period (default: ``learning``'s).
        seeds: The first ``seeds`` of the reported seeds, 1 to
            :data:`~priorlab.checks.MAX_RUNS`.
        eval_games: Evaluation games per method and seed (default: the paper's 2,500).
        seed: Base seed.
        game: The game both methods learn and are evaluated in (default ``TagConfig()``).
        learning: Both methods' learners (default ``LearningConfig()``; ``period``, if given,
            replaces its period).

    Returns:
        The rows of :func:`run_experiment` (read them with :func:`summarise`,
        :func:`figure_curriculum`).

    Raises:
        ValueError: If the curriculum, period or counts are not valid.
    """
    curriculum = tuple(curriculum)
    if not curriculum or not all(isinstance(i, Increment) for i in curriculum):
        raise ValueError("a curriculum is a non-empty sequence of Increment")
    game = TagConfig() if game is None else game
    learning = LearningConfig() if learning is None else learning
    if not isinstance(game, TagConfig) or not isinstance(learning, LearningConfig):
        raise ValueError("game must be a TagConfig and learning a LearningConfig")
    # tabula rasa has no prior, so the period does not change it: one cached run for all periods
    baseline_learning = replace(learning, period=LearningConfig().period)
    if period is not None:
        learning = replace(learning, period=period)
    if eval_games is None:
        eval_games = paper_facts("tag")["evaluation_games"]
    key = (
        check_seeds(seeds),
        check_integer("eval_games", eval_games, 1),
        check_seed(seed),
    )
    total = sum(i.games for i in curriculum)
    tabula_rasa = (Increment(2, True, total),)
    baseline = _cached_method(tabula_rasa, "tabula_rasa", game, baseline_learning, *key)
    mine = _cached_method(curriculum, "incremental", game, learning, *key)
    return pd.concat([baseline, mine], ignore_index=True)


def sensitivity(
    points: Sequence[tuple[float, float]] = SENSITIVITY_POINTS,
    seeds: int = SENSITIVITY_SEEDS,
    eval_games: int = 500,
    seed: int = SENSITIVITY_BASE_SEED,
    progress: Progress = quiet,
) -> pd.DataFrame:
    """Both methods at other Defender speeds and step sizes: how much hangs on our choices?

    Each point changes the game's ``defender_speed`` and both methods' ``alpha`` alike; the rest
    is the default experiment, with fewer seeds and evaluation games.

    Args:
        points: ``(defender_speed, alpha)`` pairs.
        seeds: Seeds per point, 1 to :data:`~priorlab.checks.MAX_RUNS` (default
            :data:`SENSITIVITY_SEEDS`).
        eval_games: Evaluation games per method and seed (>= 1).
        seed: Base seed (default :data:`SENSITIVITY_BASE_SEED`: not the main run's seeds).
        progress: Called once per point.

    Returns:
        The rows of :func:`run_experiment` with ``defender_speed`` and ``alpha`` columns added.

    Raises:
        ValueError: If ``seeds`` or ``eval_games`` is not an integer in range, or ``seed`` is
            not a seed, before any game is played.
    """
    why = "each seed learns both curricula at every point of the grid"
    seeds = check_count("seeds", seeds, MAX_RUNS, why)
    eval_games = check_integer("eval_games", eval_games, 1)
    seed = check_seed(seed)
    frames = []
    for speed, alpha in points:
        config = TagExperimentConfig(
            game=TagConfig(defender_speed=float(speed)),
            learning=LearningConfig(alpha=float(alpha)),
            eval_games=eval_games,
            seeds=seeds,
        )
        rows = run_experiment(config, seed=seed)
        rows.insert(0, "alpha", float(alpha))
        rows.insert(0, "defender_speed", float(speed))
        frames.append(rows)
        progress(f"tag: sensitivity, Defender {speed} m/s, alpha {alpha} done")
    return pd.concat(frames, ignore_index=True)
