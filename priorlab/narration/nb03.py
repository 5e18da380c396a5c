"""Notebook 03's sentences about its runs (the tag game's curriculum, Sec. 4.1).

Each function takes what the notebook computed (the hand-written Runners' score rates, a
:func:`~priorlab.experiments.tag.summarise` of a run; ``paper`` is ``paper_facts("tag")``) and
returns a :class:`~priorlab.prose.Prose` paragraph filled from them, so the words follow a
student's ``TagConfig``, ``LearningConfig`` and seed.
"""

from __future__ import annotations

from typing import Any

from priorlab.prose import Prose

__all__ = ["conclusions", "outcome", "period_one", "scripted", "what_we_see"]

#: "Hard": straight-in Runners score in at most this fraction of two-Runner games.
HARD = 0.05
#: "Winnable": the dodger scores in at least this fraction of two-Runner games.
WINNABLE = 0.5


def outcome(summary: dict[str, Any]) -> str:
    """``"better"``, ``"worse"`` or ``"unclear"``: where the paired difference's interval lies.

    Args:
        summary: :func:`~priorlab.experiments.tag.summarise` of a run.

    Returns:
        ``"better"`` if the 95% t interval over seeds of (incremental - tabula rasa) lies above
        zero, ``"worse"`` if below, ``"unclear"`` if it includes zero.
    """
    low, high = summary["difference"]["ci95_seeds"]
    return "better" if low > 0 else "worse" if high < 0 else "unclear"


def _interval(text: Prose, ci: tuple[float, float], what: str) -> str:
    low = text.num(ci[0], "{:+.3f}", what=f"{what} low")
    return f"[{low}, {text.num(ci[1], '{:+.3f}', what=f'{what} high')}]"


_BETTER = "above zero: the incremental Runners score more often, beyond luck on these seeds"
_WORSE = "below zero: the incremental Runners score less often, beyond luck on these seeds"
_UNCLEAR = "includes zero: these seeds do not tell the two methods apart"


def _learning_time(text: Prose, inc: dict[str, Any], tr: dict[str, Any]) -> str:
    """The incremental Runners' learning time against tabula rasa's: more, less or as much."""
    return text.compare(
        inc["learning_sim_days"],
        tr["learning_sim_days"],
        "more",
        "less",
        "as much",
        what="sim time",
    )


def _direction(text: Prose, summary: dict[str, Any], what: str = "difference") -> str:
    """The paired difference, its interval and the verdict on the direction, as a clause.

    Its claims are labelled ``what``, ``what low``/``high`` and ``what above``/``below zero``.
    """
    d = summary["difference"]
    start = (
        f"the paired difference (incremental − tabula rasa) is "
        f"{text.num(d['mean'], '{:+.3f}', what=what)}, its $95\\%$ t interval over seeds "
        f"{_interval(text, d['ci95_seeds'], what)} "
    )
    if outcome(summary) == "worse":
        return start + text.verdict(True, _WORSE, _UNCLEAR, what=f"{what} below zero")
    low = d["ci95_seeds"][0]
    return start + text.verdict(bool(low > 0), _BETTER, _UNCLEAR, what=f"{what} above zero")


def scripted(rates: dict[int, dict[str, float]], n_games: int) -> Prose:
    """Sec. 1: how the two hand-written Runners do in the notebook's game.

    Args:
        rates: ``{n_runners: {"straight_in": rate, "dodger": rate}}`` for 1 and 2 Runners.
        n_games: Games played per setting.

    Returns:
        The paragraph.
    """
    text = Prose()
    two = rates[2]
    hard = bool(two["straight_in"] <= HARD)
    winnable = bool(two["dodger"] >= WINNABLE)
    text.add(
        "In the game of your settings cell, straight-in Runners score in "
        f"{text.num(round(two['straight_in'] * n_games), '{:d}', what='straight in scored')} of "
        f"{text.num(n_games, '{:d}', what='games')} two-Runner games and the dodger in "
        f"{text.num(round(two['dodger'] * n_games), '{:d}', what='dodger scored')}: the game is "
        + text.verdict(hard, "hard", "not hard", what="hard")
        + " for Runners that go straight in and "
        + text.verdict(winnable, "winnable", "hardly winnable", what="winnable")
        + " for a simple dodger."
    )
    return text


