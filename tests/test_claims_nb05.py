"""Notebook 05's claims about its numbers, checked with the same library calls and configs.

The notebook prints these numbers and its text states them; it asserts nothing itself, so that
a student who changes a config value or a seed meets no AssertionError.
"""

from dataclasses import replace
from itertools import combinations

import numpy as np
import pandas as pd
import pytest

from priorlab.ecm import Mixture
from priorlab.envs.gridworld import ACTIONS, HEADINGS, ORIENTATIONS, GridWorld
from priorlab.exercises import nb05 as check
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf
from priorlab.paper import paper_facts
from priorlab.skills.gridworld import ObstacleAvoidance, softmax

CONFIG = gw.GridConfig()
WORLDS = ab.paper_worlds(sizes=gw.PAPER_WORLDS)


@pytest.fixture(scope="module")
def section1():
    """Section 1: the four conditions on both worlds, as the notebook runs them."""
    results, setups = ab.run_conditions_cached(WORLDS, ab.PAPER_CONDITIONS, CONFIG)
    conv = ab.convergence(results)
    stats = ab.convergence_stats_seeded(conv)
    return conv, stats.set_index(["world", "condition"]), setups


@pytest.fixture(scope="module")
def temperature_stats():
    """Section 3: the temperature sweep's censored means and intervals, as the notebook has them."""
    temps = pd.concat(
        [
            ab.temperature_sweep(WORLDS[0], check.TEMPERATURES, config=CONFIG),
            ab.temperature_sweep(WORLDS[1], check.TEMPERATURES, (ab.PAPER_CONDITIONS[3],), CONFIG),
        ],
        ignore_index=True,
    )
    return ab.sweep_stats_seeded(temps, "temperature")


def test_cached_runs_are_the_runs():
    """The notebook's cached runner gives run_conditions' rows."""
    cached, _ = ab.run_conditions_cached(WORLDS[:1], ab.PAPER_CONDITIONS[1:3], CONFIG)
    plain, _ = ab.run_conditions(WORLDS[:1], ab.PAPER_CONDITIONS[1:3], CONFIG)
    pd.testing.assert_frame_equal(cached, plain)


def test_state_a_sensor():
    """State A: blocked ahead and one and two turns either side; S and W free, three turns away."""
    a = check.state_a()
    world = ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0]
    oa = ObstacleAvoidance(GridWorld.from_text(world.map_text))
    sensor = oa.sensor(a["state"]).astype(int)
    assert sensor.tolist() == [1, 1, 1, 0, 0, 0, 1, 1]
    o = ORIENTATIONS.index(a["heading"])
    assert (ORIENTATIONS[(o + 3) % 8], ORIENTATIONS[(o - 3) % 8]) == ("S", "W")
    assert np.allclose(oa.probabilities(a["state"]), a["OA"])


def test_the_givens_are_the_experiments_skills(section1):
    """States A and B: their cells, headings and rows are those of the 10x10 experiment."""
    _, _, setups = section1
    setup = setups["10x10"]
    world, m = setup.world, setup.world.model
    for given in (check.state_a(), check.state_b()):
        s = given["state"]
        x, y, o = world.decode(s)
        assert ((x, y), ORIENTATIONS[o]) == (given["cell"], given["heading"])
        assert np.allclose(setup.tables["OA"][s], given["OA"])
        assert np.allclose(setup.skills["GH"].q[s], given["q_GH"], atol=1e-6)
        assert np.allclose(setup.tables["GH"][s], given["GH"], atol=1e-6)
    a = check.state_a()
    dx, dy = HEADINGS[ORIENTATIONS.index(a["heading"])]
    assert world.is_blocked(a["cell"][0] + dx, a["cell"][1] + dy)  # an obstacle ahead (NE)
    assert CONFIG.q0 == 0.0 and np.allclose(a["p0"], 1 / 3)  # nothing learned: uniform p_0
    b = check.state_b()
    s = b["state"]
    shorter = [
        a_
        for a_ in range(3)
        if not m.terminal[s, a_] and setup.dist[m.next_state[s, a_]] == setup.dist[s] - 1
    ]
    assert [ACTIONS[a_] for a_ in shorter] == [b["greedy"]]  # the shortest path turns CW here
    assert np.allclose(b["p0"], np.eye(3)[ACTIONS.index(b["greedy"])])


