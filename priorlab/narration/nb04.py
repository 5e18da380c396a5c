"""Notebook 04's sentences about its runs (skill mixing in the grid world, Sec. 4.2).

Each function takes what the notebook computed (a :func:`~priorlab.experiments.gridworld.summarise`,
tidy results, the variants table; ``paper`` is ``paper_facts("gridworld")["sizes"]``) and returns
a :class:`~priorlab.prose.Prose` paragraph filled from them, so the words follow a student's
``GridConfig`` and seed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from priorlab.experiments import gridworld as gw
from priorlab.prose import Prose

from .nb04_paper import HIGHER as _HIGHER
from .nb04_paper import SIZES as _SIZES
from .nb04_paper import all_converged as _all_converged
from .nb04_paper import beside_the_paper, gap_grows
from .nb04_paper import ratio as _ratio
from .nb04_paper import ratios as _ratios
from .nb04_paper import steps as _steps
from .nb04_paper import vs_paper as _vs_paper

__all__ = [
    "beside_the_paper",
    "boltzmann",
    "conclusions",
    "gh_exactness",
    "gh_off_paths",
    "log_axis",
    "run_spread",
    "second_maps",
    "variants",
]

#: "Close to the optimum" on a log axis: a mean greedy path within this fraction of it.
CLOSE_ON_LOG_AXIS = 0.25


def gh_exactness(setup: gw.Setup, gamma: float) -> tuple[float, float]:
    """How exact a learned goal homing is off the paths it learned, over the homing world.

    Args:
        setup: A prepared world (its ``homing`` world and its ``"GH"`` skill).
        gamma: The discount GH learned with.

    Returns:
        ``(differ, best)``: the fraction of free non-goal states whose GH Q-values differ from
        the optimal ones, and the fraction whose most likely actions (all tied ones) all start
        a shortest path.
    """
    homing, q = setup.homing, setup.skills["GH"].q
    m = homing.model
    v_star = gw.optimal_values(homing.distance_to_goal(), gamma)
    q_star = np.where(m.terminal, m.reward, m.reward + gamma * v_star[m.next_state])
    states = [
        s for s in range(homing.n_states) if m.free[s] and homing.decode(s)[:2] != homing.goal_cell
    ]
    differ = float(np.mean([not np.allclose(q[s], q_star[s]) for s in states]))
    best = float(
        np.mean([np.allclose(q_star[s, q[s] == q[s].max()], q_star[s].max()) for s in states])
    )
    return differ, best


def gh_off_paths(setup: gw.Setup, gamma: float) -> Prose:
    """Sec. 2: how far the GH shown is from the optimal values, off the paths it learned.

    Args:
        setup: The prepared world whose GH the notebook shows.
        gamma: The discount GH learned with (``config.gamma``).

    Returns:
        The paragraph.
    """
    differ, best = gh_exactness(setup, gamma)
    text = Prose()
    text.add(
        f"For the GH shown here, the Q-values differ from the optimal ones in "
        f"{text.num(100 * differ, '{:.0f}%', what='GH states off optimal')} of the homing "
        "world's states, and its most likely action starts a shortest path in "
        f"{text.num(100 * best, '{:.0f}%', what='GH best action on a shortest path')}."
    )
    return text


def log_axis(results: pd.DataFrame, optimal: int, t: int = 3_000, world: str = "10x10") -> Prose:
    """Sec. 5: what the log axis hides: the TRA's mean path near optimal, its runs not converged.

    Args:
        results: The experiment's tidy results.
        optimal: The world's optimal path length.
        t: The learning step to read the curve at (an evaluation point).
        world: The world.

    Returns:
        The paragraph.
    """
    curves = gw.learning_curves(results, world)
    tra = gw.convergence_table(results).query("world == @world and agent == 'TRA'")
    mean_t = float(curves.query("agent == 'TRA' and t == @t")["mean"].iloc[0])
    converged = float((tra["convergence_step"] <= t).mean())
    steps = tra.loc[tra["converged"], "convergence_step"]
    text = Prose()
    text.add(
        f"With your settings, after {text.num(t, '{:,}', what='t read')} learning steps the "
        f"TRA's mean greedy path at {world} is {text.num(mean_t, '{:.1f}', what='TRA mean path')} "
        f"actions (optimal: {text.num(optimal, '{:d}', what='optimal path')}), "
        + text.verdict(
            bool(mean_t <= (1 + CLOSE_ON_LOG_AXIS) * optimal),
            "hard to tell from the optimum on the log axis",
            "still clearly above the optimum",
            what="TRA curve near optimal",
        )
        + f", while {text.num(100 * converged, '{:.0f}%', what='TRA runs converged at t')} of "
        f"its runs have converged."
    )
    if not steps.empty:
        text.add(
            f" Its runs that converged did so at step "
            f"{_steps(text, steps.mean(), 'TRA mean convergence step')} on average, with a "
            f"median of {_steps(text, steps.median(), 'TRA median convergence step')}."
        )
    return text


def run_spread(results: pd.DataFrame, summary: dict[str, Any]) -> Prose:
    """Sec. 5, under the run-spread figure: how narrow the SBA's band is, how wide the TRA's.

    Args:
        results: The experiment's tidy results.
        summary: Its summary.

    Returns:
        The paragraph.
    """
    conv = gw.convergence_table(results)
    text = Prose()
    for agent in ("SBA", "TRA"):
        parts = []
        for size in _SIZES:
            a = summary[size][agent]
            steps = conv.query("world == @size and agent == @agent")["convergence_step"].dropna()
            if a["convergence_steps_median"] is None or steps.empty:
                parts.append(f"no run converged at {size}")
                continue
            mean, median = a["convergence_steps_mean_floor"], a["convergence_steps_median"]
            label = f"{agent} {size}"
            parts.append(
                f"at {size} its runs converge between step "
                f"{_steps(text, steps.min(), f'{label} fastest')} and "
                f"{_steps(text, steps.max(), f'{label} slowest')}; its censored mean "
                f"{_steps(text, mean, f'{label} censored mean')} is "
                f"{_ratio(text, mean / median, f'{label} mean over median')} its median "
                f"({_steps(text, median, f'{label} median')})"
            )
        text.add(f"The {agent}'s runs: " + "; ".join(parts) + ". ")
    wide = {
        agent: conv.query("world == '10x10' and agent == @agent")["convergence_step"].dropna()
        for agent in ("SBA", "TRA")
    }
    if all(len(w) for w in wide.values()):
        spread = {a: w.max() / w.min() for a, w in wide.items()}
        text.add(
            "At 10×10 the TRA's runs spread "
            + text.compare(
                spread["TRA"], spread["SBA"], "more", "less", "as much", what="TRA spread vs SBA"
            )
            + " than the SBA's (slowest over fastest: "
            f"{_ratio(text, spread['TRA'], 'TRA 10x10 spread')} against "
            f"{_ratio(text, spread['SBA'], 'SBA 10x10 spread')}); a run that did not converge is "
            "drawn as a cross at its budget."
        )
    return text


def second_maps(alt: dict[str, Any], summary: dict[str, Any]) -> Prose:
    """Sec. 5, the second maps: do all runs converge, how large is the speed-up, does it grow?

    Args:
        alt: The summary of the second maps (10×10, then 25×25).
        summary: The summary of the first maps.

    Returns:
        The paragraph.
    """
    text = Prose()
    every = all(_all_converged(v[a]) for v in alt.values() for a in ("TRA", "SBA"))
    text.add(
        "On the second maps "
        + text.verdict(
            every,
            "every run of both agents converges",
            "not every run converges",
            what="second maps: every run converges",
        )
        + f"; the TRA/SBA ratio of censored means is {_ratios(text, alt, 'second')} (first "
        f"maps: {_ratios(text, summary, 'first')}). "
    )
    text.add(gap_grows(text, alt, "the second maps", None))
    return text


def boltzmann(b: dict[str, Any], summary: dict[str, Any], paper: dict[str, Any]) -> Prose:
    """Sec. 5, the Boltzmann reading, and whether either regime meets the paper at 25×25.

    Args:
        b: The summary of the Boltzmann learner with sampled actions.
        summary: The summary of the notebook's own setting (greedy, epsilon-greedy rule).
        paper: ``paper_facts("gridworld")["sizes"]``.

    Returns:
        The paragraph.
    """
    text = Prose()
    every = all(_all_converged(v[a]) for v in b.values() for a in ("TRA", "SBA"))
    text.add(
        "With a Boltzmann learner and sampled actions "
        + text.verdict(
            every,
            "every run of both agents converges",
            "not every run converges",
            what="Boltzmann: every run converges",
        )
        + f"; the skills speed learning up {_ratios(text, b, 'Boltzmann')} on censored means, "
        f"against {_ratios(text, summary, 'greedy')}" + " with greedy selection. "
    )
    p_sba, p_ratio = (paper["25x25"][k]["value"] for k in ("SBA_convergence_steps", "ratio"))
    for name, s in (("greedy selection", summary), ("sampling", b)):
        v = s["25x25"]
        meets = bool(
            v["SBA"]["convergence_steps_mean_floor"] < p_sba
            and v.get("ratio_mean_floor", 0.0) > p_ratio
        )
        text.add(
            f"Under {name} the 25×25 result of the paper (an SBA under "
            f"{_steps(text, p_sba, 'paper SBA 25x25')} steps *and* a speed-up above "
            f"{_ratio(text, p_ratio, 'paper ratio 25x25', '{:,.0f}×')}) is "
            + text.verdict(meets, "met", "not met", what=f"paper 25x25 met, {name}")
            + " (SBA "
            + _steps(text, v["SBA"]["convergence_steps_mean_floor"], f"SBA 25x25, {name}")
            + " steps). "
        )
    return text


def variants(table: pd.DataFrame) -> Prose:
    """Sec. 6: the variants table in words (converged runs, the single skills, the time).

    Args:
        table: :func:`~priorlab.experiments.gridworld.variants_table` with rows
            ``"no skill (TRA)"``, ``"OA only"`` and ``"GH only"``.

    Returns:
        The paragraph.
    """
    text = Prose()
    tra = table.loc["no skill (TRA)"]
    missed = int(tra["runs"] - tra["converged"])
    text.add(
        f"{text.num(missed, '{:d}', what='TRA variant runs unconverged')} of the "
        f"{text.num(int(tra['runs']), '{:d}', what='TRA variant runs')} TRA runs do not converge "
        "within the budget here"
        + ("; its mean over converged runs leaves them out" if missed else "")
        + "; its censored mean (a run that did not converge counted at its budget, a floor) is "
        f"{_steps(text, tra['censored mean'], 'TRA variant censored mean')}"
    )
    oa, gh = table.loc["OA only"], table.loc["GH only"]
    text.add(
        ". Of the single skills, GH alone has "
        + text.compare(
            gh["median (converged)"], oa["median (converged)"], *_HIGHER, what="GH median"
        )
        + f" median than OA alone ({_steps(text, gh['median (converged)'], 'GH only median')} "
        f"against {_steps(text, oa['median (converged)'], 'OA only median')}) and "
        + text.compare(gh["censored mean"], oa["censored mean"], *_HIGHER, what="GH mean")
        + f" censored mean ({_steps(text, gh['censored mean'], 'GH only censored mean')} against "
        f"{_steps(text, oa['censored mean'], 'OA only censored mean')}). The slowest variant's "
        f"runs took {text.num(table['seconds'].max(), '{:.2f}', what='slowest variant seconds')} s."
    )
    return text


def conclusions(
    summary: dict[str, Any],
    reach: dict[tuple[str, str], int | None],
    alt: dict[str, Any],
    paper: dict[str, Any],
) -> Prose:
    """The summary's last point: what this run says about the paper's numbers.

    Args:
        summary: The summary of the paper's worlds.
        reach: ``(size, agent) ->`` Fig. 14's curve reading (``None``: never).
        alt: The summary of the second maps.
        paper: ``paper_facts("gridworld")["sizes"]``.

    Returns:
        The paragraph.
    """
    text = Prose()
    s10, s25 = summary["10x10"], summary["25x25"]
    p10 = paper["10x10"]["SBA_convergence_steps"]["value"]
    sba10 = s10["SBA"]["convergence_steps_mean_floor"]
    text.add(
        "* With your settings, at 10×10 our skill-based agent needs "
        f"{_steps(text, sba10, 'SBA 10x10 censored mean')} steps on censored means, "
        + _vs_paper(text, sba10, p10, "SBA 10x10")
        + f" the paper's {_steps(text, p10, 'paper SBA 10x10')}"
    )
    if "ratio_median" in s10:
        text.add(
            f"; the ratio of censored means is {_ratios(text, {'10x10': s10}, 'our')} and the "
            f"ratio of medians {_ratio(text, s10['ratio_median'], 'median ratio 10x10')} "
            f"(paper: {_ratio(text, paper['10x10']['ratio']['value'], 'paper ratio', '{:,.0f}×')})"
        )
    if reach["10x10", "SBA"] is not None:
        text.add(
            "; read off Fig. 14's averaged curve, our SBA needs "
            f"{_steps(text, reach['10x10', 'SBA'], 'SBA 10x10 curve')} steps"
        )
    p25 = paper["25x25"]["SBA_convergence_steps"]["value"]
    sba25 = s25["SBA"]["convergence_steps_mean_floor"]
    text.add(
        f". At 25×25 our SBA needs {_steps(text, sba25, 'SBA 25x25 censored mean')} steps, "
        + _vs_paper(text, sba25, p25, "SBA 25x25")
        + f" the paper's {_steps(text, p25, 'paper SBA 25x25')}.\n"
    )
    first = gap_grows(text, summary, "the first maps", None)
    second = gap_grows(text, alt, "the second maps", None)
    for sentence in (first, second):
        if sentence:
            text.add(f"* {sentence}\n")
    return text
