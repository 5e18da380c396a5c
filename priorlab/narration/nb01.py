"""What notebook 01 says about its Q-learning run (Sec. 4's "What we see"), computed from the run.

:func:`convergence` takes the curves of
:func:`~priorlab.experiments.mdp.run_controllers` (both controllers, several runs) and returns
the paragraph: how far each controller's worst run shrank the error, which controller ends
closer on average, when the greedy policy first is optimal, and whether the paper's claim of
Sec. 2.3 (in a table both controllers learn ``Q*``, and so ``pi*``) holds in the run.
"""

from __future__ import annotations

import pandas as pd

from priorlab.prose import Prose, relation_of

__all__ = ["convergence", "change"]

#: The two controllers of Sec. 2.3, in the order the paragraph names them.
_CONTROLLERS = ("off-policy", "on-policy")


def change(text: Prose, start: float, end: float, who: str) -> str:
    """How an error went from ``start`` to ``end``: "shrank by a factor of 59", "grew by ...".

    Args:
        text: The paragraph the claims go to.
        start: The error at the start (finite, > 0).
        end: The error at the end (finite, > 0).
        who: What the claims are about (their ``what`` labels start with it).

    Returns:
        The words, the factor always at least 1.
    """
    words = text.compare(end, start, "grew", "shrank", "stayed", what=f"{who}: end vs start")
    relation = relation_of(end, start)
    if relation == "==":
        return f"{words} where it started"
    factor = start / end if relation == "<" else end / start
    return f"{words} by a factor of {text.num(factor, '{:,.0f}', what=f'{who}: factor')}"


def convergence(curves: pd.DataFrame, steps: int) -> Prose:
    """Sec. 4's "What we see": the run's errors, greedy policies and the paper's claim.

    Args:
        curves: :func:`~priorlab.experiments.mdp.run_controllers`'s table (columns
            ``controller, run, step, max_abs_error, greedy_is_optimal``), both controllers.
        steps: The learning steps of the run (``config.steps``; its last record).

    Returns:
        The paragraph.

    Raises:
        ValueError: If ``curves`` lacks a controller, or has no record at step 0 or at
            ``steps``.
    """
    missing = set(_CONTROLLERS) - set(curves["controller"])
    if missing:
        raise ValueError(f"curves must hold both controllers; missing {sorted(missing)}")
    first, last = curves[curves["step"] == 0], curves[curves["step"] == steps]
    if first.empty or last.empty:
        raise ValueError(f"curves must have records at step 0 and at step {steps}")
    start = first.groupby("controller")["max_abs_error"].max()
    final = last.groupby("controller")["max_abs_error"]
    worst, mean = final.max(), final.mean()
    runs = int(curves["run"].nunique())
    text = Prose()
    what = "mean final error: on- vs off-policy"
    closer = text.compare(
        mean["on-policy"], mean["off-policy"], "farther from", "closer to", "as close to", what=what
    )
    text.add(
        f"**What we see.** Both controllers start at $\\max|\\hat Q - Q^*|$ = "
        f"{text.num(start.max(), '{:.1f}', what='start error')}. After "
        f"{text.num(steps, '{:,d}', what='steps')} steps, from samples alone, the error of the "
        f"worst of {text.num(runs, '{:d}', what='runs')} runs "
        f"{change(text, start['off-policy'], worst['off-policy'], 'off-policy')} off-policy (to "
        f"{text.num(worst['off-policy'], '{:.2f}', what='off-policy: worst final error')}) and "
        f"{change(text, start['on-policy'], worst['on-policy'], 'on-policy')} on-policy (to "
        f"{text.num(worst['on-policy'], '{:.2f}', what='on-policy: worst final error')}). "
        f"On average (bold) the on-policy learner ends {closer} $Q^*$ than the off-policy one ("
        f"{text.num(mean['on-policy'], '{:.2f}', what='on-policy: mean final error')} against "
        f"{text.num(mean['off-policy'], '{:.2f}', what='off-policy: mean final error')}). "
    )
    optimal = curves[curves["greedy_is_optimal"]].groupby(["controller", "run"])["step"].min()
    everyone = len(optimal) == 2 * runs
    text.add(
        "The greedy policy of $\\hat Q$ "
        + text.verdict(everyone, "reaches", "does not reach", what="greedy reaches pi* every run")
        + " $\\pi^*$ in every run"
    )
    if everyone:
        slowest = int(optimal.max())
        text.add(f", at the latest after {text.num(slowest, '{:,d}', what='steps to pi*')} steps")
    ends = last.groupby("controller")["greedy_is_optimal"].all()
    end_count = int(last["greedy_is_optimal"].sum())
    text.add(
        f"; at the end it is optimal in {text.num(end_count, '{:d}', what='runs optimal at end')} "
        f"of the {text.num(2 * runs, '{:d}', what='runs, both controllers')} runs. "
    )
    off_learned = bool(ends["off-policy"]) and worst["off-policy"] < start["off-policy"]
    text.add(
        "The off-policy learner never chose an action, yet "
        + text.verdict(
            off_learned,
            "it came closer to $Q^*$ and learned $\\pi^*$ in every run",
            "it has not learned $\\pi^*$ in every run with these settings",
            what="off-policy learned pi*",
        )
        + ". So with your settings the paper's claim that in a table both controllers learn "
        "$Q^*$, and so $\\pi^*$, "
    )
    both = bool(ends.all()) and bool((worst < start).all())
    text.add(
        text.verdict(
            both,
            "holds in this run.",
            "does not hold in this run (a longer run may change that).",
            what="paper's claim holds",
        )
    )
    return text
