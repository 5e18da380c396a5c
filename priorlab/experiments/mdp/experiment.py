"""Running the ``mdp`` experiment: DP from the model, Q-learning from samples (Sec. 2.2-2.3).

Two forms compute the same Q-learning run: :func:`run_q_learning_reference` (readable: a
Gymnasium environment, a :class:`~priorlab.learners.QLearner` and a
:class:`~priorlab.ecm.Mixture`) and the compiled loop of
:mod:`priorlab.experiments.mdp.kernel` behind :func:`run_q_learning`; for the same generator
they give the same curves and Q-tables bit for bit. Runners return tidy DataFrames.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.checks import MAX_RUNS, check_count, check_seed
from priorlab.ecm.mixture import SELECTION_RULES, Mixture
from priorlab.envs.finite import FiniteMDPEnv
from priorlab.experiments.mdp import kernel
from priorlab.experiments.mdp.sweep import CONTROLLERS, QLearningConfig
from priorlab.learners.tabular import QLearner
from priorlab.mdp import (
    FiniteMDP,
    greedy_policy,
    policy_iteration,
    three_state_mdp,
    value_iteration,
)
from priorlab.sampling import check_rng, spawn_generators

__all__ = [
    "controller_ecm",
    "run_q_learning_reference",
    "run_q_learning",
    "solve_dp",
    "run_controllers",
]

#: The state every episode starts in.
START_STATE = 0


def controller_ecm(controller: str) -> Mixture:
    """The ECM of an on- or off-policy controller (Figs. 3 and 4).

    Both are mixtures over two sources, the learner's epsilon-greedy distribution (source 0)
    and a uniformly random static controller (source 1).

    Args:
        controller: ``"on-policy"`` or ``"off-policy"``.

    Returns:
        ``Mixture([1, 0])`` or ``Mixture([0, 1])``.

    Raises:
        ValueError: If ``controller`` is not one of :data:`~.sweep.CONTROLLERS`.
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {list(CONTROLLERS)}; got {controller!r}")
    return Mixture(CONTROLLERS[controller])


def _learner(mdp: FiniteMDP, config: QLearningConfig) -> QLearner:
    """A fresh Q-learner for ``mdp`` (its arguments checked at the door)."""
    return QLearner(
        mdp.n_states,
        mdp.n_actions,
        alpha=config.alpha,
        gamma=config.gamma,
        q0=config.q0,
        alpha_decay=config.alpha_decay,
    )


def _sources(n_actions: int) -> np.ndarray:
    """The ECM's sources: row 0 the learner's (filled each step), row 1 uniformly random."""
    p_sources = np.empty((2, n_actions))
    p_sources[1] = 1.0 / n_actions
    return p_sources


def _error_curve(every: int, q_records: np.ndarray, q_star: np.ndarray) -> pd.DataFrame:
    """One row per record ``Q-hat`` of ``q_records`` (shape ``(n, S, A)``, every ``every`` steps).

    Columns ``step``, ``max_abs_error`` (``max |Q-hat - Q*|``) and ``greedy_is_optimal``: every
    greedy action of ``Q-hat`` (exact ties) is optimal under ``Q*``.
    """
    n, n_states, n_actions = q_records.shape
    pi_star = greedy_policy(q_star).ties
    # Each row Q-hat(s, .) of every record at once: greedy_policy's ties are row by row.
    ties = greedy_policy(q_records.reshape(n * n_states, n_actions), tol=0.0).ties
    return pd.DataFrame(
        {
            "step": np.arange(n) * every,
            "max_abs_error": np.abs(q_records - q_star).max(axis=(1, 2)),
            "greedy_is_optimal": np.all(pi_star | ~ties.reshape(q_records.shape), axis=(1, 2)),
        }
    )


def run_q_learning_reference(
    mdp: FiniteMDP,
    q_star: np.ndarray,
    controller: str,
    config: QLearningConfig,
    rng: np.random.Generator,
) -> tuple[pd.DataFrame, np.ndarray]:
    """Learn ``Q`` from samples of ``mdp`` and record ``max |Q - Q*|``: the readable form.

    Each step the learner's epsilon-greedy distribution and the static random controller are
    handed to the controller's ECM, which selects the action (Sec. 2.3, Figs. 3-4); the
    environment samples the next state and Eq. (1) learns from the transition. Arguments and
    result are those of :func:`run_q_learning`, which runs this loop when ``fast`` is False.

    Returns:
        The curve (one row per record) and the final Q-table, as :func:`run_q_learning`.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or the controller or a learning
            parameter is out of range.
    """
    check_rng(rng)
    ecm = controller_ecm(controller)
    env = FiniteMDPEnv(
        mdp.with_gamma(config.gamma),
        start_state=START_STATE,
        max_episode_steps=config.episode_steps,
    )
    env.np_random = rng
    learner = _learner(mdp, config)
    p_sources = _sources(mdp.n_actions)
    s, _ = env.reset()
    q_records = [learner.q.copy()]
    for t in range(1, config.steps + 1):
        p_sources[0] = learner.distribution(s, config.epsilon)
        a = ecm.select(rng, p_sources, t, check=False)
        s_next, r, terminated, truncated, _ = env.step(a)
        learner.update(s, a, r, s_next, terminated)
        s = s_next
        if terminated or truncated:
            learner.end_episode()
            s, _ = env.reset()
        if t % config.every == 0:
            q_records.append(learner.q.copy())
    return _error_curve(config.every, np.array(q_records), q_star), learner.q.copy()


