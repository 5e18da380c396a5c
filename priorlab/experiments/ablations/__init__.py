"""Experiment ``ablations``: single skills, bad advice, adaptive weights and rival methods (Sec. 6).

The paper leaves three questions open (Sec. 6): would either skill alone have given most of the
speed-up? How should the weights vary over the state space and adapt as the agent learns? Can
the agent learn to ignore bad advice? This experiment answers them on the paper's two grid
worlds with **the grid-world experiment's protocol, settings and seeds**
(:mod:`priorlab.experiments.gridworld`: its :class:`~priorlab.experiments.gridworld.GridConfig`,
budgets, evaluation every 250 steps, its definition of convergence
(:func:`~priorlab.experiments.gridworld.convergence_step`) and its seed streams, run ``r`` of
every condition starting from the same stream).

Conditions (:data:`CONDITIONS`; a condition's name is its key in ``summary.json``):

* the paper's mixture with fixed weights: ``TRA`` (no skill), ``OA``, ``GH``, ``OA+GH``;
* bad advice, mixed 1:1 with the learner: ``WALL`` (:class:`~priorlab.skills.bad.WallSeeking`),
  ``AVOID`` (:func:`~priorlab.skills.bad.goal_avoiding`), ``GH-WRONG``
  (:func:`misplaced_goal_homing`, G reflected left-right);
* adaptive weights (:class:`~priorlab.ecm.adaptive.AdaptiveMixture`): ``ADAPT:OA+GH``,
  ``ADAPT:WALL``, ``ADAPT:AVOID``, ``ADAPT:GH-WRONG``;
* rivals, all on OA+GH: ``REUSE`` (pi-reuse), ``ROLLIN`` (JumpStart-style roll-in), ``PRODUCT``
  (policy shaping by product), ``QINIT`` (Q-table initialised from the skills),
  ``SHAPE-POT`` (potential-based reward shaping from GH's values) and ``SHAPE-NAIVE`` (a reward
  bonus for following the skills: the kind Sec. 2.5 criticises); and ``REUSE:WALL``,
  ``ROLLIN:WALL``, ``PRODUCT:WALL`` (the rivals given bad advice).

The paper's fixed-weight conditions run on the grid-world experiment's own fast form
(:func:`~priorlab.experiments.gridworld.run_fast`); the others on
the same compiled loop with each condition's ECM class
(:func:`priorlab.experiments.gridworld.kernel.kernel_for`), whose readable reference form is
:func:`run_reference` (tested equal for the same seed).

The files of this package:

* ``sweep.py``: the settings as data: :class:`Condition`, :data:`CONDITIONS`,
  :data:`PAPER_CONDITIONS`, the worlds' runs and budgets (:data:`ABLATION_WORLDS`,
  :func:`paper_worlds`) and the sweep grids;
* ``experiment.py``: world setup (:func:`prepare_world`, the bad skills,
  :func:`with_gh_temperature`), the readable loop
  :func:`run_reference`, its compiled form :func:`run_fast`, and :func:`run_conditions`, which
  returns one tidy row per run x evaluation (``*_cached``: shared within a session);
* ``learner_options.py``: what the rivals change in the learner: its initial Q-table
  (:func:`q_init_from_skill`) and its reward (:func:`shaping_reward`, :func:`shaped_optimal_q`);
* ``sweeps.py``: one setting at a time: :func:`weight_sweep`, :func:`temperature_sweep`,
  :func:`rule_comparison`;
* ``cliff.py``: the ECM on Gymnasium's CliffWalking-v1 (:func:`cliff_walking_comparison`);
* ``analysis.py``: runs -> convergence, statistics, speed-ups and the summary (nothing runs
  there; intervals by :func:`priorlab.stats.bootstrap_ci`, re-exported here);
* ``figures.py``: one function per figure, each returning a matplotlib Figure;
* ``reproduce.py``: :func:`reproduce` (the files of ``priorlab reproduce ablations``) and
  :func:`report_section`.
"""

from priorlab.stats import bootstrap_ci

from .analysis import (
    convergence,
    convergence_stats,
    convergence_stats_seeded,
    intervals_overlap,
    saving_shares,
    speedup_table,
    summarise,
    sweep_stats,
    sweep_stats_seeded,
    weight_sweep_facts,
    with_censored_medians,
)
from .cliff import cliff_walking_comparison
from .experiment import (
    final_weights,
    misplaced_goal_homing,
    prepare_world,
    prepare_world_cached,
    run_conditions,
    run_conditions_cached,
    run_fast,
    run_reference,
    with_gh_temperature,
    wrong_goal_cell,
)
from .figures import (
    figure_cliff,
    figure_convergence,
    figure_convergence_censored,
    figure_stats_ci,
    figure_sweep_ci,
    figure_weight_heatmap,
    figure_weight_heatmap_censored,
)
from .learner_options import q_init_from_skill, shaped_optimal_q, shaping_reward
from .reproduce import NAME, report_section, reproduce
from .sweep import (
    ABLATION_WORLDS,
    CLIFF_AGENTS,
    CONDITIONS,
    METHODS,
    PAPER_CONDITIONS,
    RULES,
    SHAPINGS,
    TEMPERATURES,
    WEIGHT_GRID,
    Condition,
    paper_worlds,
)
from .sweeps import rule_comparison, rule_comparison_cached, temperature_sweep, weight_sweep

__all__ = [
    "NAME",
    "Condition",
    "CONDITIONS",
    "PAPER_CONDITIONS",
    "METHODS",
    "SHAPINGS",
    "wrong_goal_cell",
    "misplaced_goal_homing",
    "prepare_world",
    "q_init_from_skill",
    "shaping_reward",
    "run_reference",
    "run_fast",
    "final_weights",
    "run_conditions",
    "prepare_world_cached",
    "with_gh_temperature",
    "run_conditions_cached",
    "shaped_optimal_q",
    "speedup_table",
    "with_censored_medians",
    "paper_worlds",
    "ABLATION_WORLDS",
    "convergence",
    "bootstrap_ci",
    "convergence_stats",
    "convergence_stats_seeded",
    "weight_sweep",
    "temperature_sweep",
    "rule_comparison",
    "rule_comparison_cached",
    "figure_convergence",
    "figure_convergence_censored",
    "sweep_stats",
    "sweep_stats_seeded",
    "figure_sweep_ci",
    "figure_stats_ci",
    "figure_weight_heatmap",
    "figure_weight_heatmap_censored",
    "cliff_walking_comparison",
    "figure_cliff",
    "CLIFF_AGENTS",
    "WEIGHT_GRID",
    "TEMPERATURES",
    "RULES",
    "summarise",
    "intervals_overlap",
    "saving_shares",
    "weight_sweep_facts",
    "reproduce",
    "report_section",
]
