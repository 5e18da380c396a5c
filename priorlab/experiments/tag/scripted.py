"""Hand-written Runners: how the tag game's open parameters were chosen (hard but winnable).

A Runner that heads straight for the goal (:func:`straight_in`) must (almost) never score
against the Defender, and a simple dodging Runner (:func:`dodger`) must score most of the time;
:func:`scripted_score_rates` measures both in the Gymnasium environment (see
:class:`priorlab.envs.tag.TagConfig`'s speeds).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from priorlab.envs.tag import SCORED, TagConfig, TagGame, wedge_of

__all__ = ["straight_in", "dodger", "scripted_score_rates"]


def straight_in(runners: np.ndarray, defender: np.ndarray, i: int, game: TagConfig) -> int:
    """A Runner that heads straight for the goal, ignoring the Defender.

    Args:
        runners: Runner positions ``(n_runners, 2)``.
        defender: Defender position ``(2,)`` (ignored).
        i: Which Runner acts.
        game: The game.

    Returns:
        The heading whose wedge holds the goal.
    """
    return wedge_of(-runners[i, 0], -runners[i, 1], game.n_wedges)


def dodger(
    runners: np.ndarray,
    defender: np.ndarray,
    i: int,
    game: TagConfig,
    margin: float | None = None,
) -> int:
    """A hand-written Runner: the heading that gets closest to the goal, keeping off the Defender.

    Each heading is scored by the distance to the goal after the move, minus a penalty when the
    move ends within ``margin`` of the Defender (and not in the goal) or out of bounds. The
    default margin is ``tag_radius + runner_step + defender_step``: out of reach next step.

    Args:
        runners: Runner positions ``(n_runners, 2)``.
        defender: Defender position ``(2,)``.
        i: Which Runner acts.
        game: The game.
        margin: Distance from the Defender that is penalised (default: see above).

    Returns:
        The best heading (the lowest on a tie).
    """
    if margin is None:
        margin = game.tag_radius + game.runner_step + game.defender_step
    best, best_value = 0, -math.inf
    for a in range(game.n_actions):
        h = a * 2 * math.pi / game.n_actions
        x = runners[i, 0] + game.runner_step * math.cos(h)
        y = runners[i, 1] + game.runner_step * math.sin(h)
        d_goal = math.hypot(x, y)
        value = -d_goal
        if d_goal > game.out_radius:
            value -= 100.0
        if game.defender:
            d_def = math.hypot(x - defender[0], y - defender[1])
            if d_def < margin and d_goal > game.goal_radius:
                value -= 10.0 * (margin - d_def)
        if value > best_value:
            best, best_value = a, value
    return best


def scripted_score_rates(
    game: TagConfig,
    rng: np.random.Generator,
    n_games: int = 200,
    policies: dict[str, Callable[..., int]] | None = None,
) -> dict[str, float]:
    """P(score) of hand-written Runners, to check that a game is hard but winnable.

    Args:
        game: The game (with its players).
        rng: Random generator for the starts.
        n_games: Games per policy.
        policies: Name -> ``policy(runners, defender, i, game) -> action`` (default:
            :func:`straight_in` and :func:`dodger`).

    Returns:
        Name -> fraction of games in which a Runner scored.
    """
    policies = policies if policies is not None else {"straight_in": straight_in, "dodger": dodger}
    rates = {}
    for name, policy in policies.items():
        env = TagGame(game)
        env.np_random = rng
        scored = 0
        for _ in range(n_games):
            env.reset()
            over = truncated = False
            while not (over or truncated):
                a = [policy(env.runners, env.defender, i, game) for i in range(game.n_runners)]
                _, _, over, truncated, info = env.step(np.array(a))
            scored += bool(over and np.any(info["outcomes"] == SCORED))
        rates[name] = scored / n_games
    return rates