def test_section1_numbers(section1):
    """The numbers the text of section 1 and the conclusions quote."""
    conv, s, _ = section1
    c, med = s["censored_mean"], s["median"]
    assert s.loc[("25x25", "TRA"), "converged_runs"] == 16
    assert s.loc[("25x25", "TRA"), "runs"] == 20
    up = {(w, k): c[w, "TRA"] / c[w, k] for w in ("10x10", "25x25") for k in ("OA", "GH", "OA+GH")}
    quoted = {
        ("10x10", "OA"): 28.4,
        ("10x10", "GH"): 17.0,
        ("10x10", "OA+GH"): 43.2,
        ("25x25", "OA"): 38.0,
        ("25x25", "GH"): 9.5,
        ("25x25", "OA+GH"): 42.9,
    }
    assert {k: round(v, 1) for k, v in up.items()} == quoted
    for w in ("10x10", "25x25"):
        assert c[w, "OA+GH"] < c[w, "OA"] < c[w, "GH"] < c[w, "TRA"]
        for k in ("OA", "GH"):
            assert (c[w, "TRA"] - c[w, k]) / (c[w, "TRA"] - c[w, "OA+GH"]) > 0.9
    assert (med["10x10", "GH"], med["10x10", "OA"], round(c["10x10", "GH"])) == (2000, 2125, 3650)
    assert (med["25x25", "OA"], med["25x25", "GH"]) == (23125, 88750)
    assert (round(c["25x25", "OA+GH"]), round(c["25x25", "OA"])) == (25800, 29138)
    assert s.loc[("25x25", "OA+GH"), "ci_high"] > s.loc[("25x25", "OA"), "ci_low"]  # overlap
    # Sec. 6's guess: the second skill's gain, as the conclusions quote it
    assert min(up[w, k] for w in ("10x10", "25x25") for k in ("OA", "GH")) == up["25x25", "GH"]
    assert max(up[w, k] for w in ("10x10", "25x25") for k in ("OA", "GH")) == up["25x25", "OA"]
    tra10 = conv.query("world == '10x10' and condition == 'TRA'")["convergence_step"]
    assert tra10.max() > 900_000


def test_the_same_runs_get_the_same_interval(section1, temperature_stats):
    """OA+GH on 25x25 at T = 1: section 1's interval is the temperature table's (all converged)."""
    _, s, _ = section1
    t = temperature_stats.set_index(["world", "condition", "temperature"])
    for w in ("10x10", "25x25"):
        assert s.loc[(w, "OA+GH"), "converged_runs"] == s.loc[(w, "OA+GH"), "runs"]
        for col in ("censored_mean", "ci_low", "ci_high"):
            assert s.loc[(w, "OA+GH"), col] == t.loc[(w, "OA+GH", 1.0), col]


def test_weight_sweep_claims():
    """Section 2: the tied fastest cells, 5% over equal weights, the slower rows and column."""
    sweep = ab.weight_sweep(WORLDS[0], check.W_OA, check.W_GH, CONFIG)
    assert (sweep["converged_runs"] == sweep["runs"]).all() and (sweep["runs"] == 30).all()
    mean = sweep.set_index(["w_oa", "w_gh"])["censored_mean"]
    fast = [mean[a, b] for a in (2.0, 4.0) for b in (0.5, 1.0, 2.0, 4.0)]
    assert len(set(fast)) == 1 and fast[0] == mean.min() and round(fast[0]) == 1367
    assert round(mean[1.0, 1.0]) == 1433 and round(mean[1.0, 1.0] / fast[0] - 1, 2) == 0.05
    assert (round(mean[0.5, 1.0]), round(mean[0.5, 2.0])) == (2708, 3400)  # more GH, slower
    for a in check.W_OA:
        assert all(mean[a, 0.0] > mean[a, b] for b in check.W_GH[1:])
    row = [round(mean[0.0, b]) for b in check.W_GH[1:]]
    assert max(row) == 3650 and min(row) == 3433


