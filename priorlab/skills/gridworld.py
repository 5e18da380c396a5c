"""The two skills of the grid-world experiment (Sec. 4.2.2): obstacle avoidance and goal homing.

* :class:`ObstacleAvoidance` (OA) is hand-written. It reads an 8-neighbour obstacle sensor, not
  the learner's state: the same rule works in any world.
* :class:`GoalHoming` (GH) is learned, by the same tabular Q-learner with replay, on the homing
  world of Fig. 13 (outer walls only, same S and G) until its greedy policy is optimal from S;
  it then acts by the Boltzmann distribution ``p(a|s) = exp(Q(s,a)/T) / sum_a' exp(Q(s,a')/T)``
  with temperature ``T = 1`` as in the paper.

A learned skill saves to ``.npz`` (arrays and JSON metadata, never pickle) with
:meth:`GoalHoming.save` and loads with :func:`load_skill`; :mod:`priorlab.skills.files` reads
and writes the file, with caps on its size checked before any array is read.

The checks of a temperature (a real number, finite, ``> 0``, and large enough that ``Q/T`` does
not overflow for the skill's table) are made where a user gives one: :class:`GoalHoming` and
:meth:`GoalHoming.with_temperature`. The formula functions :func:`boltzmann_distribution` and
:func:`oa_rule`, compiled by the experiment kernels, are left as they are.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from priorlab.checks import check_integer, is_real
from priorlab.envs.gridworld import CCW, CW, FWD, HEADINGS, GridWorld
from priorlab.skills.base import Skill
from priorlab.skills.files import read_skill_file, write_skill_file

__all__ = [
    "ObstacleAvoidance",
    "GoalHoming",
    "oa_rule",
    "boltzmann_distribution",
    "softmax",
    "load_skill",
]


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
        """The eight neighbour readings of ``state``, relative to its heading.

        Raises:
            ValueError: If ``state`` is not a state index of the world (checked by
                :meth:`GridWorld.decode`).
        """
        x, y, o = self.world.decode(state)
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


def _check_temperature(temperature: Any) -> float:
    """``temperature`` as a float, if it is a real number (not a bool), finite and ``> 0``."""
    if not is_real(temperature):
        raise ValueError(
            "temperature must be a real number > 0 (the paper's is 1.0); "
            f"got {temperature!r} ({type(temperature).__name__})"
        )
    try:
        value = float(temperature)
    except OverflowError:
        value = math.inf
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"temperature must be a finite number > 0; got {temperature!r}")
    return value


def _check_boltzmann_finite(q: np.ndarray, temperature: float) -> None:
    """Refuse a temperature at which ``Q/T`` overflows, so that a Boltzmann row would be NaN.

    :func:`boltzmann_distribution` computes ``exp(Q(s,a)/T - max_a' Q(s,a')/T)``: if every
    ``Q/T`` is finite each exponent is at most 0 (and exactly 0 for the largest), so every row
    is finite and sums to 1; an infinite ``Q/T`` gives ``inf - inf = NaN``. ``|Q|/T`` is
    finite for every entry exactly when ``max |Q| / T`` is (division rounds monotonically).
    """
    peak = float(np.max(np.abs(q)))
    if not math.isfinite(peak / temperature):
        raise ValueError(
            f"temperature {temperature!r} is too small for this Q-table: max |Q| / T = "
            f"{peak:g} / {temperature!r} overflows, so the Boltzmann probabilities would be "
            f"NaN; use a temperature of at least about {peak / sys.float_info.max:.3g}"
        )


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
        ValueError: If ``q`` is not a finite ``(S, 3)`` table of real numbers (floating or
            integer; bool, complex, strings and objects are refused), ``temperature`` is not a
            real number (``None``, a bool, a string), is not finite or ``<= 0``, or is so
            small that ``Q/T`` overflows (the Boltzmann rows would be NaN), or ``metadata`` is
            not a dict.
    """

    name = "GH"

    def __init__(
        self, q: np.ndarray, temperature: float = 1.0, metadata: dict[str, Any] | None = None
    ) -> None:
        try:
            arr = np.asarray(q)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"q must be an (S, 3) table of numbers: {exc}") from None
        if arr.dtype.kind not in "fiu":
            raise ValueError(
                f"q must hold real numbers (a floating or integer dtype); got dtype {arr.dtype}"
            )
        with np.errstate(over="ignore"):  # a long double too large for float64: inf, refused
            arr = arr.astype(float)
        if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < 1:
            raise ValueError(f"q must have shape (S, 3); got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError("q must be finite")
        if metadata is not None and not isinstance(metadata, Mapping):
            raise ValueError(f"metadata must be a dict or None; got {type(metadata).__name__}")
        temperature = _check_temperature(temperature)
        _check_boltzmann_finite(arr, temperature)
        arr.setflags(write=False)
        self.q = arr
        self.temperature = temperature
        self.metadata = {} if metadata is None else dict(metadata)
        self.n_actions = 3
        self.n_states = arr.shape[0]

    def with_temperature(self, temperature: float) -> GoalHoming:
        """The same Q-table at another temperature.

        Args:
            temperature: The new ``T``, checked as by the constructor.

        Returns:
            A new skill with the same table and metadata.

        Raises:
            ValueError: If ``temperature`` is not a finite real number ``> 0``, or is so small
                that ``Q/T`` overflows for this table.
        """
        return GoalHoming(self.q, temperature, self.metadata)

    def probabilities(self, state: int) -> np.ndarray:
        """``p(.|state)`` over (FWD, CW, CCW)."""
        s = check_integer("state", state, 0, self.q.shape[0])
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

        Raises:
            ValueError: If the metadata is not JSON-serialisable, or the table is larger than
                :func:`load_skill` reads (:data:`priorlab.skills.files.MAX_SKILL_STATES`).
        """
        return write_skill_file(path, np.asarray(self.q), self.temperature, self.metadata)


def load_skill(path: str | Path) -> GoalHoming:
    """Load a skill saved by :meth:`GoalHoming.save`; never unpickles, never opens a FIFO.

    The file is read by :func:`priorlab.skills.files.read_skill_file`, which checks its size,
    its unpacked size and each array's header against the caps of that module before any
    array is read; the table and temperature are then checked by :class:`GoalHoming`.

    Args:
        path: The ``.npz`` file.

    Returns:
        The skill, with its metadata.

    Raises:
        ValueError: If ``path`` is not a path (``None``, a number, bytes) or is empty;
            naming the file and the problem: it is missing, a folder, a FIFO or a dangling
            link; the system refuses to read it (a file of ``/proc``); over a cap; truncated
            or corrupt; not an ``.npz``; holds pickled objects; is not a priorlab skill file;
            or its table or temperature is refused by :class:`GoalHoming`.
    """
    contents = read_skill_file(path)
    try:
        return GoalHoming(contents.q, temperature=contents.temperature, metadata=contents.metadata)
    except ValueError as exc:
        raise ValueError(f"{Path(path)}: {exc}") from None