def what_we_see(summary: dict[str, Any], paper: dict[str, Any]) -> Prose:
    """Sec. 6: direction, size, time and which interval, from the run's summary.

    Args:
        summary: :func:`~priorlab.experiments.tag.summarise` of the paper's curriculum against
            tabula rasa.
        paper: ``paper_facts("tag")``.

    Returns:
        The paragraph (a Markdown list).
    """
    text = Prose()
    tr, inc, d = summary["tabula_rasa"], summary["incremental"], summary["difference"]
    apart = bool(
        inc["p_score_ci95_seeds"][0] > tr["p_score_ci95_seeds"][1]
        or tr["p_score_ci95_seeds"][0] > inc["p_score_ci95_seeds"][1]
    )
    text.add(
        f"- *Direction*: incremental is better in "
        f"{text.num(d['better_seeds'], '{:d}', what='better seeds')} of "
        f"{text.num(d['seeds'], '{:d}', what='seeds')} seeds (one-sided sign test p = "
        f"{text.num(d['sign_test_p'], '{:.3f}', what='sign test p')}); {_direction(text, summary)}"
        "; the two methods' own intervals over seeds "
        + text.verdict(apart, "do not overlap", "overlap", what="intervals apart")
        + ".\n"
    )
    ratio = inc["p_score"] / tr["p_score"] if tr["p_score"] > 0 else None
    paper_ratio = (
        paper["p_score"]["incremental"]["value"] / paper["p_score"]["tabula_rasa"]["value"]
    )
    if ratio is not None:
        text.add(
            f"- *Size*: incremental's P(score) is "
            f"{text.num(ratio, '{:.2f}', what='ratio')} times tabula rasa's, where the paper's is "
            f"{text.num(paper_ratio, '{:.2f}', what='paper ratio')} times: "
            + text.compare(
                ratio,
                paper_ratio,
                "larger than",
                "smaller than",
                "as large as",
                what="size vs paper",
            )
            + " the paper's.\n"
        )
    text.add(
        "- *Time*: the incremental Runners learn in "
        + _learning_time(text, inc, tr)
        + f" simulated time ({text.num(inc['learning_sim_days'], '{:.2f}', what='inc days')}"
        f" against {text.num(tr['learning_sim_days'], '{:.2f}', what='tabula rasa days')} days).\n"
    )
    seeds_half = (inc["p_score_ci95_seeds"][1] - inc["p_score_ci95_seeds"][0]) / 2
    wilson_half = (inc["ci95"][1] - inc["ci95"][0]) / 2
    text.add(
        "- *Which interval*: for the incremental Runners the t interval over seeds is ±"
        f"{text.num(seeds_half, '{:.3f}', what='t half-width')}, the Wilson interval of the "
        f"pooled games ±{text.num(wilson_half, '{:.3f}', what='Wilson half-width')}: the Wilson "
        "interval is "
        + text.compare(
            seeds_half, wilson_half, "narrower", "wider", "as wide", what="Wilson narrower"
        )
        + ", and the evidence is the interval over seeds."
    )
    return text


def period_one(summary: dict[str, Any], period: int) -> Prose:
    """Sec. 7: the paper's curriculum with another multiplexor period, against tabula rasa.

    Args:
        summary: :func:`~priorlab.experiments.tag.summarise` of that run.
        period: Its multiplexor period.

    Returns:
        The paragraph.
    """
    text = Prose()
    inc, tr = summary["incremental"]["p_score"], summary["tabula_rasa"]["p_score"]
    text.add(
        f"With a period of {text.num(period, '{:,d}', what='period')} the incremental Runners "
        f"score {text.num(inc, '{:.3f}', what='period P(score)')}, "
        + text.compare(inc, tr, "above", "below", "level with", what="period vs tabula rasa")
        + f" tabula rasa's {text.num(tr, '{:.3f}', what='tabula rasa P(score)')}; "
        + _direction(text, summary, "period difference")
        + "."
    )
    return text


def conclusions(summary: dict[str, Any], rates: dict[int, dict[str, float]], n_games: int) -> Prose:
    """The summary's run-dependent points: the game, and the main comparison.

    Args:
        summary: :func:`~priorlab.experiments.tag.summarise` of Sec. 6's run.
        rates: The hand-written Runners' rates (see :func:`scripted`).
        n_games: Their games per setting.

    Returns:
        The paragraph (a Markdown list).
    """
    text = Prose()
    straight = round(rates[2]["straight_in"] * n_games)
    text.add(
        "* In your game, straight-in Runners scored in "
        f"{text.num(straight, '{:d}', what='straight in scored')} of "
        f"{text.num(n_games, '{:d}', what='games')} two-Runner games, the dodger in "
        f"{text.num(round(rates[2]['dodger'] * n_games), '{:d}', what='dodger scored')}.\n"
    )
    tr, inc, d = summary["tabula_rasa"], summary["incremental"], summary["difference"]
    text.add(
        f"* Over the {text.num(d['seeds'], '{:d}', what='seeds')} seeds of your run the "
        "incremental Runners score "
        + text.compare(
            inc["p_score"], tr["p_score"], "more often", "less often", "as often", what="score"
        )
        + f" than tabula rasa Runners with the same learners and games (P(score) "
        f"{text.num(inc['p_score'], '{:.3f}', what='incremental P(score)')} against "
        f"{text.num(tr['p_score'], '{:.3f}', what='tabula rasa P(score)')}, better in "
        f"{text.num(d['better_seeds'], '{:d}', what='better seeds')} seeds); "
        + _direction(text, summary)
        + ". They learn in "
        + _learning_time(text, inc, tr)
        + " simulated time.\n"
    )
    return text
