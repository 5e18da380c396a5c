"""Checkers for the exercises of notebook 06 (bad advice, adaptive weights, rivals).

Each checker takes the student's answer and the table the notebook computed, prints a verdict
with a hint, and never raises, whatever it is handed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

__all__ = ["BAD_SKILLS", "check_costliest_bad_skill", "check_naive_shaping_runs"]

#: The bad-advice conditions of exercise 1.
BAD_SKILLS = ("WALL", "AVOID", "GH-WRONG")


def _censored_means(stats: pd.DataFrame, world: str) -> dict[str, float]:
    try:
        sub = stats[stats["world"] == world]
        return dict(zip(sub["condition"], sub["censored_mean"].astype(float), strict=True))
    except (KeyError, TypeError, ValueError):
        return {}


def check_costliest_bad_skill(answer: Any, stats: pd.DataFrame, world: str = "25x25") -> bool:
    """Exercise 1: which bad skill, mixed 1:1, slows the fixed mixture most on 25x25?

    Args:
        answer: ``"WALL"``, ``"AVOID"`` or ``"GH-WRONG"``.
        stats: The notebook's table (``world, condition, censored_mean``).
        world: Which world.

    Returns:
        Whether the answer is right.
    """
    text = answer.strip().upper() if isinstance(answer, str) else None
    if text not in BAD_SKILLS:
        print(f"Not yet: answer one of {BAD_SKILLS}.")
        return False
    means = _censored_means(stats, world)
    if not set(BAD_SKILLS) <= set(means):
        print("The table lacks the bad-advice rows: run the cells above first.")
        return False
    worst = max(BAD_SKILLS, key=lambda k: means[k])
    if text == worst:
        tra = means.get("TRA", float("nan"))
        print(f"Correct! {worst}: censored mean >= {means[worst]:,.0f} steps (TRA: {tra:,.0f}).")
        return True
    print(f"Not quite: compare the censored means of {', '.join(BAD_SKILLS)} in the {world} rows.")
    return False


def check_naive_shaping_runs(answer: Any, stats: pd.DataFrame, world: str = "25x25") -> bool:
    """Exercise 2: how many SHAPE-NAIVE runs converge on 25x25?

    Args:
        answer: A whole number of runs.
        stats: The notebook's table (``world, condition, converged_runs``).
        world: Which world.

    Returns:
        Whether the answer is right.
    """
    value = float("nan")
    if not isinstance(answer, (str, bytes, bool, np.bool_)):  # False is not 0 runs
        try:
            value = float(np.asarray(answer, dtype=float).reshape(()))
        except (TypeError, ValueError):
            pass
    if not np.isfinite(value) or value != int(value):
        print("Not yet: give a whole number of runs.")
        return False
    try:
        row = stats[(stats["world"] == world) & (stats["condition"] == "SHAPE-NAIVE")]
        truth, runs = int(row["converged_runs"].iloc[0]), int(row["runs"].iloc[0])
    except (KeyError, IndexError, TypeError, ValueError):
        print("The table lacks the SHAPE-NAIVE row: run the cells above first.")
        return False
    if int(value) == truth:
        print(
            f"Correct! {truth} of {runs}: the bonus for following the skills is worth more than "
            "the goal, so the learner's greedy policy circles instead of ending the episode."
        )
        return True
    print(f"Not quite: read converged_runs of SHAPE-NAIVE in the {world} rows ({runs} runs).")
    return False
