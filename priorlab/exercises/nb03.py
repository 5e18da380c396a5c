"""Checkers for the exercise of notebook 03 (the multiplexor curriculum, Sec. 4.1).

The checker runs the student's decomposition against tabula rasa with the library and prints a
verdict with the measured numbers; it never raises, whatever the student hands in. A verdict
rests on :data:`EXERCISE_SEEDS` seeds: when the paired difference's 95% interval over those
seeds includes zero, the measurement cannot tell the two methods apart and the checker says
"inconclusive" instead of right or wrong.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from priorlab.experiments.tag import Increment, paper_curriculum, quick_comparison
from priorlab.paper import paper_facts

__all__ = ["EXERCISE_SEEDS", "EXERCISE_EVAL_GAMES", "EXERCISE_BASE_SEED", "check_decomposition"]

#: Seeds the checker runs (each method).
EXERCISE_SEEDS = 6
#: Evaluation games per method and seed in the checker.
EXERCISE_EVAL_GAMES = 300
#: Base seed of the checker's runs (neither the tuning seeds nor the notebook's main run).
EXERCISE_BASE_SEED = 200

_TARGET = (2, True)


def _problem(answer: Any) -> str | None:
    """What is wrong with the shape of an answer, or ``None`` if it can be run."""
    if not isinstance(answer, dict) or set(answer) != {"curriculum", "beats_tabula_rasa"}:
        return 'give a dict {"curriculum": (Increment, ...), "beats_tabula_rasa": True or False}'
    cur = answer["curriculum"]
    if (
        not isinstance(cur, tuple | list)
        or not cur
        or not all(isinstance(i, Increment) for i in cur)
    ):
        return "the curriculum must be a non-empty tuple of Increment(n_runners, defender, games)"
    if not isinstance(answer["beats_tabula_rasa"], bool):
        return "beats_tabula_rasa must be True or False (your prediction)"
    total = paper_facts("tag")["tabula_rasa_games"]
    if sum(i.games for i in cur) != total:
        return f"the increments must add up to {total:,} games, as for tabula rasa"
    if (cur[-1].n_runners, cur[-1].defender) != _TARGET:
        return "the last increment must be the target task: two Runners vs the Defender"
    if len(cur) < 2:
        return "one increment of the target task is tabula rasa itself; decompose it"
    if all((i.n_runners, i.defender) == _TARGET for i in cur):
        return "every increment is the target task; a decomposition needs an easier sub-task"
    if tuple(cur) == paper_curriculum():
        return "that is the paper's decomposition; design a different one"
    return None


@lru_cache(maxsize=16)
def _measure(curriculum: tuple[Increment, ...]) -> dict[str, Any]:
    """The checker's run of one curriculum against tabula rasa (cached: same seeds, same result)."""
    return quick_comparison(
        curriculum, seeds=EXERCISE_SEEDS, eval_games=EXERCISE_EVAL_GAMES, seed=EXERCISE_BASE_SEED
    )


def check_decomposition(answer: Any) -> bool:
    """The exercise: a different decomposition and a prediction of whether it beats tabula rasa.

    The curriculum is run with the notebook's game and learners for :data:`EXERCISE_SEEDS`
    seeds (:func:`priorlab.experiments.tag.quick_comparison`). It "beats tabula rasa" when the
    95% t interval of the paired difference (curriculum - tabula rasa, over seeds) lies above
    zero, and "does not" when it lies below; the answer is right when the prediction matches.
    When the interval includes zero the result is inconclusive and the answer is not accepted.

    Args:
        answer: ``{"curriculum": (Increment, ...), "beats_tabula_rasa": bool}``.

    Returns:
        Whether the prediction matches a conclusive measurement.
    """
    problem = _problem(answer)
    if problem is not None:
        print(f"Not yet: {problem}.")
        return False
    try:
        s = _measure(tuple(answer["curriculum"]))
    except ValueError as exc:
        print(f"Not yet: {exc}.")
        return False
    inc, tr = s["incremental"]["p_score"], s["tabula_rasa"]["p_score"]
    d = s["difference"]
    low, high = d["ci95_seeds"]
    print(
        f"Your curriculum: P(score) = {inc:.3f}; tabula rasa: {tr:.3f} "
        f"(mean of {EXERCISE_SEEDS} seeds, better in {d['better_seeds']}); paired difference "
        f"{d['mean']:+.3f}, 95% interval over seeds [{low:+.3f}, {high:+.3f}]."
    )
    if low <= 0.0 <= high:
        print(
            "Inconclusive: the difference lies within the seed-to-seed noise, so this "
            "measurement cannot say whether your curriculum beats tabula rasa. Try a "
            "decomposition whose effect should be larger, or reason about why it is small."
        )
        return False
    beats = low > 0.0
    if beats == answer["beats_tabula_rasa"]:
        print("Correct! Your prediction matches the measurement.")
        return True
    print(
        "Not quite: the measurement says it does "
        f"{'' if beats else 'not '}beat tabula rasa. Which sub-skill does each increment teach, "
        "and does the prior of the last increment help the Runners past the Defender?"
    )
    return False
