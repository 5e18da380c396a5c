"""What notebook 02 says about its runs (off-policy divergence, the ECM), computed from the runs.

One builder per paragraph, each taking the values the notebook computed and returning a
:class:`~priorlab.prose.Prose`: :func:`recall` (Sec. 1, the tabular reminder), :func:`off_policy`
(Sec. 5, Fig. 11.2), :func:`on_policy` (Sec. 5, ``beta = 1``), :func:`sweep` (Sec. 7's "What we
see") and :func:`paper_claim` (what the sweep shows of the paper's Sec. 3.2 claim).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import pandas as pd

from priorlab.narration.nb01 import change
from priorlab.prose import Prose

__all__ = ["recall", "off_policy", "on_policy", "sweep", "paper_claim"]

#: The two learners of Fig. 11.2, as :func:`~priorlab.experiments.divergence.run_baird` names
#: them, and how the paragraphs call them.
_METHODS = {"semi-gradient DP": "semi-gradient DP", "semi-gradient TD(0)": "TD($0$)"}


def _methods(norms: Mapping[str, float]) -> None:
    missing = set(_METHODS) - set(norms)
    if missing:
        raise ValueError(f"norms must hold both learners; missing {sorted(missing)}")


def recall(curves: pd.DataFrame) -> Prose:
    """Sec. 1: how far the short tabular run of each controller got.

    Args:
        curves: :func:`~priorlab.experiments.mdp.run_controllers`'s table (one or more runs).

    Returns:
        The sentence.
    """
    first = curves[curves["step"] == curves["step"].min()].groupby("controller")["max_abs_error"]
    last = curves[curves["step"] == curves["step"].max()].groupby("controller")["max_abs_error"]
    start, end = first.max(), last.max()
    text = Prose()
    text.add(
        f"In this table, after {text.num(int(curves['step'].max()), '{:,d}', what='steps')} "
        "steps, $\\max|\\hat Q - Q^*|$ "
        f"{change(text, start['on-policy'], end['on-policy'], 'on-policy')} on-policy and "
        f"{change(text, start['off-policy'], end['off-policy'], 'off-policy')} off-policy."
    )
    return text


def off_policy(norms: Mapping[str, float], w0_norm: float, steps: int, rate: float) -> Prose:
    """Sec. 5: Fig. 11.2's learners at ``beta = 0``, and whether they diverge.

    Args:
        norms: ``||w||`` at the end, per learner (:func:`~priorlab.experiments.divergence.
            final_weight_norms`).
        w0_norm: ``||w0||``.
        steps: The updates run (``config.figure_steps``).
        rate: The expected update's discrete growth rate at ``beta = 0`` (positive: grows).

    Returns:
        The paragraph.

    Raises:
        ValueError: If a learner is missing from ``norms``.
    """
    _methods(norms)
    text = Prose()
    text.add(f"After {text.num(steps, '{:,d}', what='updates')} updates, ")
    parts = []
    for method, name in _METHODS.items():
        ratio = norms[method] / w0_norm
        grew = text.compare(norms[method], w0_norm, "it grew", "it shrank", "unchanged", what=name)
        parts.append(
            f"{name}'s $\\|w\\|$ is {text.num(ratio, '{:,.1f}', what=f'{name}: ||w|| / ||w0||')} "
            f"times $\\|w_0\\|$ ({grew})"
        )
    grows = rate > 0.0
    both = all(norms[m] > w0_norm for m in _METHODS)
    text.add(
        " and ".join(parts)
        + ". The expected update, with no sampling at all, "
        + text.verdict(grows, "grows without bound", "stays bounded", what="expected update grows")
        + " at this $\\alpha$ and $\\gamma$. So with your settings S&B's Fig. 11.2 "
        + text.verdict(
            grows and both,
            "is reproduced: off-policy TD($0$) and DP diverge.",
            "is not reproduced: off-policy TD($0$) and DP do not both diverge here.",
            what="Fig. 11.2 reproduced",
        )
    )
    return text


def on_policy(
    norms: Mapping[str, float],
    w0_norm: float,
    steps: int,
    constant_factor: bool,
    v7_left: float,
    upper_changed: Sequence[int],
) -> Prose:
    """Sec. 5: the same learners on-policy (``beta = 1``).

    Args:
        norms: ``||w||`` at the end, per learner.
        w0_norm: ``||w0||``.
        steps: The updates run (``config.on_policy_steps``).
        constant_factor: Whether ``v(7)`` of the expected update shrank by one constant factor
            (between 0 and 1) at every update.
        v7_left: ``v(7)`` at the end as a fraction of its start (expected update).
        upper_changed: The upper weights (``1..6``, S&B's numbers) TD(0) moved from 1.

    Returns:
        The paragraph.

    Raises:
        ValueError: If a learner is missing from ``norms``.
    """
    _methods(norms)
    text = Prose()
    largest = max(norms[m] for m in _METHODS)
    text.add(
        f"On-policy, after {text.num(steps, '{:,d}', what='updates')} updates, "
        + " and ".join(
            f"{name}'s $\\|w\\|$ is {text.num(norms[m], '{:,.3f}', what=f'{name}: ||w||')}"
            for m, name in _METHODS.items()
        )
        + ", "
        + text.compare(largest, w0_norm, "above", "below", "at", what="largest ||w|| vs ||w0||")
        + f" $\\|w_0\\|$ = {text.num(w0_norm, '{:.2f}', what='||w0||')}. The expected update "
        + text.verdict(
            constant_factor,
            "shrinks $v(7)$ by one constant factor $c$ per update",
            "does not shrink $v(7)$ by one constant factor per update",
            what="constant factor",
        )
        + "; at the end "
        + text.verdict(
            abs(v7_left) < 0.01,
            "less than 1%",
            "more than 1%",
            what="v(7) under 1%",
        )
        + " of $v(7)$ is left. Of the upper weights, TD($0$) moved "
    )
    if upper_changed:
        names = ", ".join(
            f"$w_{{{text.num(k, '{:d}', what='upper weight moved')}}}$" for k in upper_changed
        )
        text.add(
            f"only {names} (the start state's, updated once on the way to the lower state)"
            if len(upper_changed) == 1
            else f"{names}"
        )
    else:
        text.add("none: the run started in the lower state")
    text.add(".")
    return text


def _fmt(text: Prose, value: float, what: str) -> str:
    """A threshold, or "none" where no swept ``beta`` keeps every run bounded (``nan``)."""
    return "none" if math.isnan(value) else text.num(value, "{:.2f}", what=what)


def sweep(
    table: pd.DataFrame,
    per_run: pd.DataFrame,
    measured: float,
    exact: float,
    seed: int,
    others: Mapping[int, float],
) -> Prose:
    """Sec. 7's "What we see": the sampled thresholds against the expected update's.

    Args:
        table: :func:`~priorlab.experiments.divergence.summarise_sweep`'s table.
        per_run: :func:`~priorlab.experiments.divergence.per_run_beta_thresholds`'s table.
        measured: The all-runs threshold of the sweep (``nan``: none).
        exact: The expected update's threshold (eigenvalues of ``A(beta)``).
        seed: The sweep's base seed.
        others: ``{base seed: all-runs threshold}`` of other sweeps.

    Returns:
        The paragraph.
    """
    s = table.sort_values("beta")
    low, high = s.iloc[0], s.iloc[-1]
    runs = int(high["runs"])
    text = Prose()
    text.add(
        "**What we see.** The median final $\\|w\\|$ is "
        f"{text.num(low['w_norm_median'], '{:.4g}', what='median ||w|| at the smallest beta')} at "
        f"the smallest swept $\\beta$ and "
        f"{text.num(high['w_norm_median'], '{:.4g}', what='median ||w|| at the largest beta')} at "
        "the largest: "
        + text.compare(
            high["w_norm_median"],
            low["w_norm_median"],
            "larger",
            "smaller",
            "the same",
            what="median ||w||: largest vs smallest beta",
        )
        + " with more of the learner in the behaviour. "
    )
    if math.isnan(measured):
        text.add(
            f"No swept $\\beta$ keeps all {text.num(runs, '{:d}', what='runs')} runs of seed "
            f"{text.num(seed, '{:d}', what='seed')} bounded"
        )
    else:
        text.add(
            f"From $\\beta$ = {text.num(measured, '{:.2f}', what='measured threshold')} on, all "
            f"{text.num(runs, '{:d}', what='runs')} runs of seed "
            f"{text.num(seed, '{:d}', what='seed')} stay bounded"
        )
    if others:
        text.add(
            " ("
            + " and ".join(
                f"{_fmt(text, v, 'other threshold')} with base seed "
                f"{text.num(k, '{:d}', what='other seed')}"
                for k, v in others.items()
            )
            + ")"
        )
    thresholds = per_run["beta_threshold"].dropna()
    if len(thresholds):
        text.add(
            "; run by run the threshold lies between "
            f"{text.num(thresholds.min(), '{:.2f}', what='per-run threshold: min')} and "
            f"{text.num(thresholds.max(), '{:.2f}', what='per-run threshold: max')}"
        )
    text.add(
        f". The expected update's exact threshold is "
        f"{text.num(exact, '{:.4f}', what='exact threshold')}"
    )
    if not math.isnan(measured):
        where = text.compare(measured, exact, "above", "below", "at", what="measured vs exact")
        text.add(f"; the sampled one lies {where} it")
        if measured != exact:
            text.add(f", by {text.num(abs(measured - exact), '{:.4f}', what='measured - exact')}")
    text.add(".")
    return text


def paper_claim(table: pd.DataFrame, measured: float, exact: float) -> Prose:
    """What the sweep shows of the paper's Sec. 3.2 claim, with the run's settings.

    Args:
        table: :func:`~priorlab.experiments.divergence.summarise_sweep`'s table.
        measured: The all-runs threshold of the sweep (``nan``: none).
        exact: The expected update's threshold.

    Returns:
        The paragraph.
    """
    s = table.sort_values("beta")
    diverges = not bool(s["bounded"].iloc[0]) and exact > 0.0
    remedied = not math.isnan(measured) and measured < 1.0
    text = Prose()
    text.add(
        "With your settings the plain off-policy controller's runs "
        + text.verdict(diverges, "diverge", "do not diverge", what="off-policy diverges")
        + ", and "
    )
    if remedied:
        text.add(
            f"an ECM with $\\beta$ from {text.num(measured, '{:.2f}', what='measured threshold')} "
            "on keeps every run bounded"
        )
    else:
        text.add("no ECM weight short of the on-policy one keeps every run bounded")
    text.add(
        ". So this run "
        + text.verdict(
            diverges and remedied,
            "shows the mechanism the paper names",
            "does not show the mechanism the paper names",
            what="mechanism shown",
        )
        + ": divergence comes from the visiting distribution, and an ECM that mixes enough of "
        "the learner's own policy into the behaviour removes it, on Baird's problem. For the "
        f"expected update it takes $\\beta$ = {text.num(exact, '{:.4f}', what='exact threshold')}: "
        "the behaviour must follow the learner "
        f"{text.num(100 * exact, '{:.0f}%', what='exact threshold, percent')} of the time, "
        + text.compare(exact, 0.5, "more than", "less than", "exactly", what="exact vs one half")
        + " half of it"
    )
    if exact > 0.5:
        text.add(", which leaves little room for guidance by prior knowledge")
    text.add(".")
    return text
