"""What notebook 06 says about its runs: bad advice, adaptive weights, rivals, CliffWalking.

Each function takes the run's results and returns a :class:`~priorlab.prose.Prose` paragraph.
The grid-world ones take the statistics table the notebook computes (one row per world and
condition: ``runs``, ``converged_runs``, ``censored_mean``, ``censored_median``,
``median_exact``), the CliffWalking ones a frame of returns (``agent``, ``episode``,
``return``; ``skill`` where two skills ran). Two conditions are compared by censored mean and
by censored median; either decides only where the smaller of the two is exact.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.prose import Prose

from .nb06_cliff import EARLY, LATE_FROM, cliff_edge, cliff_safe, compare_returns, windows
from .nb06_cliff import RETURN as _RETURN
from .nb06_cliff import count as _int

__all__ = ["BAD_SKILLS", "reading", "bad_advice", "ignored_skill", "rivals"]
__all__ += ["state_weights", "cliff_safe", "cliff_edge", "conclusions"]

#: The bad skills of section 1, each mixed 1:1 with the learner.
BAD_SKILLS = ("WALL", "AVOID", "GH-WRONG")
#: The rivals given good skills (OA+GH), and those given the wall-seeking skill.
GOOD_RIVALS = ("REUSE", "ROLLIN", "PRODUCT", "QINIT", "SHAPE-POT")
WALL_METHODS = ("WALL", "ADAPT:WALL", "REUSE:WALL", "ROLLIN:WALL", "PRODUCT:WALL")
_STEPS = "{:,.0f}"
_RATIO = "{:.2f}"
_SLOWER = ("slower than", "faster than", "as fast as")


def _table(stats: pd.DataFrame) -> pd.DataFrame:
    """``stats`` indexed by ``(world, condition)``."""
    if isinstance(stats.index, pd.MultiIndex):
        return stats
    return stats.set_index(["world", "condition"])


def _has(table: pd.DataFrame, world: str, name: str) -> bool:
    return (world, name) in table.index


def _worlds(table: pd.DataFrame) -> list[str]:
    return list(dict.fromkeys(table.index.get_level_values(0)))  # in the table's order


def _by_mean(text: Prose, table: pd.DataFrame, world: str, name: str, ref: str) -> str:
    """``"<name> is faster than <ref> by censored mean (a against b steps)"``, recorded.

    Sure only where the smaller censored mean is exact (every run converged): the other is a
    lower bound on its mean, so the order holds whatever its unconverged runs need.
    """
    a, b = table.loc[(world, name)], table.loc[(world, ref)]
    ma, mb = float(a["censored_mean"]), float(b["censored_mean"])
    word = text.compare(ma, mb, *_SLOWER, what=f"{world} {name} vs {ref} by mean")
    smaller = a if ma < mb else b
    sure = bool(smaller["converged_runs"] == smaller["runs"])
    tail = text.verdict(sure, "", "; the smaller is a lower bound: a rough guide", what="")
    return (
        f"`{name}` is {word} `{ref}` by censored mean ({text.num(ma, _STEPS)} "
        f"against {text.num(mb, _STEPS)} steps{tail})"
    )


def _by_median(text: Prose, table: pd.DataFrame, world: str, name: str, ref: str) -> str:
    """How ``name`` compares with ``ref`` by censored median, or why the medians cannot say."""
    a, b = table.loc[(world, name)], table.loc[(world, ref)]
    ma, mb = float(a["censored_median"]), float(b["censored_median"])
    smaller = a if ma < mb else b
    exact = bool(a["median_exact"] and b["median_exact"])
    decided = exact or (ma != mb and bool(smaller["median_exact"]))
    what = f"{world} {name} vs {ref} by median"
    numbers = f"({text.num(ma, _STEPS)} against {text.num(mb, _STEPS)} steps"
    if not decided:
        words = text.verdict(decided, "", "by median no verdict", what=f"{what} decided")
        return f"{words} {numbers}, the smaller only a lower bound)"
    return f"{text.compare(ma, mb, 'slower', 'faster', 'as fast', what=what)} by median {numbers})"


def _counts(text: Prose, table: pd.DataFrame, world: str, name: str, ref: str) -> str:
    """``"<k> of <n> runs converge, more than <ref>'s <k0>"``, recorded."""
    k, n = int(table.loc[(world, name), "converged_runs"]), int(table.loc[(world, name), "runs"])
    k0 = int(table.loc[(world, ref), "converged_runs"])
    word = text.compare(
        k, k0, "more than", "fewer than", "as many as", what=f"{world} {name} vs {ref} converged"
    )
    return f"{_int(text, k)} of {_int(text, n)} runs converge, {word} `{ref}`'s {_int(text, k0)}"


def _against(text: Prose, table: pd.DataFrame, world: str, name: str, ref: str) -> str:
    """One line: ``name`` against ``ref`` by mean, by median and by converged runs."""
    return (
        f"{_by_mean(text, table, world, name, ref)}, {_by_median(text, table, world, name, ref)}; "
        f"{_counts(text, table, world, name, ref)}"
    )


def reading(stats: pd.DataFrame) -> Prose:
    """How far the censored statistics of the run are exact: TRA's converged runs per world.

    Args:
        stats: The statistics table (see the module docstring).

    Returns:
        The paragraph.
    """
    table, text = _table(stats), Prose()
    for world in _worlds(table):
        tra = table.loc[(world, "TRA")]
        k, n = int(tra["converged_runs"]), int(tra["runs"])
        exact, total = int(table.loc[world]["median_exact"].sum()), len(table.loc[world])
        all_k = text.verdict(
            k == n,
            "its censored mean is its mean",
            "its censored mean is a lower bound, and so is the speed-up by mean of every "
            "condition that always converges",
            what=f"{world} TRA all converged",
        )
        median = text.verdict(
            bool(tra["median_exact"]),
            "its censored median is exact",
            "its censored median is only a bound, so the speed-ups by median are lower bounds "
            "as well (NaN where the condition's own median is also only a bound)",
            what=f"{world} TRA median exact",
        )
        text.add(
            f"On {world}, `TRA` converges in {_int(text, k)} of {_int(text, n)} "
            f"runs: {all_k}; {median}. More than half of the runs converge (an exact median) "
            f"for {_int(text, exact)} of its {_int(text, total)} conditions.\n\n"
        )
    return text


def _adaptive_tally(table: pd.DataFrame) -> tuple[int, int, int]:
    """How often the adaptive ECM beats the fixed mixture with a bad skill: by mean, by median."""
    by_mean = by_median = cases = 0
    for world in _worlds(table):
        for bad in BAD_SKILLS:
            if not (_has(table, world, bad) and _has(table, world, f"ADAPT:{bad}")):
                continue
            fixed, adaptive = table.loc[(world, bad)], table.loc[(world, f"ADAPT:{bad}")]
            cases += 1
            by_mean += bool(adaptive["censored_mean"] < fixed["censored_mean"])
            by_median += bool(
                adaptive["censored_median"] < fixed["censored_median"] and adaptive["median_exact"]
            )
    return by_mean, by_median, cases


def bad_advice(stats: pd.DataFrame) -> Prose:
    """Section 1: the fixed mixture and the adaptive ECM, with good and with bad skills.

    Args:
        stats: The statistics table of section 1's conditions (see the module docstring).

    Returns:
        The paragraph: one bullet per comparison, and the verdicts they add up to.
    """
    table, text = _table(stats), Prose()
    text.add("What the tables say, read with the converged counts:\n\n* **Good skills.** ")
    for world in _worlds(table):
        text.add(f"On {world}: {_against(text, table, world, 'ADAPT:OA+GH', 'OA+GH')}. ")
    text.add(
        "The adaptive ECM judges the skills by the learner's Q, so wherever the learner has "
        "values, soft advice is charged a regret against the learner's greedy action "
        "(question 2 computes one such step).\n"
    )
    for label, prefix in (("fixed weights", ""), ("adaptive weights", "ADAPT:")):
        text.add(f"* **Bad skills, {label}, against `TRA`.**\n")
        for world in _worlds(table):
            for bad in BAD_SKILLS:
                text.add(f"  * {world}: {_against(text, table, world, prefix + bad, 'TRA')}.\n")
    text.add("* **Bad skills, adaptive against fixed weights.**\n")
    for world in _worlds(table):
        for bad in BAD_SKILLS:
            text.add(f"  * {world}: {_against(text, table, world, 'ADAPT:' + bad, bad)}.\n")
    by_mean, by_median, cases = _adaptive_tally(table)
    every = text.verdict(
        by_mean == cases and by_median == cases,
        "faster than the fixed mixture with every bad skill on both worlds, by both statistics",
        "not faster than the fixed mixture with every bad skill on both worlds by both statistics",
        what="adaptive beats fixed with every bad skill",
    )
    text.add(
        f"\nSo the adaptive ECM is {every}: by censored mean in {_int(text, by_mean)} of "
        f"the {_int(text, cases)} cases, by an exact smaller median in "
        f"{_int(text, by_median)}."
    )
    return text


def ignored_skill(quality: Any, below: float, changed: int, steps: int) -> Prose:
    """What the adaptive ECM has learned of the wall-seeking skill at the end of one run.

    Args:
        quality: The quality factors ``g`` (learner, WALL).
        below: The fraction of the changed states where WALL's weight is below the learner's.
        changed: How many states' weights have changed.
        steps: The run's learning steps.

    Returns:
        The paragraph.
    """
    text, g = Prose(), float(np.asarray(quality)[1])
    everywhere = text.verdict(
        g < 5e-5,
        "The quality factor is shared by all states, so the skill is ignored everywhere, also "
        "in states the learner has not explored.",
        "The quality factor has not fallen to zero, so where the learner has not explored the "
        "skill still has a say.",
        what="WALL ignored everywhere",
    )
    text.add(
        f"After {text.num(steps, '{:,d}')} learning steps WALL's quality factor is "
        f"{text.num(g, '{:.4f}', what='g WALL')}, and its weight is below the learner's in "
        f"{text.num(below, '{:.0%}', what='WALL below')} of the {_int(text, changed)} "
        f"states whose weights have changed. {everywhere}"
    )
    return text


def state_weights(stats: pd.DataFrame) -> Prose:
    """Fixed weights that vary over the states (``STATE:OA+GH``) against the SBA's (``OA+GH``).

    Args:
        stats: The statistics table of both conditions (and any others).

    Returns:
        One line per world: by censored mean, by censored median and by converged runs.
    """
    table, text = _table(stats), Prose()
    text.add("With obstacle avoidance counted only where the way ahead is blocked:\n")
    for world in _worlds(table):
        if _has(table, world, "STATE:OA+GH") and _has(table, world, "OA+GH"):
            text.add(f"* {world}: {_against(text, table, world, 'STATE:OA+GH', 'OA+GH')}.\n")
    return text


def _add_rivals_vs_fixed(text: Prose, table: Any, worlds: Any) -> bool:
    """Add :func:`_rivals_vs_fixed`'s sentence for each world; whether no rival wins on any."""
    verdicts = []
    for world in worlds:
        sentence, none_wins = _rivals_vs_fixed(text, table, world)
        verdicts.append(none_wins)
        text.add(sentence + " ")
    return all(verdicts)


