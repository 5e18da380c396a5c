"""Notebook 05's sentences about its runs (ablations: each skill alone, Sec. 4.2.1 and 6).

Each function takes what the notebook computed (section 1's ``stats``,
:func:`~priorlab.experiments.ablations.convergence_stats_seeded`; the weight ``sweep``; the
temperature and rule tables, :func:`~priorlab.experiments.ablations.sweep_stats_seeded`; the
family's per-map table and summary, :mod:`priorlab.experiments.mapfamily`) and returns a
:class:`~priorlab.prose.Prose` paragraph whose numbers, comparisons and verdicts are filled from
them, so that the words follow a student's ``config`` and ``seed`` (``paper``: the whole
:func:`priorlab.paper.paper_facts`). A ranking is said with its statistic, and two groups are told
apart only where their 95% intervals do not overlap (``ab.intervals_overlap``).
"""

from __future__ import annotations

import math
from itertools import combinations
from typing import Any

import pandas as pd

from priorlab.experiments import ablations as ab
from priorlab.narration.nb05_family import (
    _g,
    _interval,
    _level,
    _speedup,
    _steps,
    _table,
    _vs_paper,
    _worlds,
    _x,
    family,
    family_head,
    noise,
)
from priorlab.prose import Prose, relation_of
from priorlab.stats import censored_steps

__all__ = [
    "DRAMATIC",
    "SATURATED",
    "table_reading",
    "savings",
    "beside_paper",
    "weights",
    "temperatures",
    "rules",
    "family",
    "conclusions",
    "family",
]

#: Our reading of Sec. 6's "dramatically increased": at least this speed-up over TRA.
DRAMATIC = 5.0
#: A share of the pair's saving over TRA that we call "most of it".
SATURATED = 0.9
_FASTER = ("faster than", "slower than", "as fast as")


# --- section 1 ----------------------------------------------------------------------------------


def _converged(text: Prose, t: pd.DataFrame) -> str:
    short = [key for key, row in t.iterrows() if row["converged_runs"] < row["runs"]]
    head = text.verdict(
        not short,
        "Every run of every condition converged, so each censored mean is the plain mean",
        "Not every run converged",
        what="all converged",
    )
    if not short:
        return head + ". "
    parts = [
        f"{k} on {w} in {text.num(t.loc[(w, k), 'converged_runs'], what=f'converged {w} {k}')}"
        f" of its {text.num(t.loc[(w, k), 'runs'])} runs"
        for w, k in short
    ]
    return (
        f"{head}: {'; '.join(parts)}. These censored means are lower bounds, and so are the "
        "speed-ups over a censored TRA. "
    )


def _single(text: Prose, t: pd.DataFrame, w: str) -> str:
    """OA alone against GH alone on ``w``: censored mean, intervals, median."""
    oa, gh = t.loc[(w, "OA")], t.loc[(w, "GH")]
    word = text.compare(gh["censored_mean"], oa["censored_mean"], *_FASTER, what=f"OA vs GH {w}")
    both = ab.intervals_overlap(oa, gh)
    out = (
        f"On {w}, by the censored mean, OA alone is {word} GH alone "
        f"({_steps(text, oa['censored_mean'], f'censored mean {w} OA')} against "
        f"{_steps(text, gh['censored_mean'], f'censored mean {w} GH')} steps); the "
        f"{_level(text)} intervals of their means (over converged runs) "
        f"{text.verdict(both, 'overlap', 'do not overlap', what=f'intervals overlap {w} OA GH')} "
        f"({_interval(text, oa, f'interval {w} OA')} against "
        f"{_interval(text, gh, f'interval {w} GH')})"
        + (", so by the mean these runs do not single out the faster skill. " if both else ". ")
    )
    if not (math.isfinite(oa["median"]) and math.isfinite(gh["median"])):
        return out + "One of them has no converged run, so no median to rank them by. "
    by_median = text.compare(gh["median"], oa["median"], *_FASTER, what=f"OA vs GH median {w}")
    order = relation_of(gh["median"], oa["median"])
    agree = relation_of(gh["censored_mean"], oa["censored_mean"]) == order
    out += (
        f"By the median OA alone is {by_median} GH alone ({_steps(text, oa['median'])} against "
        f"{_steps(text, gh['median'])}): "
        + text.verdict(
            agree,
            "the two statistics agree. ",
            "the statistic decides the ranking, so say which one you use. ",
            what=f"statistics agree {w}",
        )
    )
    if not agree and order != "==":
        name = "GH" if order == "<" else "OA"
        row = t.loc[(w, name)]
        out += (
            f"{name} alone has the lower median, but its mean, {_steps(text, row['mean'])} "
            f"steps, is {text.num(row['mean'] / row['median'], '{:.1f}')} times that median: a "
            "tail of slow runs, which the mean counts. "
        )
    return out


