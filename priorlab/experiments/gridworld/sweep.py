"""The grid-world experiment's settings as data: our config, the paper's agents and worlds.

:class:`GridConfig` holds every setting the paper leaves open (our choices, shared by both
agents); :data:`AGENTS` the paper's two agents (Sec. 4.2.1); :data:`PAPER_WORLDS` the sizes,
runs (Sec. 4.2.3) and budgets (ours) of its two worlds, which :func:`paper_world` reads from
``data/maps/``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from priorlab.checks import is_integer, is_real, renamed_fields
from priorlab.ecm.mixture import SELECTION_RULES, check_weights
from priorlab.envs.gridworld import map_path

#: The learner's own distributions ``p_0`` a config may choose.
P0_KINDS = ("greedy", "epsilon_greedy", "boltzmann")
#: When a run stops: at the certificate of an optimal greedy policy, or never.
STOP_RULES = ("certified", "never")
#: The fields of :class:`GridConfig` that must be real numbers (numpy's scalars pass; a bool,
#: a string or ``None`` does not).
_REAL_FIELDS = (
    "alpha",
    "gamma",
    "q0",
    "p0_epsilon",
    "p0_temperature",
    "rule_epsilon",
    "gh_temperature",
)
#: A bound on how far the learner's ``|Q|`` can move from ``|q0|`` in any run: the grid world's
#: rewards lie in ``[-1, 1]`` and ``alpha, gamma <= 1``, so one update raises ``max |Q|`` by at
#: most 1, and no run makes ``2**63`` updates (the visit counts are 64-bit integers).
Q_DRIFT_BOUND = 2.0**63
#: The fields that must be integers (``episode_cap`` and ``workers`` may also be ``None``).
_INT_FIELDS = ("eval_every", "eval_cap", "episode_cap", "gh_max_steps", "workers")


@renamed_fields(
    {
        "epsilon": "rule_epsilon: the ECM selection rule's epsilon, so that each epsilon says "
        "whose it is (the learner's own p_0 has p0_epsilon)"
    }
)
@dataclass(frozen=True)
class GridConfig:
    """Every setting of the grid-world experiment the paper leaves open, shared by TRA and SBA.

    Attributes:
        alpha: Step size of Eq. (1). 1 (our choice): the world is deterministic, so the newest
            target is exact; it also makes early stopping provably safe (package docstring).
        gamma: Discount factor; below 1 so that shorter paths are worth more (rewards are only
            +1 at G, -1 for a strike, 0 otherwise). With ``alpha = 1`` and ``q0 = 0`` every
            learned value is ``gamma ** k`` or a strike's ``-1 + gamma ** k``, whose order does
            not depend on ``gamma``: the learner's choices are the same for any ``gamma`` in
            ``(0, 1)``; only goal homing's Boltzmann probabilities change with it.
        q0: Initial Q-value. 0: nothing is known (the paper's "random walk" at first).
        p0: The learner's own distribution ``p_0^t(.|s)``: ``"greedy"`` (uniform over the
            actions of highest Q, so an unexplored state gives a uniform ``p_0``),
            ``"epsilon_greedy"`` (with ``p0_epsilon``) or ``"boltzmann"`` (GH's formula of
            Sec. 4.2.2 on the learner's own Q, temperature ``p0_temperature``).
        p0_epsilon: Epsilon of an epsilon-greedy ``p_0``; unused otherwise.
        p0_temperature: Temperature of a Boltzmann ``p_0``; unused otherwise. With
            ``p0 = "boltzmann"`` it must be at least ``(|q0| + 2**63) / 1.8e308`` (about
            ``5.1e-290`` for ``q0 = 0``; :data:`Q_DRIFT_BOUND`), so that ``Q/T`` cannot
            overflow in any run (NaN probabilities), as :class:`~priorlab.skills.GoalHoming`
            refuses a temperature too small for its table.
        rule: Selection rule of the ECM (Sec. 4.2.1): ``"epsilon_greedy"`` (the paper's
            epsilon-greedy on ``p_ECM``: the greedy action of ``p_ECM``, ties uniform, except
            with probability ``rule_epsilon`` a uniformly random action) or ``"sample"``.
        rule_epsilon: Epsilon of the ECM's epsilon-greedy rule (the paper does not give it;
            it was ``epsilon`` before, and that name is now an error naming this one). 0.5 (our
            choice, see the notebook): less leaves the tabula rasa agent stuck for millions of
            steps on a slightly longer path.
        eval_every: Learning steps between evaluations (the paper's 250).
        eval_cap: Step cap of one evaluation run; a run that does not reach G records the cap.
        episode_cap: Step cap of a learning episode (then replay, and restart at S), or
            ``None`` for none: an episode lasts until G.
        stop: ``"certified"`` stops a run once its greedy policy is certified optimal (safe
            with ``alpha = 1`` and ``q0 <= 0`` only; otherwise treated as ``"never"``);
            ``"never"`` runs the whole budget.
        gh_temperature: Temperature of the goal-homing skill (the paper's 1).
        gh_max_steps: Learning-step limit of goal-homing training.
        workers: Threads running independent runs at once (``None``: one per core, at most 8).

    Raises:
        ValueError: Naming the field that is not a number of its kind (a real number, or an
            integer where a count is meant; never a bool, a string or ``None`` unless allowed),
            is out of range, or is not one of its choices; or a Boltzmann ``p0_temperature``
            so small that ``Q/T`` could overflow.
    """

    alpha: float = 1.0
    gamma: float = 0.9
    q0: float = 0.0
    p0: str = "greedy"
    p0_epsilon: float = 0.0
    p0_temperature: float = 1.0
    rule: str = "epsilon_greedy"
    rule_epsilon: float = 0.5
    eval_every: int = 250
    eval_cap: int = 1000
    episode_cap: int | None = None
    stop: str = "certified"
    gh_temperature: float = 1.0
    gh_max_steps: int = 5_000_000
    workers: int | None = None

    def __post_init__(self) -> None:
        """Check every field: first its type, then its range or its choices."""
        for name in _REAL_FIELDS:
            value = getattr(self, name)
            if not is_real(value):
                raise ValueError(
                    f"{name} must be a real number; got {value!r} ({type(value).__name__})"
                )
        for name in _INT_FIELDS:
            value = getattr(self, name)
            if value is None and name in ("episode_cap", "workers"):
                continue
            if not is_integer(value):
                none = " or None" if name in ("episode_cap", "workers") else ""
                raise ValueError(
                    f"{name} must be an integer{none}; got {value!r} ({type(value).__name__})"
                )
        for name in ("alpha", "gamma"):
            value = getattr(self, name)
            if not 0.0 < value <= 1.0:
                raise ValueError(f"{name} must lie in (0, 1]; got {value}")
        for name in ("rule_epsilon", "p0_epsilon"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1]; got {value}")
        if not np.isfinite(self.q0):
            raise ValueError(f"q0 must be finite; got {self.q0}")
        if self.p0 not in P0_KINDS:
            raise ValueError(f"p0 must be one of {P0_KINDS}; got {self.p0!r}")
        if self.rule not in SELECTION_RULES:
            raise ValueError(f"rule must be one of {SELECTION_RULES}; got {self.rule!r}")
        if self.stop not in STOP_RULES:
            raise ValueError(f"stop must be one of {STOP_RULES}; got {self.stop!r}")
        for name in ("eval_every", "eval_cap", "gh_max_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")
        if self.episode_cap is not None and self.episode_cap < 1:
            raise ValueError(f"episode_cap must be >= 1 or None; got {self.episode_cap}")
        for name in ("p0_temperature", "gh_temperature"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0; got {value}")
        if self.p0 == "boltzmann":
            self._check_p0_temperature()
        if self.workers is not None and self.workers < 1:
            raise ValueError(f"workers must be >= 1 or None; got {self.workers}")

    def _check_p0_temperature(self) -> None:
        """Refuse a Boltzmann temperature at which ``Q/T`` could overflow in a run.

        The compiled and the readable loops build ``p_0`` from ``Q(s, .)/T`` (minus its
        largest entry, as :func:`~priorlab.skills.gridworld.boltzmann_distribution` does):
        finite for every ``|Q| <= |q0| + Q_DRIFT_BOUND`` exactly when that bound over ``T`` is.
        """
        peak = abs(float(self.q0)) + Q_DRIFT_BOUND
        if not math.isfinite(peak / float(self.p0_temperature)):  # no numpy warning
            raise ValueError(
                f"p0_temperature {self.p0_temperature!r} is too small: the learner's |Q| may "
                f"reach |q0| + 2**63 = {peak:g} in a run, and Q / T would overflow, so the "
                f"Boltzmann probabilities of p_0 would be NaN; use a temperature of at least "
                f"about {peak / sys.float_info.max:.3g}"
            )

    @property
    def stops_early(self) -> bool:
        """Whether runs stop at the certificate (only where it is provably safe)."""
        return self.stop == "certified" and self.alpha == 1.0 and self.q0 <= 0.0


@dataclass(frozen=True)
class AgentSpec:
    """One agent: which skills its ECM mixes and with which weights.

    Attributes:
        name: Display name (``"TRA"``, ``"SBA"``, ...).
        skills: Names of the skills, sources 1..N (``"OA"``, ``"GH"``, or any name in the
            ``extra_skills`` given to :func:`~priorlab.experiments.gridworld.run_experiment`).
        weights: ``w_0..w_N``; ``w_0`` is the learner's own distribution's weight.

    Raises:
        ValueError: If the weights are not one per source, negative, or all zero.
    """

    name: str
    skills: tuple[str, ...] = ()
    weights: tuple[float, ...] = (1.0,)

    def __post_init__(self) -> None:
        check_weights(self.weights, len(self.skills) + 1)


#: The paper's two agents: identical but for the ECM's skills (equal weights, our choice).
AGENTS = (
    AgentSpec("TRA", (), (1.0,)),
    AgentSpec("SBA", ("OA", "GH"), (1.0, 1.0, 1.0)),
)


@dataclass(frozen=True)
class WorldSpec:
    """One world of the experiment.

    Attributes:
        key: Name in the summary (``"10x10"``).
        map_text: The target world's map.
        homing_text: The homing world's map (Fig. 13), or ``None`` to derive it.
        runs: Independent runs per agent.
        budget: Learning steps per run, the same for every agent.
    """

    key: str
    map_text: str
    homing_text: str | None
    runs: int
    budget: int


#: Sizes, runs and budgets of the paper's two worlds (runs from Sec. 4.2.3; budgets ours).
PAPER_WORLDS = (("10x10", 30, 1_000_000), ("25x25", 20, 3_000_000))


def paper_world(size: str, runs: int, budget: int) -> WorldSpec:
    """The paper's world of ``size`` from ``data/maps/``, with its homing world (Fig. 13).

    Args:
        size: ``"10x10"`` or ``"25x25"``.
        runs: Independent runs per agent.
        budget: Learning steps per run.

    Returns:
        The world's spec.

    Raises:
        ValueError: If there is no map of that size.
    """
    return WorldSpec(
        size,
        map_path(f"gridworld-{size}").read_text(encoding="utf-8"),
        map_path(f"homing-{size}").read_text(encoding="utf-8"),
        runs,
        budget,
    )
