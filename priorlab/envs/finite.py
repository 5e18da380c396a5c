"""A :class:`~priorlab.mdp.FiniteMDP` stepped as a Gymnasium environment (Sec. 2.2).

DP reads the model; RL only samples it. This wrapper hides the arrays behind ``reset`` and
``step`` so a Q-learner can learn from samples alone, exactly the contrast of Sec. 2.2.
"""

from __future__ import annotations

from typing import Any

import gymnasium
from gymnasium import spaces

from priorlab.envs.spaces import check_action
from priorlab.mdp import FiniteMDP, three_state_mdp
from priorlab.sampling import categorical

__all__ = ["FiniteMDPEnv"]


class FiniteMDPEnv(gymnasium.Env):
    """Step a finite MDP by sampling ``s' ~ p(s, a, .)`` and paying ``r(s, a, s')``.

    ## Action Space
    ``Discrete(A)``: the MDP's actions.

    ## Observation Space
    ``Discrete(S)``: the current state index.

    ## Rewards
    ``r(s, a, s')`` of the MDP (Sec. 2.1).

    ## Episode End
    Terminated on entering a terminal state of the MDP; truncated after ``max_episode_steps``
    steps if that is set (a continuing MDP such as the three-state one never terminates).

    Args:
        mdp: The MDP; defaults to :func:`priorlab.mdp.three_state_mdp`.
        start_state: State every episode starts in.
        max_episode_steps: Truncation length, or ``None`` for none.
        render_mode: ``"ansi"`` or ``None``.

    Raises:
        ValueError: If ``start_state`` is out of range or ``max_episode_steps < 1``.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(
        self,
        mdp: FiniteMDP | None = None,
        start_state: int = 0,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.mdp = mdp if mdp is not None else three_state_mdp()
        if not 0 <= int(start_state) < self.mdp.n_states:
            raise ValueError(
                f"start_state must lie in 0..{self.mdp.n_states - 1}; got {start_state}"
            )
        if max_episode_steps is not None and int(max_episode_steps) < 1:
            raise ValueError(f"max_episode_steps must be >= 1; got {max_episode_steps}")
        if render_mode not in (None, "ansi"):
            raise ValueError(f"render_mode must be None or 'ansi'; got {render_mode!r}")
        self.start_state = int(start_state)
        self.max_episode_steps = max_episode_steps
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(self.mdp.n_states)
        self.action_space = spaces.Discrete(self.mdp.n_actions)
        self._state = self.start_state
        self._steps = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        """Start an episode in ``start_state``."""
        super().reset(seed=seed)
        self._state = self.start_state
        self._steps = 0
        return self._state, {}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        """Take ``action``: sample the next state, return the 5-tuple of Gymnasium.

        Raises:
            ValueError: If ``action`` is not an integer in ``0..A-1`` (see
                :func:`priorlab.envs.spaces.check_action`: bools and floats are refused).
        """
        a = check_action(action, self.mdp.n_actions)
        s = self._state
        s_next = categorical(self.np_random, self.mdp.P[s, a])
        reward = float(self.mdp.R[s, a, s_next])
        self._state = s_next
        self._steps += 1
        terminated = bool(self.mdp.terminal[s_next])
        truncated = self.max_episode_steps is not None and self._steps >= self.max_episode_steps
        return s_next, reward, terminated, bool(truncated), {}

    def render(self) -> str | None:
        """Return the current state as text (``ansi`` mode)."""
        if self.render_mode != "ansi":
            return None
        names = self.mdp.state_names
        name = names[self._state] if names else str(self._state)
        return f"state {self._state} ({name}) after {self._steps} steps\n"