def _rivals_vs_fixed(text: Prose, table: pd.DataFrame, world: str) -> tuple[str, bool]:
    """The good-skill rivals run on ``world`` against OA+GH: a sentence, and whether none wins."""
    names = [n for n in GOOD_RIVALS if _has(table, world, n)]
    fixed = table.loc[(world, "OA+GH")]
    parts, none_wins = [], True
    for column, label in (("censored_mean", "censored mean"), ("censored_median", "median")):
        values = [float(table.loc[(world, n), column]) for n in names]
        lo, hi = min(values), max(values)
        words = ("more steps than", "fewer steps than", "as many steps as")
        word = text.compare(fixed[column], lo, *words, what=f"{world} OA+GH vs rivals {label}")
        none_wins &= bool(fixed[column] <= lo)
        parts.append(
            f"by {label} `OA+GH` needs {word} the best of them "
            f"({text.num(fixed[column], _STEPS)}; the rivals {text.num(lo, _STEPS)} to "
            f"{text.num(hi, _STEPS)})"
        )
    listed = ", ".join(f"`{n}`" for n in names)
    return f"On {world} (rivals run there: {listed}), {'; '.join(parts)}.", none_wins


def rivals(
    stats: pd.DataFrame, naive_last: dict[str, list[int]], shortest: dict[str, int]
) -> Prose:
    """Section 2: naive and potential shaping, the rivals with good skills and with WALL.

    Args:
        stats: The statistics table of every condition run (see the module docstring).
        naive_last: ``{world: the steps of each SHAPE-NAIVE run's last greedy evaluation}``.
        shortest: ``{world: the task's shortest path}``.

    Returns:
        The paragraph.
    """
    table, text = _table(stats), Prose()
    text.add("What it says:\n\n* **Shaping.** ")
    for world, name in ((w, n) for w in _worlds(table) for n in ("SHAPE-NAIVE", "SHAPE-POT")):
        if _has(table, world, name):
            row = table.loc[(world, name)]
            text.add(
                f"On {world} `{name}` converges in {_int(text, row['converged_runs'])} "
                f"of {_int(text, row['runs'])} runs. "
            )
        last = sorted(set(naive_last.get(world, []))) if name == "SHAPE-NAIVE" else []
        if last and _has(table, world, name):
            words = ("a longer path than", "a shorter path than", "the length of")
            longest = text.compare(max(last), shortest[world], *words, what=f"{world} naive path")
            shown = " or ".join(_int(text, v) for v in last)
            text.add(
                f"Its runs' last greedy evaluations take {shown} steps, {longest} the task's "
                f"shortest path ({_int(text, shortest[world])}). "
            )
    text.add("\n* **Good skills.** ")
    text.add(
        text.verdict(
            _add_rivals_vs_fixed(text, table, _worlds(table)),
            "So no rival run here beats the paper's fixed mixture, by either statistic.",
            "So some rival run here beats the paper's fixed mixture, by one statistic at least.",
            what="no rival beats OA+GH",
        )
        + "\n* **With the wall-seeking skill**, against `TRA`:\n"
    )
    for world in _worlds(table):
        if _has(table, world, "REUSE:WALL"):
            for name in (n for n in WALL_METHODS if _has(table, world, n)):
                text.add(f"  * {world}: {_against(text, table, world, name, 'TRA')}.\n")
    text.add(
        "\n  Of these methods only the adaptive ECM is built to ignore advice (Sec. 6's "
        "question): roll-in hands over to the learner on a fixed schedule, whatever the advice "
        "is worth, and pi-reuse, as implemented here, never hands over: every episode starts "
        "by following the skill."
    )
    return text


