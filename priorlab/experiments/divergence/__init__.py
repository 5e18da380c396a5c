"""Experiment ``divergence``: off-policy divergence and how the ECM removes it (Sec. 2.4, 3.2).

The paper claims two things here. Sec. 2.4: with function approximation, "even linear
mappings", an off-policy controller may diverge, because "the states the static controller
visits are drawn from a different distribution than the off-policy controller would generate".
Sec. 3.2: the Exploration Control Module (ECM) "can be designed to have a state-visitation
distribution that is arbitrarily similar to that of the RL controller", which "alleviates the
divergence problems of strict off-policy controllers". The paper shows neither; we show both on
the standard examples of Sutton & Barto (S&B), 2nd ed., Sec. 11.2:

1. the two-state "w -> 2w" example: each off-policy update multiplies ``w`` by
   ``1 + alpha (2 gamma - 1)``, so it diverges for ``gamma > 1/2``; and Tsitsiklis & Van Roy's
   variant, where even least-squares DP diverges for ``gamma > 5 / (6 - 4 epsilon)``;
2. Baird's counterexample: semi-gradient off-policy TD(0) and semi-gradient DP diverge
   (S&B Fig. 11.2), while under the target policy's own (on-policy) distribution they converge;
3. the ECM as the remedy: the behaviour is the mixture ``Mixture([beta, 1 - beta])`` over
   (source 0) the learner's target policy and (source 1) the static controller, S&B's
   behaviour policy. ``beta = 0`` is the paper's plain off-policy controller (Fig. 4),
   ``beta = 1`` is on-policy (Fig. 3). The learner corrects with ``rho = pi / b`` where ``b`` is
   the mixture's distribution. We sweep ``beta`` and find where the weights stop growing,
   both by sampling and exactly from the eigenvalues of the expected update matrix
   ``A(beta) = Phi^T D_beta (gamma P_pi - I) Phi`` (``D_beta``: the behaviour's stationary
   distribution).

Choices the paper (and S&B) leave open are fields of :class:`DivergenceConfig`; the chief one:
in Baird's problem the learner's target policy is fixed (always solid), as in S&B -- a
prediction problem. In the paper's control setting the target is the learner's changing greedy
policy; we do not claim more than the fixed-target case shows.

The package, in reading order:

* ``sweep.py``: the settings as data (:class:`DivergenceConfig`, the swept ``beta`` grid);
* ``experiment.py``: the ECM view (:func:`ecm_behaviour`, :func:`behaviour_distribution`)
  and the runs, returning tidy DataFrames (:func:`run_two_state`,
  :func:`run_tsitsiklis_van_roy`, :func:`run_baird`, :func:`run_beta_sweep`), the growth
  factors measured by the learner code, and :func:`run_baird_td`, the sampled TD(0) runs;
* ``kernel.py``: the compiled twin of the reference loop
  :func:`priorlab.learners.linear.run_off_policy_td`, made from the library's own update
  functions (tested equal to it, bit for bit);
* ``theory.py``: the expected update matrix ``A(beta)``, its growth rate, the threshold
  ``beta*`` (eigenvalues and closed form) and the on-policy fixed point;
* ``analysis.py``: tables and thresholds from the DataFrames, and one function per figure;
* ``reproduce.py``: :func:`reproduce` (the files) and :func:`report_section` (report.md).

The notebook's slider body ``show_weight_trajectories`` lives in
:mod:`priorlab.widgets.divergence`.
"""

from priorlab.experiments.divergence.analysis import (
    bounded_runs,
    expected_growth_table,
    figure_11_2,
    figure_baird_star,
    figure_beta_sweep,
    figure_trajectories,
    figure_two_state,
    final_weight_norms,
    measured_beta_threshold,
    per_run_beta_thresholds,
    summarise_sweep,
    trajectory_verdict,
)
from priorlab.experiments.divergence.experiment import (
    behaviour_distribution,
    ecm_behaviour,
    measured_gamma_threshold,
    run_baird,
    run_baird_td,
    run_beta_sweep,
    run_tsitsiklis_van_roy,
    run_two_state,
    two_state_measured_growth,
)
from priorlab.experiments.divergence.reproduce import report_section, reproduce
from priorlab.experiments.divergence.sweep import NAME, DivergenceConfig, default_betas
from priorlab.experiments.divergence.theory import (
    beta_threshold_closed_form,
    beta_threshold_from_eigenvalues,
    expected_growth_rate,
    expected_update_matrix,
    on_policy_fixed_point,
    on_policy_fixed_point_error,
)

__all__ = [
    "behaviour_distribution",
    "beta_threshold_closed_form",
    "beta_threshold_from_eigenvalues",
    "bounded_runs",
    "default_betas",
    "DivergenceConfig",
    "ecm_behaviour",
    "expected_growth_rate",
    "expected_growth_table",
    "expected_update_matrix",
    "figure_11_2",
    "figure_baird_star",
    "figure_beta_sweep",
    "figure_trajectories",
    "figure_two_state",
    "final_weight_norms",
    "measured_beta_threshold",
    "measured_gamma_threshold",
    "NAME",
    "on_policy_fixed_point",
    "on_policy_fixed_point_error",
    "per_run_beta_thresholds",
    "report_section",
    "reproduce",
    "run_baird",
    "run_baird_td",
    "run_beta_sweep",
    "run_tsitsiklis_van_roy",
    "run_two_state",
    "summarise_sweep",
    "trajectory_verdict",
    "two_state_measured_growth",
]
