"""Experiment ``mapfamily``: does the paper's grid-world claim hold beyond one map?

The paper's headline for skill mixing is that the skill-based agent (SBA) converges ~20x faster
than tabula rasa (TRA) at 10x10 and more than 75x at 25x25, "greater as the state space size was
increased", on one map per size that it does not print. This study draws a family of random maps
with the paper's counts (:func:`priorlab.envs.gridworld.random_map`), runs both agents on each
with the grid-world experiment's protocol, settings and budgets, and asks whether the ratio, and
its growth with size, are a property of the method or of a map.

The files of this package:

* ``sweep.py`` -- the study as data: :data:`SIZES` (the paper's counts), :data:`BUDGETS`,
  other sizes' counts and budgets (:func:`size_counts`, :func:`size_budget`),
  :class:`FamilyConfig` (maps, runs, sizes, obstacle blocks, S/G placement) and the two
  sensitivity axes declared in advance (:data:`RELATIVE_TEMPERATURE`, :data:`TOLERANCE`);
* ``experiment.py`` -- :func:`run_family`: each map drawn, set up (goal homing learned on its
  homing world) and run by TRA, SBA and SBA-T (GH at the relative temperature); one row per run
  with its convergence under both criteria, one row per map with its features
  (:func:`run_family_cached`: the same, once per session);
* ``analysis.py`` -- :func:`per_map` ratios of censored means, :func:`summarise` (medians over
  maps with bootstrap intervals, the size effect, both axes, the features' correlations),
  :func:`figure_ratios` and :func:`figure_features`;
* ``reproduce.py`` -- ``priorlab reproduce mapfamily`` (:func:`reproduce`) and
  :func:`report_section`.

There is no kernel of its own: every run is the grid-world experiment's compiled loop
(:func:`priorlab.experiments.gridworld.run_fast`).
"""

from __future__ import annotations

from priorlab.experiments.mapfamily.analysis import (
    FEATURES,
    figure_features,
    figure_ratios,
    map_tails,
    meets_paper,
    per_map,
    size_effect,
    size_trend,
    summarise,
)
from priorlab.experiments.mapfamily.experiment import (
    AGENT_NAMES,
    family_map,
    map_features,
    map_seed,
    prepare_map,
    relative_temperature,
    run_family,
    run_family_cached,
    run_rows,
)
from priorlab.experiments.mapfamily.reproduce import (
    NAME,
    report_section,
    reproduce,
    single_map_ratios,
)
from priorlab.experiments.mapfamily.sweep import (
    BUDGETS,
    MAX_MAPS,
    MAX_SIDE,
    MAX_SIZES,
    MIN_SIDE,
    RATIO_AROUND,
    RELATIVE_TEMPERATURE,
    SIZES,
    TOLERANCE,
    FamilyConfig,
    size_budget,
    size_counts,
    size_key,
)

__all__ = [
    "AGENT_NAMES",
    "BUDGETS",
    "FEATURES",
    "MAX_MAPS",
    "MAX_SIDE",
    "MAX_SIZES",
    "MIN_SIDE",
    "NAME",
    "RATIO_AROUND",
    "RELATIVE_TEMPERATURE",
    "SIZES",
    "TOLERANCE",
    "FamilyConfig",
    "family_map",
    "figure_features",
    "figure_ratios",
    "map_features",
    "map_seed",
    "map_tails",
    "meets_paper",
    "per_map",
    "prepare_map",
    "relative_temperature",
    "report_section",
    "reproduce",
    "run_family",
    "run_family_cached",
    "run_rows",
    "single_map_ratios",
    "size_budget",
    "size_counts",
    "size_effect",
    "size_key",
    "size_trend",
    "summarise",
]
