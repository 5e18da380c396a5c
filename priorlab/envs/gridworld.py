"""The oriented grid world of Sec. 4.2.2 (Figs. 11-13), with its tabular model as arrays.

The map format (``#`` obstacle, ``.`` free, ``S``, ``G``; ``x`` the column growing East, ``y``
the row growing South) and the paper's map files are in :mod:`priorlab.envs.gridworld_maps`;
matplotlib pictures of a world are in :mod:`priorlab.envs.gridworld_draw`.

The paper's worlds draw their outer wall inside their size: a 10x10 world has
``10 * 10 * 8 = 800`` states (Sec. 4.2.2) and 51 free cells (1,224 reachable state-action
pairs = 51 x 8 x 3), so its 49 blocked cells are the 36 border cells and 13 obstacles; at
25x25, 406 free cells leave the 96 border cells and 123 obstacles.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from priorlab.checks import check_integer, is_integer
from priorlab.envs.gridworld_maps import (
    MAX_MAP_BYTES,
    MAX_MAP_CELLS,
    check_map_path,
    homing_map_text,
    map_path,
    parse_map,
    read_map_file,
)
from priorlab.envs.gridworld_random import random_map
from priorlab.envs.spaces import check_action

__all__ = [
    "GridWorld",
    "GridModel",
    "ORIENTATIONS",
    "ACTIONS",
    "FWD",
    "CW",
    "CCW",
    "HEADINGS",
    "parse_map",
    "random_map",
    "homing_map_text",
    "map_path",
    "read_map_file",
    "MAX_MAP_BYTES",
    "MAX_MAP_CELLS",
    "MAX_RENDER_CELL",
]

#: The eight orientations of Fig. 12, clockwise from North: orientation ``o`` is ORIENTATIONS[o].
ORIENTATIONS = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
#: The actions in their fixed order: 0 = FWD, 1 = CW, 2 = CCW (Sec. 4.2.2).
ACTIONS = ("FWD", "CW", "CCW")
FWD, CW, CCW = 0, 1, 2
#: ``(dx, dy)`` of one FWD step for each orientation (``y`` grows South).
HEADINGS = ((0, -1), (1, -1), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1))

#: The most pixels a side of one cell :meth:`GridWorld.render_rgb` draws: a map at
#: ``MAX_MAP_CELLS`` (158 x 158) is then a 5056 x 5056 image of about 77 MB; a larger cell only
#: costs memory (``cell = 20000`` asked for 22 GiB), and 12 (the default) is plenty on screen.
MAX_RENDER_CELL = 32

_ARROWS = ("↑", "↗", "→", "↘", "↓", "↙", "←", "↖")


@dataclass(frozen=True)
class GridModel:
    """The grid world's deterministic tabular model, as arrays over state-action pairs.

    Attributes:
        next_state: ``next_state[s, a]``, shape ``(S, 3)``, int64.
        reward: ``reward[s, a]``: +1 entering G, -1 striking a wall or obstacle, else 0.
        terminal: ``terminal[s, a]``: True when the transition enters G (the episode ends).
        free: ``free[s]``: True for states on a free cell (the others cannot be reached).
        start: The start state index.
        n_states: ``width * height * 8``.
        n_actions: 3.
    """

    next_state: np.ndarray
    reward: np.ndarray
    terminal: np.ndarray
    free: np.ndarray
    start: int
    n_states: int
    n_actions: int = 3


class GridWorld(gymnasium.Env):
    """The oriented grid world of Sec. 4.2.2: reach G from S without striking obstacles.

    The agent occupies a cell and faces one of eight orientations (N, NE, E, SE, S, SW, W, NW,
    Fig. 12). The cell behind it is a neighbouring cell but not a neighbouring state: reaching it
    takes five actions (four turns, then FWD). Sizes in the paper: 10x10 (800 states) and 25x25
    (5,000 states), Fig. 11; the homing world of Fig. 13 has only the outer walls.

    ## Action Space
    ``Discrete(3)``, in this fixed order: 0 = FWD (move one cell in the faced direction),
    1 = CW (turn one orientation step clockwise), 2 = CCW (turn counter-clockwise).

    ## Observation Space
    ``Discrete(width * height * 8)``: the state index ``s = (y * width + x) * 8 + o`` of cell
    ``(x, y)`` (``x`` the column, ``y`` the row from the top) and orientation ``o`` (0 = N, then
    clockwise). :meth:`decode` and :meth:`encode` convert. States on obstacle cells exist in the
    space but are never reached.

    ## Starting State
    Cell S, facing ``start_orientation`` (the paper does not say; default North).

    ## Rewards
    +1 for entering G (the episode terminates), -1 for striking a wall or obstacle (the agent
    stays where it is), 0 after every other action (Sec. 4.2.2). Turns never strike.

    ## Episode End
    Terminated on entering G; truncated after ``max_episode_steps`` actions if that is set.

    ## Options the paper leaves open
    * ``start_orientation``: the orientation at S (default ``"N"``).
    * ``diagonal_past_corners``: whether a diagonal FWD may pass between two blocked orthogonal
      neighbours' corners. Default True: a move succeeds exactly when the cell ahead is free,
      which is what the OA skill's sensor ("an object directly in front") looks at. With False a
      diagonal move is a strike if either orthogonal cell it passes is blocked.
    * ``max_episode_steps``: step cap of an episode (default none; experiments set their own).

    Args:
        map_text: The map (``#`` obstacle, ``.`` free, ``S``, ``G``); default the 10x10 world.
        start_orientation: Name (``"N"``, ...) or index 0..7 of the orientation at S.
        diagonal_past_corners: See above; a bool (``"no"`` is refused, not taken as True).
        max_episode_steps: Truncation length, an integer >= 1, or ``None``.
        render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
        map_name: Name of a map in ``data/maps/`` (e.g. ``"gridworld-25x25"``), used when
            ``map_text`` is not given.

    Raises:
        ValueError: For a bad map (saying where; one of more than ``MAX_MAP_CELLS`` cells is
            refused before anything is built), orientation, ``diagonal_past_corners`` that is
            not a bool, step cap that is not an integer >= 1 or ``None`` (a bool, a float
            such as 2.7 or inf, a string), or render mode.
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 8}

    def __init__(
        self,
        map_text: str | None = None,
        start_orientation: str | int = "N",
        diagonal_past_corners: bool = True,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
        map_name: str | None = None,
    ) -> None:
        if map_text is None:
            default = "gridworld-10x10"
            map_text = map_path(default if map_name is None else map_name).read_text(
                encoding="utf-8"
            )
        elif map_name is not None:
            raise ValueError("give map_text or map_name, not both")
        self.blocked, self.start_cell, self.goal_cell = parse_map(map_text)
        self.map_text = map_text.removeprefix("\ufeff")
        self.height, self.width = self.blocked.shape
        self.start_orientation = _orientation_index(start_orientation)
        if not isinstance(diagonal_past_corners, bool | np.bool_):
            raise ValueError(
                f"diagonal_past_corners must be True or False; got {diagonal_past_corners!r} "
                f"({type(diagonal_past_corners).__name__})"
            )
        self.diagonal_past_corners = bool(diagonal_past_corners)
        if max_episode_steps is not None and not is_integer(max_episode_steps):
            raise ValueError(
                f"max_episode_steps must be an integer >= 1 or None; got {max_episode_steps!r} "
                f"({type(max_episode_steps).__name__})"
            )
        if max_episode_steps is not None and max_episode_steps < 1:
            raise ValueError(f"max_episode_steps must be >= 1 or None; got {max_episode_steps}")
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"render_mode must be None, 'ansi' or 'rgb_array'; got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.n_states = self.width * self.height * 8
        self.n_actions = 3
        self.observation_space = spaces.Discrete(self.n_states)
        self.action_space = spaces.Discrete(3)
        self.model = self._build_model()
        self.start_state = self.model.start
        dist = self.distance_to_goal()
        if dist[self.start_state] < 0:
            gx, gy = self.goal_cell
            raise ValueError(
                f"the goal at row {gy}, column {gx} cannot be reached from the start "
                f"at row {self.start_cell[1]}, column {self.start_cell[0]}"
            )
        self._state = self.start_state
        self._steps = 0

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_text(cls, text: str, **kwargs: Any) -> GridWorld:
        """Build a world from map text (see the class docstring for the options)."""
        return cls(map_text=text, **kwargs)

    @classmethod
    def from_file(cls, path: str | Path, **kwargs: Any) -> GridWorld:
        """Build a world from a map file.

        The file is read by :func:`~priorlab.envs.gridworld_maps.read_map_file`: a folder,
        FIFO or broken link is named as such and never opened, and a file over
        ``MAX_MAP_BYTES`` is refused unread; its text must then pass :func:`parse_map`
        (``MAX_MAP_CELLS`` included).

        Raises:
            ValueError: If ``path`` is not a path (``None``, a number, bytes) or is empty;
                naming the file, if it does not exist, is not a readable regular file, is too
                large, is not UTF-8, or is not a valid map.
        """
        path = check_map_path(path)
        text = read_map_file(path)
        try:
            return cls(map_text=text, **kwargs)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from exc

    def homing_world(self) -> GridWorld:
        """The homing world of this map (Fig. 13), with the same options."""
        return GridWorld(
            map_text=homing_map_text(self.map_text),
            start_orientation=self.start_orientation,
            diagonal_past_corners=self.diagonal_past_corners,
            max_episode_steps=self.max_episode_steps,
        )

    # -- states ---------------------------------------------------------------------------------

    def encode(self, x: int, y: int, o: int) -> int:
        """State index of cell ``(x, y)`` facing orientation ``o``.

        Raises:
            ValueError: If ``x``, ``y`` or ``o`` is not an integer in ``0..width-1``,
                ``0..height-1`` or ``0..7`` (so ``encode(-1, 0, 0)`` is refused, not -8).
        """
        x = check_integer("x", x, 0, self.width)
        y = check_integer("y", y, 0, self.height)
        return self._encode(x, y, check_integer("o", o, 0, 8))

    def _encode(self, x: int, y: int, o: int) -> int:
        """:meth:`encode` without its checks, for cells this class has found itself."""
        return (y * self.width + x) * 8 + o

    def _check_state(self, name: str, s: object) -> int:
        """``s`` as an ``int`` if it is a state index ``0..n_states-1`` (never -1 for the last)."""
        return check_integer(name, s, 0, self.n_states)

    def decode(self, s: int) -> tuple[int, int, int]:
        """``(x, y, o)`` of state index ``s``.

        Raises:
            ValueError: If ``s`` is not an integer in ``0..n_states-1``.
        """
        cell, o = divmod(self._check_state("s", s), 8)
        y, x = divmod(cell, self.width)
        return x, y, o

    def is_blocked(self, x: int, y: int) -> bool:
        """Whether cell ``(x, y)`` is an obstacle or outside the map (the outer wall).

        Raises:
            ValueError: If ``x`` or ``y`` is not an integer (numpy's integers count; a bool or
                a float such as 1.5 does not).
        """
        if type(x) is not int or type(y) is not int:
            x, y = check_integer("x", x, -(2**62)), check_integer("y", y, -(2**62))
        return self._blocked(x, y)

    def _blocked(self, x: int, y: int) -> bool:
        """:meth:`is_blocked` without its checks."""
        if not (0 <= x < self.width and 0 <= y < self.height):
            return True
        return bool(self.blocked[y, x])

    @property
    def free_cells(self) -> int:
        """Number of free cells (S and G included)."""
        return int((~self.blocked).sum())

    def reachable_pairs(self) -> int:
        """Number of state-action pairs on cells reachable from S: reachable cells x 8 x 3."""
        seen = {self.start_cell}
        todo = deque([self.start_cell])
        while todo:
            x, y = todo.popleft()
            for dx, dy in HEADINGS:
                nxt = (x + dx, y + dy)
                if nxt not in seen and self._can_move(x, y, dx, dy):
                    seen.add(nxt)
                    todo.append(nxt)
        return len(seen) * 8 * 3

    def _can_move(self, x: int, y: int, dx: int, dy: int) -> bool:
        if self._blocked(x + dx, y + dy):
            return False
        if dx and dy and not self.diagonal_past_corners:
            return not (self._blocked(x + dx, y) or self._blocked(x, y + dy))
        return True

    def _build_model(self) -> GridModel:
        n = self.n_states
        next_state = np.empty((n, 3), dtype=np.int64)
        reward = np.zeros((n, 3))
        terminal = np.zeros((n, 3), dtype=bool)
        free = np.zeros(n, dtype=bool)
        gx, gy = self.goal_cell
        for s in range(n):
            x, y, o = self.decode(s)
            next_state[s, CW] = self._encode(x, y, (o + 1) % 8)
            next_state[s, CCW] = self._encode(x, y, (o - 1) % 8)
            if self.blocked[y, x]:
                next_state[s, FWD] = s
                continue
            free[s] = True
            if (x, y) == (gx, gy):
                next_state[s] = s
                terminal[s] = True
                continue
            dx, dy = HEADINGS[o]
            if self._can_move(x, y, dx, dy):
                next_state[s, FWD] = self._encode(x + dx, y + dy, o)
                if (x + dx, y + dy) == (gx, gy):
                    reward[s, FWD] = 1.0
                    terminal[s, FWD] = True
            else:
                next_state[s, FWD] = s
                reward[s, FWD] = -1.0
        for arr in (next_state, reward, terminal, free):
            arr.setflags(write=False)
        start = self.encode(*self.start_cell, self.start_orientation)
        return GridModel(next_state, reward, terminal, free, start, n)

    def distance_to_goal(self) -> np.ndarray:
        """Fewest actions from each state to enter G (BFS on the model); -1 where impossible.

        The goal cell's own states get 0. ``distance_to_goal()[start_state]`` is the optimal
        path length that the experiments' evaluations are compared with.
        """
        m = self.model
        n = m.n_states
        preds: list[list[int]] = [[] for _ in range(n)]
        dist = np.full(n, -1, dtype=np.int64)
        todo: deque[int] = deque()
        gx, gy = self.goal_cell
        for o in range(8):
            dist[self._encode(gx, gy, o)] = 0
        for s in range(n):
            if not m.free[s] or dist[s] == 0:
                continue
            for a in range(3):
                if m.terminal[s, a]:
                    if dist[s] != 1:
                        dist[s] = 1
                        todo.append(s)
                else:
                    preds[int(m.next_state[s, a])].append(s)
        while todo:
            s2 = todo.popleft()
            for s in preds[s2]:
                if dist[s] < 0:
                    dist[s] = dist[s2] + 1
                    todo.append(s)
        return dist

    def steps_from(self, state: int) -> np.ndarray:
        """Fewest actions from ``state`` to every state (BFS on the model); -1 if unreachable.

        ``steps_from(s)`` shows how far apart neighbouring *cells* can be as *states*: the cell
        behind the agent is five actions away (four turns, then FWD).

        Raises:
            ValueError: If ``state`` is not an integer in ``0..n_states-1``.
        """
        state = self._check_state("state", state)
        m = self.model
        dist = np.full(m.n_states, -1, dtype=np.int64)
        dist[state] = 0
        todo = deque([state])
        while todo:
            s = todo.popleft()
            for a in range(3):
                if m.terminal[s, a]:
                    continue
                s2 = int(m.next_state[s, a])
                if dist[s2] < 0:
                    dist[s2] = dist[s] + 1
                    todo.append(s2)
        return dist

    def optimal_path_length(self) -> int:
        """Fewest actions from the start state to G."""
        return int(self.distance_to_goal()[self.start_state])

    # -- Gymnasium interface --------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        """Start an episode at S facing ``start_orientation``."""
        super().reset(seed=seed)
        self._state = self.start_state
        self._steps = 0
        return self._state, {}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict[str, Any]]:
        """Take ``action`` (0 FWD, 1 CW, 2 CCW); return Gymnasium's 5-tuple.

        Raises:
            ValueError: If ``action`` is not 0, 1 or 2 as an integer (see
                :func:`priorlab.envs.spaces.check_action`: bools and floats are refused).
        """
        a = check_action(action, 3, ACTIONS)
        s = self._state
        self._state = int(self.model.next_state[s, a])
        self._steps += 1
        reward = float(self.model.reward[s, a])
        terminated = bool(self.model.terminal[s, a])
        truncated = self.max_episode_steps is not None and self._steps >= self.max_episode_steps
        return self._state, reward, terminated, bool(truncated and not terminated), {}

    @property
    def state(self) -> int:
        """The current state index."""
        return self._state

    def render(self) -> str | np.ndarray | None:
        """Draw the world with the agent (``ansi``: text; ``rgb_array``: an image)."""
        if self.render_mode == "ansi":
            return self.render_text(self._state)
        if self.render_mode == "rgb_array":
            return self.render_rgb(self._state)
        return None

    def render_text(self, state: int | None = None) -> str:
        """The map as text with the agent drawn as an arrow at ``state`` (if given).

        Raises:
            ValueError: If ``state`` is not ``None`` or an integer in ``0..n_states-1``.
        """
        if state is not None:
            state = self._check_state("state", state)
        rows = [["#" if b else "." for b in row] for row in self.blocked]
        rows[self.start_cell[1]][self.start_cell[0]] = "S"
        rows[self.goal_cell[1]][self.goal_cell[0]] = "G"
        if state is not None:
            x, y, o = self.decode(state)
            rows[y][x] = _ARROWS[o]
        return "\n".join("".join(r) for r in rows) + "\n"

    def render_rgb(self, state: int | None = None, cell: int = 12) -> np.ndarray:
        """The map as an RGB image, ``cell`` pixels a cell, the agent a red wedge at ``state``.

        Raises:
            ValueError: If ``state`` is not ``None`` or an integer in ``0..n_states-1``, or
                ``cell`` is not an integer in ``1..MAX_RENDER_CELL`` (checked before the image
                is allocated).
        """
        cell = check_integer("cell", cell, 1, MAX_RENDER_CELL + 1)
        if state is not None:
            self._check_state("state", state)
        colours = np.where(self.blocked[..., None], [[[90, 90, 90]]], [[[245, 245, 245]]])
        colours = colours.astype(np.uint8)
        colours[self.start_cell[1], self.start_cell[0]] = (120, 170, 240)
        colours[self.goal_cell[1], self.goal_cell[0]] = (90, 200, 110)
        img = np.repeat(np.repeat(colours, cell, axis=0), cell, axis=1)
        if state is not None:
            x, y, o = self.decode(state)
            dx, dy = HEADINGS[o]
            c = (cell - 1) / 2.0
            yy, xx = np.mgrid[0:cell, 0:cell]
            u, v = (xx - c) / c, (yy - c) / c
            norm = np.hypot(dx, dy)
            along = (u * dx + v * dy) / norm
            across = np.abs(u * dy - v * dx) / norm
            wedge = (across <= 0.5 * (1.0 - along)) & (along >= -0.7) & (along <= 1.0)
            patch = img[y * cell : (y + 1) * cell, x * cell : (x + 1) * cell]
            patch[wedge] = (210, 40, 40)
        return img


def _orientation_index(value: str | int) -> int:
    if isinstance(value, str):
        if value.upper() not in ORIENTATIONS:
            raise ValueError(f"start_orientation must be one of {ORIENTATIONS}; got {value!r}")
        return ORIENTATIONS.index(value.upper())
    if not is_integer(value) or not 0 <= value < 8:
        raise ValueError(f"start_orientation must be 0..7 or one of {ORIENTATIONS}; got {value!r}")
    return int(value)
