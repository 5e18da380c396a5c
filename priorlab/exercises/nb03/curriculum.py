"""Question 3 of notebook 03: a curriculum of the student's and a prediction (Sec. 4.1, 6).

:func:`q3` takes a decomposition of the 4,000 games and a prediction of how it compares with
tabula rasa. It is a "predict, then run" question (:mod:`priorlab.exercises.predictions`): the
check cell records the answer and says nothing of right or wrong; the cell after it runs the
curriculum (:func:`q3_run`) and reveals the verdict (``check.reveal("q3")``). The verdict runs
the notebook's own experiment (:func:`priorlab.experiments.tag.compare_curriculum`: the 10
reported seeds, 2,500 evaluation games) and grades the prediction against the 95% t interval
over seeds of the paired difference: ``"better"`` (above zero), ``"worse"`` (below zero) or
``"unclear"`` (it includes zero). Degenerate curricula (a throwaway increment, a restart of the
same game, no easier sub-task) are refused with the reason, before and after the run. A near
copy of the paper's own curriculum and a curriculum that plays a game setting twice are refused
too.

**No answer one call away** (issue 22): the outcome of a measurement is private to the checker;
a measurement the student asks for (:func:`q3_run`, :func:`q3_measure`) counts as the experiment
having run in the kernel, so a prediction recorded after it is reported as such.

The question is the same for every student (its truth is a measurement of the student's own
design); ``variant`` is accepted so that a bound checker's record, run and reveal share one key.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from priorlab.exercises.answers import describe, not_yet, say
from priorlab.exercises.predictions import BOOK
from priorlab.exercises.questions import graded
from priorlab.experiments.tag import (
    EVALUATION_BASE_SEED,
    Increment,
    compare_curriculum,
    figure_curriculum,
    paper_curriculum,
    summarise,
)
from priorlab.paper import paper_facts

#: Seeds of the curriculum checker: the notebook's ten reported seeds (base seed 100).
CHECK_SEEDS = 10
#: Games an increment needs at least: the paper's smallest increment (100 solo games). Fewer
#: games cannot teach a controller worth handing on; the increment would only restart learning.
MIN_INCREMENT_GAMES = 100
#: A curriculum with the paper's three settings in the paper's order, each increment's games
#: within this fraction of the paper's (100 / 1,900 / 2,000), is the paper's curriculum moved a
#: little, not a new design (our choice of "close"): refused.
NEAR_PAPER = 0.10
#: The predictions question 3 accepts.
PREDICTIONS = ("better", "worse", "unclear")

_TARGET = (2, True)
_SETUP_NAMES = {
    (1, False): "one Runner alone",
    (1, True): "one Runner vs the Defender",
    (2, False): "two Runners, no Defender",
    (2, True): "two Runners vs the Defender (the target task)",
}


def _near_paper(cur: tuple[Increment, ...]) -> bool:
    """The paper's settings in the paper's order, each increment within NEAR_PAPER of its games."""
    paper = paper_curriculum()
    if len(cur) != len(paper):
        return False
    return all(
        (a.n_runners, a.defender) == (b.n_runners, b.defender)
        and abs(a.games - b.games) <= NEAR_PAPER * b.games
        for a, b in zip(cur, paper, strict=True)
    )


def _problem(answer: Any) -> str | None:
    """What stops an answer from being graded, or ``None`` if it can be run."""
    keys = {"curriculum", "prediction"}
    if not isinstance(answer, dict) or set(answer) != keys:
        return (
            'give a dict {"curriculum": (Increment, ...), "prediction": "better", "worse" or '
            '"unclear"}'
            + ("" if isinstance(answer, dict) else f", not {describe(answer, limit=None)}")
        )
    prediction = answer["prediction"]
    if not isinstance(prediction, str) or prediction.strip().lower() not in PREDICTIONS:
        shown = describe(prediction, limit=None)
        return f'the prediction must be one of "better", "worse", "unclear", not {shown}'
    return _curriculum_problem(answer["curriculum"])


def _curriculum_problem(cur: Any) -> str | None:
    """What makes ``cur`` not a real decomposition of the 4,000 games, or ``None``."""
    if not isinstance(cur, tuple | list) or not cur:
        return "the curriculum must be a non-empty tuple of Increment(n_runners, defender, games)"
    if not all(isinstance(i, Increment) for i in cur):
        other = next(i for i in cur if not isinstance(i, Increment))
        return (
            f"every step of the curriculum must be an Increment, not {describe(other, limit=None)}"
        )
    cur = tuple(cur)
    total = paper_facts("tag")["tabula_rasa_games"]
    if sum(i.games for i in cur) != total:
        return (
            f"the increments must add up to {total:,} games, as many as tabula rasa plays; "
            f"yours add up to {sum(i.games for i in cur):,}"
        )
    if (cur[-1].n_runners, cur[-1].defender) != _TARGET:
        return "the last increment must be the target task: Increment(2, True, games)"
    if len(cur) < 2:
        return "a single increment of the target task is tabula rasa itself; decompose it"
    if any((i.n_runners, i.defender) == _TARGET for i in cur[:-1]):
        return (
            "the target task comes only at the end: an earlier increment of it is not an easier "
            "sub-task, only a restart of learning (each increment starts a fresh learner)"
        )
    short = [i for i in cur if i.games < MIN_INCREMENT_GAMES]
    if short:
        return (
            f"every increment needs at least {MIN_INCREMENT_GAMES} games (the paper's smallest); "
            f"{short[0]} is too short to learn a controller worth handing on: it would only "
            f"restart the learner, which is not a decomposition"
        )
    setups = [(i.n_runners, i.defender) for i in cur]
    twice = next((x for x in setups if setups.count(x) > 1), None)
    if twice is not None:
        return (
            f"your curriculum plays {_SETUP_NAMES[twice]} {setups.count(twice)} times: each game "
            f"setting may come at most once (merge them); going back to a setting only restarts "
            f"a fresh learner on a game already learned"
        )
    if _near_paper(cur):
        paper = " / ".join(f"{i.games:,}" for i in paper_curriculum())
        return (
            f"that is the paper's decomposition, run in Section 6, or close to it (the same "
            f"three settings in the same order, each within {NEAR_PAPER:.0%} of the paper's "
            f"{paper} games); moving a few games between its increments is not a new design: "
            f"change which increments there are, or move more games"
        )
    return None


def _curriculum_rows(curriculum: Any) -> pd.DataFrame:
    """The rows of the notebook's experiment run with ``curriculum`` (cached by the library)."""
    return compare_curriculum(tuple(curriculum), seeds=CHECK_SEEDS, seed=EVALUATION_BASE_SEED)