def conclusions(
    stats: pd.DataFrame,
    both: pd.DataFrame,
    naive_last: dict[str, list[int]],
    shortest: dict[str, int],
    wall_quality: float,
) -> Prose:
    """The notebook's conclusions on the paper's open questions (Sec. 6), from this run.

    Args:
        stats: The statistics table of every condition run.
        both: The CliffWalking runs of both skills (see :func:`cliff_edge`).
        naive_last: See :func:`rivals`.
        shortest: See :func:`rivals`.
        wall_quality: WALL's quality factor at the end of the separate adaptive run.

    Returns:
        The paragraph: a numbered list.
    """
    table, text = _table(stats), Prose()
    worlds = _worlds(table)
    big = worlds[-1]
    means = {b: float(table.loc[(big, b), "censored_mean"]) for b in BAD_SKILLS}
    counts = {b: int(table.loc[(big, b), "converged_runs"]) for b in BAD_SKILLS}
    worst = max(BAD_SKILLS, key=lambda b: (means[b], -counts[b]))
    others = [
        f"{text.compare(means[worst], means[b], 'above', 'below', 'level with', what=b)} `{b}`'s "
        f"{text.num(means[b], _STEPS)} ({_int(text, counts[b])} converged)"
        for b in BAD_SKILLS
        if b != worst
    ]
    text.add(
        "What the tables above say about the paper's open questions (Sec. 6), for these tasks, "
        f"budgets and seeds:\n\n1. **Bad advice and a fixed-weight mixture.** On {big} "
        f"`{worst}` costs the most: censored mean {text.num(means[worst], _STEPS)} steps "
        f"({_int(text, counts[worst])} runs converged), {' and '.join(others)}. "
        "Against `TRA`:\n"
    )
    for world in worlds:
        for bad in BAD_SKILLS:
            text.add(f"   * {world}: {_against(text, table, world, bad, 'TRA')}.\n")
    text.add("   The paper's ECM has no way to notice any of it.\n")
    m = windows(both, EARLY, LATE_FROM, ["skill", "agent"])
    _conclude_adaptive(text, table, worlds, m, wall_quality)
    text.add(
        text.verdict(
            _add_rivals_vs_fixed(text, table, worlds),
            "No rival run here beats the fixed mixture.",
            "Some rival run here beats the fixed mixture.",
            what="conclusion no rival beats OA+GH",
        )
        + "\n4. **Sec. 2.5's warning.** "
    )
    _conclude_shaping(text, table, worlds, naive_last, shortest)
    _conclude_cliff(text, m)
    for world in worlds:
        k, n = table.loc[(world, "TRA"), ["converged_runs", "runs"]]
        text.add(f"`TRA` converged in {_int(text, k)} of {_int(text, n)} runs on {world}. ")
    text.add(
        "Where it did not always converge, the speed-up by censored mean of a condition that "
        "always converged is a lower bound; `eta_quality` was chosen on these tasks, so the "
        "adaptive numbers flatter it somewhat."
    )
    return text


