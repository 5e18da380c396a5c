"""Tests of the map-family study (priorlab.experiments.mapfamily): its analysis by hand, a run."""

import json

import numpy as np
import pandas as pd
import pytest

from priorlab.cli import main
from priorlab.experiments import PAPER_EXPERIMENTS
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf
from priorlab.experiments.common import ReproduceOptions
from priorlab.paper import paper_facts

SIZE_KEYS = {
    "maps",
    "runs_per_map",
    "ratio_median",
    "ratio_ci95",
    "sba_mean_median",
    "tra_mean_median",
    "maps_matching_paper",
}


def _runs(rows):
    """A runs frame from ``(size, map, agent, run, step or None, step_tol or None, taken)``."""
    out = []
    for size, m, agent, run, step, step_tol, taken in rows:
        out.append(
            {
                "size": size,
                "map": m,
                "agent": agent,
                "run": run,
                "converged": step is not None,
                "convergence_step": np.nan if step is None else float(step),
                "converged_tol": step_tol is not None,
                "convergence_step_tol": np.nan if step_tol is None else float(step_tol),
                "steps_taken": taken,
            }
        )
    return pd.DataFrame(out)


HAND = _runs(
    [
        ("10x10", 0, "TRA", 0, 1000, 500, 1000),
        ("10x10", 0, "TRA", 1, None, 800, 3000),  # censored: counted at its 3000 steps
        ("10x10", 0, "SBA", 0, 100, 50, 100),
        ("10x10", 0, "SBA", 1, 300, 150, 300),
        ("10x10", 0, "SBA-T", 0, 400, 400, 400),
        ("10x10", 0, "SBA-T", 1, 400, 400, 400),
    ]
)


def test_per_map_ratio_of_censored_means_by_hand():
    """TRA (1000 + 3000) / 2 = 2000 over SBA (100 + 300) / 2 = 200: ratio 10, one censored."""
    row = mf.per_map(HAND).iloc[0]
    assert (row["tra_mean"], row["sba_mean"], row["ratio"]) == (2000.0, 200.0, 10.0)
    assert (row["tra_censored"], row["sba_censored"]) == (1, 0)


def test_per_map_under_each_axis_by_hand():
    """SBA-T: 2000 / 400 = 5; within tolerance: (500 + 800) / 2 = 650 over 100, 6.5."""
    assert mf.per_map(HAND, sba="SBA-T").iloc[0]["ratio"] == 5.0
    tol = mf.per_map(HAND, tolerance=True).iloc[0]
    assert (tol["tra_mean"], tol["sba_mean"], tol["ratio"]) == (650.0, 100.0, 6.5)
    assert tol["tra_censored"] == 0


@pytest.mark.parametrize(
    ("size", "sba", "ratio", "expected"),
    [
        ("10x10", 2499.0, 10.0, True),  # ~20 read as 10 to 40
        ("10x10", 2499.0, 40.0, True),
        ("10x10", 2499.0, 9.99, False),
        ("10x10", 2499.0, 40.01, False),
        ("10x10", 2500.0, 20.0, False),  # "< 2,500" is strict
        ("25x25", 3999.0, 75.01, True),
        ("25x25", 3999.0, 75.0, False),  # "> 75" is strict
        ("25x25", 4000.0, 100.0, False),
    ],
)
def test_meets_paper_at_its_edges(size, sba, ratio, expected):
    """Both of the paper's numbers must hold: the SBA's steps and the ratio."""
    assert mf.meets_paper(size, sba, ratio, paper_facts()) is expected


def test_size_effect_by_hand():
    """Medians 4 and 20: the 25x25 ratio is 5x the 10x10 one; the interval holds the point."""
    effect = mf.size_effect(
        np.array([2.0, 4.0, 8.0]), np.array([10.0, 20.0, 40.0]), np.random.default_rng(0)
    )
    assert effect["ratio_of_median_ratios"] == 5.0
    low, high = effect["ci95"]
    assert low <= 5.0 <= high and low >= 10.0 / 8.0 and high <= 40.0 / 2.0
    again = mf.size_effect(
        np.array([2.0, 4.0, 8.0]), np.array([10.0, 20.0, 40.0]), np.random.default_rng(0)
    )
    assert again == effect


