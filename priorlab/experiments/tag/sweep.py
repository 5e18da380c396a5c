"""The tag experiment's settings as data (Sec. 4.1.2): curricula, shared learning settings, seeds.

* :class:`Increment` is one step of a curriculum (who plays, how many games); a curriculum is a
  tuple of them: the paper's (:func:`paper_curriculum`, read from ``data/paper.json``), the
  *tabula rasa* baseline (:func:`tabula_rasa_curriculum`) and three-step variants
  (:func:`custom_curriculum`);
* :class:`LearningConfig` is what both methods share (learners, step sizes, exploration, the
  multiplexor's period), with the reason for each of our choices;
* :class:`TagExperimentConfig` is the whole experiment (game, learning, both curricula,
  evaluation games, seeds);
* the seeds: the open parameters were tuned on base seed :data:`TUNING_BASE_SEED`, the reported
  runs use :data:`EVALUATION_BASE_SEED`, trying things out uses :data:`EXPLORATION_BASE_SEED`;
* :data:`SENSITIVITY_POINTS` is the grid of :func:`priorlab.experiments.tag.sensitivity`, run
  on :data:`SENSITIVITY_SEEDS` seeds of base :data:`SENSITIVITY_BASE_SEED`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from priorlab.checks import MAX_RUNS, check_count, check_integer, check_real, is_integer
from priorlab.envs.tag import TagConfig
from priorlab.paper import paper_facts

__all__ = [
    "METHODS",
    "METHOD_LABELS",
    "TUNING_BASE_SEED",
    "EVALUATION_BASE_SEED",
    "EXPLORATION_BASE_SEED",
    "Increment",
    "paper_curriculum",
    "tabula_rasa_curriculum",
    "custom_curriculum",
    "LearningConfig",
    "TagExperimentConfig",
    "check_seeds",
    "SENSITIVITY_POINTS",
    "SENSITIVITY_BASE_SEED",
    "SENSITIVITY_SEEDS",
]

#: The two methods compared in Figs. 9 and 10.
METHODS = ("tabula_rasa", "incremental")
#: Method -> its name in tables and figures.
METHOD_LABELS = {"tabula_rasa": "tabula rasa", "incremental": "incremental"}


#: Base seed of the runs on which the Defender's and Runners' speeds, alpha and the multiplexor
#: period were chosen (``SeedSequence(0).spawn(4)``: 4 seeds).
TUNING_BASE_SEED = 0
#: Base seed of the reported experiment (``SeedSequence(100).spawn(seeds)``): seeds disjoint
#: from the tuning runs. ``priorlab reproduce tag --seed s`` uses base seed ``100 + s``.
EVALUATION_BASE_SEED = 100
#: Base seed for trying things out (notebook 03's curriculum widget): neither the tuning nor the
#: reported seeds, so that trial and error on them is not tuning on the reported seeds.
EXPLORATION_BASE_SEED = 200


@dataclass(frozen=True)
class Increment:
    """One step of a curriculum: a game setup and how many learning games to play in it.

    Attributes:
        n_runners: Runners in the game (1 or 2).
        defender: Whether the Defender plays.
        games: Learning games in this increment (>= 1).
    """

    n_runners: int
    defender: bool
    games: int

    def __post_init__(self) -> None:
        if self.n_runners not in (1, 2):
            raise ValueError(f"an increment has 1 or 2 Runners; got {self.n_runners!r}")
        if not isinstance(self.defender, bool):
            raise ValueError(f"defender must be True or False; got {self.defender!r}")
        if not is_integer(self.games) or self.games < 1:
            raise ValueError(
                f"games must be an integer >= 1 (to drop an increment, leave it out of the "
                f"curriculum, as custom_curriculum does for 0); got {self.games!r}"
            )


def paper_curriculum(scale: float = 1.0) -> tuple[Increment, ...]:
    """The paper's three increments (Sec. 4.1.2), read from ``data/paper.json``.

    Args:
        scale: Multiply every increment's games by this (at least 1 game each), for quick runs.

    Returns:
        ``(Increment(1, False, 100), Increment(1, True, 1900), Increment(2, True, 2000))``
        at ``scale = 1``.
    """
    return tuple(
        Increment(int(s["runners"]), bool(s["defender"]), max(1, round(s["games"] * scale)))
        for s in paper_facts("tag")["curriculum_games"]
    )


def tabula_rasa_curriculum(scale: float = 1.0) -> tuple[Increment, ...]:
    """The baseline (Sec. 4.1.2): all 4,000 games two Runners vs the Defender, no prior.

    Args:
        scale: Multiply the games by this (at least 1 game), for quick runs.

    Returns:
        ``(Increment(2, True, 4000),)`` at ``scale = 1``.
    """
    games = paper_facts("tag")["tabula_rasa_games"]
    return (Increment(2, True, max(1, round(games * scale))),)


@dataclass(frozen=True)
class LearningConfig:
    """What both methods share: the learners, their step sizes and exploration, the ECM period.

    Used unchanged for both methods. Unlike the paper's decisions, ``alpha`` and ``period``
    were chosen after learning runs, on seeds that are not the reported ones (see below).

    Attributes:
        alpha: Step size of each active bin's weight (Eq. (1) as a semi-gradient step). Our
            choice: 0.2, tuned after seeing results: the best of 0.05, 0.1, 0.2, 0.4 for the
            *tabula rasa* Runners on the 4 tuning seeds (:data:`TUNING_BASE_SEED`), so the
            baseline is not handicapped; ``Q(s, a)`` moves by up to 0.6 of the TD error (3
            active bins).
        gamma: Discount per 1-s step. Our choice: 0.95 (a score 9 steps away is worth 0.63).
        epsilon: Exploration rate of the learner's epsilon-greedy ``p_0`` while it is in control.
            Our choice: 0.1. Evaluation is greedy (epsilon = 0).
        w0: Initial weights (0: every action looks the same until learned).
        period: Multiplexor period (Sec. 3.2), in learning steps: the prior controller acts for
            ``period`` steps, then the learner for ``period`` steps, and so on (prior first). The
            paper does not give it. Our choice: 25 steps, tuned after seeing results: the best of
            1, 5, 10, 25, 100 for the incremental Runners on the 4 tuning seeds; it has no
            effect on tabula rasa (no prior), so this tuning favours the incremental method.

    Raises:
        ValueError: Naming the field that is not a number of its kind (a finite real number,
            or an integer for ``period``; never a bool, a string or ``None``) or is out of
            range: ``alpha`` and ``gamma`` in ``(0, 1]``, ``epsilon`` in ``[0, 1]``,
            ``period`` >= 1.
    """

    alpha: float = 0.2
    gamma: float = 0.95
    epsilon: float = 0.1
    w0: float = 0.0
    period: int = 25

    def __post_init__(self) -> None:
        """Check every field: first its type, then its range (the values are kept as given)."""
        check_real("alpha", self.alpha, 0.0, 1.0, low_open=True)
        check_real("gamma", self.gamma, 0.0, 1.0, low_open=True)
        check_real("epsilon", self.epsilon, 0.0, 1.0)
        check_real("w0", self.w0)
        check_integer("period", self.period, low=1)


def check_seeds(seeds: object) -> int:
    """The number of seeds of a tag experiment: an integer in ``1..MAX_RUNS``.

    Raises:
        ValueError: If ``seeds`` is not an integer, or lies outside ``1..MAX_RUNS``
            (:func:`~priorlab.checks.check_count`).
    """
    why = "each seed learns both methods' curricula and plays their evaluation games"
    return check_count("seeds", seeds, MAX_RUNS, why)


@dataclass(frozen=True)
class TagExperimentConfig:
    """The whole experiment of Sec. 4.1.

    Attributes:
        game: The game (players are set per increment).
        learning: Learners and ECM, shared by both methods.
        curriculum: The incremental method's increments (default: the paper's).
        baseline: The tabula rasa method's increments (default: the paper's single one).
        eval_games: Evaluation games per method and seed (the paper: 2,500).
        eval_setup: ``(n_runners, defender)`` of the evaluation games (the target task).
        seeds: Independent repetitions (the paper reports one; we use 10 to show the spread
            and test the difference over seeds). 20 would narrow the intervals over seeds by
            about a third but double the run time, past the notebook's and ``priorlab
            reproduce tag``'s budgets; ``--runs 20`` runs them.
        carry_weights: Whether a learner starts an increment from the previous increment's
            weights. Default ``False``: knowledge passes only through the multiplexor, as in
            Sec. 3.1-3.2 (the prior is a controller; its representation need not match).

    Raises:
        ValueError: Naming the field that is not of its kind (``game`` a :class:`TagConfig`,
            ``learning`` a :class:`LearningConfig`, the curricula non-empty sequences of
            :class:`Increment`, ``eval_games`` an integer >= 1, ``seeds`` one in ``1..MAX_RUNS``
            (:func:`check_seeds`), ``eval_setup`` a
            pair ``(1 or 2, bool)``, ``carry_weights`` a bool), or if the two methods do not
            end on the evaluation game's Runners.
    """

    game: TagConfig = field(default_factory=TagConfig)
    learning: LearningConfig = field(default_factory=LearningConfig)
    curriculum: tuple[Increment, ...] = field(default_factory=paper_curriculum)
    baseline: tuple[Increment, ...] = field(default_factory=tabula_rasa_curriculum)
    eval_games: int = field(default_factory=lambda: paper_facts("tag")["evaluation_games"])
    eval_setup: tuple[int, bool] = (2, True)
    seeds: int = 10
    carry_weights: bool = False

    def __post_init__(self) -> None:
        """Check every field: first its type, then its range."""
        for name, kind in (("game", TagConfig), ("learning", LearningConfig)):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise ValueError(
                    f"{name} must be a {kind.__name__}; got {value!r} ({type(value).__name__})"
                )
        for name in ("curriculum", "baseline"):
            value = getattr(self, name)
            incs = tuple(value) if isinstance(value, tuple | list) else ()
            if not incs or not all(isinstance(i, Increment) for i in incs):
                raise ValueError(f"{name} must be a non-empty sequence of Increment; got {value!r}")
            object.__setattr__(self, name, incs)
        check_integer("eval_games", self.eval_games, low=1)
        check_seeds(self.seeds)
        setup = self.eval_setup
        if (
            not isinstance(setup, tuple | list)
            or len(setup) != 2
            or not is_integer(setup[0])
            or setup[0] not in (1, 2)
            or not isinstance(setup[1], bool)
        ):
            raise ValueError(
                f"eval_setup must be a pair (n_runners 1 or 2, defender True or False); "
                f"got {setup!r}"
            )
        if not isinstance(self.carry_weights, bool):
            raise ValueError(
                f"carry_weights must be True or False; got {self.carry_weights!r} "
                f"({type(self.carry_weights).__name__})"
            )
        last = (self.curriculum[-1].n_runners, self.baseline[-1].n_runners)
        if last != (self.eval_setup[0], self.eval_setup[0]):
            raise ValueError(
                f"both methods must end on the evaluation game's {self.eval_setup[0]} Runner(s); "
                f"the last increments have {last}"
            )

    def methods(self) -> dict[str, tuple[Increment, ...]]:
        """Method name -> its increments.

        Returns:
            ``{"tabula_rasa": baseline, "incremental": curriculum}``.
        """
        return {"tabula_rasa": self.baseline, "incremental": self.curriculum}


def custom_curriculum(solo: int, vs_defender: int, two_runners: int) -> tuple[Increment, ...]:
    """A three-step curriculum like the paper's, with other game counts (0 drops a step).

    Args:
        solo: Games of one Runner alone.
        vs_defender: Games of one Runner vs the Defender.
        two_runners: Games of two Runners vs the Defender (the target task, >= 1).

    Returns:
        The increments with a positive number of games, in the paper's order.

    Raises:
        ValueError: If a count is negative or ``two_runners < 1``.
    """
    counts = (int(solo), int(vs_defender), int(two_runners))
    if min(counts) < 0 or counts[2] < 1:
        raise ValueError(f"game counts must be >= 0 and two_runners >= 1; got {counts}")
    setups = ((1, False), (1, True), (2, True))
    return tuple(Increment(n, d, g) for (n, d), g in zip(setups, counts, strict=True) if g > 0)


#: The sensitivity grid of ``reproduce_sensitivity``: (Defender speed, alpha) around our choice
#: (0.6, 0.2).
SENSITIVITY_POINTS = ((0.5, 0.2), (0.6, 0.2), (0.7, 0.2), (0.6, 0.1), (0.6, 0.4))
#: Base seed of the sensitivity grid (``SeedSequence(1000).spawn(seeds)`` at every point):
#: neither the tuning, the reported nor the exploration seeds.
SENSITIVITY_BASE_SEED = 1000
#: Seeds per point of the sensitivity grid (``priorlab reproduce tag --sensitivity-seeds``).
SENSITIVITY_SEEDS = 4
