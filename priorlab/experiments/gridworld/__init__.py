"""Experiment ``gridworld``: skill mixing in the oriented grid world (Sec. 4.2, Figs. 11-14).

Two tabular Q-learners (Eq. (1)) with the paper's experience replay learn to go from S to G:
the tabula rasa agent (TRA) and the skill-based agent (SBA). Both choose their actions through
the mixture ECM of Sec. 4.2.1; the TRA's ECM has one source (its own distribution ``p_0``),
the SBA's three (``p_0``, obstacle avoidance, goal homing). Every other setting is shared.

The protocol (Sec. 4.2.3): learning steps are actions taken; every ``eval_every`` = 250 of
them the current greedy policy runs from S with uniform random tie-breaking and no learning,
and its number of steps to G is recorded (capped at ``eval_cap``). The optimal path length
comes from BFS on the model.

**Converged** (the one definition used everywhere): a run converges at the first evaluation
point from which every later evaluation of that run reaches G in the optimal number of steps;
its convergence step is that point's learning step. :func:`convergence_step` computes it.

Runs stop early only when the greedy policy is *certified*: every greedy path from S (every
way of breaking ties) is a shortest path and its Q-values equal the optimal ``V*``. With
``alpha = 1`` and ``q0 <= 0`` in a deterministic world, Q-values of non-strike actions only
rise toward ``Q*`` and never pass it, so a certified policy stays optimal for every later
evaluation: the rest of the run is known without running it (and the tests check this by
running on). Runs that are not certified run the whole budget.

Two forms compute the same thing: :func:`run_reference` (readable: a Gymnasium env, a
:class:`~priorlab.learners.tabular.QLearner`, a :class:`~priorlab.ecm.Mixture`, the skills) and
:func:`run_fast` (the numba kernel); for the same seed they give exactly the same numbers.

The files of this package:

* ``sweep.py`` -- the settings as data: :class:`GridConfig` (our choices), :data:`AGENTS`,
  :data:`PAPER_WORLDS` and :func:`paper_world`;
* ``loop.py`` -- one run: :class:`Setup`, :func:`run_reference` (the paper's agent through the
  one readable loop, :func:`run_ecm_reference`), :func:`run_fast`, the
  evaluation (:func:`evaluate_greedy`, :func:`greedy_path`, :func:`evaluate_point`) and the
  certificate;
* ``kernel.py`` -- the compiled loop that :func:`run_fast` drives;
* ``experiment.py`` -- world setup (:func:`prepare`, :func:`with_skill`, goal homing learned by
  :func:`learn_goal_homing`) and :func:`run_experiment`, one tidy row per run x evaluation;
* ``variants.py`` -- SBA variants of notebook 04 (:func:`run_variant`, :func:`variants_table`);
* ``analysis.py`` -- results -> convergence, learning curves, :func:`summarise`, the tables,
  :func:`figure_14` and :func:`figure_converged`;
* ``figures.py`` -- the notebook's pictures: skills and paths on a map, every run's
  convergence step, the widget's curves;
* ``reproduce.py`` -- :func:`reproduce` (the files of ``priorlab reproduce gridworld``) and
  :func:`report_section`.

The world's own pictures are in :mod:`priorlab.envs.gridworld_draw`, the widget in
:mod:`priorlab.widgets.gridworld`.
"""

from __future__ import annotations

# the world and its maps, which notebooks and tests reach as gw.GridWorld, gw.map_path
from priorlab.envs.gridworld import GridWorld as GridWorld
from priorlab.envs.gridworld import homing_map_text as homing_map_text
from priorlab.envs.gridworld import map_path as map_path
from priorlab.experiments.gridworld.analysis import (
    AGENT_COLOURS,
    convergence_step,
    convergence_table,
    figure_14,
    figure_converged,
    learning_curves,
    summarise,
    summary_table,
    variant_text,
)
from priorlab.experiments.gridworld.experiment import (
    learn_goal_homing,
    learn_homing_q,
    prepare,
    results_frame,
    run_experiment,
    with_skill,
)
from priorlab.experiments.gridworld.figures import (
    figure_paths,
    figure_run_spread,
    figure_skill,
    figure_skill_likely,
    figure_variant_curves,
)
from priorlab.experiments.gridworld.loop import (
    Setup,
    certified,
    evaluate_greedy,
    evaluate_point,
    greedy_path,
    optimal_values,
    run_ecm_reference,
    run_fast,
    run_reference,
)
from priorlab.experiments.gridworld.reproduce import NAME, report_section, reproduce
from priorlab.experiments.gridworld.sweep import (
    AGENTS,
    P0_KINDS,
    PAPER_WORLDS,
    STOP_RULES,
    AgentSpec,
    GridConfig,
    WorldSpec,
    paper_world,
)
from priorlab.experiments.gridworld.variants import run_variant, variants_table

__all__ = [
    "NAME",
    "P0_KINDS",
    "STOP_RULES",
    "GridConfig",
    "AgentSpec",
    "WorldSpec",
    "AGENTS",
    "PAPER_WORLDS",
    "paper_world",
    "Setup",
    "prepare",
    "with_skill",
    "optimal_values",
    "certified",
    "evaluate_greedy",
    "evaluate_point",
    "greedy_path",
    "run_ecm_reference",
    "run_reference",
    "run_fast",
    "learn_homing_q",
    "learn_goal_homing",
    "run_experiment",
    "results_frame",
    "run_variant",
    "variants_table",
    "convergence_step",
    "convergence_table",
    "learning_curves",
    "summarise",
    "summary_table",
    "variant_text",
    "AGENT_COLOURS",
    "figure_14",
    "figure_converged",
    "figure_skill",
    "figure_skill_likely",
    "figure_paths",
    "figure_run_spread",
    "figure_variant_curves",
    "reproduce",
    "report_section",
]
