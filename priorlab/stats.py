"""Statistics: every interval, test and censored mean of priorlab, in one module.

Is a difference between two methods a result or luck?

A seed of an experiment is one independent repetition: its own learning run, its own learned
policy. Pooling the evaluation games of several seeds into one Bernoulli trial (a Wilson
interval of all games) measures how well we know the *average* policy's score from those
games, not how much the score varies from one learning run to the next; when single seeds
range widely, only statistics over seeds say whether another run would tell the same story.

* :func:`t_interval`: mean over seeds with its Student-t interval;
* :func:`t_statistic`: the paired t statistic of per-seed differences;
* :func:`sign_test`: exact one-sided sign test of paired differences (how often method B
  beats method A, against a fair coin);
* :func:`paired_permutation_test`: one-sided sign-flip permutation test of the mean paired
  difference (exact for up to :data:`EXACT_PERMUTATION_MAX` pairs);
* :func:`t_quantile`: the Student-t quantile (no SciPy needed), from the regularised
  incomplete beta function;
* :func:`wilson_interval`: the Wilson score interval of a Bernoulli parameter (pooled games);
* :func:`bootstrap_ci`: the percentile bootstrap interval of a mean;
* :func:`normal_band`: mean -+ z sd / sqrt(n), the normal-approximation band of a curve;
* :func:`censored_steps`: steps to convergence, a run that never converged counted at the
  steps it used (the censored mean is a lower bound on the true mean).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

__all__ = [
    "EXACT_PERMUTATION_MAX",
    "Z95",
    "wilson_interval",
    "bootstrap_ci",
    "normal_band",
    "censored_steps",
    "t_cdf",
    "t_quantile",
    "t_interval",
    "t_statistic",
    "sign_test",
    "paired_permutation_test",
]

#: Up to this many pairs the permutation test enumerates all 2^n sign flips.
EXACT_PERMUTATION_MAX = 20

#: The standard normal's 97.5% quantile: a two-sided 95% normal interval is mean -+ Z95 * se.
Z95 = 1.959963984540054


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta function (modified Lentz's method)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def _betainc(a: float, b: float, x: float) -> float:
    """Regularised incomplete beta function ``I_x(a, b)``."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(
        math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    )
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, dof: int) -> float:
    """Cumulative distribution function of Student's t with ``dof`` degrees of freedom.

    Raises:
        ValueError: If ``dof < 1``.
    """
    if int(dof) < 1:
        raise ValueError(f"dof must be >= 1; got {dof}")
    x = dof / (dof + t * t)
    tail = 0.5 * _betainc(dof / 2.0, 0.5, x)
    return 1.0 - tail if t >= 0 else tail


def t_quantile(q: float, dof: int) -> float:
    """The ``q`` quantile of Student's t with ``dof`` degrees of freedom (by bisection).

    For example ``t_quantile(0.975, 9) = 2.2622`` (the two-sided 95% value for 10 seeds).

    Raises:
        ValueError: If ``q`` is not in (0, 1) or ``dof < 1``.
    """
    if not 0.0 < q < 1.0:
        raise ValueError(f"q must lie in (0, 1); got {q}")
    if int(dof) < 1:
        raise ValueError(f"dof must be >= 1; got {dof}")
    if q < 0.5:
        return -t_quantile(1.0 - q, dof)
    low, high = 0.0, 1.0
    while t_cdf(high, dof) < q:
        high *= 2.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if t_cdf(mid, dof) < q:
            low = mid
        else:
            high = mid
        if high - low < 1e-12:
            break
    return 0.5 * (low + high)


def _values(values: Sequence[float] | np.ndarray, name: str, at_least: int) -> np.ndarray:
    v = np.asarray(values, dtype=float).ravel()
    if v.size < at_least or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be at least {at_least} finite numbers; got {v.tolist()}")
    return v


def t_interval(
    values: Sequence[float] | np.ndarray, level: float = 0.95
) -> tuple[float, float, float]:
    """Mean of per-seed values with its Student-t interval: ``mean -+ t * sd / sqrt(n)``.

    Each seed is one independent draw of the whole experiment, so ``sd`` (with ``ddof = 1``) is
    the seed-to-seed spread and ``n - 1`` the degrees of freedom.

    Args:
        values: One number per seed (at least 2).
        level: Two-sided confidence level.

    Returns:
        ``(mean, low, high)``.

    Raises:
        ValueError: If fewer than 2 finite values, or ``level`` not in (0, 1).
    """
    v = _values(values, "values", 2)
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1); got {level}")
    mean = float(v.mean())
    half = t_quantile(0.5 + level / 2.0, v.size - 1) * float(v.std(ddof=1)) / math.sqrt(v.size)
    return mean, mean - half, mean + half


def t_statistic(differences: Sequence[float] | np.ndarray) -> float | None:
    """The paired t statistic of per-seed differences: ``mean / (sd / sqrt(n))``.

    Args:
        differences: One paired difference per seed (at least 2).

    Returns:
        The statistic, or ``None`` when every difference is the same (``sd = 0``).

    Raises:
        ValueError: If fewer than 2 finite values.
    """
    d = _values(differences, "differences", 2)
    sd = float(d.std(ddof=1))
    return float(d.mean() / (sd / math.sqrt(d.size))) if sd > 0 else None