def _measure(curriculum: tuple[Increment, ...]) -> dict[str, Any]:
    """The checker's measurement: :func:`summarise` of ``curriculum`` against tabula rasa.

    The notebook's experiment with ``curriculum`` in place of the paper's
    (:func:`~priorlab.experiments.tag.compare_curriculum` with its defaults: the
    :data:`CHECK_SEEDS` reported seeds of base seed 100, 2,500 evaluation games each; cached).

    Raises:
        ValueError: If the experiment refuses the curriculum.
    """
    return summarise(_curriculum_rows(curriculum))


def _outcome(summary: dict[str, Any]) -> str:
    """``"better"``, ``"worse"`` or ``"unclear"``: where the paired difference's interval lies.

    ``"better"`` if the 95% t interval over seeds of (curriculum - tabula rasa) lies above zero,
    ``"worse"`` if below, ``"unclear"`` if it includes zero.
    """
    low, high = summary["difference"]["ci95_seeds"]
    if low > 0.0:
        return "better"
    if high < 0.0:
        return "worse"
    return "unclear"


def _ran(variant: int | None) -> None:
    """Question 3's experiment has run in this kernel: later predictions come after it."""
    BOOK.mark_ran((__name__, "q3", variant))


def q3_measure(curriculum: tuple[Increment, ...], variant: int | None = None) -> dict[str, Any]:
    """Run question 3's experiment with ``curriculum``: its summary against tabula rasa.

    This *is* the experiment the prediction is about: in this kernel, a prediction of question
    3 recorded after it is reported as made after the run.

    Args:
        curriculum: The increments, the last one the target task.
        variant: The question's variant (passed by a bound checker; the same question for all).

    Returns:
        :func:`~priorlab.experiments.tag.summarise` of the run (its ``"difference"`` holds the
        paired difference and its 95% t interval over seeds).

    Raises:
        ValueError: If the experiment refuses the curriculum.
    """
    _ran(variant)
    return _measure(tuple(curriculum))


