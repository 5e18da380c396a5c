"""Experiment ``mdp``: DP versus Q-learning on the three-state MDP (Sec. 2.1-2.3, Figs. 2-4).

Dynamic programming reads the model and finds ``V*``, ``Q*`` and ``pi*`` (value iteration and
policy iteration agree). Q-learning, Eq. (1), only samples the environment and still converges
to ``Q*`` -- whether the learner picks its own actions (on-policy controller, Fig. 3) or a
static random controller acts while it watches (off-policy controller, Fig. 4), because the
problem is tabular. Notebook 02 shows what changes with function approximation.

Both controllers are written as Exploration Control Modules over two sources, the learner's
epsilon-greedy distribution (source 0) and a uniformly random static controller (source 1):
on-policy is ``Mixture([1, 0])``, off-policy ``Mixture([0, 1])``.

The files:

* :mod:`~priorlab.experiments.mdp.sweep` -- the settings as data: :data:`CONTROLLERS`,
  :class:`QLearningConfig`, the runs of ``priorlab reproduce``;
* :mod:`~priorlab.experiments.mdp.experiment` -- DP (:func:`solve_dp`), the readable
  Q-learning loop (:func:`run_q_learning_reference`), its fast form (:func:`run_q_learning`)
  and the runner of both controllers (:func:`run_controllers`, a tidy DataFrame);
* :mod:`~priorlab.experiments.mdp.kernel` -- the compiled Q-learning loop, made of the
  library's own functions and equal to the readable one bit for bit;
* :mod:`~priorlab.experiments.mdp.analysis` -- :func:`summarise`, the tables, the summary and
  the convergence figures;
* :mod:`~priorlab.experiments.mdp.reproduce` -- :func:`reproduce` (the files of ``priorlab
  reproduce mdp``) and :func:`report_section`.

Notebook 01's slider widget is :func:`priorlab.widgets.mdp.show_q_learning`.
"""

from __future__ import annotations

from priorlab.experiments.mdp.analysis import (
    dp_table,
    figure_convergence,
    figure_convergence_runs,
    summarise,
    summary_dict,
)
from priorlab.experiments.mdp.experiment import (
    controller_ecm,
    run_controllers,
    run_q_learning,
    run_q_learning_reference,
    solve_dp,
)
from priorlab.experiments.mdp.reproduce import report_section, reproduce
from priorlab.experiments.mdp.sweep import CONTROLLERS, NAME, RUNS, QLearningConfig

__all__ = [
    "NAME",
    "RUNS",
    "QLearningConfig",
    "CONTROLLERS",
    "controller_ecm",
    "run_q_learning",
    "run_q_learning_reference",
    "run_controllers",
    "solve_dp",
    "summarise",
    "dp_table",
    "summary_dict",
    "figure_convergence",
    "figure_convergence_runs",
    "reproduce",
    "report_section",
]