def run_q_learning(
    mdp: FiniteMDP,
    q_star: np.ndarray,
    controller: str,
    config: QLearningConfig,
    rng: np.random.Generator,
    fast: bool = True,
) -> tuple[pd.DataFrame, np.ndarray]:
    """Learn ``Q`` from samples of ``mdp`` and record ``max |Q - Q*|`` as it goes.

    The learner sees only ``(s, a, r, s')`` samples of the MDP; ``q_star`` is used for the
    record only, never for learning. By the compiled loop
    :func:`priorlab.experiments.mdp.kernel.learn` unless ``fast`` is False; either way exactly
    :func:`run_q_learning_reference` (the same draws from ``rng``, the same numbers).

    Args:
        mdp: The MDP (its ``gamma`` is replaced by ``config.gamma``).
        q_star: ``Q*`` of the MDP at ``config.gamma``, for the error curve.
        controller: ``"on-policy"`` or ``"off-policy"``.
        config: Learning parameters.
        rng: Random generator (actions and transitions are drawn from it).
        fast: Use the compiled loop (else the reference loop; identical numbers, slower).

    Returns:
        One row per record (``step``, ``max_abs_error``, ``greedy_is_optimal``: every greedy
        action of ``Q-hat`` is optimal) and the final Q-table.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or the controller or a learning
            parameter is out of range.
    """
    check_rng(rng)
    if not fast:
        return run_q_learning_reference(mdp, q_star, controller, config, rng)
    ecm = controller_ecm(controller)
    learner = _learner(mdp, config)
    q_records = np.empty((config.steps // config.every + 1, mdp.n_states, mdp.n_actions))
    kernel.learn(
        rng,
        mdp.P,
        mdp.R,
        mdp.terminal,
        START_STATE,
        int(config.episode_steps),
        _sources(mdp.n_actions),
        ecm.weights,
        SELECTION_RULES.index(ecm.rule),
        ecm.epsilon,
        float(config.epsilon),
        learner.alpha,
        float(learner.alpha_decay),
        learner.gamma,
        learner.q,
        learner.visits,
        int(config.steps),
        int(config.every),
        q_records,
    )
    return _error_curve(config.every, q_records, q_star), learner.q.copy()


def solve_dp(mdp: FiniteMDP) -> dict[str, Any]:
    """``V*``, ``Q*``, ``pi*`` by value iteration and by policy iteration, and whether they agree.

    Args:
        mdp: The MDP (Sec. 2.2: DP reads its model).

    Returns:
        ``{"value_iteration": DPResult, "policy_iteration": DPResult, "agree": bool}``.
    """
    vi = value_iteration(mdp)
    pi = policy_iteration(mdp)
    return {
        "value_iteration": vi,
        "policy_iteration": pi,
        "agree": bool(np.allclose(vi.v, pi.v, atol=1e-8) and np.array_equal(vi.policy, pi.policy)),
    }


def run_controllers(
    config: QLearningConfig,
    runs: int,
    seed: int,
    mdp: FiniteMDP | None = None,
    fast: bool = True,
) -> pd.DataFrame:
    """Q-learning under both controllers, ``runs`` seeded runs each, as one tidy DataFrame.

    Args:
        config: Learning parameters.
        runs: Runs per controller, 1 to :data:`~priorlab.checks.MAX_RUNS` (as
            ``priorlab reproduce --runs``).
        seed: Base seed, an integer >= 0 (each run its own ``SeedSequence`` child, shared
            across controllers). ``None`` is refused: it would draw fresh entropy, a different
            result every call.
        mdp: The MDP (default: :func:`~priorlab.mdp.three_state_mdp`).
        fast: Use the compiled loop (else the reference loop; identical numbers, slower).

    Returns:
        Columns ``controller``, ``run``, ``step``, ``max_abs_error``, ``greedy_is_optimal``.

    Raises:
        ValueError: If ``seed`` is not an integer >= 0
            (:func:`~priorlab.checks.check_seed`) or ``runs`` not one in
            ``1..MAX_RUNS`` (checked before any generator is made).
    """
    seed = check_seed(seed)
    why = (
        "each run makes its own generator and error curve for both controllers, all held in "
        "memory; the cap of priorlab reproduce --runs"
    )
    runs = check_count("runs", runs, MAX_RUNS, why)
    mdp = (mdp or three_state_mdp()).with_gamma(config.gamma)
    q_star = value_iteration(mdp).q
    frames = []
    for controller in CONTROLLERS:
        for run, rng in enumerate(spawn_generators(seed, runs)):
            frame, _ = run_q_learning(mdp, q_star, controller, config, rng, fast)
            frames.append(frame.assign(controller=controller, run=run))
    columns = ["controller", "run", "step", "max_abs_error", "greedy_is_optimal"]
    return pd.concat(frames, ignore_index=True)[columns]
