"""Incremental learning with the multiplexor ECM: the robot tag game of Sec. 4.1 (Figs. 9, 10).

The paper's experiment, as data and functions:

* a *curriculum* is a tuple of :class:`Increment` (who plays, how many games). The paper's
  (Sec. 4.1.2, read from ``data/paper.json``): 100 games one Runner alone, 1,900 games one
  Runner vs the Defender, 2,000 games two Runners vs the Defender. Each increment's learned
  greedy controller is the prior knowledge of the next, through a two-source
  :class:`~priorlab.ecm.multiplexor.Multiplexor` (learner, prior);
* the *tabula rasa* baseline is the curriculum of one increment: 4,000 games two Runners vs
  the Defender, no prior (the multiplexor has the learner as its only source);
* both methods use the same learners (:class:`~priorlab.learners.linear_q.LinearQ`, one per
  Runner, own rewards), step sizes, exploration and number of games (:class:`LearningConfig`);
* after learning, 2,500 evaluation games with the greedy learned controllers give P(score), a
  Bernoulli parameter with a 95% Wilson interval (Fig. 9); the simulated time of the learning
  games is Fig. 10's "simulation days";
* the statistics that tell a result from luck are over *seeds* (each seed is a whole learning
  run, and single seeds' P(score) ranges widely): a Student-t interval of the mean over seeds
  per method, the paired difference with its interval, a sign test and a permutation test
  (:mod:`priorlab.stats`). The Wilson interval of the pooled games (our reading of the paper's
  intervals) only says how well the evaluation games pin down the seeds' average.

Seeds: the open parameters were tuned on base seed :data:`TUNING_BASE_SEED`; the reported runs
use base seed :data:`EVALUATION_BASE_SEED`, disjoint from them.

:func:`run_experiment` returns a tidy DataFrame (one row per method x seed);
:func:`summarise`, :func:`figure_9` and :func:`figure_10` read it.

The files of this package:

* ``sweep.py``: the settings as data (:class:`Increment` and the curricula,
  :class:`LearningConfig`, :class:`TagExperimentConfig`, the base seeds, the sensitivity grid);
* ``experiment.py``: the readable loop :func:`play_games_reference`, its fast form
  :func:`play_games`, the curriculum (:func:`run_curriculum`), the evaluation and the runners
  returning DataFrames (:func:`run_experiment`, :func:`run_method`, :func:`record_games`);
* ``kernel.py``: the compiled loop that :func:`play_games` drives;
* ``variants.py``: the experiment with other curricula and settings (:func:`compare_curriculum`,
  :func:`sensitivity`);
* ``scripted.py``: hand-written Runners (:func:`straight_in`, :func:`dodger`,
  :func:`scripted_score_rates`), how the game's open parameters were chosen;
* ``analysis.py``: rows -> :func:`summarise`, :func:`sensitivity_table` and the figures
  (:func:`figure_9`, :func:`figure_10`, :func:`figure_curriculum`, :func:`figure_sensitivity`);
* ``reproduce.py``: ``priorlab reproduce tag`` (:func:`reproduce`), the sensitivity grid's run
  (:func:`reproduce_sensitivity`) and the section of ``report.md`` (:func:`report_section`).

The game's drawing (Figs. 7, 8, animations) is the environment's, :mod:`priorlab.envs.tag_draw`;
notebook 03's widgets are in :mod:`priorlab.widgets.tag`.
"""

from __future__ import annotations

from priorlab.experiments.tag.analysis import (
    figure_9,
    figure_10,
    figure_curriculum,
    figure_sensitivity,
    sensitivity_table,
    summarise,
)
from priorlab.experiments.tag.experiment import (
    N_FEATURES,
    evaluate,
    play_games,
    play_games_reference,
    record_games,
    run_curriculum,
    run_experiment,
    run_method,
)
from priorlab.experiments.tag.reproduce import report_section, reproduce, reproduce_sensitivity
from priorlab.experiments.tag.scripted import dodger, scripted_score_rates, straight_in
from priorlab.experiments.tag.sweep import (
    EVALUATION_BASE_SEED,
    EXPLORATION_BASE_SEED,
    METHOD_LABELS,
    METHODS,
    SENSITIVITY_BASE_SEED,
    SENSITIVITY_POINTS,
    SENSITIVITY_SEEDS,
    TUNING_BASE_SEED,
    Increment,
    LearningConfig,
    TagExperimentConfig,
    custom_curriculum,
    paper_curriculum,
    tabula_rasa_curriculum,
)
from priorlab.experiments.tag.variants import compare_curriculum, sensitivity

__all__ = [
    "Increment",
    "LearningConfig",
    "TagExperimentConfig",
    "paper_curriculum",
    "tabula_rasa_curriculum",
    "custom_curriculum",
    "N_FEATURES",
    "play_games",
    "play_games_reference",
    "record_games",
    "run_curriculum",
    "evaluate",
    "run_experiment",
    "run_method",
    "compare_curriculum",
    "summarise",
    "figure_9",
    "figure_10",
    "figure_curriculum",
    "reproduce",
    "reproduce_sensitivity",
    "report_section",
    "straight_in",
    "dodger",
    "scripted_score_rates",
    "SENSITIVITY_POINTS",
    "SENSITIVITY_BASE_SEED",
    "SENSITIVITY_SEEDS",
    "sensitivity",
    "sensitivity_table",
    "figure_sensitivity",
    "METHODS",
    "METHOD_LABELS",
    "TUNING_BASE_SEED",
    "EVALUATION_BASE_SEED",
    "EXPLORATION_BASE_SEED",
]
