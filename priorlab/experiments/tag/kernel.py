"""The compiled form of the tag-game learning loop (Sec. 4.1), driven by ``experiment.play_games``.

:func:`play_games` plays ``n_games`` games of :class:`priorlab.envs.tag.TagGame`, every Runner
choosing through the multiplexor (or greedily, for evaluation) and, when learning, updating its
own linear Q-learner after every step. It is the fast twin of
:func:`priorlab.experiments.tag.play_games_reference`, which spells the same loop out with the
environment, :class:`~priorlab.learners.linear_q.LinearQ` and
:class:`~priorlab.ecm.multiplexor.Multiplexor` objects; the two consume the random generator in
the same order (start bearings, then one draw per Runner per step) and give the same numbers
bit for bit (tested). Geometry, the active inputs, Q-values, the update, the switching rule,
the learner's epsilon-greedy distribution and the sampling are the library's own functions,
compiled, not rewritten.
"""

from __future__ import annotations

import numpy as np

from priorlab.ecm.multiplexor import active_source
from priorlab.envs.tag import (
    BINS_PER_OBJECT,
    NONE,
    REWARD_OF_OUTCOME,
    advance,
    game_outcome,
    sense,
    start_positions,
)
from priorlab.jit import compiled, njit
from priorlab.learners.linear_q import fill_active_bins, linear_q_update, q_values
from priorlab.learners.tabular import (
    epsilon_greedy_distribution,
    greedy_distribution,
    q_learning_target,
)
from priorlab.sampling import index_from_uniform

__all__ = ["play_games"]


_active_source = compiled(active_source)
_greedy = compiled(greedy_distribution)
_epsilon_greedy = compiled(epsilon_greedy_distribution, greedy_distribution=_greedy)
_index_from_uniform = compiled(index_from_uniform)
_active_bins = compiled(fill_active_bins)
_q_values = compiled(q_values)
_update = compiled(
    linear_q_update, q_values=_q_values, q_learning_target=compiled(q_learning_target)
)


@njit(cache=True, nogil=True)
def play_games(
    rng: np.random.Generator,
    n_games: int,
    n_runners: int,
    has_defender: bool,
    geometry: np.ndarray,
    max_steps: int,
    edges: np.ndarray,
    n_wedges: int,
    w: np.ndarray,
    priors: np.ndarray,
    periods: np.ndarray,
    start_source: int,
    t0: int,
    epsilon: float,
    alpha: float,
    gamma: float,
    learn: bool,
    outcomes: np.ndarray,
    steps: np.ndarray,
) -> int:
    """Play ``n_games`` games; learn from them if ``learn``. Returns the learning step reached.

    Args:
        rng: The random generator (start bearings, then one draw per Runner per step).
        n_games: Games to play.
        n_runners: Runners (1 or 2).
        has_defender: Whether the Defender plays.
        geometry: ``[start_radius, runner_step, defender_step, goal_radius, tag_radius,
            out_radius]``.
        max_steps: Step cap of a game (then a draw).
        edges: Ring edges.
        n_wedges: Wedges (= actions).
        w: Learner weights ``(n_runners, n_actions, n_features)``, updated when learning.
        priors: Prior controllers' weights ``(n_priors, n_runners, n_actions, n_features)``,
            each a greedy controller (sources ``1..n_priors`` of the multiplexor).
        periods: Multiplexor periods, one per source (learner first).
        start_source: Multiplexor source at step ``t = 0``.
        t0: Learning step at the first step of these games.
        epsilon: The learner's epsilon-greedy rate when it acts.
        alpha: Step size.
        gamma: Discount.
        learn: Learn (multiplexor, updates) or evaluate (the learner alone, no updates).
        outcomes: Game outcome codes, written (``n_games``).
        steps: Game lengths in steps, written (``n_games``).

    Returns:
        The learning step after the last game (``t0`` plus the steps played when learning).
    """
    n_actions = w.shape[1]
    runners = np.zeros((n_runners, 2))
    defender = np.zeros(2)
    codes = np.zeros((n_runners, 3), dtype=np.int64)
    act = np.zeros((n_runners, 3), dtype=np.int64)
    act_next = np.zeros((n_runners, 3), dtype=np.int64)
    n_act = np.zeros(n_runners, dtype=np.int64)
    n_act_next = np.zeros(n_runners, dtype=np.int64)
    actions = np.zeros(n_runners, dtype=np.int64)
    outcome = np.zeros(n_runners, dtype=np.int64)
    q = np.zeros(n_actions)
    p = np.zeros(n_actions)
    scratch = np.zeros(n_actions)
    t = t0
    for g in range(n_games):
        start_positions(rng, geometry[0], runners)
        defender[0] = 0.0
        defender[1] = 0.0
        for i in range(n_runners):
            sense(runners, defender, has_defender, i, edges, n_wedges, codes[i])
            n_act[i] = _active_bins(codes[i], act[i], BINS_PER_OBJECT)
        k = 0
        over = False
        while not over and k < max_steps:
            for i in range(n_runners):
                source = _active_source(t, periods, start_source) if learn else 0
                if source == 0:
                    _q_values(w[i], act[i], n_act[i], q)
                    _epsilon_greedy(q, epsilon, p)
                else:
                    _q_values(priors[source - 1, i], act[i], n_act[i], q)
                    _greedy(q, p)
                actions[i] = _index_from_uniform(p, rng.random())
            over = advance(
                runners,
                defender,
                has_defender,
                actions,
                geometry[1],
                geometry[2],
                geometry[3],
                geometry[4],
                geometry[5],
                n_wedges,
                outcome,
            )
            k += 1
            for i in range(n_runners):
                sense(runners, defender, has_defender, i, edges, n_wedges, codes[i])
                n_act_next[i] = _active_bins(codes[i], act_next[i], BINS_PER_OBJECT)
                if learn:
                    _update(
                        w[i],
                        act[i],
                        n_act[i],
                        actions[i],
                        REWARD_OF_OUTCOME[outcome[i]],
                        act_next[i],
                        n_act_next[i],
                        over,
                        alpha,
                        gamma,
                        scratch,
                    )
                n_act[i] = n_act_next[i]
                for j in range(3):
                    act[i, j] = act_next[i, j]
            if learn:
                t += 1
        outcomes[g] = game_outcome(outcome) if over else NONE
        steps[g] = k
    return t
