"""The rules of the tag game (Sec. 4.1, Figs. 7-8): parameters, sensor, moves, outcomes.

The paper fixes the rewards, the tag radius (1 m), the out-of-bounds radius (10 m), the start
(Runners on a disc 10 m from the goal, the Defender on the goal), the end of a game (a Runner
scores or is tagged) and the sensor (Sec. 4.1.2, Fig. 8: distance and bearing of the goal, the
other Runner and the Defender, 8 rings x 8 wedges per object, 2^18 states). Everything else is
our choice, a field of :class:`TagConfig` with its reason in the field's docstring.

The geometry (sensor bins, moves, the Defender's policy, the rules) is written once, here, as
small compiled functions (``numba.njit``) that the Gymnasium environment
:class:`priorlab.envs.tag.TagGame` and the fast learning kernel of
:mod:`priorlab.experiments.tag.kernel` both call, so the two cannot disagree.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from priorlab.jit import njit

__all__ = [
    "TagConfig",
    "ABSENT",
    "BINS_PER_OBJECT",
    "N_OBJECTS",
    "OBJECTS",
    "OUTCOMES",
    "NONE",
    "SCORED",
    "TAGGED",
    "OUT",
    "REWARD_OF_OUTCOME",
    "ring_of",
    "wedge_of",
    "object_code",
    "sense",
    "state_index",
    "start_positions",
    "advance",
    "game_outcome",
]

#: The objects a Runner senses, in the order of its observation row (Sec. 4.1.2).
OBJECTS = ("goal", "other_runner", "defender")
#: Number of sensed objects.
N_OBJECTS = 3
#: Bins per object: 8 distance rings x 8 bearing wedges = 2^6 (Sec. 4.1.2).
BINS_PER_OBJECT = 64
#: Observation code of an object that is not in the game (its one-hot block is all zero).
ABSENT = BINS_PER_OBJECT

#: Per-Runner outcome codes of one step.
NONE, SCORED, TAGGED, OUT = 0, 1, 2, 3
#: Outcome code -> name.
OUTCOMES = ("none", "scored", "tagged", "out")


@dataclass(frozen=True)
class TagConfig:
    """Every parameter of the tag game; the paper gives some, we chose the rest (data/paper.json).

    Distances are in metres, times in seconds, bearings in the world frame (see ``n_wedges``).

    The values that the paper leaves open were first chosen from the game alone: a Runner that
    runs straight at the goal must (almost) never score against the Defender (hard), and a
    simple hand-written dodging Runner must score most of the time (winnable); see
    :func:`priorlab.experiments.tag.scripted_score_rates`. The speeds were then revised once
    after learning runs, as ``runner_speed`` and ``defender_speed`` say, in the same way for
    both learning methods; those runs used the tuning seeds (base seed 0), not the seeds of the
    reported experiment (base seed 100, ``priorlab.experiments.tag.EVALUATION_BASE_SEED``).

    Attributes:
        n_runners: Runners in the game, 1 or 2 (the curriculum's increments use 1 then 2).
        defender: Whether the Defender plays (the first increment has none).
        goal_radius: A Runner scores when it is within this distance of the goal (at the
            origin). Our choice: 1 m, the size of the tag radius, a robot-sized goal.
        tag_radius: A Runner is tagged within this distance of the Defender: 1 m (the paper).
        out_radius: A Runner farther than this from the goal is out: 10 m (the paper).
        start_radius: Runners start at uniformly random bearings on the circle of this radius
            around the goal: 10 m (the paper's "disc ten meters away from the goal"). A Runner
            on the circle that steps sideways or outward is out at once.
        runner_speed: Runner speed, m/s. Our choice: 1 m/s. (At 0.5 m/s, 100 solo games were
            too few for a Runner to learn to go for the goal, the paper's first increment.)
        defender_speed: Defender speed, m/s. Our choice: 0.6 m/s, 60% of the Runners': a
            Runner running straight in is always tagged (the Defender starts on the goal and
            meets it), a hand-written dodger scores in nearly every game
            (:func:`priorlab.experiments.tag.scripted_score_rates`). At 0.8 m/s the dodger still
            won most games, but after 4,000 learning games neither method's Runners scored in
            more than 1% of evaluation games (3 seeds), so the game was too hard to compare
            methods on.
        dt: Simulated time step, s: every robot moves once per step. Our choice: 1 s, so a
            Runner moves 1 m a step and needs 9 steps straight in from the start.
        max_time: Simulated time cap of a game, s. The paper has none; without one a Runner
            that learned only to stay inside the disc could play forever. A game that reaches
            the cap ends as a draw (reward 0, ``truncated``). Our choice: 200 s (200 steps).
        ring_edges: Inner radii of distance rings 1..7, m (ring 0 is ``[0, ring_edges[0])``,
            ring 7 is ``[ring_edges[6], inf)``); the same 8 rings for every object (Fig. 8).
            Our choice: fine near a robot, where dodging happens, coarse far away.
        n_wedges: Bearing wedges: 8 (the paper). Bearings are measured in the world frame
            (east = 0, counter-clockwise): the Runners are holonomic and keep a fixed
            orientation, so their omnidirectional camera's bearings are world bearings. Wedge
            ``k`` is centred on bearing ``k * 360 / n_wedges`` degrees.
        n_actions: Runner actions: move one step at ``runner_speed`` toward wedge centre
            ``k`` (the eight compass headings). Our choice: the action set matches the wedges,
            so "move toward the object in wedge k" is action ``k``.
    """

    n_runners: int = 2
    defender: bool = True
    goal_radius: float = 1.0
    tag_radius: float = 1.0
    out_radius: float = 10.0
    start_radius: float = 10.0
    runner_speed: float = 1.0
    defender_speed: float = 0.6
    dt: float = 1.0
    max_time: float = 200.0
    ring_edges: tuple[float, ...] = field(default=(1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0))
    n_wedges: int = 8
    n_actions: int = 8

    def __post_init__(self) -> None:
        if self.n_runners not in (1, 2):
            raise ValueError(f"n_runners must be 1 or 2; got {self.n_runners!r}")
        if not isinstance(self.defender, bool | np.bool_):
            raise ValueError(f"defender must be True or False; got {self.defender!r}")
        for name in (
            "goal_radius",
            "tag_radius",
            "out_radius",
            "start_radius",
            "runner_speed",
            "defender_speed",
            "dt",
            "max_time",
        ):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive finite number; got {value!r}")
        if self.start_radius > self.out_radius:
            raise ValueError(
                f"start_radius ({self.start_radius}) must not exceed out_radius "
                f"({self.out_radius}): Runners would start out of bounds"
            )
        if self.goal_radius >= self.start_radius:
            raise ValueError(
                f"goal_radius ({self.goal_radius}) must be below start_radius "
                f"({self.start_radius}): Runners would start in the goal"
            )
        if self.n_wedges != 8 or self.n_actions != 8:
            raise ValueError(
                "the sensor has 8 bearing wedges and the Runners 8 headings (Sec. 4.1.2); "
                f"got n_wedges={self.n_wedges}, n_actions={self.n_actions}"
            )
        edges = tuple(float(e) for e in self.ring_edges)
        if len(edges) != 7 or any(e <= 0 for e in edges) or list(edges) != sorted(set(edges)):
            raise ValueError(
                "ring_edges must be 7 increasing positive radii (8 rings, Sec. 4.1.2); "
                f"got {self.ring_edges!r}"
            )
        object.__setattr__(self, "ring_edges", edges)

    @property
    def max_steps(self) -> int:
        """Steps in a game that reaches ``max_time``."""
        return int(round(self.max_time / self.dt))

    @property
    def runner_step(self) -> float:
        """Distance a Runner moves in one step, m."""
        return self.runner_speed * self.dt

    @property
    def defender_step(self) -> float:
        """Distance the Defender moves in one step, m."""
        return self.defender_speed * self.dt

    def edges_array(self) -> np.ndarray:
        """``ring_edges`` as a float array (what the compiled functions take)."""
        return np.asarray(self.ring_edges, dtype=np.float64)

    def with_setup(self, n_runners: int, defender: bool) -> TagConfig:
        """The same game with another set of players (a curriculum increment)."""
        return replace(self, n_runners=n_runners, defender=defender)

    def as_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (for result rows and JSON)."""
        d = asdict(self)
        d["ring_edges"] = list(self.ring_edges)
        return d


@njit(cache=True)
def ring_of(distance: float, edges: np.ndarray) -> int:
    """Distance ring (0..7) of a distance: the number of ring edges it reaches (Fig. 8)."""
    ring = 0
    for e in edges:
        if distance >= e:
            ring += 1
    return ring


@njit(cache=True)
def wedge_of(dx: float, dy: float, n_wedges: int) -> int:
    """Bearing wedge of the direction ``(dx, dy)`` in the world frame.

    Wedge ``k`` is centred on bearing ``k * 2 pi / n_wedges`` (east = 0, counter-clockwise).

    A zero vector (an object exactly on the Runner) is given wedge 0.
    """
    width = 2.0 * math.pi / n_wedges
    k = int(math.floor(math.atan2(dy, dx) / width + 0.5))
    return k % n_wedges


@njit(cache=True)
def object_code(dx: float, dy: float, edges: np.ndarray, n_wedges: int) -> int:
    """Bin of an object seen at offset ``(dx, dy)``: ``ring * n_wedges + wedge`` (0..63)."""
    return ring_of(math.sqrt(dx * dx + dy * dy), edges) * n_wedges + wedge_of(dx, dy, n_wedges)


@njit(cache=True)
def sense(
    runners: np.ndarray,
    defender: np.ndarray,
    has_defender: bool,
    i: int,
    edges: np.ndarray,
    n_wedges: int,
    out: np.ndarray,
) -> None:
    """Runner ``i``'s observation (Sec. 4.1.2) into ``out``: goal, other Runner, Defender codes.

    Each code is a bin ``0..63`` (see :func:`object_code`) or :data:`ABSENT` for an object that is
    not in the game.

    Args:
        runners: Runner positions, shape ``(n_runners, 2)``.
        defender: Defender position, shape ``(2,)`` (ignored without a Defender).
        has_defender: Whether the Defender plays.
        i: Which Runner senses.
        edges: Ring edges (:meth:`TagConfig.edges_array`).
        n_wedges: Bearing wedges.
        out: Integer array of length 3, written in place.
    """
    x = runners[i, 0]
    y = runners[i, 1]
    out[0] = object_code(-x, -y, edges, n_wedges)
    out[1] = ABSENT
    for j in range(runners.shape[0]):
        if j != i:
            out[1] = object_code(runners[j, 0] - x, runners[j, 1] - y, edges, n_wedges)
    out[2] = ABSENT
    if has_defender:
        out[2] = object_code(defender[0] - x, defender[1] - y, edges, n_wedges)


def state_index(codes: np.ndarray) -> int:
    """The paper's state number ``0..2^18-1`` of a full observation (all three objects present).

    Args:
        codes: The three codes of one Runner's observation row.

    Returns:
        ``codes[0] * 64^2 + codes[1] * 64 + codes[2]``.

    Raises:
        ValueError: If an object is absent or a code is out of range.
    """
    c = [int(v) for v in np.asarray(codes).ravel()]
    if len(c) != N_OBJECTS or any(not 0 <= v < BINS_PER_OBJECT for v in c):
        raise ValueError(f"a state number needs three present objects with codes in 0..63; got {c}")
    return (c[0] * BINS_PER_OBJECT + c[1]) * BINS_PER_OBJECT + c[2]


@njit(cache=True)
def start_positions(rng: np.random.Generator, start_radius: float, runners: np.ndarray) -> None:
    """Place the Runners at uniform random bearings on the start circle (one draw per Runner)."""
    for i in range(runners.shape[0]):
        theta = 2.0 * math.pi * rng.random()
        runners[i, 0] = start_radius * math.cos(theta)
        runners[i, 1] = start_radius * math.sin(theta)


@njit(cache=True)
def advance(
    runners: np.ndarray,
    defender: np.ndarray,
    has_defender: bool,
    actions: np.ndarray,
    runner_step: float,
    defender_step: float,
    goal_radius: float,
    tag_radius: float,
    out_radius: float,
    n_wedges: int,
    outcome: np.ndarray,
) -> bool:
    """One time step of the game, in place; returns whether the game ended.

    Order within a step: (1) every Runner moves ``runner_step`` toward wedge centre
    ``actions[i]``; (2) a Runner within ``goal_radius`` of the goal has scored, one farther than
    ``out_radius`` is out; (3) the Defender moves ``defender_step`` straight at the Runner closest
    to the goal (the lower index on a tie; it stops on the Runner rather than overshoot) -- its
    fixed policy, pursuit of the most dangerous Runner; (4) a Runner that has not scored and is
    within ``tag_radius`` of the Defender is tagged. Runners pass through each other.

    Args:
        runners: Runner positions ``(n_runners, 2)``, updated.
        defender: Defender position ``(2,)``, updated (ignored without a Defender).
        has_defender: Whether the Defender plays.
        actions: One action ``0..n_wedges-1`` per Runner.
        runner_step: Runner move per step.
        defender_step: Defender move per step.
        goal_radius: Scoring distance.
        tag_radius: Tagging distance.
        out_radius: Out-of-bounds distance.
        n_wedges: Headings (= wedges).
        outcome: Per-Runner outcome code (:data:`NONE`, :data:`SCORED`, :data:`TAGGED`,
            :data:`OUT`), written.

    Returns:
        ``True`` if any Runner scored, was tagged or went out: the game is over.
    """
    width = 2.0 * math.pi / n_wedges
    n = runners.shape[0]
    for i in range(n):
        heading = actions[i] * width
        runners[i, 0] += runner_step * math.cos(heading)
        runners[i, 1] += runner_step * math.sin(heading)
    over = False
    closest = 0
    closest_d = math.inf
    for i in range(n):
        d = math.sqrt(runners[i, 0] * runners[i, 0] + runners[i, 1] * runners[i, 1])
        outcome[i] = NONE
        if d <= goal_radius:
            outcome[i] = SCORED
            over = True
        elif d > out_radius:
            outcome[i] = OUT
            over = True
        if d < closest_d:
            closest_d = d
            closest = i
    if has_defender:
        dx = runners[closest, 0] - defender[0]
        dy = runners[closest, 1] - defender[1]
        d = math.sqrt(dx * dx + dy * dy)
        if d > 0.0:
            move = min(defender_step, d)
            defender[0] += move * dx / d
            defender[1] += move * dy / d
        for i in range(n):
            if outcome[i] == SCORED:
                continue
            dx = runners[i, 0] - defender[0]
            dy = runners[i, 1] - defender[1]
            if math.sqrt(dx * dx + dy * dy) <= tag_radius:
                outcome[i] = TAGGED
                over = True
    return over


@njit(cache=True)
def game_outcome(outcome: np.ndarray) -> int:
    """A finished game's result: scored if any Runner scored, else tagged, else out, else none."""
    for code in (SCORED, TAGGED, OUT):
        for i in range(outcome.shape[0]):
            if outcome[i] == code:
                return code
    return NONE


#: Reward of each outcome (Sec. 4.1.1): +1 scoring, -1 tagged or out, 0 otherwise.
REWARD_OF_OUTCOME = np.array([0.0, 1.0, -1.0, -1.0])