def _conclude_adaptive(
    text: Prose, table: pd.DataFrame, worlds: list[str], m: pd.DataFrame, wall_quality: float
) -> None:
    """Conclusion 2: the adaptive ECM with bad skills, with good ones, on CliffWalking."""
    by_mean, by_median, cases = _adaptive_tally(table)
    text.add(
        "2. **Adapting the weights from the learner's Q.** With a bad skill the adaptive ECM "
        f"has the smaller censored mean in {_int(text, by_mean)} of "
        f"{_int(text, cases)} cases and an exact smaller median in "
        f"{_int(text, by_median)}; in the separate run WALL's quality factor ends at "
        f"{text.num(wall_quality, '{:.4f}')}. With good skills it gives up speed: "
    )
    for world in worlds:
        text.add(f"on {world}, {_by_mean(text, table, world, 'ADAPT:OA+GH', 'OA+GH')}; ")
    ad, alone = m.loc[("safe", "adaptive"), "early"], m.loc[("safe", "learner alone"), "early"]
    text.add(
        f"on CliffWalking its first episodes average {text.num(ad, _RETURN)}, "
        f"{compare_returns(text, ad, alone, 'conclusion adaptive vs alone early')} the learner "
        f"alone's {text.num(alone, _RETURN)}. A weighting function that \"varies over the state "
        'space", adjusted as the agent learns, can be built; doing it without losing the good '
        "skills' speed-up is not solved here.\n3. **The rivals with good skills.** "
    )


