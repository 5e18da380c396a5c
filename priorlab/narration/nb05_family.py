"""Notebook 05's sentences about section 5 (the family of random maps), and their helpers.

Split from :mod:`priorlab.narration.nb05` for size (as :mod:`priorlab.exercises.nb05_family` is
from its checker): :func:`family` reads the family's per-map table and summary
(:mod:`priorlab.experiments.mapfamily`) beside section 1's one map per size, and the small
helpers that both modules use to state a step count, a speed-up or one of the paper's numbers.
"""

from __future__ import annotations

import math
from typing import Any

import pandas as pd

from priorlab.experiments import mapfamily as mf
from priorlab.prose import Prose

__all__ = ["family", "family_head", "noise"]

_PAPER = {"<": "under {:,.0f}", ">": "more than {:,.0f}", "~": "~{:,.0f}"}
_SIZES = ("10x10", "25x25")


def _table(stats: pd.DataFrame, *by: str) -> pd.DataFrame:
    return stats.set_index(["world", "condition", *by])


def _steps(text: Prose, value: float, what: str = "") -> str:
    return text.num(value, "{:,.0f}", what=what)


def _x(text: Prose, value: float, what: str = "") -> str:
    return text.num(value, "{:.1f}x", what=what)


def _g(text: Prose, value: float, what: str = "") -> str:
    return text.num(value, "{:g}", what=what)


def _level(text: Prose) -> str:
    return text.num(0.95, "{:.0%}", what="interval level")


def _worlds(stats: pd.DataFrame) -> list[str]:
    return list(dict.fromkeys(stats["world"]))


def _interval(text: Prose, row: pd.Series, what: str) -> str:
    if not (math.isfinite(row["ci_low"]) and math.isfinite(row["ci_high"])):
        return "no interval (no run converged)"
    return f"{_steps(text, row['ci_low'], what)} to {_steps(text, row['ci_high'], what)}"


def _speedup(t: pd.DataFrame, world: str, condition: str) -> float:
    """TRA's censored mean over ``condition``'s, on ``world``."""
    return float(
        t.loc[(world, "TRA"), "censored_mean"] / t.loc[(world, condition), "censored_mean"]
    )


def _vs_paper(text: Prose, value: float, fact: dict[str, Any], unit: str, what: str) -> str:
    """``"above the paper's ~20x"``: ``value`` against one of the paper's numbers."""
    target, relation = float(fact["value"]), fact["relation"]
    shown = text.num(target, _PAPER[relation] + unit, what=f"paper {what}")
    if relation == "~" and target / mf.RATIO_AROUND <= value <= target * mf.RATIO_AROUND:
        word = text.verdict(True, "near", "far from", what=what)
    elif relation == "~":
        word = text.compare(value, target, "above", "below", "at", what=what)
    elif relation == "<":
        word = text.verdict(bool(value < target), "within", "above", what=what)
    else:
        word = text.verdict(bool(value > target), "beyond", "short of", what=what)
    return f"({word} the paper's {shown})"


# --- section 5: the family ----------------------------------------------------------------------


def family_head(text: Prose, summary: dict[str, Any], paper: dict[str, Any]) -> str:
    """The family's two medians, beside the paper's numbers and beside each other."""
    small, large = summary["10x10"]["ratio_median"], summary["25x25"]["ratio_median"]
    sizes, effect = paper["gridworld"]["sizes"], summary["size_effect"]["ratio_of_median_ratios"]
    word = text.compare(large, small, "larger", "smaller", "the same", what="family 25x25 vs 10x10")
    return (
        f"the median TRA/SBA ratio of censored means is {_x(text, small, 'family median 10x10')} "
        f"over the 10x10 maps {_vs_paper(text, small, sizes['10x10']['ratio'], 'x', 'f10')} "
        f"and {_x(text, large, 'family median 25x25')} over the 25x25 maps "
        f"{_vs_paper(text, large, sizes['25x25']['ratio'], 'x', 'f25')}: {word} at the larger "
        f"size (size effect {text.num(effect, '{:.2f}', what='size effect')}), "
        + text.verdict(
            bool(large > small),
            'as the paper\'s "greater as the state space size was increased" says',
            'which does not bear out the paper\'s "greater as the state space size was increased"',
            what="family bears out the paper",
        )
    )


