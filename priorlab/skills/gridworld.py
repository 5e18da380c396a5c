"""The two skills of the grid-world experiment (Sec. 4.2.2): obstacle avoidance and goal homing.

* :class:`ObstacleAvoidance` (OA) is hand-written. It reads an 8-neighbour obstacle sensor, not
  the learner's state: the same rule works in any world.
* :class:`GoalHoming` (GH) is learned, by the same tabular Q-learner with replay, on the homing
  world of Fig. 13 (outer walls only, same S and G) until its greedy policy is optimal from S;
  it then acts by the Boltzmann distribution ``p(a|s) = exp(Q(s,a)/T) / sum_a' exp(Q(s,a')/T)``
  with temperature ``T = 1`` as in the paper.

A learned skill saves to ``.npz`` (arrays and JSON metadata, never pickle) with
:meth:`GoalHoming.save` and loads with :func:`load_skill`.
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from priorlab.envs.gridworld import CCW, CW, FWD, HEADINGS, GridWorld
from priorlab.skills.base import Skill

__all__ = [
    "ObstacleAvoidance",
    "GoalHoming",
    "oa_rule",
    "boltzmann_distribution",
    "softmax",
    "load_skill",
]

_FORMAT = "priorlab-skill"
_FORMAT_VERSION = 1


def oa_rule(occupied: Any) -> np.ndarray:
    """The obstacle-avoidance rule of Sec. 4.2.2 on one sensor reading.

    ``occupied[k]`` says whether the neighbour cell ``k`` orientation steps clockwise from the
    agent's heading is occupied (``k = 0`` straight ahead, ``1`` ahead-right, ..., ``4`` behind,
    ..., ``7`` ahead-left). The rule:

    * nothing directly ahead: FWD with probability 1;
    * otherwise FWD gets 0, and the agent turns toward the free neighbour nearest to the forward
      direction among the other seven. "Nearest" is the fewest 45-degree turns needed to face
      it, ``min(k, 8 - k)``; a free cell on the clockwise side (``k = 1..3``) means CW, on the
      counter-clockwise side (``k = 5..7``) CCW.
    * a tie -- the nearest free cells are as near on both sides, or the only free cell is the
      one behind (``k = 4``), or (our choice, the paper is silent) no neighbour is free -- gives
      CW and CCW 1/2 each.

    Plain loops over an array, so the rule compiles (``priorlab.jit.compiled(oa_rule)``) and its
    test runs on both forms.

    Args:
        occupied: Eight booleans, relative to the heading as above.

    Returns:
        ``p(.)`` over (FWD, CW, CCW).

    Raises:
        ValueError: If ``occupied`` does not hold eight values.
    """
    occ = np.asarray(occupied, dtype=np.bool_)
    if occ.shape != (8,):
        raise ValueError(f"occupied must hold 8 neighbour readings; got shape {occ.shape}")
    p = np.zeros(3)
    if not occ[0]:
        p[FWD] = 1.0
        return p
    for turns in (1, 2, 3, 4):
        cw_free = not occ[turns]
        ccw_free = not occ[(8 - turns) % 8]
        if turns == 4 and cw_free:
            break
        if cw_free and not ccw_free:
            p[CW] = 1.0
            return p
        if ccw_free and not cw_free:
            p[CCW] = 1.0
            return p
        if cw_free and ccw_free:
            break
    p[CW] = 0.5
    p[CCW] = 0.5
    return p


class ObstacleAvoidance(Skill):
    """Obstacle avoidance (OA), the hand-written skill of Sec. 4.2.2.

    The skill's "sensor" reads the eight cells around the agent in ``world`` (outside the map
    counts as occupied) and applies :func:`oa_rule`. It takes the state index of ``world``.

    Args:
        world: The world whose obstacles the sensor sees.
    """

    name = "OA"

    def __init__(self, world: GridWorld) -> None:
        if not isinstance(world, GridWorld):
            raise ValueError(f"world must be a GridWorld; got {type(world).__name__}")
        self.world = world
        self.n_actions = 3
        self.n_states = world.n_states

    def sensor(self, state: int) -> np.ndarray:
        """The eight neighbour readings of ``state``, relative to its heading."""
        x, y, o = self.world.decode(_state_index(state, self.world))
        return np.array(
            [
                self.world.is_blocked(x + HEADINGS[(o + k) % 8][0], y + HEADINGS[(o + k) % 8][1])
                for k in range(8)
            ]
        )

    def probabilities(self, state: int) -> np.ndarray:
        """``p(.|state)`` over (FWD, CW, CCW)."""
        return oa_rule(self.sensor(state))

    def table(self) -> np.ndarray:
        """The skill tabulated over every state of the world, shape ``(S, 3)``."""
        return np.array([self.probabilities(s) for s in range(self.world.n_states)])


def boltzmann_distribution(
    q_row: np.ndarray, temperature: float, out: np.ndarray | None = None
) -> np.ndarray | None:
    """The Boltzmann row of Sec. 4.2.2: ``p(a|s) = exp(Q(s,a)/T) / sum_a' exp(Q(s,a')/T)``.

    GH's distribution, and the learner's own Boltzmann ``p_0`` of the grid-world experiment.
    ``max_a Q(s,a)/T`` is subtracted before ``exp`` (the same distribution, without overflow).
    ``math.exp`` is the C library's scalar ``exp``, the one the compiled form calls too
    (numpy's vectorised ``exp`` may differ from it in the last bit on some processors), so the
    readable and the compiled form agree bit for bit.

    Args:
        q_row: ``Q(s, .)``, shape ``(A,)``.
        temperature: ``T > 0``.
        out: Array of shape ``(A,)`` to write into, in place (as a compiled loop does, so that
            nothing is allocated or returned); ``None`` for a new array.

    Returns:
        ``p(.|s)``, shape ``(A,)``; ``None`` when written into ``out``.
    """
    p = np.empty(q_row.shape[0]) if out is None else out
    z_max = q_row[0] / temperature
    for i in range(1, q_row.shape[0]):
        if q_row[i] / temperature > z_max:
            z_max = q_row[i] / temperature
    total = 0.0
    for i in range(q_row.shape[0]):
        p[i] = math.exp(q_row[i] / temperature - z_max)
        total += p[i]
    for i in range(q_row.shape[0]):
        p[i] = p[i] / total
    if out is None:
        return p
    return None


def softmax(q_rows: np.ndarray, temperature: float) -> np.ndarray:
    """:func:`boltzmann_distribution` over the last axis (Sec. 4.2.2), e.g. a whole Q-table.

    Args:
        q_rows: Q-values, shape ``(..., A)``.
        temperature: ``T > 0``.

    Returns:
        Probabilities of the same shape.
    """
    q = np.asarray(q_rows, dtype=float)
    p = np.empty(q.shape)
    rows, p_rows = q.reshape(-1, q.shape[-1]), p.reshape(-1, q.shape[-1])
    for i in range(rows.shape[0]):
        boltzmann_distribution(rows[i], temperature, p_rows[i])
    return p


def _check_temperature(temperature: float) -> float:
    temperature = float(temperature)
    if not (np.isfinite(temperature) and temperature > 0.0):
        raise ValueError(f"temperature must be a finite number > 0; got {temperature}")
    return temperature


def _state_index(state: Any, world: GridWorld) -> int:
    if isinstance(state, bool) or not isinstance(state, int | np.integer):
        raise ValueError(f"a state must be a state index (int); got {state!r}")
    if not 0 <= int(state) < world.n_states:
        raise ValueError(f"state must lie in 0..{world.n_states - 1}; got {state}")
    return int(state)


class GoalHoming(Skill):
    """Goal homing (GH), the learned skill of Sec. 4.2.2.

    ``p(a|s) = exp(Q(s,a)/T) / sum_a' exp(Q(s,a')/T)`` over the Q-table learned on the homing
    world. With ``T = 1`` (the paper's) and Q-values in ``[-1, 1]`` this is a weak preference:
    e.g. ``Q = (0.5, 0.45, 0.45)`` gives ``(0.345, 0.328, 0.328)``.

    Build it with :meth:`learn`, or from a Q-table. The homing world has the target world's size,
    so its states are the target world's states.

    Args:
        q: Q-table of the homing world, shape ``(S, 3)``.
        temperature: ``T > 0`` of the Boltzmann distribution (default 1, the paper's).
        metadata: What made the table (JSON-serialisable), saved with it.

    Raises:
        ValueError: If ``q`` is not a finite ``(S, 3)`` table or ``temperature <= 0``.
    """

    name = "GH"

    def __init__(
        self, q: np.ndarray, temperature: float = 1.0, metadata: dict[str, Any] | None = None
    ) -> None:
        arr = np.asarray(q, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
            raise ValueError(f"q must have shape (S, 3); got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError("q must be finite")
        arr = arr.copy()
        arr.setflags(write=False)
        self.q = arr
        self.temperature = _check_temperature(temperature)
        self.metadata = dict(metadata or {})
        self.n_actions = 3
        self.n_states = arr.shape[0]

    def with_temperature(self, temperature: float) -> GoalHoming:
        """The same Q-table at another temperature."""
        return GoalHoming(self.q, temperature, self.metadata)

    def probabilities(self, state: int) -> np.ndarray:
        """``p(.|state)`` over (FWD, CW, CCW)."""
        s = int(state)
        if not 0 <= s < self.q.shape[0]:
            raise ValueError(f"state must lie in 0..{self.q.shape[0] - 1}; got {state!r}")
        return softmax(self.q[s], self.temperature)

    def table(self) -> np.ndarray:
        """The skill tabulated over every state, shape ``(S, 3)``."""
        return softmax(self.q, self.temperature)

    def save(self, path: str | Path) -> Path:
        """Save to ``.npz``: the Q-table, the temperature and the metadata as JSON (no pickle).

        Args:
            path: Destination (``.npz`` is appended if missing).

        Returns:
            The path written.
        """
        from priorlab.io import atomic_write

        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")
        header = {
            "format": _FORMAT,
            "version": _FORMAT_VERSION,
            "class": "GoalHoming",
            "temperature": self.temperature,
            "metadata": self.metadata,
        }
        arrays = {"q": np.asarray(self.q), "header": np.array(json.dumps(header))}
        return atomic_write(path, lambda f: np.savez(f, **arrays), binary=True)


def load_skill(path: str | Path) -> GoalHoming:
    """Load a skill saved by :meth:`GoalHoming.save` (``allow_pickle=False``: never unpickles).

    Args:
        path: The ``.npz`` file.

    Returns:
        The skill, with its metadata.

    Raises:
        ValueError: If the file is missing, truncated, not an ``.npz``, holds pickled objects,
            or is not a priorlab skill file.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"skill file {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if not {"q", "header"} <= names:
                raise ValueError(
                    f"{path} is not a priorlab skill file: expected arrays 'q' and 'header', "
                    f"found {sorted(names)}"
                )
            header = json.loads(str(data["header"][()]))
            q = np.array(data["q"])
    except ValueError as exc:
        if str(path) in str(exc):
            raise
        # numpy's own message here suggests loading with allow_pickle=True: never do that with
        # a file you did not write, so the advice is not passed on.
        raise ValueError(
            f"{path} is not a priorlab skill file (a priorlab skill is an .npz archive of "
            "arrays; files holding pickled objects are refused, since loading them could run code)"
        ) from exc
    except (OSError, EOFError, zipfile.BadZipFile, KeyError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path} is truncated or not an .npz skill file: {exc}") from exc
    if not isinstance(header, dict) or header.get("format") != _FORMAT:
        raise ValueError(f"{path} is not a priorlab skill file (no '{_FORMAT}' header)")
    if header.get("version") != _FORMAT_VERSION or header.get("class") != "GoalHoming":
        raise ValueError(
            f"{path}: unsupported skill {header.get('class')!r} version {header.get('version')!r}; "
            f"expected GoalHoming version {_FORMAT_VERSION}"
        )
    return GoalHoming(q, temperature=header["temperature"], metadata=header.get("metadata"))
