"""Notebook 04's sentences beside the paper (its section 5), and the helpers nb04 shares.

Split from :mod:`priorlab.narration.nb04` by concept (as :mod:`priorlab.narration.nb05_family`
is from nb05): :func:`beside_the_paper` sets our numbers beside the paper's under both readings
of its counts, :func:`gap_grows` says whether the gap grows from 10×10 to 25×25, and the small
helpers state a step count, a ratio or one of the paper's numbers.
"""

from __future__ import annotations

from typing import Any

from priorlab.prose import Prose

__all__ = [
    "ABOVE",
    "HIGHER",
    "SIZES",
    "all_converged",
    "beside_the_paper",
    "gap_grows",
    "ratio",
    "ratios",
    "steps",
    "vs_paper",
]

#: The paper's two worlds, in order.
SIZES = ("10x10", "25x25")


def steps(text: Prose, value: float, what: str) -> str:
    """A step count, recorded as a number the text states."""
    return text.num(value, "{:,.0f}", what=what)


def ratio(text: Prose, value: float, what: str, fmt: str = "{:.1f}×") -> str:
    """A ratio, recorded as a number the text states."""
    return text.num(value, fmt, what=what)


#: A comparison's words: a ratio against another, a step count against another.
ABOVE, HIGHER = ("above", "below", "equal to"), ("a higher", "a lower", "the same")


def vs_paper(text: Prose, ours: float, paper: float, what: str) -> str:
    """The words "above", "within" or "exactly": a step count of ours against the paper's."""
    return text.compare(ours, paper, "above", "within", "exactly", what=what)


def ratios(text: Prose, summary: dict[str, Any], label: str) -> str:
    """The TRA/SBA ratios of censored means of each world, as "4.2× at 10x10, ..."."""
    return ", ".join(
        f"{ratio(text, v['ratio_mean_floor'], f'{label} censored ratio {k}')} at {k.split()[-1]}"
        for k, v in summary.items()
        if "ratio_mean_floor" in v
    )


def all_converged(agent: dict[str, Any]) -> bool:
    """Whether every run of an agent's summary converged."""
    return agent["converged_runs"] == agent["runs"]


def beside_the_paper(
    summary: dict[str, Any], reach: dict[tuple[str, str], int | None], paper: dict[str, Any]
) -> Prose:
    """Sec. 5: our numbers beside the paper's, both readings, and whether the gap grows.

    Args:
        summary: :func:`~priorlab.experiments.gridworld.summarise` of the paper's worlds.
        reach: ``(size, agent) ->`` the step from which Fig. 14's averaged curve stays at the
            optimum (``None``: never).
        paper: ``paper_facts("gridworld")["sizes"]``.

    Returns:
        The paragraphs (Markdown, separated by blank lines).
    """
    text = Prose()
    s10, s25 = summary["10x10"], summary["25x25"]
    all_sba = all(all_converged(summary[z]["SBA"]) for z in SIZES)
    faster = all(
        summary[z]["SBA"]["convergence_steps_mean_floor"]
        < summary[z]["TRA"]["convergence_steps_mean_floor"]
        for z in SIZES
    )
    text.add(
        "**What the run shows.** "
        + text.verdict(
            all_sba,
            "Every skill-based run converges, at both sizes",
            "Not every skill-based run converges",
            what="every SBA run converges",
        )
        + ", and on censored means the skill-based agent is "
        + text.verdict(
            faster, "faster than", "not faster than", what="SBA faster on censored means"
        )
        + " the tabula rasa agent at both sizes.\n\n"
    )
    sba10, tra10 = s10["SBA"], s10["TRA"]
    p_sba10 = paper["10x10"]["SBA_convergence_steps"]["value"]
    text.add(
        "**Two readings of the paper's numbers.** *Our reading* is a mean of each run's "
        "censored convergence step: then our 10×10 SBA needs "
        f"{steps(text, sba10['convergence_steps_mean_floor'], 'SBA 10x10 censored mean')} "
        f"steps, {vs_paper(text, sba10['convergence_steps_mean_floor'], p_sba10, 'SBA 10x10')}"
        f" the paper's {steps(text, p_sba10, 'paper SBA 10x10')}; our TRA needs "
        f"{steps(text, tra10['convergence_steps_mean_floor'], 'TRA 10x10 censored mean')} "
        f"(paper: nearly "
        f"{steps(text, paper['10x10']['TRA_convergence_steps']['value'], 'paper TRA 10x10')}). "
    )
    _curve_reading(text, reach, p_sba10)
    _median_reading(text, s10, paper)
    sba25, tra25 = s25["SBA"], s25["TRA"]
    p_sba25 = paper["25x25"]["SBA_convergence_steps"]["value"]
    text.add(
        f"**At 25×25** our SBA needs "
        f"{steps(text, sba25['convergence_steps_mean_floor'], 'SBA 25x25 censored mean')} steps "
        f"on average, "
        + vs_paper(text, sba25["convergence_steps_mean_floor"], p_sba25, "SBA 25x25")
        + f" the paper's {steps(text, p_sba25, 'paper SBA 25x25')}; "
        f"{text.num(tra25['runs'] - tra25['converged_runs'], '{:d}', what='TRA 25x25 missed')} "
        f"of the {text.num(tra25['runs'], '{:d}', what='TRA 25x25 runs')} tabula rasa runs do not "
        f"converge within their budget.\n\n"
    )
    text.add(gap_grows(text, summary, "these maps", paper).rstrip())
    return text