def noise(text: Prose, summary: dict[str, Any]) -> str:
    """The medians' and the size effect's intervals, and what they leave open."""
    low, high = summary["size_effect"]["ci95"]
    ci = {s: [text.num(v, "{:.1f}") for v in summary[s]["ratio_ci95"]] for s in _SIZES}
    return (
        f"A small family is noisy: with {text.num(summary['10x10']['maps'])} maps per size the "
        f"medians' {_level(text)} intervals are {ci['10x10'][0]} to {ci['10x10'][1]} at 10x10 "
        f"and {ci['25x25'][0]} to {ci['25x25'][1]} at 25x25, and the size effect's, "
        f"{text.num(low, '{:.2f}', what='size effect low')} to "
        f"{text.num(high, '{:.2f}', what='size effect high')}, "
        + text.verdict(
            bool(low < 1 < high),
            "holds both answers to question 7: another seed, or another `config`, may give the "
            "other one",
            "lies on one side of one: this family's answer is clear, though its maps are few",
            what="size effect holds both answers",
        )
        + ". "
    )


def _tails(text: Prose, table: pd.DataFrame) -> str:
    out = []
    for s, f in mf.map_tails(table).items():
        spread = text.compare(
            f["spread"]["sba"], f["spread"]["tra"], "more", "less", "as much", what=f"spread {s}"
        )
        g = table[table["size"] == s].set_index("map")
        top = g.loc[f["top"]]
        stuck = ", ".join(
            f"map {text.num(m)} (unconverged runs: {text.num(r['tra_censored'])}; ratio "
            f"{text.num(r['ratio'], '{:.1f}')}, a lower bound)"
            for m, r in f["stuck"].iterrows()
        )
        out.append(
            f"At {s} the SBA's means vary {spread} from map to map than the TRA's (SBA "
            f"{_steps(text, f['sba'][0])} to {_steps(text, f['sba'][1])} steps, TRA "
            f"{_steps(text, f['tra'][0])} to {_steps(text, f['tra'][1])}); the largest ratio, "
            f"{text.num(top['ratio'], '{:.1f}', what=f'largest ratio {s}')} (map "
            f"{text.num(f['top'])}), comes from a TRA mean of {_steps(text, top['tra_mean'])} "
            f"against the SBA's {_steps(text, top['sba_mean'])}. "
            + (
                f"The TRA left runs unconverged at the {_steps(text, mf.BUDGETS[s])}-step "
                f"budget on {stuck}. "
                if stuck
                else ""
            )
        )
    return "".join(out)


def family(
    table: pd.DataFrame, summary: dict[str, Any], stats: pd.DataFrame, paper: dict[str, Any]
) -> Prose:
    """Section 5 read (after question 7): the family's medians, our maps among them, the tails.

    Args:
        table: :func:`~priorlab.experiments.mapfamily.per_map` of the family.
        summary: :func:`~priorlab.experiments.mapfamily.summarise` of it (both sizes).
        stats: Section 1's table (our one map per size).
        paper: :func:`priorlab.paper.paper_facts`.

    Returns:
        The paragraph.
    """
    text, t, by_map = Prose(), _table(stats), table.set_index(["size", "map"])
    ours = {s: _speedup(t, s, "OA+GH") for s in _SIZES}
    below = [
        f"{text.num(int((by_map.loc[s, 'ratio'] < ours[s]).sum()), what=f'maps below ours {s}')}"
        f" of the {text.num(len(by_map.loc[s]))} maps at {s}"
        for s in _SIZES
    ]
    target = float(paper["gridworld"]["sizes"]["25x25"]["ratio"]["value"])
    beyond = int((by_map.loc["25x25", "ratio"] > target).sum())
    short = (ours["25x25"] <= target, summary["25x25"]["ratio_median"] <= target)
    text.add(
        f"Over this family {family_head(text, summary, paper)}. Our own maps' ratios (the stars "
        "in the first figure), "
        + " and ".join(f"{_x(text, ours[s], f'speed-up {s} OA+GH')} at {s}" for s in _SIZES)
        + f", lie above {' and '.join(below)}. "
        + _tails(text, table)
        + text.verdict(
            int(by_map["sba_censored"].sum()) == 0,
            "Every SBA run converged. ",
            "Not every SBA run converged. ",
            what="SBA all converged",
        )
        + f"{text.num(beyond, what='maps beyond the paper')} of the 25x25 maps "
        f"{'has' if beyond == 1 else 'have'} a ratio above the paper's "
        f"{text.num(target, 'more than {:,.0f}x')}; our 25x25 map "
        f"{'falls short of' if short[0] else 'meets'} it and the family's median "
        f"{'falls short' if short[1] else 'meets it'}, "
        + text.verdict(
            short[0] == short[1],
            "so the comparison with the paper does not hinge on our map: it belongs to the "
            "method as we run it, with settings the paper does not give. ",
            "so our map is not a typical one for this comparison. ",
            what="our map is typical",
        )
        + noise(text, summary)
    )
    return text
