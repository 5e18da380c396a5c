"""Notebook 06's sentences about CliffWalking (section 5), and the helpers they share.

Split from :mod:`priorlab.narration.nb06` by concept (as :mod:`priorlab.narration.nb05_family`
is from nb05): :func:`cliff_safe` and :func:`cliff_edge` read a frame of returns (``agent``,
``episode``, ``return``; ``skill`` where two skills ran); :func:`windows` averages its early
and late episodes; :func:`count` states a count.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from priorlab.prose import Prose

__all__ = ["EARLY", "LATE_FROM", "cliff_safe", "cliff_edge", "windows", "compare_returns", "count"]

#: How an average return is printed.
RETURN = "{:.1f}"
#: The CliffWalking windows: the first episodes ("early"), and the first late one.
EARLY, LATE_FROM = 10, 60
_BETTER = ("better than", "worse than", "as good as")


def count(text: Prose, value: Any, what: str = "") -> str:
    """A count, recorded as a number the text states."""
    return text.num(int(value), "{:,d}", what=what)


def windows(frame: pd.DataFrame, early: int, late_from: int, keys: list[str]) -> pd.DataFrame:
    """Mean return over the first ``early`` episodes and from ``late_from`` on, worst late."""
    late = frame[frame["episode"] >= late_from].groupby(keys, sort=False)["return"]
    first = frame[frame["episode"] < early].groupby(keys, sort=False)["return"].mean()
    return pd.DataFrame({"early": first, "late": late.mean(), "worst": late.min()})


def compare_returns(text: Prose, a: float, b: float, what: str) -> str:
    """``better than``, ``worse than`` or ``as good as``: average return ``a`` against ``b``."""
    return text.compare(a, b, *_BETTER, what=what)


def cliff_safe(cliff: pd.DataFrame) -> Prose:
    """CliffWalking with the safe skill: the fixed mixture early and late, the adaptive ECM.

    Early: the first :data:`EARLY` episodes; late: from episode :data:`LATE_FROM` on.

    Args:
        cliff: The runs (``agent``, ``seed``, ``episode``, ``return``).

    Returns:
        The paragraph.
    """
    text, m = Prose(), windows(cliff, EARLY, LATE_FROM, ["agent"])
    runs, last = cliff["seed"].nunique(), int(cliff["episode"].max())
    fixed, alone, adaptive = m.loc["fixed 1:1"], m.loc["learner alone"], m.loc["adaptive"]
    table = cliff[cliff["episode"].between(5, 12)].pivot_table("return", "episode", "agent")
    worst = int((table["fixed 1:1"] == table.min(axis=1)).sum())
    text.add(
        f"With {count(text, runs)} runs per agent, over the first "
        f"{count(text, EARLY)} episodes the fixed mixture averages "
        f"{text.num(fixed['early'], RETURN)}, "
        f"{compare_returns(text, fixed['early'], alone['early'], 'safe fixed vs alone early')} the "
        f"learner alone's {text.num(alone['early'], RETURN)}; in "
        f"{count(text, worst)} of the episodes {count(text, 5)} to "
        f"{count(text, 12)} of the second table it is the worst of the three. From episode "
        f"{count(text, LATE_FROM)} to {count(text, last)} it averages "
        f"{text.num(fixed['late'], RETURN)}, "
        f"{compare_returns(text, fixed['late'], alone['late'], 'safe fixed vs alone late')} the "
        f"learner alone's {text.num(alone['late'], RETURN)}. The adaptive ECM averages "
        f"{text.num(adaptive['late'], RETURN)} late "
        f"({compare_returns(text, adaptive['late'], alone['late'], 'safe adaptive late')}"
        f" the learner alone) and {text.num(adaptive['early'], RETURN)} early "
        f"({compare_returns(text, adaptive['early'], alone['early'], 'safe adaptive early')}"
        " the learner alone): "
        + text.verdict(
            bool(adaptive["early"] <= alone["early"]),
            "it gives up all of the skill's early gain.",
            "it keeps part of the skill's early gain.",
            what="safe adaptive gives up early gain",
        )
    )
    return text


def cliff_edge(both: pd.DataFrame) -> Prose:
    """CliffWalking with the safe and the edge skill: the fixed mixture's start and end.

    Args:
        both: The runs of both skills (``skill``, ``agent``, ``episode``, ``return``).

    Returns:
        The paragraph.
    """
    text, m = Prose(), windows(both, EARLY, LATE_FROM, ["skill", "agent"])
    safe, edge = m.loc[("safe", "fixed 1:1")], m.loc[("edge", "fixed 1:1")]
    alone, adaptive = m.loc[("edge", "learner alone")], m.loc[("edge", "adaptive")]
    text.add(
        f"With the edge skill the fixed mixture's first {count(text, EARLY)} episodes "
        f"average {text.num(edge['early'], RETURN)}, "
        f"{compare_returns(text, edge['early'], safe['early'], 'fixed edge vs safe early')} with "
        f"the safe one ({text.num(safe['early'], RETURN)}) and "
        f"{compare_returns(text, edge['early'], alone['early'], 'fixed edge vs alone early')} the "
        f"learner alone's {text.num(alone['early'], RETURN)}. Late it averages "
        f"{text.num(edge['late'], RETURN)}, "
        f"{compare_returns(text, edge['late'], safe['late'], 'fixed edge vs safe late')} with the "
        f"safe skill ({text.num(safe['late'], RETURN)}) and "
        f"{compare_returns(text, edge['late'], alone['late'], 'fixed edge vs alone late')} the "
        f"learner alone's {text.num(alone['late'], RETURN)}; its worst late episode returns "
        f"{text.num(edge['worst'], RETURN)}, "
        + text.verdict(
            bool(edge["worst"] > -100), "no fall", "a fall off the cliff", what="edge late fall"
        )
        + ". "
        + text.verdict(
            bool(edge["early"] < safe["early"]),
            "Advice that is best for an agent that follows it is risky for a mixture that takes "
            "half of its actions from a learner that knows nothing, next to a cliff.",
            "Here the shorter path's advice pays from the start.",
            what="edge starts worse",
        )
        + f" The adaptive ECM averages {text.num(adaptive['late'], RETURN)} late and "
        f"{text.num(adaptive['early'], RETURN)} early "
        f"({compare_returns(text, adaptive['early'], alone['early'], 'edge adaptive early')}"
        " the learner alone)."
    )
    return text
