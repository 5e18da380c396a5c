"""Question 1 of notebook 06: bad advice in the grid world, predicted and then run (Sec. 6).

* :func:`q1`: predict, then run: which bad skill, mixed 1:1 with fixed weights, costs the most
  on the 25x25 world. The check cell records the prediction; the experiment's cell reveals the
  verdict (``check.reveal("q1", config, worlds)``), graded against the library's run of the
  three bad-advice conditions in the notebook's *stated* setting (``gw.GridConfig()``,
  ``ab.paper_worlds()``), whatever the notebook's ``config`` and ``worlds`` have become.

:func:`note_setting` is the one line a checker of a question about the stated setting prints
when the notebook's ``config`` or ``worlds`` differ from it (questions 1 and 4).
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from priorlab.exercises.answers import choice, describe, never_raises, not_yet, say, verdict
from priorlab.exercises.questions import graded
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw

__all__ = ["BAD_SKILLS", "STATED", "note_setting", "q1"]

#: The bad-advice conditions of question 1.
BAD_SKILLS = ("WALL", "AVOID", "GH-WRONG")
#: The notebook's stated setting, in the words its checks print.
STATED = "gw.GridConfig(), ab.paper_worlds(), seed 0"


def _stated(config: Any, worlds: Any, seed: Any = None) -> list[str]:
    """Which of the notebook's ``config``, ``worlds`` and ``seed`` differ from the stated ones."""
    differs = []
    if config is not None and not (isinstance(config, gw.GridConfig) and config == gw.GridConfig()):
        differs.append("config")
    if worlds is not None:
        specs = tuple(worlds) if isinstance(worlds, list | tuple) else None
        stated = ab.paper_worlds()
        if specs is None or not all(isinstance(w, gw.WorldSpec) for w in specs):
            differs.append("worlds")
        elif specs != stated:
            differs.append("worlds")
    if seed is not None and (
        isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or int(seed) != 0
    ):
        differs.append("seed")
    return differs


def note_setting(config: Any, worlds: Any, question: int, seed: Any = None) -> bool:
    """Print one note if ``config``, ``worlds`` or ``seed`` differ from the stated setting.

    A question about the stated setting is checked on it whatever the student changed (the
    grader, which passes neither, checks it there too); the note says so. Never raises.

    Args:
        config: The notebook's ``config`` (anything; ``None``: not passed).
        worlds: The notebook's ``worlds`` (anything; ``None``: not passed).
        question: The question's number, for the note.
        seed: The notebook's ``seed`` (anything; ``None``: not passed; the stated one is 0).

    Returns:
        Whether a note was printed.
    """
    try:
        differs = _stated(config, worlds, seed)
    except Exception:  # noqa: BLE001 -- a note never raises, whatever it is handed
        differs = ["config, worlds or seed"]
    if differs:
        say(
            f"Note: your {' and '.join(differs)} {'differs' if len(differs) == 1 else 'differ'} "
            "from the notebook's stated setting "
            f"({STATED}); question {question} is about that setting, so it is checked there, "
            "and the numbers this check prints are that setting's, not your run's."
        )
    return bool(differs)


def _bad_advice_stats() -> dict[str, tuple[float, int]]:
    """``{bad skill: (censored mean, converged runs)}`` on 25x25 in the stated setting.

    The runs are the library's (cached by it), with the stated ``gw.GridConfig()`` and
    ``ab.paper_worlds()``'s 25x25 world: the notebook's own when it has not changed them.
    """
    spec = ab.paper_worlds()[1]
    by_name = {c.name: c for c in ab.CONDITIONS}
    conds = [by_name[n] for n in BAD_SKILLS]
    results, _ = ab.run_conditions_cached([spec], conds, gw.GridConfig(), world_indices=(1,))
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    return {
        row.condition: (float(row.censored_mean), int(row.converged_runs))
        for row in stats.itertuples()
    }


def _is_bad_skill(answer: Any) -> bool:
    """Whether ``answer`` is a prediction of question 1 by its form: one of :data:`BAD_SKILLS`."""
    return choice(answer, BAD_SKILLS) is not None


@graded(prediction=_is_bad_skill)
@never_raises()
def q1(
    answer: Any,
    config: Any = None,
    worlds: Any = None,
    seed: Any = None,
    variant: int | None = None,
) -> bool:
    """Question 1 (predict, then run): the bad skill that costs the fixed 1:1 mixture the most.

    Graded against the library's run of the three bad-advice conditions on 25x25 in the stated
    setting: the highest censored mean (fewest converged runs on a tie).

    Args:
        answer: ``"WALL"``, ``"AVOID"`` or ``"GH-WRONG"``.
        config: The notebook's ``GridConfig`` (only for :func:`note_setting`: the question is
            about the stated one).
        worlds: The notebook's worlds (likewise).
        seed: The notebook's seed (likewise; the stated one is 0).
        variant: The question's variant (the prediction is the same for every variant; the
            keyword keeps a bound checker's record and reveal of it in step).

    Returns:
        Whether the prediction is right.
    """
    text = choice(answer, BAD_SKILLS)
    if text is None:
        return not_yet(f"answer one of {BAD_SKILLS}, not {describe(answer)}.")
    note_setting(config, worlds, 1, seed)
    stats = _bad_advice_stats()
    worst = max(BAD_SKILLS, key=lambda k: (stats[k][0], -stats[k][1]))
    counts = ", ".join(f"{k} {stats[k][1]}" for k in BAD_SKILLS)
    runs = ab.paper_worlds()[1].runs
    return verdict(
        text == worst,
        f"In the stated setting ({STATED}), {worst} costs the most on 25x25: censored mean "
        f">= {stats[worst][0]:,.0f} steps; converged runs of {runs}: {counts}.",
        f"{text} is not the costliest on 25x25. Compare the converged runs and censored means "
        "of WALL, AVOID and GH-WRONG in the 25x25 rows of the table.",
    )