def test_convergence_within_a_tolerance():
    """Optimal 10: exact needs every later 10; within 10% every later step <= 11."""
    t = np.array([0, 250, 500, 750])
    steps = np.array([30, 11, 10, 11])
    assert gw.convergence_step(t, steps, 10) is None
    assert gw.convergence_step(t, steps, 10, 0.1) == 250
    assert gw.convergence_step(t, np.array([30, 12, 10, 10]), 10) == 500


def test_map_features_on_a_hand_made_map():
    """A 7x5 map with a wall across the straight S-G line: the obstacles lengthen the path."""
    text = "#######\n#....G#\n#.###.#\n#S....#\n#######\n"
    setup = gw.prepare(text, None, gw.GridConfig(), np.random.default_rng(0))
    features = mf.map_features(setup)
    assert features["line_obstacles"] >= 1
    assert features["excess"] == features["optimal"] - features["free_optimal"] > 0
    open_map = "#######\n#....G#\n#.....#\n#S....#\n#######\n"
    free = mf.map_features(gw.prepare(open_map, None, gw.GridConfig(), np.random.default_rng(0)))
    assert free["excess"] == 0 and free["line_obstacles"] == 0


def test_relative_temperature_is_half_the_median_spread():
    """Recomputed from the learned GH table: 0.5 x the median of max - min over free states."""
    setup = gw.prepare(
        gw.map_path("gridworld-10x10").read_text(), None, gw.GridConfig(), np.random.default_rng(3)
    )
    world, q = setup.world, setup.skills["GH"].q
    spreads = [
        q[s].max() - q[s].min()
        for s in range(world.n_states)
        if world.model.free[s] and world.decode(s)[:2] != world.goal_cell
    ]
    assert mf.relative_temperature(setup) == pytest.approx(0.5 * np.median(spreads))
    assert mf.relative_temperature(setup) < 1.0  # far below the default temperature


def test_family_maps_have_the_paper_counts_and_depend_on_the_seed():
    """Each map has the paper's free cells; map i of seed 0 differs from seed 1's."""
    family = mf.FamilyConfig(maps=2, runs=1)
    for size, (_, _, free) in mf.SIZES.items():
        text = mf.family_map(size, mf.map_seed(0, size, 1), family)
        assert gw.GridWorld.from_text(text).free_cells == free
        assert text == mf.family_map(size, mf.map_seed(0, size, 1), family)
        assert text != mf.family_map(size, mf.map_seed(1, size, 1), family)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A small study written by reproduce: 3 maps per size, 2 runs per agent."""
    out = tmp_path_factory.mktemp("mapfamily")
    summary = mf.reproduce(out, ReproduceOptions(seed=5, runs=2, maps=3))
    return out, summary


def test_summary_has_the_issue_keys(small):
    """Per size the named keys; the size effect with its interval; both axes; the files."""
    out, summary = small
    for size in ("10x10", "25x25"):
        entry = summary[size]
        assert SIZE_KEYS <= set(entry)
        assert entry["maps"] == 3 and entry["runs_per_map"] == 2
        low, high = entry["ratio_ci95"]
        assert low <= entry["ratio_median"] <= high
        assert 0 <= entry["maps_matching_paper"] <= 3
    assert set(summary["size_effect"]) == {"ratio_of_median_ratios", "ci95"}
    assert set(summary["sensitivity"]) == {"gh_temperature_relative", "tolerance"}
    written = json.loads((out / "mapfamily" / "summary.json").read_text())
    assert written["10x10"]["ratio_median"] == summary["10x10"]["ratio_median"]
    for name in ("runs.csv", "maps.csv", "per_map.csv", "ratios.png", "features.png"):
        assert (out / "mapfamily" / name).stat().st_size > 0


def test_summary_recomputes_from_the_written_runs(small):
    """The medians in summary.json are those of per_map.csv, recomputed from runs.csv."""
    out, summary = small
    runs = pd.read_csv(out / "mapfamily" / "runs.csv")
    table = mf.per_map(runs)
    for size, g in table.groupby("size"):
        assert summary[size]["ratio_median"] == pytest.approx(g["ratio"].median())
        assert summary[size]["tra_mean_median"] == pytest.approx(g["tra_mean"].median())
    counts = runs.groupby(["size", "agent"]).size()
    assert (counts == 3 * 2).all()


def test_report_section_sets_the_family_beside_the_paper(small):
    """The section names the paper's numbers, the size effect and both axes."""
    _, summary = small
    text = mf.report_section(summary, paper_facts())
    assert "> 75" in text and "~ 20" in text and "Size effect" in text
    assert "within 10% of optimal" in text
    assert "priorlab reproduce gridworld" in text  # no single-map result in this folder
    with_single = mf.report_section({**summary, "single_map_ratio": {"10x10": 9.5}}, paper_facts())
    assert "| 9.5 |" in with_single


