"""Running the tag experiment (Sec. 4.1): the game loop, the curriculum, the evaluation, the runs.

* :func:`play_games_reference` is the readable loop: each step every Runner senses, the
  multiplexor (Sec. 3.2) hands control to its learner or to a prior controller, the game moves
  and each learner takes its own reward into Eq. (1). :func:`play_games` is its fast form,
  driving the compiled loop of :mod:`priorlab.experiments.tag.kernel`; the two give the same
  numbers for the same generator, bit for bit (tested);
* :func:`run_curriculum` learns through a curriculum, each increment's greedy controller the
  prior knowledge of the next; :func:`evaluate` plays greedy evaluation games;
* :func:`run_experiment` runs both methods on every seed and returns a tidy DataFrame (one row
  per method x seed); :func:`run_method` runs one method on the same seeds and streams;
* :func:`record_games` keeps the positions of greedy games (for the animations).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pandas as pd

from priorlab.checks import check_seed
from priorlab.cluster import map_units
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
)
from priorlab.experiments.common import Progress, quiet
from priorlab.experiments.tag import kernel
from priorlab.experiments.tag.sweep import (
    EVALUATION_BASE_SEED,
    METHODS,
    Increment,
    LearningConfig,
    TagExperimentConfig,
)
from priorlab.learners.linear_q import LinearQ, active_bins
from priorlab.sampling import categorical, check_rng
from priorlab.stats import wilson_interval

__all__ = [
    "N_FEATURES",
    "play_games",
    "play_games_reference",
    "record_games",
    "run_curriculum",
    "evaluate",
    "run_experiment",
    "run_method",
]

#: Inputs of a Runner's perceptron: 3 objects x 64 bins.
N_FEATURES = N_OBJECTS * BINS_PER_OBJECT
_SECONDS_PER_DAY = 86400.0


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

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or ``w`` or ``priors`` has the
            wrong shape.
    """
    check_rng(rng)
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
    t = kernel.play_games(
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

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    check_rng(rng)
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

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator`` or the curriculum is empty.
    """
    check_rng(rng)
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
                **_outcome_counts(outcomes),
            }
        )
        prior = w
    return w, pd.DataFrame(rows)


def _outcome_counts(outcomes: np.ndarray) -> dict[str, int]:
    """How many games ended each way: ``{"scored", "tagged", "out", "draws"}``, in that order."""
    return {
        "scored": int(np.sum(outcomes == SCORED)),
        "tagged": int(np.sum(outcomes == TAGGED)),
        "out": int(np.sum(outcomes == OUT)),
        "draws": int(np.sum(outcomes == NONE)),
    }


def evaluate(
    rng: np.random.Generator, game: TagConfig, w: np.ndarray, n_games: int
) -> dict[str, int]:
    """Play ``n_games`` games with the greedy learned controllers ``w``; count the outcomes.

    Returns:
        ``{"games", "scored", "tagged", "out", "draws", "steps"}``.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``, or ``w`` has the wrong shape.
    """
    check_rng(rng)
    outcomes, steps, _ = play_games(rng, game, w, None, n_games, LearningConfig(), learn=False)
    return {
        "games": int(n_games),
        **_outcome_counts(outcomes),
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

    Raises:
        ValueError: If ``seed`` is not an integer >= 0 or ``workers < 1``.
    """
    config = config if config is not None else TagExperimentConfig()
    seed = check_seed(seed)
    if int(workers) < 1:
        raise ValueError(f"workers must be >= 1; got {workers}")
    seqs = np.random.SeedSequence(seed).spawn(config.seeds)
    _warm_up()
    rows: list[dict] = []
    for seed_rows in map_units(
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
    seed = check_seed(seed)
    if int(workers) < 1:
        raise ValueError(f"workers must be >= 1; got {workers}")
    increments = config.methods()[method]
    seqs = np.random.SeedSequence(seed).spawn(config.seeds)
    _warm_up()
    rows = map_units(
        lambda job: _method_row(config, method, increments, job[0], *job[1].spawn(2)),
        enumerate(seqs),
        int(workers),
    )
    return pd.DataFrame(rows)


def record_games(
    rng: np.random.Generator,
    game: TagConfig,
    w: np.ndarray | None,
    n_games: int = 1,
) -> tuple[list[np.ndarray], np.ndarray]:
    """Play greedy games with learned weights ``w`` (``None``: random Runners) and keep positions.

    Zero weights make every action tie, so the greedy controller with uniform tie-breaking is
    the random controller.

    Returns:
        The positions of each game ``(steps + 1, n_objects, 2)`` and the outcome codes.

    Raises:
        ValueError: If ``rng`` is not a ``np.random.Generator``.
    """
    check_rng(rng)
    n_r = game.n_runners
    learners = [LinearQ(N_FEATURES, game.n_actions) for _ in range(n_r)]
    if w is not None:
        for i, learner in enumerate(learners):
            learner.w = np.array(w[i], dtype=float)
    frames: list[np.ndarray] = []
    outcomes, _, _ = play_games_reference(
        rng, game, learners, [], n_games, LearningConfig(), learn=False, record=frames
    )
    return frames, outcomes
