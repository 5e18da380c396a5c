"""Incremental learning with the multiplexor ECM: the robot tag game of Sec. 4.1 (Figs. 9, 10).

The paper's experiment, as data and functions:

* a *curriculum* is a tuple of :class:`Increment` (who plays, how many games). The paper's
  (Sec. 4.1.2, read from ``data/paper.json``): 100 games one Runner alone, 1,900 games one
  Runner vs the Defender, 2,000 games two Runners vs the Defender. Each increment's learned
  greedy controller is the prior knowledge of the next, through a two-source
  :class:`~priorlab.ecm.multiplexor.Multiplexor` (learner, prior);
* the *tabula rasa* baseline is the curriculum of one increment: 4,000 games two Runners vs
  the Defender, no prior (the multiplexor has the learner as its only source);
* both methods use the same learners (:class:`~priorlab.learners.linear_q.LinearQ`, one per
  Runner, own rewards), step sizes, exploration and number of games (:class:`LearningConfig`);
* after learning, 2,500 evaluation games with the greedy learned controllers give P(score), a
  Bernoulli parameter with a 95% Wilson interval (Fig. 9); the simulated time of the learning
  games is Fig. 10's "simulation days";
* the statistics that tell a result from luck are over *seeds* (each seed is a whole learning
  run, and single seeds' P(score) ranges widely): a Student-t interval of the mean over seeds
  per method, the paired difference with its interval, a sign test and a permutation test
  (:mod:`priorlab.stats`). The Wilson interval of the pooled games (our
  reading of the paper's intervals) only says how well the evaluation games pin down the seeds'
  average.

Seeds: the open parameters were tuned on base seed :data:`TUNING_BASE_SEED`; the reported runs
use base seed :data:`EVALUATION_BASE_SEED`, disjoint from them.

:func:`run_experiment` returns a tidy DataFrame (one row per method x seed);
:func:`summarize`, :func:`figure_9` and :func:`figure_10` read it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from priorlab.ecm.multiplexor import Multiplexor
from priorlab.envs.tag import (
    BINS_PER_OBJECT,
    N_OBJECTS,
    NONE,
    OUT,
    SCORED,
    TAGGED,
    TagConfig,
    TagGame,
    game_outcome,
    wedge_of,
)
from priorlab.experiments.common import Progress, ReproduceOptions, map_in_threads, quiet
from priorlab.io import ensure_dir, write_csv, write_figure, write_json
from priorlab.learners.linear_q import LinearQ, active_bins
from priorlab.paper import paper_facts
from priorlab.sampling import categorical
from priorlab.stats import paired_permutation_test, sign_test, t_interval

__all__ = [
    "Increment",
    "LearningConfig",
    "TagExperimentConfig",
    "paper_curriculum",
    "tabula_rasa_curriculum",
    "wilson_interval",
    "play_games",
    "play_games_reference",
    "run_curriculum",
    "evaluate",
    "run_experiment",
    "summarize",
    "figure_9",
    "figure_10",
    "reproduce",
    "report_section",
    "straight_in",
    "dodger",
    "scripted_score_rates",
    "custom_curriculum",
    "quick_comparison",
    "show_quick_comparison",
    "run_method",
    "compare_curriculum",
    "figure_curriculum",
    "SENSITIVITY_POINTS",
    "sensitivity",
    "sensitivity_table",
    "figure_sensitivity",
    "METHODS",
    "TUNING_BASE_SEED",
    "EVALUATION_BASE_SEED",
    "EXPLORATION_BASE_SEED",
    "main",
]

#: The two methods compared in Figs. 9 and 10.
METHODS = ("tabula_rasa", "incremental")
#: Inputs of a Runner's perceptron: 3 objects x 64 bins.
N_FEATURES = N_OBJECTS * BINS_PER_OBJECT
#: z of a two-sided 95% interval.
Z95 = 1.959963984540054
_SECONDS_PER_DAY = 86400.0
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
        if isinstance(self.games, bool) or not isinstance(self.games, int) or self.games < 1:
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
    """The baseline (Sec. 4.1.2): all 4,000 games two Runners vs the Defender, no prior."""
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
    """

    alpha: float = 0.2
    gamma: float = 0.95
    epsilon: float = 0.1
    w0: float = 0.0
    period: int = 25

    def __post_init__(self) -> None:
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must lie in (0, 1]; got {self.alpha}")
        if not 0.0 < self.gamma <= 1.0:
            raise ValueError(f"gamma must lie in (0, 1]; got {self.gamma}")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must lie in [0, 1]; got {self.epsilon}")
        if not math.isfinite(self.w0):
            raise ValueError(f"w0 must be finite; got {self.w0}")
        if isinstance(self.period, bool) or not isinstance(self.period, int) or self.period < 1:
            raise ValueError(f"period must be an integer >= 1; got {self.period!r}")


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
        for name in ("curriculum", "baseline"):
            incs = tuple(getattr(self, name))
            if not incs or not all(isinstance(i, Increment) for i in incs):
                raise ValueError(f"{name} must be a non-empty sequence of Increment")
            object.__setattr__(self, name, incs)
        if isinstance(self.eval_games, bool) or int(self.eval_games) < 1:
            raise ValueError(f"eval_games must be >= 1; got {self.eval_games!r}")
        if isinstance(self.seeds, bool) or int(self.seeds) < 1:
            raise ValueError(f"seeds must be >= 1; got {self.seeds!r}")
        last = (self.curriculum[-1].n_runners, self.baseline[-1].n_runners)
        if last != (self.eval_setup[0], self.eval_setup[0]):
            raise ValueError(
                f"both methods must end on the evaluation game's {self.eval_setup[0]} Runner(s); "
                f"the last increments have {last}"
            )

    def methods(self) -> dict[str, tuple[Increment, ...]]:
        """Method name -> its increments."""
        return {"tabula_rasa": self.baseline, "incremental": self.curriculum}


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval for a Bernoulli parameter from ``k`` successes in ``n`` trials.

    ``(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`` with ``p = k/n``.

    Raises:
        ValueError: If ``n < 1`` or ``k`` is not in ``0..n``.
    """
    if int(n) < 1 or not 0 <= int(k) <= int(n):
        raise ValueError(f"need 0 <= k <= n and n >= 1; got k={k}, n={n}")
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


# ---------------------------------------------------------------------------------------------
# Playing games: the fast kernel and the readable reference, same numbers for the same rng.


def _geometry(game: TagConfig) -> np.ndarray:
    return np.array(
        [
            game.start_radius,
            game.runner_step,
            game.defender_step,
            game.goal_radius,
            game.tag_radius,
            game.out_radius,
        ]
    )


def play_games(
    rng: np.random.Generator,
    game: TagConfig,
    w: np.ndarray,
    priors: np.ndarray | None,
    n_games: int,
    learning: LearningConfig,
    learn: bool,
    t0: int = 0,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Play games with the compiled kernel (fast form of :func:`play_games_reference`).

    Args:
        rng: Random generator.
        game: The game, with its players.
        w: Learner weights ``(n_runners, n_actions, n_features)``, updated if ``learn``.
        priors: Prior controllers' weights ``(n_priors, n_runners, n_actions, n_features)``,
            or ``None`` (tabula rasa, or evaluation).
        n_games: Games to play.
        learning: Step sizes, exploration and multiplexor period.
        learn: Learn through the multiplexor, or evaluate greedily.
        t0: Learning step of the first step.

    Returns:
        ``(outcomes, steps, t)``: per-game outcome codes and lengths, and the learning step
        reached.
    """
    from priorlab.experiments.tag.kernel import play_games as kernel

    n_r = game.n_runners
    if w.shape != (n_r, game.n_actions, N_FEATURES):
        raise ValueError(f"w must have shape {(n_r, game.n_actions, N_FEATURES)}; got {w.shape}")
    if priors is None:
        priors = np.zeros((0, n_r, game.n_actions, N_FEATURES))
    if priors.shape[1:] != w.shape:
        raise ValueError(f"priors must have shape (n_priors, *{w.shape}); got {priors.shape}")
    mux = _multiplexor(priors.shape[0], learning.period)
    outcomes = np.zeros(n_games, dtype=np.int64)
    steps = np.zeros(n_games, dtype=np.int64)
    t = kernel(
        rng,
        int(n_games),
        n_r,
        game.defender,
        _geometry(game),
        game.max_steps,
        game.edges_array(),
        game.n_wedges,
        w,
        np.ascontiguousarray(priors),
        np.asarray(mux.periods, dtype=np.int64),
        mux.start,
        int(t0),
        learning.epsilon if learn else 0.0,
        learning.alpha,
        learning.gamma,
        bool(learn),
        outcomes,
        steps,
    )
    return outcomes, steps, int(t)


def _multiplexor(n_priors: int, period: int) -> Multiplexor:
    """The ECM of a method: the learner and ``n_priors`` prior controllers, ``period`` each."""
    return Multiplexor(periods=[period] * (1 + n_priors))


def play_games_reference(
    rng: np.random.Generator,
    game: TagConfig,
    learners: Sequence[LinearQ],
    priors: Sequence[Sequence[LinearQ]],
    n_games: int,
    learning: LearningConfig,
    learn: bool,
    t0: int = 0,
    record: list[np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Play games step by step with the environment, the learners and the multiplexor.

    The readable form of the experiment's loop: each step, every Runner senses, the
    multiplexor hands control to the learner (epsilon-greedy ``p_0``) or to a prior controller
    (greedy), one action is drawn per Runner, the game moves, and each Runner's learner takes its
    own reward into Eq. (1). In evaluation (``learn=False``) the learners act greedily alone.

    Args:
        rng: Random generator (the environment draws its starts from it too).
        game: The game, with its players.
        learners: One :class:`LinearQ` per Runner.
        priors: Per prior source, one greedy controller (a :class:`LinearQ`) per Runner.
        n_games: Games to play.
        learning: Step sizes, exploration and multiplexor period.
        learn: Learn, or evaluate greedily.
        t0: Learning step of the first step.
        record: If given, each game's positions are appended, shape ``(steps + 1, n_objects, 2)``
            (Runners, then the Defender if any).

    Returns:
        ``(outcomes, steps, t)`` as :func:`play_games`.
    """
    env = TagGame(game)
    env.np_random = rng
    mux = _multiplexor(len(priors), learning.period)
    epsilon = learning.epsilon if learn else 0.0
    outcomes = np.zeros(n_games, dtype=np.int64)
    steps = np.zeros(n_games, dtype=np.int64)
    t = t0
    for g in range(n_games):
        obs, _ = env.reset()
        frames = [_positions(env)]
        active = [active_bins(row) for row in obs]
        over = truncated = False
        while not (over or truncated):
            actions = []
            for i, learner in enumerate(learners):
                p0 = learner.distribution(active[i], epsilon)
                if learn:
                    p = np.stack([p0] + [src[i].distribution(active[i], 0.0) for src in priors])
                    actions.append(mux.select(rng, p, t))
                else:
                    actions.append(categorical(rng, p0))
            obs, _, over, truncated, info = env.step(np.array(actions))
            frames.append(_positions(env))
            active_next = [active_bins(row) for row in obs]
            if learn:
                for i, learner in enumerate(learners):
                    learner.update(active[i], actions[i], info["rewards"][i], active_next[i], over)
                t += 1
            active = active_next
        outcomes[g] = game_outcome(info["outcomes"]) if over else NONE
        steps[g] = env.steps
        if record is not None:
            record.append(np.array(frames))
    return outcomes, steps, t


def _positions(env: TagGame) -> np.ndarray:
    if env.config.defender:
        return np.vstack([env.runners, env.defender[None, :]])
    return env.runners.copy()


# ---------------------------------------------------------------------------------------------
# The curriculum and the evaluation.


def run_curriculum(
    rng: np.random.Generator,
    increments: Sequence[Increment],
    game: TagConfig,
    learning: LearningConfig,
    carry_weights: bool = False,
) -> tuple[np.ndarray, pd.DataFrame]:
    """Learn through a curriculum; each increment's greedy controller is the next one's prior.

    Increment 1 has no prior (its multiplexor has the learner alone). Increment ``k + 1``'s
    multiplexor alternates between a fresh learner (or the carried-over weights, with
    ``carry_weights``) and increment ``k``'s learned weights used greedily. A Runner of the
    next increment that has no counterpart (one Runner -> two) gets Runner 0's controller.

    Args:
        rng: Random generator.
        increments: The curriculum.
        game: The game's parameters (the players are set per increment).
        learning: Learners and ECM.
        carry_weights: Start each increment from the previous weights instead of zero.

    Returns:
        The final learners' weights ``(n_runners, n_actions, n_features)`` and a DataFrame with
        one row per increment: ``increment, n_runners, defender, games, steps, sim_seconds,
        scored, tagged, out, draws`` (outcomes of the learning games).
    """
    if not increments:
        raise ValueError("a curriculum needs at least one increment")
    rows = []
    prior: np.ndarray | None = None
    for k, inc in enumerate(increments):
        g = game.with_setup(inc.n_runners, inc.defender)
        shape = (inc.n_runners, g.n_actions, N_FEATURES)
        if prior is None:
            w = np.full(shape, learning.w0)
            priors = None
        else:
            prior = prior[[min(i, prior.shape[0] - 1) for i in range(inc.n_runners)]]
            w = prior.copy() if carry_weights else np.full(shape, learning.w0)
            priors = prior[None]
        outcomes, steps, _ = play_games(rng, g, w, priors, inc.games, learning, learn=True)
        rows.append(
            {
                "increment": k + 1,
                "n_runners": inc.n_runners,
                "defender": inc.defender,
                "games": inc.games,
                "steps": int(steps.sum()),
                "sim_seconds": float(steps.sum() * g.dt),
                "scored": int(np.sum(outcomes == SCORED)),
                "tagged": int(np.sum(outcomes == TAGGED)),
                "out": int(np.sum(outcomes == OUT)),
                "draws": int(np.sum(outcomes == NONE)),
            }
        )
        prior = w
    return w, pd.DataFrame(rows)


def evaluate(
    rng: np.random.Generator, game: TagConfig, w: np.ndarray, n_games: int
) -> dict[str, int]:
    """Play ``n_games`` games with the greedy learned controllers ``w``; count the outcomes.

    Returns:
        ``{"games", "scored", "tagged", "out", "draws", "steps"}``.
    """
    outcomes, steps, _ = play_games(rng, game, w, None, n_games, LearningConfig(), learn=False)
    return {
        "games": int(n_games),
        "scored": int(np.sum(outcomes == SCORED)),
        "tagged": int(np.sum(outcomes == TAGGED)),
        "out": int(np.sum(outcomes == OUT)),
        "draws": int(np.sum(outcomes == NONE)),
        "steps": int(steps.sum()),
    }


def _run_seed(config: TagExperimentConfig, seed: int, seq: np.random.SeedSequence) -> list[dict]:
    """Both methods on one seed: learn, then evaluate on common evaluation starts."""
    learn_seq, eval_seq = seq.spawn(2)
    return [
        _method_row(config, method, increments, seed, learn_seq, eval_seq)
        for method, increments in config.methods().items()
    ]


def _method_row(
    config: TagExperimentConfig,
    method: str,
    increments: tuple[Increment, ...],
    seed: int,
    learn_seq: np.random.SeedSequence,
    eval_seq: np.random.SeedSequence,
) -> dict:
    """One method on one seed (a row of :func:`run_experiment`), from the seed's two streams."""
    eval_game = config.game.with_setup(*config.eval_setup)
    rng = np.random.default_rng(learn_seq)
    w, log = run_curriculum(rng, increments, config.game, config.learning, config.carry_weights)
    result = evaluate(np.random.default_rng(eval_seq), eval_game, w, config.eval_games)
    k, n = result["scored"], result["games"]
    low, high = wilson_interval(k, n)
    return {
        "method": method,
        "seed": seed,
        "p_score": k / n,
        "ci_low": low,
        "ci_high": high,
        "eval_games": n,
        "eval_scored": k,
        "eval_tagged": result["tagged"],
        "eval_out": result["out"],
        "eval_draws": result["draws"],
        "learning_games": int(log["games"].sum()),
        "learning_steps": int(log["steps"].sum()),
        "learning_sim_days": float(log["sim_seconds"].sum()) / _SECONDS_PER_DAY,
        "learning_scored": int(log["scored"].sum()),
    }


def run_experiment(
    config: TagExperimentConfig | None = None,
    seed: int = EVALUATION_BASE_SEED,
    progress: Progress = quiet,
    workers: int = 2,
) -> pd.DataFrame:
    """Run both methods on ``config.seeds`` seeds (threads: the kernel releases the GIL).

    Args:
        config: The experiment (default: the paper's curriculum, our game).
        seed: Base seed; seed ``i`` uses ``SeedSequence(seed).spawn(seeds)[i]``. Default
            :data:`EVALUATION_BASE_SEED`, not the tuning seeds.
        progress: Called once per finished seed.
        workers: Threads.

    Returns:
        One row per method x seed: ``method, seed, p_score, ci_low, ci_high, eval_games,
        eval_scored, eval_tagged, eval_out, eval_draws, learning_games, learning_steps,
        learning_sim_days, learning_scored``.
    """
    config = config if config is not None else TagExperimentConfig()
    if int(seed) < 0 or int(workers) < 1:
        raise ValueError(f"seed must be >= 0 and workers >= 1; got {seed}, {workers}")
    seqs = np.random.SeedSequence(int(seed)).spawn(config.seeds)
    _warm_up()
    rows: list[dict] = []
    for seed_rows in map_in_threads(
        lambda job: _run_seed(config, *job),
        enumerate(seqs),
        int(workers),
        on_result=lambda i, _: progress(f"tag: seed {i + 1}/{config.seeds} done"),
    ):
        rows.extend(seed_rows)
    return pd.DataFrame(rows)


def _warm_up() -> None:
    """Compile the kernel once (from the on-disk cache when present) before threads use it."""
    game = TagConfig(n_runners=1, max_time=2.0)
    play_games(
        np.random.default_rng(0),
        game,
        np.zeros((1, 8, N_FEATURES)),
        np.zeros((1, 1, 8, N_FEATURES)),
        1,
        LearningConfig(),
        learn=True,
    )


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


def quick_comparison(
    curriculum: Sequence[Increment],
    period: int | None = None,
    seeds: int = 2,
    eval_games: int = 500,
    seed: int = 0,
) -> dict[str, Any]:
    """A smaller experiment: ``curriculum`` vs tabula rasa with as many games (for widgets).

    Args:
        curriculum: The incremental method's increments.
        period: Multiplexor period (default: :class:`LearningConfig`'s).
        seeds: Seeds.
        eval_games: Evaluation games per method and seed.
        seed: Base seed.

    Returns:
        :func:`summarize` of the run.
    """
    curriculum = tuple(curriculum)
    learning = LearningConfig() if period is None else LearningConfig(period=int(period))
    total = sum(i.games for i in curriculum)
    config = TagExperimentConfig(
        learning=learning,
        curriculum=curriculum,
        baseline=(Increment(2, True, total),),
        eval_games=int(eval_games),
        seeds=int(seeds),
    )
    return summarize(run_experiment(config, seed=seed))


def show_quick_comparison(
    solo: int = 100, vs_defender: int = 1900, two_runners: int = 2000, period: int = 25
) -> None:
    """Run :func:`quick_comparison` on :func:`custom_curriculum` and print P(score) (the widget).

    It returns nothing, so that a widget's Run button shows only the printed lines; call
    :func:`quick_comparison` for the numbers.

    Args:
        solo: Games of one Runner alone.
        vs_defender: Games of one Runner vs the Defender.
        two_runners: Games of two Runners vs the Defender.
        period: Multiplexor period.
    """
    start = time.perf_counter()
    s = quick_comparison(custom_curriculum(solo, vs_defender, two_runners), period=period)
    for m in METHODS:
        low, high = s[m]["ci95"]
        print(
            f"{_LABELS[m]:12s} P(score) = {s[m]['p_score']:.3f}  "
            f"(Wilson CI of the pooled games [{low:.3f}, {high:.3f}])"
        )
    d = s["difference"]
    print(
        f"better in {d['better_seeds']} of {d['seeds']} seeds; with {d['seeds']} seeds only a "
        f"large difference is more than luck ({time.perf_counter() - start:.1f} s)"
    )


def run_method(
    increments: Sequence[Increment],
    method: str = "incremental",
    config: TagExperimentConfig | None = None,
    seed: int = EVALUATION_BASE_SEED,
    workers: int = 2,
) -> pd.DataFrame:
    """One method of :func:`run_experiment` alone, on the same seeds and random streams.

    Seed ``i`` learns and is evaluated on the very streams it has in :func:`run_experiment`
    with the same ``config`` and ``seed``, so these rows are the ones ``run_experiment`` gives
    the method when ``increments`` is its curriculum; and because ``SeedSequence(seed).spawn``
    hands out its children in order, ``config.seeds = 4`` runs the first four of the ten
    reported seeds.

    Args:
        increments: The method's curriculum (it must end on ``config.eval_setup``'s Runners).
        method: ``"incremental"`` or ``"tabula_rasa"``: the label of the rows (and which of
            ``config``'s two curricula ``increments`` replaces).
        config: The experiment (default: :class:`TagExperimentConfig`'s defaults).
        seed: Base seed, as in :func:`run_experiment`.
        workers: Threads.

    Returns:
        One row per seed, with the columns of :func:`run_experiment`.

    Raises:
        ValueError: If ``method`` is not one of :data:`METHODS` or ``increments`` is not a
            curriculum ``config`` accepts.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}; got {method!r}")
    config = config if config is not None else TagExperimentConfig()
    field_name = "curriculum" if method == "incremental" else "baseline"
    config = replace(config, **{field_name: tuple(increments)})
    if int(seed) < 0 or int(workers) < 1:
        raise ValueError(f"seed must be >= 0 and workers >= 1; got {seed}, {workers}")
    increments = config.methods()[method]
    seqs = np.random.SeedSequence(int(seed)).spawn(config.seeds)
    _warm_up()
    rows = map_in_threads(
        lambda job: _method_row(config, method, increments, job[0], *job[1].spawn(2)),
        enumerate(seqs),
        int(workers),
    )
    return pd.DataFrame(rows)


@lru_cache(maxsize=128)
def _cached_method(
    increments: tuple[Increment, ...],
    method: str,
    learning: LearningConfig,
    seeds: int,
    eval_games: int,
    seed: int,
) -> pd.DataFrame:
    """:func:`run_method` on the default game, cached (callers must not modify the rows)."""
    config = TagExperimentConfig(learning=learning, eval_games=eval_games, seeds=seeds)
    return run_method(increments, method, config, seed)


def compare_curriculum(
    curriculum: Sequence[Increment],
    period: int | None = None,
    seeds: int = 10,
    eval_games: int | None = None,
    seed: int = EVALUATION_BASE_SEED,
) -> pd.DataFrame:
    """``curriculum`` against tabula rasa with as many games: the notebook's experiment, rows.

    :func:`run_experiment` with :class:`TagExperimentConfig`'s defaults (our game and learners,
    2,500 evaluation games, 10 seeds of :data:`EVALUATION_BASE_SEED`), except that
    ``curriculum`` is the incremental method and ``Increment(2, True, games)`` is tabula rasa,
    ``games`` being the curriculum's total. Each method's rows are cached (in this process, per
    curriculum, period, seeds, evaluation games and base seed): asking again costs nothing, and
    tabula rasa runs once for every curriculum of the same total (the period does not change it:
    with no prior the multiplexor has the learner alone).

    Args:
        curriculum: The incremental method's increments (the last one two Runners).
        period: Multiplexor period (default: :class:`LearningConfig`'s).
        seeds: The first ``seeds`` of the reported seeds.
        eval_games: Evaluation games per method and seed (default: the paper's 2,500).
        seed: Base seed.

    Returns:
        The rows of :func:`run_experiment` (read them with :func:`summarize`,
        :func:`figure_curriculum`).

    Raises:
        ValueError: If the curriculum, period or counts are not valid.
    """
    curriculum = tuple(curriculum)
    if not curriculum or not all(isinstance(i, Increment) for i in curriculum):
        raise ValueError("a curriculum is a non-empty sequence of Increment")
    learning = LearningConfig() if period is None else LearningConfig(period=int(period))
    if eval_games is None:
        eval_games = paper_facts("tag")["evaluation_games"]
    if isinstance(seeds, bool) or int(seeds) < 1 or int(eval_games) < 1:
        raise ValueError(f"seeds and eval_games must be >= 1; got {seeds}, {eval_games}")
    key = (int(seeds), int(eval_games), int(seed))
    total = sum(i.games for i in curriculum)
    baseline = _cached_method((Increment(2, True, total),), "tabula_rasa", LearningConfig(), *key)
    mine = _cached_method(curriculum, "incremental", learning, *key)
    return pd.concat([baseline, mine], ignore_index=True)


def figure_curriculum(rows: pd.DataFrame, title: str | None = None):
    """A curriculum against tabula rasa, seed by seed (the widget's figure).

    Left: P(score) of each method, one dot per seed, each seed's two methods joined by a line,
    and the mean with its 95% t interval over seeds. Right: the paired differences curriculum -
    tabula rasa, one dot per seed, with their mean and 95% t interval: the comparison to read.

    Args:
        rows: Rows of :func:`compare_curriculum` (or :func:`run_experiment`), two seeds or more.
        title: The figure's title.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    summary = summarize(rows)
    pivot = rows.pivot(index="seed", columns="method", values="p_score")
    labels = {"tabula_rasa": "tabula rasa", "incremental": "curriculum"}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(7.0, 3.0), width_ratios=(1.6, 1.0))
    jitter = np.linspace(-0.1, 0.1, len(pivot))
    for j, (_, row) in enumerate(pivot.iterrows()):
        ax.plot([jitter[j], 1 + jitter[j]], row[list(METHODS)], color="0.6", lw=0.6)
    for x, method in enumerate(METHODS):
        s = summary[method]
        ax.bar(x, s["p_score"], color=_COLOURS[method], alpha=0.5, width=0.6)
        ax.plot(x + jitter, pivot[method], "o", color="k", ms=3)
        if s["p_score_ci95_seeds"] is not None:
            low, high = s["p_score_ci95_seeds"]
            ax.errorbar(
                x + 0.2,
                s["p_score"],
                [[s["p_score"] - low], [high - s["p_score"]]],
                color="k",
                capsize=4,
            )
    ax.set_xticks(range(len(METHODS)), [labels[m] for m in METHODS])
    ax.set_ylim(0, 1)
    ax.set_ylabel("P(score)")
    d = summary["difference"]
    diff = (pivot["incremental"] - pivot["tabula_rasa"]).to_numpy()
    bx.axhline(0.0, color="0.4", lw=0.8)
    bx.plot(np.linspace(-0.1, 0.1, len(diff)), diff, "o", color="k", ms=3, label="one seed")
    if d["ci95_seeds"] is not None:
        low, high = d["ci95_seeds"]
        colour = "tab:blue" if low > 0 else "tab:red" if high < 0 else "0.3"
        bx.errorbar(
            0.3,
            d["mean"],
            [[d["mean"] - low], [high - d["mean"]]],
            fmt="s",
            color=colour,
            capsize=4,
            label="mean, 95% t interval",
        )
    bx.set_xlim(-0.5, 0.8)
    bx.set_ylim(-1, 1)
    bx.set_xticks([])
    bx.set_ylabel("curriculum - tabula rasa")
    heading = f"better in {d['better_seeds']} of {d['seeds']} seeds"
    if d["ci95_seeds"] is not None:
        heading += f"\n95% t interval [{d['ci95_seeds'][0]:+.2f}, {d['ci95_seeds'][1]:+.2f}]"
    bx.set_title(heading, fontsize=9)
    bx.legend(loc="lower right", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


#: The sensitivity check of ``reproduce``: (Defender speed, alpha) around our choice (0.6, 0.2).
SENSITIVITY_POINTS = ((0.5, 0.2), (0.6, 0.2), (0.7, 0.2), (0.6, 0.1), (0.6, 0.4))


def sensitivity(
    points: Sequence[tuple[float, float]] = SENSITIVITY_POINTS,
    seeds: int = 4,
    eval_games: int = 500,
    seed: int = 1000,
    progress: Progress = quiet,
) -> pd.DataFrame:
    """Both methods at other Defender speeds and step sizes: how much hangs on our choices?

    Each point changes the game's ``defender_speed`` and both methods' ``alpha`` alike; the rest
    is the default experiment, with fewer seeds and evaluation games.

    Args:
        points: ``(defender_speed, alpha)`` pairs.
        seeds: Seeds per point.
        eval_games: Evaluation games per method and seed.
        seed: Base seed (default: not the main run's seeds).
        progress: Called once per point.

    Returns:
        The rows of :func:`run_experiment` with ``defender_speed`` and ``alpha`` columns added.
    """
    frames = []
    for speed, alpha in points:
        config = TagExperimentConfig(
            game=TagConfig(defender_speed=float(speed)),
            learning=LearningConfig(alpha=float(alpha)),
            eval_games=int(eval_games),
            seeds=int(seeds),
        )
        rows = run_experiment(config, seed=seed)
        rows.insert(0, "alpha", float(alpha))
        rows.insert(0, "defender_speed", float(speed))
        frames.append(rows)
        progress(f"tag: sensitivity, Defender {speed} m/s, alpha {alpha} done")
    return pd.concat(frames, ignore_index=True)


def sensitivity_table(rows: pd.DataFrame) -> pd.DataFrame:
    """Mean P(score) per point and method, and the seeds where incremental is better.

    Args:
        rows: Rows of :func:`sensitivity`.

    Returns:
        One row per ``(defender_speed, alpha)`` point.
    """
    out = []
    for (speed, alpha), r in rows.groupby(["defender_speed", "alpha"], sort=False):
        s = summarize(r)
        out.append(
            {
                "defender_speed": speed,
                "alpha": alpha,
                "tabula_rasa": s["tabula_rasa"]["p_score"],
                "incremental": s["incremental"]["p_score"],
                "incremental_better_seeds": s["incremental_better_seeds"],
                "seeds": s["incremental"]["seeds"],
            }
        )
    return pd.DataFrame(out)


def figure_sensitivity(rows: pd.DataFrame):
    """P(score) of both methods at each (Defender speed, alpha) point of :func:`sensitivity`.

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    table = sensitivity_table(rows)
    fig, ax = plt.subplots(figsize=(6.0, 3.4))
    x = np.arange(len(table))
    for k, method in enumerate(METHODS):
        ax.bar(
            x + (k - 0.5) * 0.38,
            table[method],
            width=0.38,
            color=_COLOURS[method],
            label=_LABELS[method],
        )
    labels = [f"D {r.defender_speed:g} m/s\nalpha {r.alpha:g}" for r in table.itertuples()]
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("P(score), mean over seeds")
    ax.set_ylim(0, 1)
    ax.set_title("How much hangs on the Defender's speed and the step size", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Analysis: DataFrame -> summary, figures.


def summarize(results: pd.DataFrame) -> dict[str, Any]:
    """The summary of :func:`run_experiment`'s rows (what ``summary.json`` holds).

    For each method: ``p_score`` (mean over seeds), ``ci95`` (Wilson interval of the pooled
    evaluation games, our reading of the paper's: how well the games pin down the seeds' average,
    *not* how much a new learning run would differ), ``p_score_ci95_seeds`` (Student-t 95%
    interval of the mean over seeds: the honest one), ``seeds``, ``learning_sim_days`` (mean
    over seeds) and its t interval, and the spread (``p_score_sd``, ``p_score_min``,
    ``p_score_max``, ``learning_sim_days_sd``). Then ``incremental_better_seeds`` (seeds where
    the incremental P(score) is above tabula rasa's) and ``difference``: the paired difference
    incremental - tabula rasa over seeds (``mean``, ``ci95_seeds``, ``t``, ``dof``,
    ``sign_test_p`` and ``permutation_p``, both one-sided), ``None`` entries with one seed.
    """
    out: dict[str, Any] = {}
    for method in METHODS:
        r = results[results["method"] == method]
        if r.empty:
            raise ValueError(f"results have no rows for method {method!r}")
        k, n = int(r["eval_scored"].sum()), int(r["eval_games"].sum())
        low, high = wilson_interval(k, n)
        several = len(r) > 1
        out[method] = {
            "p_score": float(r["p_score"].mean()),
            "ci95": [low, high],
            "p_score_ci95_seeds": list(t_interval(r["p_score"])[1:]) if several else None,
            "seeds": int(len(r)),
            "learning_sim_days": float(r["learning_sim_days"].mean()),
            "learning_sim_days_ci95_seeds": list(t_interval(r["learning_sim_days"])[1:])
            if several
            else None,
            "p_score_sd": float(r["p_score"].std(ddof=1)) if several else 0.0,
            "p_score_min": float(r["p_score"].min()),
            "p_score_max": float(r["p_score"].max()),
            "learning_sim_days_sd": float(r["learning_sim_days"].std(ddof=1)) if several else 0.0,
            "eval_games_pooled": n,
            "eval_tagged": int(r["eval_tagged"].sum()),
            "eval_out": int(r["eval_out"].sum()),
            "eval_draws": int(r["eval_draws"].sum()),
        }
    pivot = results.pivot(index="seed", columns="method", values="p_score")
    diff = (pivot["incremental"] - pivot["tabula_rasa"]).to_numpy()
    out["incremental_better_seeds"] = int(np.sum(diff > 0))
    out["difference"] = _paired_difference(diff)
    return out


def _paired_difference(diff: np.ndarray) -> dict[str, Any]:
    """Statistics of per-seed differences incremental - tabula rasa (see :func:`summarize`)."""
    n = int(diff.size)
    stats: dict[str, Any] = {
        "mean": float(diff.mean()),
        "ci95_seeds": None,
        "t": None,
        "dof": n - 1,
        "sign_test_p": float(sign_test(diff)),
        # exact for up to 20 seeds; above that 100,000 random sign flips from a fixed stream
        "permutation_p": float(paired_permutation_test(diff, rng=np.random.default_rng(0))),
        "better_seeds": int(np.sum(diff > 0)),
        "seeds": n,
    }
    if n > 1:
        sd = float(diff.std(ddof=1))
        stats["ci95_seeds"] = list(t_interval(diff)[1:])
        stats["t"] = float(diff.mean() / (sd / math.sqrt(n))) if sd > 0 else None
    return stats


_LABELS = {"tabula_rasa": "tabula rasa", "incremental": "incremental"}
_COLOURS = {"tabula_rasa": "tab:gray", "incremental": "tab:blue"}


def figure_9(results: pd.DataFrame, paper: dict[str, Any] | None = None):
    """Fig. 9: P(score) of each method: mean over seeds with its 95% t interval, seeds as dots.

    Each seed's two methods are joined by a thin line (the comparison is paired). The paper's
    numbers are one run with no interval given; they are drawn as red marks.

    Args:
        results: Rows of :func:`run_experiment`.
        paper: ``paper_facts("tag")`` (default: read it).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    paper = paper if paper is not None else paper_facts("tag")
    summary = summarize(results)
    pivot = results.pivot(index="seed", columns="method", values="p_score")
    fig, ax = plt.subplots(figsize=(5.2, 3.9))
    jitter = np.linspace(-0.12, 0.12, len(pivot))
    for j, (_, row) in enumerate(pivot.iterrows()):
        ax.plot(
            [0 + jitter[j], 1 + jitter[j]],
            [row["tabula_rasa"], row["incremental"]],
            color="0.6",
            lw=0.6,
            zorder=1,
        )
    for x, method in enumerate(METHODS):
        s = summary[method]
        mean = s["p_score"]
        ax.bar(x, mean, color=_COLOURS[method], alpha=0.6, width=0.6, zorder=0)
        ax.plot(
            x + jitter,
            pivot[method],
            "o",
            color="k",
            ms=3,
            zorder=2,
            label="one seed (lines pair seeds)" if x else None,
        )
        if s["p_score_ci95_seeds"] is not None:
            low, high = s["p_score_ci95_seeds"]
            ax.errorbar(
                x - 0.2,
                mean,
                yerr=[[mean - low], [high - mean]],
                color="k",
                capsize=5,
                lw=1.5,
                zorder=3,
                label="mean, 95% t interval over seeds" if x else None,
            )
        ax.plot(
            x + 0.38,
            paper["p_score"][method]["value"],
            "<",
            color="tab:red",
            ms=9,
            label="paper (one run, no interval given)" if x else None,
        )
    d = summary["difference"]
    note = f"incremental - tabula rasa: {d['mean']:+.3f}"
    if d["ci95_seeds"] is not None:
        note += f" [{d['ci95_seeds'][0]:+.3f}, {d['ci95_seeds'][1]:+.3f}]"
    note += f"\nbetter in {d['better_seeds']} of {d['seeds']} seeds, sign test p = "
    note += f"{d['sign_test_p']:.3f}"
    ax.text(0.98, 0.97, note, transform=ax.transAxes, ha="right", va="top", fontsize=7)
    ax.set_xticks(range(len(METHODS)), [_LABELS[m] for m in METHODS])
    ax.set_ylabel("P(score), greedy evaluation games")
    ax.set_ylim(0, 1)
    ax.set_title(f"Fig. 9: probability of scoring ({len(pivot)} seeds)", fontsize=10)
    ax.legend(loc="upper left", fontsize=7, bbox_to_anchor=(0.0, 0.86))
    fig.tight_layout()
    return fig


def figure_10(results: pd.DataFrame, paper: dict[str, Any] | None = None):
    """Fig. 10: simulated learning time of the 4,000 games, and the ratio beside the paper's.

    Left: our simulated days per method (seeds as dots). Our days are game steps x our time
    step; the paper's are its simulator's, whose speeds and rate it does not give, so the days
    themselves are not comparable. Right: the ratio tabula rasa / incremental, per seed and on
    average, beside the paper's ratio, the comparable number.

    Args:
        results: Rows of :func:`run_experiment`.
        paper: ``paper_facts("tag")`` (default: read it).

    Returns:
        The matplotlib Figure.
    """
    import matplotlib.pyplot as plt

    paper = paper if paper is not None else paper_facts("tag")
    days = results.pivot(index="seed", columns="method", values="learning_sim_days")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(7.0, 3.5), width_ratios=(2, 1.2))
    jitter = np.linspace(-0.15, 0.15, len(days))
    for x, method in enumerate(METHODS):
        ax.bar(x, days[method].mean(), color=_COLOURS[method], alpha=0.7, width=0.6)
        ax.plot(x + jitter, days[method], "o", color="k", ms=3, label="one seed" if x else None)
    ax.set_xticks(range(len(METHODS)), [_LABELS[m] for m in METHODS])
    ax.set_ylabel("simulated days of learning (ours)")
    ax.set_title("Our simulated learning time", fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    ax.text(
        0.98,
        0.80,
        "the paper's days are in its\nsimulator's units: not comparable",
        transform=ax.transAxes,
        ha="right",
        fontsize=7,
        color="0.3",
    )
    ratio = days["tabula_rasa"] / days["incremental"]
    paper_days = paper["learning_sim_days"]
    paper_ratio = paper_days["tabula_rasa"]["value"] / paper_days["incremental"]["value"]
    bx.plot(np.zeros(len(ratio)) + jitter, ratio, "o", color="k", ms=3, label="ours, one seed")
    bx.plot(
        [-0.25, 0.25], [ratio.mean()] * 2, color="tab:blue", lw=2, label=f"ours {ratio.mean():.2f}"
    )
    bx.plot(0.4, paper_ratio, "<", color="tab:red", ms=9, label=f"paper {paper_ratio:.2f}")
    bx.set_xlim(-0.5, 0.6)
    bx.set_ylim(0, max(float(ratio.max()), paper_ratio) * 1.3)
    bx.set_xticks([])
    bx.set_ylabel("days tabula rasa / days incremental")
    bx.set_title("The comparable number", fontsize=9)
    bx.legend(loc="lower center", fontsize=7)
    fig.suptitle("Fig. 10: simulated learning time of the 4,000 games", fontsize=10)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Hand-written Runners: how the game's open parameters were chosen (hard but winnable).


def straight_in(runners: np.ndarray, defender: np.ndarray, i: int, game: TagConfig) -> int:
    """A Runner that heads straight for the goal, ignoring the Defender."""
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


# ---------------------------------------------------------------------------------------------
# priorlab reproduce tag


def reproduce(
    out_dir: Path, options: ReproduceOptions, progress: Progress = quiet
) -> dict[str, Any]:
    """Run Sec. 4.1 (both methods, ``options.runs`` seeds, default 10) and write ``tag/``.

    Writes ``tag/results.csv`` (one row per method x seed), ``tag/figure_9.png``,
    ``tag/figure_10.png`` and ``tag/summary.json``. The base seed is
    ``EVALUATION_BASE_SEED + options.seed`` (default 100), so the default run's seeds are not
    the ones the open parameters were tuned on. The sensitivity grid (other Defender speeds
    and step sizes) is a separate run: ``python -m priorlab.experiments.tag --sensitivity OUT``
    (:func:`main`), so that ``priorlab reproduce tag`` stays short.

    Returns:
        The summary (see :func:`summarize`) and the configuration. Wall time goes to
        ``progress`` only, so that the files are the same for the same seed.
    """
    config = TagExperimentConfig()
    if options.runs is not None:
        config = replace(config, seeds=int(options.runs))
    base_seed = EVALUATION_BASE_SEED + int(options.seed)
    start = time.perf_counter()
    results = run_experiment(config, seed=base_seed, progress=progress)
    progress(f"tag: {config.seeds} seeds in {time.perf_counter() - start:.1f} s")
    folder = ensure_dir(Path(out_dir) / "tag")
    paper = paper_facts("tag")
    summary = summarize(results)
    summary["base_seed"] = base_seed
    summary["tuning_base_seed"] = TUNING_BASE_SEED
    summary["config"] = {
        "game": config.game.as_dict(),
        "learning": asdict(config.learning),
        "curriculum": [asdict(i) for i in config.curriculum],
        "baseline": [asdict(i) for i in config.baseline],
        "eval_games": int(config.eval_games),
        "carry_weights": config.carry_weights,
    }
    write_csv(folder / "results.csv", results)
    write_figure(folder / "figure_9.png", figure_9(results, paper))
    write_figure(folder / "figure_10.png", figure_10(results, paper))
    write_json(folder / "summary.json", summary)
    return summary


def reproduce_sensitivity(
    out_dir: Path, seeds: int = 4, seed: int = 1000, progress: Progress = quiet
) -> pd.DataFrame:
    """The sensitivity grid (:data:`SENSITIVITY_POINTS`), written to ``tag_sensitivity/``.

    Writes ``sensitivity.csv``, ``table.csv`` and ``figure_sensitivity.png``. About 10 s per
    point with 4 seeds on an idle 2-core machine.

    Args:
        out_dir: Output folder (``tag_sensitivity/`` is made in it).
        seeds: Seeds per point.
        seed: Base seed (default: neither the tuning nor the reported seeds).
        progress: Called once per point.

    Returns:
        The rows of :func:`sensitivity`.
    """
    sweep = sensitivity(SENSITIVITY_POINTS, seeds=seeds, seed=seed, progress=progress)
    folder = ensure_dir(Path(out_dir) / "tag_sensitivity")
    write_csv(folder / "sensitivity.csv", sweep)
    write_csv(folder / "table.csv", sensitivity_table(sweep))
    write_figure(folder / "figure_sensitivity.png", figure_sensitivity(sweep))
    return sweep


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m priorlab.experiments.tag --sensitivity OUT [--seeds N]``: the grid alone.

    Returns:
        The exit status (0).
    """
    import argparse

    from priorlab.experiments.common import StderrProgress

    parser = argparse.ArgumentParser(prog="python -m priorlab.experiments.tag")
    parser.add_argument("--sensitivity", type=Path, required=True, metavar="OUT")
    parser.add_argument("--seeds", type=int, default=4)
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be >= 1; got {args.seeds}")
    table = sensitivity_table(
        reproduce_sensitivity(args.sensitivity, seeds=args.seeds, progress=StderrProgress())
    )
    print(table.round(3).to_string(index=False))
    return 0


def _interval(v: list[float] | None, digits: int = 3) -> str:
    return "n/a" if v is None else f"[{v[0]:.{digits}f}, {v[1]:.{digits}f}]"


def _half(v: list[float] | None) -> float:
    return float("nan") if v is None else (v[1] - v[0]) / 2


def _p_value(p: float | None) -> str:
    return "n/a" if p is None else f"{p:.4f}"


def _overlap(a: list[float] | None, b: list[float] | None) -> bool | None:
    if a is None or b is None:
        return None
    return not (a[0] > b[1] or b[0] > a[1])


def report_section(summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """Markdown for ``report.md``: our Figs. 9 and 10 numbers beside the paper's (Sec. 4.1.3)."""
    tag = paper["tag"] if "tag" in paper else paper
    lines = [
        "## Sec. 4.1: incremental learning with the multiplexor (robot tag, Figs. 9-10)",
        "",
        "| method | P(score), ours (mean over seeds) | 95% t interval over seeds | "
        "95% Wilson CI (pooled games) | seed range | P(score), paper | sim. days, ours | "
        "sim. days, paper |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for method in METHODS:
        s = summary[method]
        lines.append(
            f"| {_LABELS[method]} | {s['p_score']:.4f} | {_interval(s.get('p_score_ci95_seeds'))} "
            f"| {_interval(s['ci95'], 4)} "
            f"| {s.get('p_score_min', float('nan')):.3f}-{s.get('p_score_max', float('nan')):.3f} "
            f"| {tag['p_score'][method]['value']} | {s['learning_sim_days']:.2f} "
            f"| {tag['learning_sim_days'][method]['value']} |"
        )
    tr, inc = summary["tabula_rasa"], summary["incremental"]
    seeds = inc["seeds"]
    ratio = inc["p_score"] / tr["p_score"] if tr["p_score"] > 0 else float("inf")
    paper_ratio = tag["p_score"]["incremental"]["value"] / tag["p_score"]["tabula_rasa"]["value"]
    days_ratio = tr["learning_sim_days"] / inc["learning_sim_days"]
    paper_days = tag["learning_sim_days"]
    paper_days_ratio = paper_days["tabula_rasa"]["value"] / paper_days["incremental"]["value"]
    d = summary.get("difference", {})
    seeds_overlap = _overlap(inc.get("p_score_ci95_seeds"), tr.get("p_score_ci95_seeds"))
    diff_ci = d.get("ci95_seeds")
    if diff_ci is None:
        verdict = "With one seed there is no statement over seeds to make."
    elif diff_ci[0] > 0:
        verdict = (
            "The paired difference's 95% interval excludes zero: over these seeds the "
            "incremental Runners are better, though by how much is uncertain"
            + (" and the two methods' own intervals over seeds overlap." if seeds_overlap else ".")
        )
    else:
        verdict = (
            "The paired difference's 95% interval includes zero: these seeds do not show "
            "that the incremental Runners are better; the direction is suggestive only."
        )
    lines += [
        "",
        f"Base seed {summary.get('base_seed', 'n/a')} ({seeds} seeds); the open parameters were "
        f"tuned on other seeds (base {summary.get('tuning_base_seed', TUNING_BASE_SEED)}).",
        "",
        f"Incremental P(score) is {ratio:.2f}x tabula rasa's (paper: {paper_ratio:.2f}x). "
        f"**Paired difference** incremental - tabula rasa over seeds: {d.get('mean', 0.0):+.3f}, "
        f"95% t interval {_interval(diff_ci)} (t = "
        + (f"{d['t']:.2f}" if d.get("t") is not None else "n/a")
        + f", {d.get('dof', 0)} dof); incremental better in "
        f"{summary['incremental_better_seeds']} of {seeds} seeds (one-sided sign test "
        f"p = {d.get('sign_test_p', float('nan')):.3f}, sign-flip permutation test "
        f"p = {_p_value(d.get('permutation_p'))}). "
        f"{verdict}",
        "",
        "**Two kinds of interval.** The Wilson interval pools all evaluation games of all seeds "
        f"into one Bernoulli trial; it is narrow (half-width about {_half(inc['ci95']):.3f}) "
        "because it only measures how well the games pin down the average of *these* learned "
        "policies. A new learning run gives a different policy and single seeds range widely "
        "(table), so the interval over seeds (half-width about "
        f"{_half(inc.get('p_score_ci95_seeds')):.3f}) is the one that says whether the result "
        "would hold again; the two methods' intervals over seeds "
        + {True: "overlap", False: "do not overlap", None: "need at least 2 seeds"}[seeds_overlap]
        + " here. Seeds matter: on the 10 seeds of base 0, which include the 4 tuning seeds, "
        "the same comparison was borderline (tabula rasa 0.328, incremental 0.518, better in "
        "8 of 10, sign test p = 0.055, paired difference +0.19 +- 0.19). 20 seeds of base 100 "
        "(`--runs 20`, twice the time; the default stays 10 to keep `priorlab reproduce tag` "
        "short) gave 0.333 vs 0.505 (ratio 1.52), better in 18 of 20, paired difference "
        "+0.17 [+0.10, +0.24]: the size of the effect is uncertain to within a factor of two.",
        "",
        f"Learning took {inc['learning_sim_days']:.2f} vs {tr['learning_sim_days']:.2f} "
        f"simulated days (paper: {paper_days['incremental']['value']} vs "
        f"{paper_days['tabula_rasa']['value']}). Our days are game steps x our 1 s time step; the "
        "paper's are its simulator's, so only the ratio is comparable: "
        f"{days_ratio:.2f}x ours, {paper_days_ratio:.2f}x the paper's.",
        "",
        "**How we chose what the paper leaves open, honestly.** The paper stresses that its "
        "decisions were made before results; ours were not all. The game's speeds started "
        "from the game alone (hand-written Runners: one running straight at the goal never "
        "scores against the Defender, a simple dodger nearly always does), but were then "
        "revised after learning runs: at a Defender speed of 0.8 m/s neither method's Runners "
        "scored in more than 1% of evaluation games, so we lowered it to 0.6 m/s, and we "
        "raised the Runners' speed from 0.5 to 1 m/s because at 0.5 m/s 100 solo games were "
        "too few to learn to go for the goal. The shared step size alpha is the best of 0.05, "
        "0.1, 0.2, 0.4 *for tabula rasa*; the multiplexor period, which only the incremental "
        "method has, is the best of 1, 5, 10, 25, 100 *for it* -- a tuning that favours the "
        "incremental method. All of this tuning used 4 seeds from base seed "
        f"{TUNING_BASE_SEED}; the numbers above are from other seeds (base "
        f"{summary.get('base_seed', EVALUATION_BASE_SEED)}). The sensitivity grid (other "
        "Defender speeds and step sizes; `python -m priorlab.experiments.tag --sensitivity "
        "OUT`) shows the advantage is a property of the game and the learners: at a slower "
        "Defender tabula rasa learns the game by itself and the curriculum adds little or "
        "nothing; with alpha 0.4 the incremental Runners do worse.",
        "",
        "**Where ours differ and why.** The direction of the paper's result holds; its size "
        "is smaller and far less certain than a single run suggests. Absolute P(score) and "
        "days depend on the game, which the paper does not give. The paper reports one run. "
        "A design confound: each increment starts a fresh learner, so the curriculum also "
        "differs from tabula rasa in restarting learning; restarting alone costs a lot (two "
        "increments of 2,000 games, both two Runners vs the Defender: P(score) 0.107 against "
        "0.313 for tabula rasa; 10 seeds of base 100, 500 evaluation games each). And which "
        "increments are used matters for *performance*, not only for learning time: skipping "
        "the one-Runner-vs-Defender increment drops P(score) to 0.069, while skipping the solo "
        "increment raises it to 0.619 (same runs). The paper's Sec. 6 expects this "
        "sensitivity but says 'the primary difference in results is in the learning time, "
        "not in the performance of the system itself'; in our game it is the performance.",
        "",
        "![Fig. 9](tag/figure_9.png) ![Fig. 10](tag/figure_10.png)",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