def test_the_study_is_not_in_the_default_run_and_its_options_are_checked(tmp_path, capsys):
    """``priorlab reproduce`` runs the paper's five; --maps needs mapfamily and a range."""
    assert "mapfamily" not in PAPER_EXPERIMENTS
    with pytest.raises(SystemExit) as info:
        main(["reproduce", "gridworld", "--maps", "3", "--out", str(tmp_path)])
    assert info.value.code == 2
    assert "--maps applies to the mapfamily experiment only" in capsys.readouterr().err
    for bad in ("0", "501"):
        with pytest.raises(SystemExit) as info:
            main(["reproduce", "mapfamily", "--maps", bad, "--out", str(tmp_path)])
        assert info.value.code == 2
        assert "maps must lie in 1..500" in capsys.readouterr().err
    for bad in (0, 10_001):  # the library's cap is the cluster's (the CLI's, 500, is above)
        with pytest.raises(ValueError, match="maps must lie in 1..10000"):
            mf.FamilyConfig(maps=bad)
    with pytest.raises(ValueError, match="sizes must be 1 to 8 distinct sizes"):
        mf.FamilyConfig(sizes=("10x10", "10"))
    with pytest.raises(SystemExit) as info:
        main(["reproduce", "gridworld", "--sizes", "10", "--out", str(tmp_path)])
    assert info.value.code == 2
    assert "--sizes applies to the mapfamily experiment only" in capsys.readouterr().err
    for bad, message in (
        ("10,x", "a size is N (for N x N) or WxH"),
        ("", "a size is N (for N x N) or WxH"),
        ("4", "sides must lie in 5..100"),
        ("10,101", "sides must lie in 5..100"),
        ("10,10x10", "distinct sizes"),
        (",".join(str(n) for n in range(10, 19)), "1 to 8 distinct sizes"),
    ):
        with pytest.raises(SystemExit) as info:
            main(["reproduce", "mapfamily", "--sizes", bad, "--out", str(tmp_path)])
        assert info.value.code == 2
        assert message in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing written for a refused command


@pytest.mark.parametrize(
    "given, key",
    [(10, "10x10"), ("25", "25x25"), (" 50 ", "50x50"), ("30X20", "30x20"), ("5x100", "5x100")],
)
def test_size_key_forms(given, key):
    """N, "N" and "WxH" (any case, spaces around) are one key."""
    assert mf.size_key(given) == key


@pytest.mark.parametrize(
    "bad",
    [True, 10.0, None, "10x", "x10", "10x10x10", "-10", "1e1", "\u0661\u0660", "4", "101", "5x4"],
)
def test_size_key_refuses(bad):
    """Bools, floats, malformed text, non-ASCII digits and sides outside 5..100 are refused."""
    with pytest.raises(ValueError, match="size"):
        mf.size_key(bad)