def sign_test(differences: Sequence[float] | np.ndarray) -> float:
    """Exact one-sided sign test: P(at least this many positive differences | fair coin).

    Ties (zero differences) are dropped. With ``k`` positive of ``n`` non-zero differences the
    p-value is ``sum_{j >= k} C(n, j) / 2^n``; 8 of 10 gives 56 / 1024 = 0.0547.

    Args:
        differences: Paired differences, one per seed (method B minus method A).

    Returns:
        The one-sided p-value (1.0 if every difference is zero).
    """
    d = _values(differences, "differences", 1)
    nonzero = d[d != 0.0]
    n = int(nonzero.size)
    if n == 0:
        return 1.0
    k = int(np.sum(nonzero > 0))
    return sum(math.comb(n, j) for j in range(k, n + 1)) / 2.0**n


def paired_permutation_test(
    differences: Sequence[float] | np.ndarray,
    rng: np.random.Generator | None = None,
    n_resamples: int = 100_000,
) -> float:
    """One-sided sign-flip permutation test of the mean paired difference.

    Under "no difference between the methods" each seed's difference is as likely to have
    either sign; the p-value is the fraction of sign assignments whose mean is at least the
    observed mean. All ``2^n`` assignments are enumerated for ``n <=``
    :data:`EXACT_PERMUTATION_MAX`; above that, ``n_resamples`` random ones are drawn from
    ``rng`` (then required).

    Args:
        differences: Paired differences, one per seed.
        rng: Random generator, for ``n >`` :data:`EXACT_PERMUTATION_MAX` only.
        n_resamples: Random sign assignments when not exact.

    Returns:
        The one-sided p-value.

    Raises:
        ValueError: If no differences, or ``rng`` is missing when it is needed.
    """
    d = _values(differences, "differences", 1)
    n = d.size
    observed = d.sum() - 1e-12 * max(1.0, abs(d).sum())
    if n <= EXACT_PERMUTATION_MAX:
        sums = np.zeros(1)
        for x in d:  # every sign assignment of the differences seen so far
            sums = np.concatenate([sums + x, sums - x])
        return float(np.mean(sums >= observed))
    if rng is None:
        raise ValueError(f"more than {EXACT_PERMUTATION_MAX} differences need an rng")
    signs = 1.0 - 2.0 * (rng.random((int(n_resamples), n)) < 0.5)
    return float((np.sum(signs @ d >= observed) + 1) / (n_resamples + 1))


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval for a Bernoulli parameter from ``k`` successes in ``n`` trials.

    ``(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`` with ``p = k/n``.

    Raises:
        ValueError: If ``n < 1`` or ``k`` is not in ``0..n``.
    """
    if int(n) < 1 or not 0 <= int(k) <= int(n):
        raise ValueError(f"need 0 <= k <= n and n >= 1; got k={k}, n={n}")
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def bootstrap_ci(
    values: Sequence[float] | np.ndarray,
    rng: np.random.Generator,
    n_boot: int = 2000,
    level: float = 0.95,
    statistic: Callable[..., np.ndarray] | None = None,
) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean (Efron & Tibshirani 1993, Ch. 13).

    Args:
        values: The sample (NaNs dropped).
        rng: Random generator of the resamples.
        n_boot: Number of resamples (>= 1).
        level: Coverage in ``(0, 1)``.
        statistic: Another statistic instead of the mean, a numpy reduction called as
            ``statistic(resamples, axis=1)`` (e.g. ``np.median``).

    Returns:
        ``(low, high)``; ``(nan, nan)`` for an empty sample.

    Raises:
        ValueError: If ``n_boot < 1`` or ``level`` is outside ``(0, 1)``.
    """
    if int(n_boot) < 1:
        raise ValueError(f"n_boot must be >= 1; got {n_boot}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1); got {level}")
    x = np.asarray(values, dtype=float)
    x = x[~np.isnan(x)]
    if x.size == 0:
        return float("nan"), float("nan")
    idx = rng.integers(0, x.size, size=(int(n_boot), x.size))
    means = x[idx].mean(axis=1) if statistic is None else np.asarray(statistic(x[idx], axis=1))
    tail = (1.0 - level) / 2.0
    return float(np.quantile(means, tail)), float(np.quantile(means, 1.0 - tail))


def normal_band(
    mean: np.ndarray, sd: np.ndarray | float, n: np.ndarray | int, z: float = Z95
) -> tuple[np.ndarray, np.ndarray]:
    """The normal-approximation band ``mean -+ z * sd / sqrt(n)`` (``n`` below 1 counted as 1).

    Args:
        mean: Means (any shape).
        sd: Standard deviations, broadcast against ``mean``.
        n: Sample sizes, broadcast against ``mean``.
        z: The normal quantile (default: a two-sided 95% band).

    Returns:
        ``(low, high)`` arrays.
    """
    half = z * np.asarray(sd, dtype=float) / np.sqrt(np.maximum(n, 1))
    mean = np.asarray(mean, dtype=float)
    return mean - half, mean + half


def censored_steps(frame: Any) -> Any:
    """Steps to convergence per run, a run that did not converge counted at the steps it used.

    The mean of these is the *censored mean*: a lower bound on the true mean steps to
    convergence, since a censored run would have needed more.

    Args:
        frame: A DataFrame with a ``convergence_step`` column (NaN where the run did not
            converge) and a ``steps_taken`` column (the steps the run used).

    Returns:
        A float Series, index as ``frame``'s.
    """
    return frame["convergence_step"].fillna(frame["steps_taken"].astype(float))