def table_reading(stats: pd.DataFrame) -> Prose:
    """Section 1's table read: censored runs, and OA alone against GH alone by each statistic.

    Args:
        stats: The four conditions (``TRA``, ``OA``, ``GH``, ``OA+GH``) on each world.

    Returns:
        The paragraph.
    """
    text, t = Prose(), _table(stats)
    text.add(_converged(text, t))
    for w in _worlds(stats):
        text.add(_single(text, t, w))
    return text


def _shares(text: Prose, stats: pd.DataFrame) -> tuple[str, list[float]]:
    """Each single skill's share of the pair's saving, per world, in words and as values."""
    parts, values = [], []
    for w, share in ab.saving_shares(stats).items():
        if share is None:
            parts.append(f"on {w} the pair saves nothing over TRA")
            continue
        values += share.values()
        pct = {k: text.num(v, "{:.1%}", what=f"share {w} {k}") for k, v in share.items()}
        parts.append(f"on {w} OA alone gives {pct['OA']} of it and GH alone {pct['GH']}")
    return "; ".join(parts), values


def _factors(text: Prose, t: pd.DataFrame, worlds: list[str]) -> str:
    return "; ".join(
        f"on {w} OA alone {_x(text, _speedup(t, w, 'OA'), f'speed-up {w} OA')}, GH alone "
        f"{_x(text, _speedup(t, w, 'GH'), f'speed-up {w} GH')}, the pair "
        f"{_x(text, _speedup(t, w, 'OA+GH'), f'speed-up {w} OA+GH')}"
        for w in worlds
    )


def savings(stats: pd.DataFrame, conv: pd.DataFrame) -> Prose:
    """Section 1's two readings: learning steps saved, and the speed-up factor.

    Args:
        stats: Section 1's table (as :func:`table_reading`).
        conv: Its runs (:func:`~priorlab.experiments.ablations.convergence`).

    Returns:
        The paragraph.
    """
    text, t, worlds = Prose(), _table(stats), _worlds(stats)
    parts, shares = _shares(text, stats)
    text.add(f"Two ways to read the same table. In **learning steps saved** by the pair, {parts}. ")
    w, most = worlds[0], text.num(SATURATED, "{:.0%}")
    tra = censored_steps(conv[(conv["world"] == w) & (conv["condition"] == "TRA")])
    if shares:
        ratio = text.num(tra.mean() / tra.median(), "{:.1f}", what="TRA mean over median")
        text.add(
            text.verdict(
                bool(min(shares) > SATURATED),
                f"Either skill alone gives more than {most} of it: the share saturates",
                f"Not every skill alone gives more than {most} of it",
                what="shares saturate",
            )
            + f" (on {w} TRA's censored mean is {ratio} times its censored median, and its "
            f"slowest run uses {_steps(text, tra.max(), 'slowest TRA')} learning steps: the "
            "slowest runs weigh most in TRA's mean). "
        )
    text.add(
        "As a **speed-up factor** (TRA's censored mean over the condition's), which tells the "
        f"skills apart once the slow runs are gone: {_factors(text, t, worlds)}. "
    )
    for w in worlds:
        oa, gh = t.loc[(w, "OA"), "censored_mean"], t.loc[(w, "GH"), "censored_mean"]
        best = "OA" if oa <= gh else "GH"
        pair, single = t.loc[(w, "OA+GH")], t.loc[(w, best)]
        word = text.compare(
            single["censored_mean"], pair["censored_mean"], *_FASTER, what=f"pair vs {best} {w}"
        )
        both = text.verdict(
            ab.intervals_overlap(single, pair),
            "their intervals overlap",
            "their intervals do not overlap",
            what=f"intervals overlap {w} {best} pair",
        )
        text.add(f"On {w} the pair is {word} the faster single skill, {best} alone ({both}). ")
    return text