def test_sizes_keep_the_paper_counts_and_interpolate_between_them():
    """The paper's two sizes are exact; others on the documented line; budgets grow with size."""
    assert mf.size_counts("10") == (10, 10, 51) and mf.size_budget("10") == 1_000_000
    assert mf.size_counts("25") == (25, 25, 406) and mf.size_budget("25") == 3_000_000
    assert mf.size_counts("50") == (50, 50, 1768) and mf.size_budget("50") == 10_700_000
    # halfway in interior cells: the mean of the paper's two fractions
    f10, f25 = 51 / 64, 406 / 529
    interior = (64 + 529) / 2
    side = next(n for n in range(10, 26) if (n - 2) ** 2 >= interior)
    frac = mf.size_counts(side)[2] / (side - 2) ** 2
    assert min(f10, f25) <= frac <= max(f10, f25)
    free = [mf.size_counts(n)[2] for n in range(5, 101)]
    budgets = [mf.size_budget(n) for n in range(5, 101)]
    assert free == sorted(free) and budgets == sorted(budgets)
    assert all(b % 100_000 == 0 and b >= 100_000 for b in budgets)
    for n in range(5, 101):  # every size can be drawn with S and G in the corners
        assert 2 * (n - 2) - 1 <= mf.size_counts(n)[2] <= (n - 2) ** 2


def test_other_sizes_have_their_own_streams_and_counts():
    """A paper size's stream is as before; another size's does not depend on the size list."""
    assert mf.map_seed(3, "25x25", 4).entropy == np.random.SeedSequence([3, 1, 4]).entropy
    assert mf.map_seed(3, "25x25", 4).spawn_key == ()
    a, b = mf.map_seed(3, "12x12", 4), mf.map_seed(3, "12", 4)
    assert a.entropy == b.entropy == np.random.SeedSequence([3, 2, 12, 12, 4]).entropy
    family = mf.FamilyConfig(maps=1, runs=1, sizes=("12",))
    text = mf.family_map("12x12", mf.map_seed(0, "12x12", 0), family)
    world = gw.GridWorld.from_text(text)
    assert (world.width, world.height, world.free_cells) == (12, 12, mf.size_counts(12)[2])


@pytest.fixture(scope="module")
def three_sizes(tmp_path_factory):
    """A study of the paper's 10x10, a 12x12 and a 7x9: 2 maps, 1 run."""
    out = tmp_path_factory.mktemp("mapfamily3")
    options = ReproduceOptions(seed=2, runs=1, maps=2, sizes=("10", "12", "7x9"))
    return out, mf.reproduce(out, options)


def test_a_size_list_adds_a_trend_and_rows_the_paper_did_not_run(three_sizes):
    """Every size has its entry; the trend follows size order; the report says 'not run'."""
    out, summary = three_sizes
    assert [k for k in summary if "x" in k and k[0].isdigit()] == ["10x10", "12x12", "7x9"]
    assert summary["12x12"]["maps_matching_paper"] is None
    assert summary["10x10"]["maps_matching_paper"] is not None
    assert summary["size_effect"] is None  # the paper's 25x25 is not in the study
    assert list(summary["size_trend"]) == ["7x9->10x10", "10x10->12x12"]
    assert summary["budgets"]["12x12"] == mf.size_budget(12)
    assert summary["other_sizes"]["7x9"] == dict(
        zip(("width", "height", "free_cells"), mf.size_counts("7x9"), strict=True)
    )
    runs = pd.read_csv(out / "mapfamily" / "runs.csv")
    assert list(dict.fromkeys(runs["size"])) == ["10x10", "12x12", "7x9"]
    text = mf.report_section(summary, paper_facts())
    assert "| 12x12 | 2 x 1 |" in text and "not run" in text and "Size trend" in text


def test_a_size_runs_the_same_alone_or_beside_others(three_sizes):
    """The 12x12 rows of the three-size study equal a study of the 12x12 alone."""
    out, _ = three_sizes
    runs = pd.read_csv(out / "mapfamily" / "runs.csv")
    alone, _ = mf.run_family(mf.FamilyConfig(maps=2, runs=1, sizes=("12x12",)), seed=2)
    mine = runs[runs["size"] == "12x12"].reset_index(drop=True)
    pd.testing.assert_frame_equal(
        mine.drop(columns="size"), alone.drop(columns="size"), check_dtype=False
    )