def test_tied_weight_cells_run_identically():
    """Section 2: the cells w_OA in (2, 4), w_GH > 0 are the same runs, evaluation by evaluation."""
    conds = tuple(
        ab.Condition(f"{a:g}|{b:g}", ("OA", "GH"), (1.0, a, b))
        for a in (2.0, 4.0)
        for b in (0.5, 1.0, 2.0, 4.0)
    )
    results, _ = ab.run_conditions(WORLDS[:1], conds, CONFIG)
    steps = results.pivot_table(index=["run", "t"], columns="condition", values="steps")
    assert steps.notna().all().all() and (steps.nunique(axis=1) == 1).all()


def test_after_one_strike():
    """Section 3: one strike later the pair turns at every T; GH alone goes FWD at 0.05 and 0.1."""
    a = check.state_a()
    p0_after = np.array([0.0, 0.5, 0.5])
    for t in check.TEMPERATURES:
        p_gh = softmax(np.array(a["q_GH"]), t)
        pair = Mixture([1.0, 1.0, 1.0]).distribution(np.array([p0_after, a["OA"], p_gh]))
        alone = Mixture([1.0, 1.0]).distribution(np.array([p0_after, p_gh]))
        assert ACTIONS[int(np.argmax(pair))] != "FWD"
        assert (ACTIONS[int(np.argmax(alone))] == "FWD") == (t in (0.05, 0.1))


def test_temperature_claims(temperature_stats):
    """Section 3: GH alone's means, overlapping intervals; the pair's narrow ranges."""
    st = temperature_stats
    assert (st["converged_runs"] == st["runs"]).all()

    def rows(world, cond):
        return st[(st["world"] == world) & (st["condition"] == cond)].set_index("temperature")

    gh = rows("10x10", "GH")
    means = [round(gh.loc[t, "censored_mean"]) for t in check.TEMPERATURES]
    assert means == [2758, 5375, 3392, 3650]
    assert gh["censored_mean"].idxmin() == 0.05
    for world, cond, low, high in (
        ("10x10", "GH", None, None),
        ("10x10", "OA+GH", 1433, 1667),
        ("25x25", "OA+GH", 23012, 26662),
    ):
        r = rows(world, cond)
        for t1, t2 in combinations(check.TEMPERATURES, 2):
            assert r.loc[t1, "ci_low"] <= r.loc[t2, "ci_high"]
            assert r.loc[t2, "ci_low"] <= r.loc[t1, "ci_high"]
        if low is not None:
            assert (round(r["censored_mean"].min()), round(r["censored_mean"].max())) == (low, high)


def test_rule_claims():
    """Section 4: converged counts and censored means under both rules."""
    spec10 = replace(WORLDS[0], budget=check.RULE_BUDGET)
    rules10 = ab.rule_comparison_cached(spec10, config=CONFIG)
    pd.testing.assert_frame_equal(rules10, ab.rule_comparison(spec10, config=CONFIG))
    rules = pd.concat(
        [rules10, ab.rule_comparison_cached(WORLDS[1], (ab.PAPER_CONDITIONS[3],), CONFIG)],
        ignore_index=True,
    )
    t = ab.sweep_stats_seeded(rules, "rule").set_index(["world", "condition", "rule"])
    n, m = t["converged_runs"], t["censored_mean"].round()
    assert n["10x10", "TRA", "sample"] == 0 and n["10x10", "TRA", "epsilon_greedy"] == 27
    assert (n["10x10", "OA", "sample"], n["10x10", "GH", "sample"]) == (6, 28)
    assert n["10x10", "OA+GH", "sample"] == 30
    assert (m["10x10", "OA+GH", "sample"], m["10x10", "OA+GH", "epsilon_greedy"]) == (1708, 1433)
    assert (m["25x25", "OA+GH", "sample"], m["25x25", "OA+GH", "epsilon_greedy"]) == (24238, 25800)