def _measurement_line(s: dict[str, Any]) -> str:
    inc, tr, d = s["incremental"]["p_score"], s["tabula_rasa"]["p_score"], s["difference"]
    low, high = d["ci95_seeds"]
    return (
        f"Your curriculum: P(score) = {inc:.3f}; tabula rasa: {tr:.3f} (means over "
        f"{d['seeds']} seeds; yours better in {d['better_seeds']}). Paired difference "
        f"{d['mean']:+.3f}, 95% t interval over seeds [{low:+.3f}, {high:+.3f}]: {_outcome(s)}."
    )


def _is_prediction(answer: Any) -> bool:
    """Whether ``answer`` is a prediction of question 3 by its form (a curriculum that runs)."""
    return _problem(answer) is None


@graded(prediction=_is_prediction)
def q3(answer: Any, variant: int | None = None) -> bool:
    """Question 3: a decomposition of the 4,000 games and a prediction of its outcome.

    The curriculum is checked for shape and for being a real decomposition (see the module
    docstring), then run; the prediction is right when it names the outcome of that run. A
    wrong prediction gets a hint that does not name the outcome. In the notebook the check cell
    only records the answer; its verdict comes with the run (``check.reveal("q3")``).

    Args:
        answer: ``{"curriculum": (Increment, ...), "prediction": "better" | "worse" |
            "unclear"}``.
        variant: The question's variant (the same question for every variant).

    Returns:
        Whether the prediction matches the measured outcome.
    """
    problem = _problem(answer)
    if problem is not None:
        return not_yet(f"{problem}.")
    try:
        s = _measure(tuple(answer["curriculum"]))
    except ValueError as exc:
        return not_yet(f"{exc}.")
    prediction = answer["prediction"].strip().lower()
    if prediction == _outcome(s):
        low, high = s["difference"]["ci95_seeds"]
        say(
            f'Correct! You predicted "{prediction}", and so it is: the paired difference '
            f"{s['difference']['mean']:+.3f}, 95% t interval over seeds [{low:+.3f}, {high:+.3f}]."
        )
        return True
    return not_yet(
        f'"{prediction}" is not what the measurement on the 10 reported seeds shows. '
        "Think again: which sub-skill does each increment teach; does the prior handed to the "
        "last increment lead the Runners round the Defender or into it; and is the effect you "
        "expect large next to the spread over seeds (Section 6)?"
    )


def q3_run(answer: Any, variant: int | None = None) -> Any:
    """After the prediction: run question 3's curriculum and show what was measured.

    Prints the measurement (P(score) of the curriculum and of tabula rasa, the paired
    difference's 95% t interval over the 10 reported seeds and its outcome) and draws the
    seeds (:func:`~priorlab.experiments.tag.figure_curriculum`). It is the experiment: a
    prediction recorded after it is reported as such. The notebook's cell then reveals the
    verdict on the prediction recorded before it (``check.reveal("q3")``).

    Args:
        answer: Question 3's answer (only its curriculum is run).
        variant: The question's variant (the same question for every variant).

    Returns:
        The matplotlib Figure, or ``None`` when there is nothing to run (then it says why).
    """
    cur = answer.get("curriculum") if isinstance(answer, dict) else None
    problem = _curriculum_problem(cur)
    if problem is not None:
        say(f"Nothing to run yet: {problem}.")
        return None
    try:
        rows = _curriculum_rows(cur)
    except ValueError as exc:
        say(f"Nothing to run: {exc}.")
        return None
    _ran(variant)
    say(_measurement_line(summarise(rows)))
    title = " / ".join(
        f"{_SETUP_NAMES[(i.n_runners, i.defender)].split(' (')[0]} {i.games:,}" for i in cur
    )
    return figure_curriculum(rows, f"{title} (the 10 reported seeds)")