def beside_paper(stats: pd.DataFrame, paper: dict[str, Any]) -> Prose:
    """Section 1's pair beside the paper's SBA: its steps and its speed-up over TRA, per size.

    Args:
        stats: Section 1's table (as :func:`table_reading`).
        paper: :func:`priorlab.paper.paper_facts` (the whole dict).

    Returns:
        The paragraph.
    """
    text, t, worlds = Prose(), _table(stats), _worlds(stats)
    sizes, parts = paper["gridworld"]["sizes"], []
    for w in worlds:
        pair, up = t.loc[(w, "OA+GH"), "censored_mean"], _speedup(t, w, "OA+GH")
        bound = t.loc[(w, "TRA"), "converged_runs"] < t.loc[(w, "TRA"), "runs"]
        parts.append(
            f"on {w} our pair takes {_steps(text, pair, f'censored mean {w} OA+GH')} steps "
            f"{_vs_paper(text, pair, sizes[w]['SBA_convergence_steps'], '', f'SBA steps {w}')} "
            f"and its speed-up over TRA is {_x(text, up, f'speed-up {w} OA+GH')}"
            f"{', a lower bound' if bound else ''} "
            f"{_vs_paper(text, up, sizes[w]['ratio'], 'x', f'ratio {w}')}"
        )
    text.add("Beside the paper's numbers (printed at the top): " + "; ".join(parts) + ". ")
    if len(worlds) > 1:
        grow = text.compare(
            _speedup(t, worlds[1], "OA+GH"),
            _speedup(t, worlds[0], "OA+GH"),
            "larger than",
            "smaller than",
            "the same as",
            what="speed-up growth",
        )
        text.add(
            f"Our speed-up on {worlds[1]} is {grow} on {worlds[0]}, where the paper's grows with "
            "the size of the world. Notebook 04 discusses in its Sec. 5 why our numbers and the "
            "paper's may differ."
        )
    return text


# --- sections 2 to 4 ----------------------------------------------------------------------------


def _weights(text: Prose, sweep: pd.DataFrame) -> str:
    """The heat map: its fastest cells against equal weights, a weight that hurts, GH's part."""
    f = ab.weight_sweep_facts(sweep)
    ties, n = f["ties"], len(f["ties"])
    oas, ghs = sorted({a for a, _ in ties}), sorted({b for _, b in ties})
    if n == len(oas) * len(ghs) > 1:
        cells = (
            f"w_OA = {' or '.join(_g(text, a) for a in oas)} with w_GH = "
            f"{' or '.join(_g(text, b) for b in ghs)}"
        )
    else:
        cells = "; ".join(f"w_OA = {_g(text, a)} with w_GH = {_g(text, b)}" for a, b in ties)
    more = text.num(f["equal"] / f["best"] - 1, "{:.0%}", what="equal weights over fastest")
    out = (
        f"{text.num(n, what='fastest cells')} cell{'s' if n > 1 else ''} ({cells}) "
        f"{'share' if n > 1 else 'has'} the lowest censored mean of the grid, "
        f"{_steps(text, f['best'], 'fastest cell')} steps; the equal weights of section 1 take "
        f"{_steps(text, f['equal'], 'equal weights')}"
        + (" (the same). " if (1.0, 1.0) in ties else f" ({more} more). ")
    )
    out += text.verdict(
        f["worst_raise"] is not None,
        "More weight on a skill is not always better",
        "Raising a weight already above zero never slowed the agent in this grid",
        what="more weight hurts",
    )
    if f["worst_raise"] is not None:
        (a1, b1), (a2, b2) = f["worst_raise"]
        m = sweep.set_index(["w_oa", "w_gh"])["censored_mean"]
        axis, k, lo, hi = ("w_GH", "w_OA", b1, b2) if a1 == a2 else ("w_OA", "w_GH", a1, a2)
        out += (
            f": raising {axis} from {_g(text, lo)} to {_g(text, hi)} at {k} = "
            f"{_g(text, a1 if a1 == a2 else b1)} takes the censored mean from "
            f"{_steps(text, m[a1, b1])} to {_steps(text, m[a2, b2], 'weight that hurts')} steps"
        )
    row, without = f["gh_alone"], f["gh_not_helping"]
    return out + (
        f". GH alone (w_OA = {_g(text, 0)}) takes {_steps(text, row.min())} to "
        f"{_steps(text, row.max())} steps over w_GH from {_g(text, row.index.min())} to "
        f"{_g(text, row.index.max())}; "
        + text.verdict(
            not without,
            "without GH every w_OA is slower than with it, at every w_GH",
            "not every w_OA gains from GH at every w_GH (w_OA = "
            + " and ".join(_g(text, a) for a in without)
            + (" does not)" if len(without) == 1 else " do not)"),
            what="GH always helps",
        )
    )