def test_heatmap_shows_the_censored_mean():
    """The weight heat map prints each cell's censored mean, not the mean over converged runs."""
    import matplotlib

    matplotlib.use("Agg")
    sweep = pd.DataFrame(
        {
            "w_oa": [0.0, 0.0, 1.0, 1.0],
            "w_gh": [0.0, 1.0, 0.0, 1.0],
            "mean": [100.0, 200.0, 300.0, 400.0],
            "censored_mean": [1100.0, 1200.0, 1300.0, 1400.0],
        }
    )
    fig = ab.figure_weight_heatmap_censored(sweep)
    texts = sorted(t.get_text() for t in fig.axes[0].texts)
    assert texts == ["1,100", "1,200", "1,300", "1,400"]
    assert fig.axes[-1].get_ylabel() == "censored mean convergence step"


def test_temperature_figure_has_interval_bars():
    """The temperature figure draws each censored mean with its 95% bootstrap interval."""
    import matplotlib

    matplotlib.use("Agg")
    rng = np.random.default_rng(1)
    table = pd.DataFrame(
        {
            "world": "10x10",
            "condition": np.repeat(["GH", "OA+GH"], 20),
            "temperature": np.tile(np.repeat([0.1, 1.0], 10), 2),
            "convergence_step": rng.integers(1, 50, 40) * 250.0,
            "steps_taken": 100_000,
            "converged": True,
        }
    )
    fig = ab.figure_sweep_ci(table, "temperature")
    stats = ab.sweep_stats(table, "temperature", np.random.default_rng(0))
    ax = fig.axes[0]
    assert len(ax.containers) == 2  # one errorbar container per world x condition
    for container, (_, g) in zip(
        ax.containers, stats.groupby("condition", sort=False), strict=True
    ):
        _, _, (bars,) = container.lines
        spans = [seg[:, 1] for seg in bars.get_segments()]
        assert np.allclose([s.min() for s in spans], g["ci_low"])
        assert np.allclose([s.max() for s in spans], g["ci_high"])
    # the notebook's form: the figure of a seeded table shows exactly that table's intervals
    seeded = ab.sweep_stats_seeded(table, "temperature")
    fig = ab.figure_stats_ci(seeded, "temperature")
    for container, (_, g) in zip(
        fig.axes[0].containers, seeded.groupby("condition", sort=False), strict=True
    ):
        _, _, (bars,) = container.lines
        spans = [seg[:, 1] for seg in bars.get_segments()]
        assert np.allclose([s.min() for s in spans], g["ci_low"])
        assert np.allclose([s.max() for s in spans], g["ci_high"])


@pytest.fixture(scope="module")
def family():
    """Section 5: the notebook's family, its per-map table and its summary, as it has them."""
    runs, maps = mf.run_family_cached(check.FAMILY, CONFIG, seed=0)
    table = mf.per_map(runs)
    summary = mf.summarise(runs, maps, paper_facts(), np.random.default_rng(0), check.FAMILY.n_boot)
    return runs, table.set_index(["size", "map"]), summary


def test_family_setup_claims():
    """Section 5's setting: the paper's counts, notebook 04's budgets, the family's size."""
    assert {k: v[2] for k, v in mf.SIZES.items()} == {"10x10": 51, "25x25": 406}
    assert mf.BUDGETS == {"10x10": 1_000_000, "25x25": 3_000_000}
    assert {w.key: w.budget for w in WORLDS} == mf.BUDGETS
    assert (check.FAMILY.maps, check.FAMILY.runs) == (10, 3)
    assert check.FAMILY.block_sides == (1, 5) and check.FAMILY.placement == "corners"
    assert (mf.FamilyConfig().maps, mf.FamilyConfig().runs) == (30, 10)  # the full study
    assert [w.runs for w in WORLDS] == [30, 20]  # section 1's runs per world
    assert gw.AGENTS[1].skills == ("OA", "GH") and gw.AGENTS[1].weights == (1.0, 1.0, 1.0)


