"""Checkers for the exercise of notebook 03 (the multiplexor curriculum, Sec. 4.1).

The checker runs the student's decomposition against tabula rasa with the library and prints a
verdict with the measured numbers; it never raises, whatever the student hands in.
"""

from __future__ import annotations

from typing import Any

from priorlab.experiments.tag import Increment, paper_curriculum, quick_comparison
from priorlab.paper import paper_facts

__all__ = ["EXERCISE_SEEDS", "EXERCISE_EVAL_GAMES", "check_decomposition"]

#: Seeds the checker runs (each method).
EXERCISE_SEEDS = 4
#: Evaluation games per method and seed in the checker.
EXERCISE_EVAL_GAMES = 500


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
    if (cur[-1].n_runners, cur[-1].defender) != (2, True):
        return "the last increment must be the target task: two Runners vs the Defender"
    if tuple(cur) == paper_curriculum():
        return "that is the paper's decomposition; design a different one"
    return None


def check_decomposition(answer: Any) -> bool:
    """The exercise: a different decomposition and a prediction of whether it beats tabula rasa.

    The curriculum is run with the notebook's game and learners for :data:`EXERCISE_SEEDS`
    seeds (:func:`priorlab.experiments.tag.quick_comparison`); it "beats tabula rasa" when its
    mean P(score) over the seeds is higher. The answer is right when the prediction matches.

    Args:
        answer: ``{"curriculum": (Increment, ...), "beats_tabula_rasa": bool}``.

    Returns:
        Whether the prediction matches the measurement.
    """
    problem = _problem(answer)
    if problem is not None:
        print(f"Not yet: {problem}.")
        return False
    try:
        s = quick_comparison(
            tuple(answer["curriculum"]), seeds=EXERCISE_SEEDS, eval_games=EXERCISE_EVAL_GAMES
        )
    except ValueError as exc:
        print(f"Not yet: {exc}.")
        return False
    inc, tr = s["incremental"]["p_score"], s["tabula_rasa"]["p_score"]
    beats = inc > tr
    print(
        f"Your curriculum: P(score) = {inc:.3f}; tabula rasa: {tr:.3f} "
        f"(mean of {EXERCISE_SEEDS} seeds, better in {s['incremental_better_seeds']})."
    )
    if beats == answer["beats_tabula_rasa"]:
        print("Correct! Your prediction matches the measurement.")
        return True
    print(
        "Not quite: the measurement says it does "
        f"{'' if beats else 'not '}beat tabula rasa. Which sub-skill does each increment teach, "
        "and does the prior of the last increment help the Runners past the Defender?"
    )
    return False