def weights(sweep: pd.DataFrame) -> Prose:
    """Section 2's heat map read: its fastest cells, a weight that hurts, what GH adds.

    Args:
        sweep: :func:`~priorlab.experiments.ablations.weight_sweep` (a full grid with (1, 1)).

    Returns:
        The paragraph.
    """
    text = Prose()
    body = _weights(text, sweep)
    short = int((sweep["converged_runs"] < sweep["runs"]).sum())
    text.add(
        f"Read the heat map with question 3 in mind. {body}. "
        + text.verdict(
            short == 0,
            "Every run of every cell converged.",
            f"In {text.num(short, what='cells with censored runs')} cells not every run "
            "converged: their censored means are lower bounds.",
            what="sweep all converged",
        )
    )
    return text


def _apart(rows: pd.DataFrame) -> bool:
    """Whether every pair of the rows' intervals overlaps."""
    return all(
        ab.intervals_overlap(rows.loc[a], rows.loc[b]) for a, b in combinations(rows.index, 2)
    )


def _temperatures(text: Prose, temp_stats: pd.DataFrame) -> tuple[str, bool]:
    """GH alone's means over T and the pair's ranges; whether every pair of intervals overlaps."""
    st = temp_stats.set_index(["world", "condition", "temperature"])
    gh = st.loc[("10x10", "GH")]
    flags = [_apart(gh)]
    means = "; ".join(
        f"{_steps(text, r['censored_mean'], f'GH T={t:g}')} steps at T = {_g(text, t)}"
        for t, r in gh.iterrows()
    )
    out = (
        f"For GH alone on 10x10 the censored mean is {means}; "
        + text.verdict(
            flags[0],
            f"every pair of its intervals overlaps: with {text.num(gh['runs'].min())} "
            "heavy-tailed runs per temperature, these data single out no best temperature",
            "not every pair of its intervals overlaps",
            what="GH temperatures overlap",
        )
        + f"; its lowest mean comes at T = {_g(text, gh['censored_mean'].idxmin(), 'best T')}. "
    )
    pair = []
    for w in dict.fromkeys(st.index.get_level_values("world")):
        rows = st.loc[(w, "OA+GH")]
        flags.append(_apart(rows))
        overlap = text.verdict(
            flags[-1], "overlapping", "not all overlapping", what=f"pair temperatures overlap {w}"
        )
        pair.append(
            f"between {_steps(text, rows['censored_mean'].min())} and "
            f"{_steps(text, rows['censored_mean'].max())} steps on {w} (intervals {overlap})"
        )
    return out + "OA+GH stays " + " and ".join(pair) + ". ", all(flags)


def temperatures(temp_stats: pd.DataFrame) -> Prose:
    """Section 3's sweep read: GH alone and the pair over GH's temperature.

    Args:
        temp_stats: The temperature sweep's table (GH and OA+GH on 10x10; OA+GH elsewhere).

    Returns:
        The paragraph.
    """
    text = Prose()
    body, _ = _temperatures(text, temp_stats)
    done = bool((temp_stats["converged_runs"] == temp_stats["runs"]).all())
    text.add(
        "Read the bars before the means. "
        + body
        + text.verdict(
            done,
            "Every run of every temperature converged.",
            "Not every run converged: those censored means are lower bounds.",
            what="temperatures all converged",
        )
    )
    return text


def _rules(text: Prose, rule_stats: pd.DataFrame, budget: int) -> dict[str, str]:
    t = _table(rule_stats, "rule")
    n = {k: t.loc[("10x10", k, "sample"), "converged_runs"] for k in ("TRA", "OA", "GH", "OA+GH")}
    greedy = t.loc[("10x10", "TRA", "epsilon_greedy"), "converged_runs"]
    gh_vs_oa = text.compare(
        n["GH"], n["OA"], "more than", "fewer than", "as many as", what="GH vs OA sample"
    )
    pair = []
    for w in _worlds(rule_stats):
        s, e = t.loc[(w, "OA+GH", "sample")], t.loc[(w, "OA+GH", "epsilon_greedy")]
        overlap = text.verdict(
            ab.intervals_overlap(s, e), "overlapping", "apart", what=f"rules overlap {w}"
        )
        pair.append(
            f"on {w} {_steps(text, s['censored_mean'], f'pair sample {w}')} against "
            f"{_steps(text, e['censored_mean'], f'pair epsilon-greedy {w}')} steps (intervals "
            f"{overlap})"
        )
    return {
        "tra": f"{text.num(n['TRA'], what='TRA sample converged')} of its "
        f"{text.num(t.loc[('10x10', 'TRA', 'sample'), 'runs'])} runs within "
        f"{_steps(text, budget)} steps on 10x10 "
        f"({text.num(greedy, what='TRA epsilon-greedy converged')} under epsilon-greedy)",
        "skills": f"OA alone converges in {text.num(n['OA'], what='OA sample converged')} runs, "
        f"GH alone in {text.num(n['GH'], what='GH sample converged')} ({gh_vs_oa} OA alone), "
        f"the pair in {text.num(n['OA+GH'], what='pair sample converged')}",
        "pair": "; ".join(pair),
    }