def test_family_medians_and_size_effect(family):
    """The medians, their intervals, the size effect and its interval the text quotes."""
    _, _, summary = family
    s10, s25 = summary["10x10"], summary["25x25"]
    assert (round(s10["ratio_median"], 1), round(s25["ratio_median"], 1)) == (3.6, 2.8)
    assert [round(v, 1) for v in s10["ratio_ci95"]] == [2.4, 7.9]
    assert [round(v, 1) for v in s25["ratio_ci95"]] == [2.0, 39.1]
    effect = summary["size_effect"]
    assert round(effect["ratio_of_median_ratios"], 2) == 0.78
    low, high = effect["ci95"]
    assert (round(low, 2), round(high, 2)) == (0.37, 2.92) and low < 1 < high  # both answers


def test_family_against_our_maps_and_the_paper(family, section1):
    """Our maps' 43.2x and 42.9x lie above every 10x10 ratio and 8 of the 10 25x25 ones."""
    _, table, summary = family
    _, s, _ = section1
    ours = {
        w: s.loc[(w, "TRA"), "censored_mean"] / s.loc[(w, "OA+GH"), "censored_mean"]
        for w in mf.SIZES
    }
    assert {w: round(v, 1) for w, v in ours.items()} == {"10x10": 43.2, "25x25": 42.9}
    ratio = table["ratio"]
    assert (ratio["10x10"] < ours["10x10"]).all()
    assert (ratio["25x25"] < ours["25x25"]).sum() == 8
    assert summary["10x10"]["ratio_median"] < 20 / mf.RATIO_AROUND  # not ~20x
    assert (ratio["25x25"] > 75).sum() == 1 and round(ratio["25x25"].max(), 1) == 173.6


def test_family_tail_claims(family):
    """The SBA's ranges far narrower than the TRA's, every SBA run converged; the TRA's tail."""
    runs, table, summary = family
    sba = table["sba_mean"]
    assert (round(sba["10x10"].min()), round(sba["10x10"].max())) == (667, 4750)
    assert (round(sba["25x25"].min()), round(sba["25x25"].max())) == (11583, 31833)
    tra = table["tra_mean"]
    assert (round(tra["10x10"].min()), round(tra["10x10"].max())) == (2417, 90917)
    assert (round(tra["25x25"].min()), round(tra["25x25"].max())) == (27917, 2010750)
    assert tra["10x10"].max() / tra["10x10"].min() > 5 * sba["10x10"].max() / sba["10x10"].min()
    assert tra["25x25"].max() / tra["25x25"].min() > 5 * sba["25x25"].max() / sba["25x25"].min()
    assert runs.loc[runs["agent"] == "SBA", "converged"].all()
    assert summary["25x25"]["censored_runs"]["TRA"] == 3
    assert summary["10x10"]["censored_runs"]["TRA"] == 0
    assert (
        table.loc[("25x25", 2), "tra_censored"] == 2
        and round(table.loc[("25x25", 2), "ratio"], 1) == 173.6
    )
    assert (
        table.loc[("25x25", 1), "tra_censored"] == 1
        and round(table.loc[("25x25", 1), "ratio"], 1) == 74.3
    )
    assert (table.loc["25x25", "tra_censored"] > 0).sum() == 2
    big = table.loc["25x25"].nlargest(2, "ratio").index.tolist()
    assert sorted(big) == [1, 2]  # the two largest 25x25 ratios: the maps with unconverged TRA runs
    top10 = table.loc["10x10", "ratio"].idxmax()
    assert top10 == 2 and round(table.loc[("10x10", 2), "ratio"], 1) == 19.1
    assert round(table.loc[("10x10", 2), "tra_mean"]) == 90917


def test_another_config_may_give_the_other_answer():
    """The text warns that another config may flip question 7: epsilon = 0.3 does."""
    runs, _ = mf.run_family_cached(check.FAMILY, replace(CONFIG, rule_epsilon=0.3), seed=0)
    medians = mf.per_map(runs).groupby("size")["ratio"].median()
    assert medians["25x25"] > medians["10x10"]