def _conclude_shaping(
    text: Prose,
    table: pd.DataFrame,
    worlds: list[str],
    naive_last: dict[str, list[int]],
    shortest: dict[str, int],
) -> None:
    """Conclusion 4: naive against potential-based shaping."""
    for world in worlds:
        if _has(table, world, "SHAPE-NAIVE") and naive_last.get(world):
            k = int(table.loc[(world, "SHAPE-NAIVE"), "converged_runs"])
            pot = int(table.loc[(world, "SHAPE-POT"), "converged_runs"])
            longer = sum(v > shortest[world] for v in naive_last[world])
            text.add(
                f"On {world} naive shaping converges in {_int(text, k)} runs and ends "
                f"{_int(text, longer)} of them on a path longer than the shortest; "
                f"potential shaping converges in {_int(text, pot)}. "
            )
    text.add(
        "A bonus for following the skills changes the task (question 4); a potential keeps it."
        "\n5. **Fixed weights on CliffWalking.** "
    )


def _conclude_cliff(text: Prose, m: pd.DataFrame) -> None:
    """Conclusion 5: fixed weights on CliffWalking, late and early."""
    for skill in ("safe", "edge"):
        fixed, solo = m.loc[(skill, "fixed 1:1"), "late"], m.loc[(skill, "learner alone"), "late"]
        text.add(
            f"With the {skill} skill the fixed mixture's late episodes average "
            f"{text.num(fixed, _RETURN)}, {compare_returns(text, fixed, solo, f'{skill} late')} "
            f"the learner alone's {text.num(solo, _RETURN)}. "
        )
    e, s = m.loc[("edge", "fixed 1:1"), "early"], m.loc[("safe", "fixed 1:1"), "early"]
    text.add(
        f"Early the edge skill's mixture averages {text.num(e, _RETURN)}, "
        f"{compare_returns(text, e, s, 'conclusion edge vs safe early')} the safe one's "
        f"{text.num(s, _RETURN)}.\n\n"
    )