def rules(rule_stats: pd.DataFrame, budget: int) -> Prose:
    """Section 4 read (after question 6): each condition under the sampling rule.

    Args:
        rule_stats: The rule comparison's table (the four conditions on 10x10, OA+GH elsewhere).
        budget: The 10x10 comparison's budget of learning steps.

    Returns:
        The paragraph.
    """
    text = Prose()
    r = _rules(text, rule_stats, budget)
    text.add(
        "With a greedy p_0 (the stated setting's `p0`) and the sampling rule, TRA's p_ECM *is* "
        "p_0: it leaves its greedy action only to break ties (question 5), so once the values of "
        f"a state differ it repeats itself. Under sampling the TRA converges in {r['tra']}. The "
        "skills are then the only exploration, and only where they disagree with the learner. OA "
        "is one-hot everywhere except at a tie in front of an obstacle, where it splits between "
        "the two turns; GH spreads its probability over all three actions in every state, so it "
        f"keeps every action possible. Under sampling {r['skills']}. The pair's censored mean "
        f"under sampling against epsilon-greedy: {r['pair']}."
    )
    return text


def conclusions(
    stats: pd.DataFrame,
    sweep: pd.DataFrame,
    temp_stats: pd.DataFrame,
    rule_stats: pd.DataFrame,
    summary: dict[str, Any],
    paper: dict[str, Any],
    budget: int,
) -> Prose:
    """The notebook's conclusions, points 1 to 5, from the tables above.

    Args:
        stats: Section 1's table.
        sweep: Section 2's weight sweep.
        temp_stats: Section 3's temperature table.
        rule_stats: Section 4's rule table.
        summary: Section 5's family summary.
        paper: :func:`priorlab.paper.paper_facts`.
        budget: Section 4's 10x10 budget.

    Returns:
        A numbered list of Markdown.
    """
    text, t, worlds = Prose(), _table(stats), _worlds(stats)
    ups = [_speedup(t, w, k) for w in worlds for k in ("OA", "GH")]
    small = [
        (w, k)
        for w in worlds
        for k in ("OA", "GH")
        if ab.intervals_overlap(t.loc[(w, k)], t.loc[(w, "OA+GH")])
    ]
    first = text.verdict(bool(min(ups) >= DRAMATIC), "holds", "does not hold", what="guess 1")
    second = text.verdict(len(small) == len(ups), "holds", "does not hold", what="guess 2")
    added = ": " * bool(small) + "; ".join(
        f"{'GH' if k == 'OA' else 'OA'} added to {k} on {w}" for w, k in small
    )
    shares, _ = _shares(text, stats)
    text.add(
        f"1. **Sec. 6's guess: its first half {first}, its second {second}.** The paper guesses "
        'that either skill alone "would have dramatically increased the speed of learning" (we '
        f'read: at least {_x(text, DRAMATIC)} faster than TRA by the censored mean) and that "a '
        "second skill may have only offered a small increase beyond that\" (we read: the pair's "
        f"interval overlaps the single skill's). The speed-ups over TRA: "
        f"{_factors(text, t, worlds)}. The second skill adds little by that reading in "
        f"{text.num(len(small), what='small increases')} of the {text.num(len(ups))} cases"
        f"{added}. In learning steps saved by the pair, {shares}. {_converged(text, t)}\n"
    )
    text.add(
        "2. **The weights.** Under epsilon-greedy selection only p_ECM's greedy action (and its "
        f"ties) counts, so the weights matter where they change which source wins. "
        f"{_weights(text, sweep)}.\n"
    )
    body, same = _temperatures(text, temp_stats)
    matters = text.verdict(
        same, "singles out no best value here", "matters here", what="temperature matters"
    )
    text.add(f"3. **GH's temperature {matters}.** {body}\n")
    r = _rules(text, rule_stats, budget)
    text.add(
        f"4. **The selection rule.** Under sampling the TRA converges in {r['tra']}; "
        f"{r['skills']}. The pair under sampling against epsilon-greedy: {r['pair']}.\n"
    )
    text.add(
        f"5. **Beyond one map.** Over {text.num(summary['10x10']['maps'])} random maps per size "
        f"with the paper's counts, {family_head(text, summary, paper)}. {noise(text, summary)}"
        "`priorlab reproduce mapfamily` runs the full study, whose numbers report.md sets "
        "beside the paper."
    )
    return text
