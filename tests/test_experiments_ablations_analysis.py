"""Tests of the ablations' analysis and figures on small hand-made tables (nothing is run)."""

import matplotlib
import numpy as np
import pandas as pd
import pytest

from priorlab import stats
from priorlab.experiments import ablations as ab

matplotlib.use("Agg")

#: One world, condition A (runs at 100 and 300, one not converged after 1000 steps) and B.
CONV = pd.DataFrame(
    {
        "world": "w",
        "condition": ["A", "A", "A", "B", "B"],
        "run": [0, 1, 2, 0, 1],
        "converged": [True, True, False, True, True],
        "convergence_step": [100.0, 300.0, np.nan, 50.0, 50.0],
        "steps_taken": [400, 500, 1000, 300, 300],
    }
)


def test_convergence_stats_by_hand():
    """Mean and median over converged runs, censored mean over all, interval of the former."""
    table = ab.convergence_stats(CONV, np.random.default_rng(0)).set_index("condition")
    assert list(table.columns) == [
        "world",
        "runs",
        "converged_runs",
        "mean",
        "median",
        "ci_low",
        "ci_high",
        "censored_mean",
    ]
    a, b = table.loc["A"], table.loc["B"]
    assert (a["runs"], a["converged_runs"], a["mean"], a["median"]) == (3, 2, 200.0, 200.0)
    assert a["censored_mean"] == pytest.approx((100 + 300 + 1000) / 3)
    assert 100.0 <= a["ci_low"] <= 200.0 <= a["ci_high"] <= 300.0
    assert (b["mean"], b["ci_low"], b["ci_high"], b["censored_mean"]) == (50.0, 50.0, 50.0, 50.0)


def test_convergence_stats_without_a_converged_run():
    """No converged run: mean, median and interval are NaN; the censored mean is still there."""
    none = CONV.assign(converged=False, convergence_step=np.nan)
    row = ab.convergence_stats(none, np.random.default_rng(0)).iloc[0]
    assert row["converged_runs"] == 0
    assert np.isnan(row["mean"]) and np.isnan(row["median"]) and np.isnan(row["ci_low"])
    assert row["censored_mean"] == pytest.approx((400 + 500 + 1000) / 3)


def test_sweep_stats_interval_is_of_the_censored_steps():
    """Per swept value: the censored mean and the bootstrap interval of the censored steps."""
    table = pd.concat([CONV.assign(temperature=0.1), CONV.assign(temperature=1.0)])
    out = ab.sweep_stats(table, "temperature", np.random.default_rng(0))
    assert list(out.columns) == [
        "world",
        "condition",
        "temperature",
        "runs",
        "converged_runs",
        "censored_mean",
        "ci_low",
        "ci_high",
    ]
    assert len(out) == 4
    a = out[out["condition"] == "A"].iloc[0]
    low, high = stats.bootstrap_ci([100.0, 300.0, 1000.0], np.random.default_rng(0))
    assert (a["ci_low"], a["ci_high"]) == (low, high)
    assert a["censored_mean"] == pytest.approx(1400 / 3)


def test_seeded_stats_do_not_depend_on_the_other_groups():
    """Each group's interval comes from its own default_rng(seed): alone or in a table, equal."""
    both = ab.convergence_stats_seeded(CONV, seed=5)
    alone = ab.convergence_stats_seeded(CONV[CONV["condition"] == "A"], seed=5)
    pd.testing.assert_series_equal(both.iloc[0], alone.iloc[0])
    table = CONV.assign(rule="sample")
    swept = ab.sweep_stats_seeded(table, "rule", seed=5)
    swept_alone = ab.sweep_stats_seeded(table[table["condition"] == "A"], "rule", seed=5)
    pd.testing.assert_series_equal(swept.iloc[0], swept_alone.iloc[0])


def test_censored_medians_and_speedups():
    """Censored medians (exact when most runs converged) and the speed-up by them."""
    stats_table = ab.convergence_stats(CONV, np.random.default_rng(0))
    out = ab.with_censored_medians(stats_table, CONV, reference="A").set_index("condition")
    assert out.loc["A", "censored_median"] == 300.0 and out.loc["A", "median_exact"]
    assert out.loc["B", "speedup_median"] == 300.0 / 50.0


