"""Checkers for the exercises of notebook 05 (ablations on single skills, Sec. 6).

Each checker takes the student's answer and the table the notebook computed (so it checks
against the numbers on the student's screen, not a re-run), prints a verdict with a hint, and
never raises, whatever it is handed. The settings the notebook's exercises use are constants
here, so that the notebook, the reference solutions and the tests agree.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

__all__ = [
    "W_OA",
    "W_GH",
    "TEMPERATURES",
    "RULE_BUDGET",
    "SHARE_TOLERANCE",
    "WEIGHT_TOLERANCE",
    "speedups",
    "check_best_single_skill",
    "check_share_of_speedup",
    "check_fastest_weights",
    "check_best_temperature",
    "check_sample_rule_tra",
]

#: Weights of the heat map (``w_0 = 1``).
W_OA = (0.0, 0.5, 1.0, 2.0, 4.0)
W_GH = (0.0, 0.5, 1.0, 2.0, 4.0)
#: Temperatures of goal homing in the temperature sweep.
TEMPERATURES = (0.05, 0.1, 0.3, 1.0)
#: Learning-step budget of the selection-rule comparison on the 10x10 world.
RULE_BUDGET = 100_000
#: Exercise 2: how far from the true share (a fraction) an answer may be.
SHARE_TOLERANCE = 0.01
#: Exercise 3: relative margin over the best cell's mean that still counts as tied-best.
WEIGHT_TOLERANCE = 0.005


def _number(answer: Any) -> float | None:
    if isinstance(answer, (str, bytes, bool, np.bool_)):
        return None  # "0.99" and True are not numbers, even if numpy would convert them
    try:
        value = float(np.asarray(answer, dtype=float).reshape(()))
    except (TypeError, ValueError):
        return None
    return value if np.isfinite(value) else None


def _text(answer: Any) -> str | None:
    return answer.strip().upper() if isinstance(answer, str) and answer.strip() else None


def _censored(stats: pd.DataFrame, world: str, condition: str) -> float | None:
    try:
        row = stats[(stats["world"] == world) & (stats["condition"] == condition)]
        return float(row["censored_mean"].iloc[0])
    except (KeyError, IndexError, TypeError, ValueError):
        return None


def speedups(stats: pd.DataFrame, world: str = "10x10") -> dict[str, float]:
    """TRA's censored mean over each condition's, in one world (``{}`` if the table is odd).

    Args:
        stats: A table with ``world, condition, censored_mean`` columns.
        world: Which world.

    Returns:
        Condition -> speed-up factor over the tabula rasa agent.
    """
    tra = _censored(stats, world, "TRA")
    out = {}
    for cond in ("OA", "GH", "OA+GH"):
        v = _censored(stats, world, cond)
        if tra and v:
            out[cond] = tra / v
    return out


def check_best_single_skill(answer: Any, stats: pd.DataFrame) -> bool:
    """Exercise 1: which skill alone, ``"OA"`` or ``"GH"``, gives the larger speed-up on 10x10?

    Args:
        answer: ``"OA"`` or ``"GH"``.
        stats: The notebook's table (columns ``world, condition, censored_mean``).

    Returns:
        Whether the answer is right.
    """
    text = _text(answer)
    up = speedups(stats)
    if text not in ("OA", "GH"):
        print('Not yet: answer "OA" or "GH".')
        return False
    if not {"OA", "GH"} <= set(up):
        print("The table has no OA and GH rows for 10x10: run the cells above first.")
        return False
    best = max(("OA", "GH"), key=lambda k: up[k])
    if text == best:
        print(
            f"Correct! {best} alone is {up[best]:.1f}x faster than TRA (OA+GH: {up['OA+GH']:.1f}x)."
        )
        return True
    print(
        f"Not quite: compare the censored means of OA and GH in the 10x10 rows ({text} is slower)."
    )
    return False


def check_share_of_speedup(answer: Any, stats: pd.DataFrame) -> bool:
    """Exercise 2: the share of OA+GH's saving the better single skill delivers on 10x10.

    The share is ``(TRA - best single) / (TRA - OA+GH)`` on censored means; within
    :data:`SHARE_TOLERANCE` counts (tight enough to refuse the other skill's share).

    Args:
        answer: A number in ``[0, 1]`` (a fraction, not a percentage).
        stats: The notebook's table.

    Returns:
        Whether the answer is right.
    """
    value = _number(answer)
    if value is None:
        print("Not yet: give one number, a fraction such as 0.8.")
        return False
    tra, both = _censored(stats, "10x10", "TRA"), _censored(stats, "10x10", "OA+GH")
    singles = [v for v in (_censored(stats, "10x10", k) for k in ("OA", "GH")) if v]
    if not (tra and both and singles) or tra == both:
        print("The table lacks the 10x10 rows: run the cells above first.")
        return False
    truth = (tra - min(singles)) / (tra - both)
    if value > 1.5:
        print("That looks like a percentage: give a fraction (0.9, not 90).")
        return False
    if abs(value - truth) <= SHARE_TOLERANCE:
        print(f"Correct! The better single skill saves {truth:.0%} of what OA+GH saves.")
        return True
    print(f"Not quite: it is {'lower' if value > truth else 'higher'}. Use the censored means.")
    return False


def check_fastest_weights(answer: Any, sweep: pd.DataFrame) -> bool:
    """Exercise 3: a pair ``(w_OA, w_GH)`` of the heat map that converges fastest.

    Only the cells tied with the smallest mean count (within :data:`WEIGHT_TOLERANCE`, 0.5%).

    Args:
        answer: A pair ``(w_oa, w_gh)``.
        sweep: The notebook's sweep table (``w_oa, w_gh, mean``).

    Returns:
        Whether the answer is right.
    """
    try:
        a, b = (float(v) for v in answer)
    except (TypeError, ValueError):
        print("Not yet: give a pair (w_OA, w_GH), e.g. (1.0, 1.0).")
        return False
    try:
        best = float(sweep["mean"].min())
        cell = sweep[(sweep["w_oa"] == a) & (sweep["w_gh"] == b)]
        value = float(cell["mean"].iloc[0])
    except (KeyError, IndexError, TypeError, ValueError):
        print(
            f"({a:g}, {b:g}) is not a cell of the heat map: "
            f"pick w_OA from {W_OA}, w_GH from {W_GH}."
        )
        return False
    if value <= (1.0 + WEIGHT_TOLERANCE) * best:
        print(
            f"Correct! ({a:g}, {b:g}) converges in {value:,.0f} steps on average "
            f"(best {best:,.0f})."
        )
        return True
    print(f"Not quite: ({a:g}, {b:g}) takes {value:,.0f} steps, the best cell {best:,.0f}.")
    return False


def check_best_temperature(answer: Any, temps: pd.DataFrame, condition: str = "GH") -> bool:
    """Exercise 4: a temperature at which GH alone converges fastest on 10x10 (mean).

    With 30 heavy-tailed runs per temperature the curve is noisy, so any temperature whose mean
    lies inside the 95% bootstrap interval of the best temperature's mean counts
    (:func:`priorlab.experiments.ablations.bootstrap_ci`, its own ``default_rng(0)``).

    Args:
        answer: One of :data:`TEMPERATURES`.
        temps: The notebook's temperature table (``condition, temperature, convergence_step``).
        condition: Which agent's row to read.

    Returns:
        Whether the answer is right.
    """
    from priorlab.experiments.ablations import bootstrap_ci

    value = _number(answer)
    if value is None:
        print(f"Not yet: give one of the temperatures {TEMPERATURES}.")
        return False
    try:
        sub = temps[(temps["condition"] == condition) & (temps["world"] == "10x10")]
        groups = sub.groupby("temperature")["convergence_step"]
        means = groups.mean()
        t_best = float(means.idxmin())
        best = float(means.min())
        mine = float(means.loc[value])
        _, high = bootstrap_ci(groups.get_group(t_best).to_numpy(float), np.random.default_rng(0))
    except (KeyError, TypeError, ValueError):
        print(f"{value:g} is not in the sweep: pick one of {TEMPERATURES}.")
        return False
    if mine <= high:
        print(
            f"Correct! At T = {value:g} GH alone converges in {mine:,.0f} steps on average, "
            f"inside the 95% interval of the best mean (T = {t_best:g}: {best:,.0f}, up to "
            f"{high:,.0f}): the differences there are within the noise."
        )
        return True
    print(
        f"Not quite: T = {value:g} takes {mine:,.0f} steps on average, outside the 95% interval "
        "of the fastest temperature's mean."
    )
    return False


def check_sample_rule_tra(answer: Any, rules: pd.DataFrame) -> bool:
    """Exercise 5: how many TRA runs converge on 10x10 under the sampling rule?

    Args:
        answer: A whole number of runs.
        rules: The notebook's rule table (``rule, condition, converged``).

    Returns:
        Whether the answer is right.
    """
    value = _number(answer)
    if value is None or value != int(value):
        print("Not yet: give a whole number of runs.")
        return False
    try:
        sub = rules[(rules["rule"] == "sample") & (rules["condition"] == "TRA")]
        truth = int(sub["converged"].sum())
        runs = len(sub)
    except (KeyError, TypeError, ValueError):
        print("The rule table is missing: run the cells above first.")
        return False
    if int(value) == truth:
        print(
            f"Correct! {truth} of {runs}: with a greedy p_0, sampling from p_ECM = p_0 never "
            "explores beyond ties, so the tabula rasa agent repeats its first path."
        )
        return True
    print(f"Not quite: count the converged TRA runs under 'sample' ({runs} runs in all).")
    return False
