"""Tests of the statistics: t quantiles and intervals, sign and permutation tests, Wilson."""

import math

import numpy as np
import pytest

from priorlab.stats import (
    bootstrap_ci,
    paired_permutation_test,
    sign_test,
    t_cdf,
    t_interval,
    t_quantile,
    wilson_interval,
)


@pytest.mark.parametrize(
    ("dof", "value"),
    [(1, 12.7062), (2, 4.3027), (9, 2.2622), (19, 2.0930), (100, 1.9840)],
)
def test_t_quantile_matches_the_table(dof, value):
    """Two-sided 95% values of Student's t from a printed table."""
    assert t_quantile(0.975, dof) == pytest.approx(value, abs=1e-4)
    assert t_quantile(0.025, dof) == pytest.approx(-value, abs=1e-4)


def test_t_cdf_by_hand():
    """t with 1 dof is Cauchy: CDF(1) = 3/4; t with 2 dof: CDF(t) = 1/2 + t / (2 sqrt(2 + t^2))."""
    assert t_cdf(1.0, 1) == pytest.approx(0.75, abs=1e-12)
    assert t_cdf(0.0, 5) == pytest.approx(0.5, abs=1e-12)
    assert t_cdf(1.5, 2) == pytest.approx(0.5 + 1.5 / (2 * math.sqrt(2 + 2.25)), abs=1e-12)


def test_t_interval_by_hand():
    """1, 2, 3, 4: mean 2.5, sd sqrt(5/3), half width 3.1824 * sd / 2 = 2.0543."""
    mean, low, high = t_interval([1.0, 2.0, 3.0, 4.0])
    half = 3.182446 * math.sqrt(5 / 3) / 2
    assert mean == 2.5
    assert low == pytest.approx(2.5 - half, abs=1e-5) and high == pytest.approx(
        2.5 + half, abs=1e-5
    )


def test_t_interval_refuses_too_few_values():
    """One value has no spread; a bad level is refused."""
    with pytest.raises(ValueError, match="at least 2"):
        t_interval([0.3])
    with pytest.raises(ValueError, match="level"):
        t_interval([0.3, 0.4], level=1.0)


def test_sign_test_by_hand():
    """8 of 10 positive: (45 + 10 + 1) / 1024; ties dropped; all zero gives 1."""
    assert sign_test([1.0] * 8 + [-1.0] * 2) == pytest.approx(56 / 1024)
    assert sign_test([0.2, 0.0, -0.1]) == pytest.approx(3 / 4)  # 1 of 2 non-zero
    assert sign_test([0.0, 0.0]) == 1.0
    assert sign_test([1.0] * 10) == pytest.approx(1 / 1024)


def test_permutation_test_by_hand():
    """1, 2, 3: of the 8 sign flips only (+, +, +) reaches the sum 6, so p = 1/8."""
    assert paired_permutation_test([1.0, 2.0, 3.0]) == pytest.approx(1 / 8)
    # 3, -1: flips give sums 2, 4, -4, -2; two reach the observed 2.
    assert paired_permutation_test([3.0, -1.0]) == pytest.approx(2 / 4)


def test_permutation_test_needs_an_rng_above_the_exact_size():
    """21 differences: random flips from the passed rng, the same for the same seed."""
    d = np.linspace(-0.2, 1.0, 21)
    with pytest.raises(ValueError, match="rng"):
        paired_permutation_test(d)
    a = paired_permutation_test(d, np.random.default_rng(1), n_resamples=2000)
    b = paired_permutation_test(d, np.random.default_rng(1), n_resamples=2000)
    assert a == b and 0.0 < a < 0.01


def test_wilson_interval_textbook_case():
    """5 of 10: the textbook Wilson 95% interval is [0.2366, 0.7634]."""
    low, high = wilson_interval(5, 10)
    assert low == pytest.approx(0.2366, abs=1e-4) and high == pytest.approx(0.7634, abs=1e-4)


def test_wilson_interval_at_the_papers_number():
    """The paper's 0.5724 over its 2,500 games (1,431 scores): [0.5530, 0.5916] by hand."""
    low, high = wilson_interval(1431, 2500)
    assert low == pytest.approx(0.5530, abs=2e-4) and high == pytest.approx(0.5916, abs=2e-4)


def test_wilson_interval_edges_and_errors():
    """0 of n has lower bound 0; k outside 0..n raises."""
    assert wilson_interval(0, 20)[0] == 0.0 and wilson_interval(20, 20)[1] == 1.0
    with pytest.raises(ValueError):
        wilson_interval(3, 2)
    with pytest.raises(ValueError):
        wilson_interval(0, 0)


def test_t_statistic_by_hand():
    """Differences 1, 2, 3: mean 2, sd 1, t = 2 / (1 / sqrt 3) = 2 sqrt 3; no spread, no t."""
    import math

    from priorlab.stats import t_statistic

    assert t_statistic([1.0, 2.0, 3.0]) == pytest.approx(2.0 * math.sqrt(3.0), rel=1e-15)
    assert t_statistic([0.5, 0.5]) is None
    with pytest.raises(ValueError, match="at least 2 finite"):
        t_statistic([1.0])


def test_bootstrap_ci_of_another_statistic():
    """With statistic=np.median the interval is of the median: an outlier barely moves it."""
    values = [1.0, 2.0, 3.0, 4.0, 1000.0]
    low, high = bootstrap_ci(values, np.random.default_rng(0), statistic=np.median)
    assert 1.0 <= low <= 3.0 <= high <= 1000.0
    mean_low, _ = bootstrap_ci(values, np.random.default_rng(0))
    assert mean_low > low  # the mean's interval is pulled up by the outlier
    assert bootstrap_ci([5.0] * 4, np.random.default_rng(1), statistic=np.median) == (5.0, 5.0)
