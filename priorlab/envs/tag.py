"""The robot tag game of Sec. 4.1 (Fig. 7) as a Gymnasium environment: two Runners, one Defender.

Its rules (the parameters :class:`TagConfig`, the sensor, the moves, the outcomes) are in
:mod:`priorlab.envs.tag_rules`, re-exported here, so that ``from priorlab.envs.tag import ...``
gives the whole game; it draws itself (:meth:`TagGame.render`) with
:func:`priorlab.envs.tag_draw.draw_arena`.

Multi-agent design: one :class:`TagGame` steps *all* Runners at once. ``step(actions)`` takes one
action per Runner (``MultiDiscrete``) and returns one observation row per Runner; each Runner's
own reward is in ``info["rewards"]`` (rewards are not shared, Sec. 4.1.1). The scalar ``reward``
that Gymnasium requires is their sum, for Gymnasium tooling only; no learner reads it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from priorlab.envs import tag_rules
from priorlab.envs.spaces import check_actions
from priorlab.envs.tag_draw import draw_arena
from priorlab.envs.tag_rules import *  # noqa: F403
from priorlab.envs.tag_rules import (
    ABSENT,
    N_OBJECTS,
    REWARD_OF_OUTCOME,
    TagConfig,
    advance,
    sense,
    start_positions,
)

__all__ = ["TagGame", *tag_rules.__all__]


class TagGame(gymnasium.Env):
    """The robot tag game (Sec. 4.1.1, Fig. 7) for one or two Runners, stepped all at once.

    The goal is at the origin; the Defender (if any) starts on it; the Runners start at random
    bearings ``start_radius`` from it. Rewards are the paper's; everything the paper leaves open
    is a field of :class:`TagConfig`.

    ## Action Space
    ``MultiDiscrete([8] * n_runners)``: one heading per Runner, action ``k`` = move one step
    toward bearing ``k * 45`` degrees (east = 0, counter-clockwise).

    ## Observation Space
    ``MultiDiscrete`` of shape ``(n_runners, 3)``, each entry in ``0..64``: row ``i`` is what
    Runner ``i`` senses (Sec. 4.1.2) -- the bins of the goal, the other Runner and the Defender,
    bin = ``ring * 8 + wedge``; code 64 (:data:`ABSENT`) for an object not in the game. With all
    three objects present a row is one of the paper's 2^18 states (:func:`state_index`).

    ## Rewards
    Per Runner, not shared (Sec. 4.1.1): +1 for scoring, -1 for being tagged (within
    ``tag_radius`` of the Defender) or going out (farther than ``out_radius`` from the goal),
    0 otherwise. They are returned in ``info["rewards"]`` (shape ``(n_runners,)``); the scalar
    reward of ``step`` is their sum, for Gymnasium tools only.

    ## Episode End
    Terminated when any Runner scores, is tagged or goes out (a Runner leaving the disc ends
    the game like a tag); ``info["outcomes"]`` says what happened to each Runner. Truncated
    (a draw, all rewards 0) at ``max_time`` simulated seconds. ``info["time"]`` is the simulated
    time of the game so far.

    Args:
        config: The game; default :class:`TagConfig` (two Runners and the Defender).
        render_mode: ``"rgb_array"`` or ``None``.
        **overrides: Fields of :class:`TagConfig` to change, e.g. ``n_runners=1``.

    Raises:
        ValueError: If a field is invalid or ``render_mode`` is unknown.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 8}

    def __init__(
        self,
        config: TagConfig | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        config = config if config is not None else TagConfig()
        if not isinstance(config, TagConfig):
            raise ValueError(f"config must be a TagConfig; got {type(config).__name__}")
        unknown = set(overrides) - set(TagConfig.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown TagConfig fields {sorted(unknown)}")
        self.config = replace(config, **overrides) if overrides else config
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        self.render_mode = render_mode
        n = self.config.n_runners
        self.action_space = spaces.MultiDiscrete(np.full(n, self.config.n_actions))
        self.observation_space = spaces.MultiDiscrete(np.full((n, N_OBJECTS), ABSENT + 1))
        self._edges = self.config.edges_array()
        self.runners = np.zeros((n, 2))
        self.defender = np.zeros(2)
        self.steps = 0
        self._outcome = np.zeros(n, dtype=np.int64)

    @property
    def time(self) -> float:
        """Simulated time of the current game, s."""
        return self.steps * self.config.dt

    def observe(self) -> np.ndarray:
        """Every Runner's observation, shape ``(n_runners, 3)`` (see the class docstring)."""
        obs = np.empty((self.config.n_runners, N_OBJECTS), dtype=np.int64)
        for i in range(self.config.n_runners):
            sense(
                self.runners,
                self.defender,
                self.config.defender,
                i,
                self._edges,
                self.config.n_wedges,
                obs[i],
            )
        return obs

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a game: Runners at random on the start circle, the Defender on the goal.

        The random start draws ``n_runners`` numbers from ``self.np_random`` (one per Runner).
        """
        super().reset(seed=seed)
        start_positions(self.np_random, self.config.start_radius, self.runners)
        self.defender[:] = 0.0
        self.steps = 0
        return self.observe(), {"time": 0.0}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Move every Runner by its action, then the Defender; score, tag, out, or go on.

        Args:
            action: One action ``0..7`` per Runner: a list, tuple or integer array of
                ``n_runners`` (one Runner may also give a single action). Each follows the
                rule of :func:`priorlab.envs.spaces.check_action` (bools and floats refused).

        Returns:
            ``(observations, sum of rewards, terminated, truncated, info)`` with
            ``info["rewards"]`` and ``info["outcomes"]`` per Runner and ``info["time"]``.

        Raises:
            ValueError: If the actions have the wrong shape or an action is out of range.
        """
        c = self.config
        a = check_actions(action, c.n_actions, c.n_runners)
        terminated = advance(
            self.runners,
            self.defender,
            c.defender,
            a,
            c.runner_step,
            c.defender_step,
            c.goal_radius,
            c.tag_radius,
            c.out_radius,
            c.n_wedges,
            self._outcome,
        )
        self.steps += 1
        truncated = (not terminated) and self.steps >= c.max_steps
        rewards = REWARD_OF_OUTCOME[self._outcome]
        info = {
            "rewards": rewards,
            "outcomes": self._outcome.copy(),
            "time": self.time,
        }
        return self.observe(), float(rewards.sum()), bool(terminated), bool(truncated), info

    def render(self) -> np.ndarray | None:
        """An RGB image of the arena (``render_mode="rgb_array"``), else ``None``."""
        if self.render_mode != "rgb_array":
            return None
        import matplotlib.pyplot as plt

        fig = draw_arena(self.config, self.runners, self.defender if self.config.defender else None)
        fig.canvas.draw()
        image = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
        plt.close(fig)
        return image