def _partly(on_median: bool, on_floor: bool) -> str:
    """The words for a claim that does not hold on both measures."""
    if on_median or on_floor:
        return f"holds only on {'medians' if on_median else 'censored means'}"
    return "does not hold"


def gap_grows(
    text: Prose, summary: dict[str, Any], where: str, paper: dict[str, Any] | None
) -> str:
    """Whether the gap grows from 10×10 to 25×25 (the paper's claim in Sec. 4.2.2), as a sentence.

    The paper's claim that the difference is even more dramatic at 25×25 holds here when the
    TRA/SBA ratio grows with size both on medians of converged runs and on censored means (the
    verdict's ``what`` is ``where``; its words say which measure it holds on, if one).

    Args:
        text: The paragraph the sentence's claims are recorded in (the caller adds it).
        summary: A summary with a 10×10 and a 25×25 world (in that order).
        where: How to name the maps (``"these maps"``).
        paper: The paper's sizes (its 25×25 ratio is quoted), or ``None``.

    Returns:
        The sentence (``""`` if a ratio is missing: no converged run of an agent).
    """
    small, large = (summary[k] for k in summary)
    keys = ("ratio_median", "ratio_mean_floor")
    if not all(k in small and k in large for k in keys):
        return ""
    on_median = large["ratio_median"] > small["ratio_median"]
    on_floor = large["ratio_mean_floor"] > small["ratio_mean_floor"]
    words = ("grows", "shrinks", "stays the same")
    sentence = (
        "**The paper's claim that the difference is even more dramatic at 25×25 "
        + text.verdict(bool(on_median and on_floor), "holds", _partly(on_median, on_floor), where)
        + f" on {where}** with your settings: on medians the gap "
        + text.compare(
            large["ratio_median"], small["ratio_median"], *words, what=f"median gap, {where}"
        )
        + f", from {ratio(text, small['ratio_median'], f'median ratio small, {where}')} to "
        f"{ratio(text, large['ratio_median'], f'median ratio large, {where}')}; on censored "
        "means it "
        + text.compare(large["ratio_mean_floor"], small["ratio_mean_floor"], *words, what="cens")
        + f", from {ratio(text, small['ratio_mean_floor'], f'censored ratio small, {where}')} "
        f"to {ratio(text, large['ratio_mean_floor'], f'censored ratio large, {where}')}"
    )
    if paper is not None:
        p75 = paper["25x25"]["ratio"]["value"]
        sentence += (
            ", "
            + text.compare(large["ratio_mean_floor"], p75, *ABOVE, what=f"75, {where}")
            + f" the paper's {ratio(text, p75, 'paper ratio 25x25', '{:,.0f}×')}"
        )
    return sentence + "."


def _curve_reading(text: Prose, reach: dict[tuple[str, str], int | None], p_sba10: float) -> None:
    """The other reading of the paper's counts: off Fig. 14's averaged curve."""
    r_sba, r_tra = reach["10x10", "SBA"], reach["10x10", "TRA"]
    if r_sba is None or r_tra is None:
        text.add(
            "*The other reading* takes the numbers off Fig. 14's averaged curve, which here "
            "never stays at the optimum for "
            + ("the SBA" if r_sba is None else "the TRA")
            + ".\n\n"
        )
    else:
        text.add(
            "*The other reading* takes the numbers off Fig. 14's averaged curve, which stays at "
            f"the optimum only once the slowest run has converged: "
            f"{steps(text, r_sba, 'SBA 10x10 curve')} steps (SBA) and "
            f"{steps(text, r_tra, 'TRA 10x10 curve')} (TRA), so under that reading our 10×10 "
            f"SBA is "
            + text.compare(
                r_sba, p_sba10, "above", "within", "exactly at", what="SBA curve vs paper"
            )
            + " the paper's count.\n\n"
        )


def _median_reading(text: Prose, s10: dict[str, Any], paper: dict[str, Any]) -> None:
    """The 10×10 TRA's median, its slowest run's share of the mean, the ratios of both."""
    tra10 = s10["TRA"]
    if tra10["convergence_steps_median"] is not None and "ratio_median" in s10:
        slow_share = tra10["convergence_steps_max"] / tra10["runs"]
        p_ratio10 = paper["10x10"]["ratio"]["value"]
        text.add(
            f"Our 10×10 TRA's **median is "
            f"{steps(text, tra10['convergence_steps_median'], 'TRA 10x10 median')}**, and its "
            f"slowest converged run "
            f"({steps(text, tra10['convergence_steps_max'], 'TRA 10x10 slowest')} steps) alone "
            f"contributes {steps(text, slow_share, 'slowest run share of the mean')} to the mean. "
            f"So the ratio of means of converged runs is "
            f"{ratio(text, s10['ratio_mean'], 'ratio of means 10x10')}, "
            + text.compare(
                s10["ratio_mean"], paper["10x10"]["ratio"]["value"], *ABOVE, what="means"
            )
            + f" the paper's {ratio(text, p_ratio10, 'paper ratio', '{:,.0f}×')}, and "
            f"the ratio of medians {ratio(text, s10['ratio_median'], 'median ratio 10x10')}.\n\n"
        )