def test_summarise_by_hand():
    """From run x evaluation rows: convergence at the first of the optimal tail; None if never."""
    results = pd.DataFrame(
        {
            "world": "w",
            "condition": ["A"] * 6 + ["B"] * 3,
            "run": [0, 0, 0, 1, 1, 1, 0, 0, 0],
            "t": [0, 250, 500] * 3,
            "steps": [10, 5, 5, 10, 10, 10, 9, 9, 9],
            "optimal": 5,
            "certified": False,
        }
    )
    summary = ab.summarise(results)
    assert summary["w"]["optimal_path_length"] == 5
    assert summary["w"]["A"] == {
        "convergence_steps_mean": 250.0,
        "convergence_steps_censored_mean": 375.0,
        "convergence_steps_median": 250.0,
        "converged_runs": 1,
        "runs": 2,
        "budget_steps_max": 500,
    }
    assert summary["w"]["B"]["convergence_steps_mean"] is None
    assert summary["w"]["B"]["convergence_steps_median"] is None


def test_bootstrap_ci_is_the_statistics_module_s():
    """The ablations re-export the one bootstrap interval, not a copy of it."""
    assert ab.bootstrap_ci is stats.bootstrap_ci


def _crosses(fig):
    """The y values of each red-cross scatter (runs that did not converge) of a figure."""
    red = matplotlib.colors.to_rgba("tab:red")
    ax = fig.axes[0]
    return [
        list(c.get_offsets()[:, 1])
        for c in ax.collections
        if np.allclose(c.get_facecolor()[0], red)
    ]


def test_figure_convergence_draws_unconverged_runs_at_the_top_or_at_their_steps():
    """Default: crosses at the largest budget; censored: at each run's steps, counts in labels."""
    import matplotlib.pyplot as plt

    plain = ab.figure_convergence(CONV, "w")
    censored = ab.figure_convergence_censored(CONV, "w")
    labels = [t.get_text() for t in plain.axes[0].get_xticklabels()]
    censored_labels = [t.get_text() for t in censored.axes[0].get_xticklabels()]
    assert labels == ["A", "B"] and censored_labels == ["A 2/3", "B 2/2"]
    assert _crosses(plain) == [[1000.0]] and _crosses(censored) == [[1000.0]]
    moved = CONV.copy()
    moved.loc[2, "steps_taken"] = 700  # A's unconverged run stopped at 700 ...
    moved.loc[3, "steps_taken"] = 900  # ... and the world's largest budget is B's run 0
    assert _crosses(ab.figure_convergence(moved, "w")) == [[900.0]]
    assert _crosses(ab.figure_convergence_censored(moved, "w")) == [[700.0]]
    assert "every run" in censored.axes[0].get_title()
    plt.close("all")


def test_figure_weight_heatmap_shows_the_mean_or_the_censored_mean():
    """The censored heat map is the same map of the ``censored_mean`` column."""
    import matplotlib.pyplot as plt

    sweep = pd.DataFrame(
        {
            "w_oa": [0.0, 0.0, 1.0, 1.0],
            "w_gh": [0.0, 1.0, 0.0, 1.0],
            "mean": [4000.0, 900.0, 3000.0, np.nan],
            "censored_mean": [5000.0, 900.0, 3500.0, 9000.0],
        }
    )
    plain = ab.figure_weight_heatmap(sweep)
    censored = ab.figure_weight_heatmap_censored(sweep)
    texts = [t.get_text() for t in plain.axes[0].texts]
    censored_texts = [t.get_text() for t in censored.axes[0].texts]
    assert texts == ["4,000", "900", "3,000", "-"]
    assert censored_texts == ["5,000", "900", "3,500", "9,000"]
    assert censored.axes[-1].get_ylabel() == "censored mean convergence step"
    assert plain.axes[-1].get_ylabel() == "mean convergence step"
    plt.close("all")
