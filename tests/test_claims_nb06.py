"""Notebook 06's claims about its numbers, checked by the same library calls with the same configs.

The notebook prints its tables and states what they say; these tests hold every such sentence
(orderings, counts, bounds) against a fresh run, so a change in the library that would make the
text wrong fails here rather than silently in a classroom. The last section tests the library
functions the notebook added (``run_conditions_cached``, ``shaped_optimal_q``, ``speedup_table``,
``figure_convergence_censored``).
"""

import numpy as np
import pandas as pd
import pytest

from priorlab.envs.gridworld import ORIENTATIONS
from priorlab.exercises import nb06 as check
from priorlab.exercises.nb06 import adaptive_step, cliff_walking
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw

CONFIG = gw.GridConfig()
WORLDS = ab.paper_worlds()
BY_NAME = {c.name: c for c in ab.CONDITIONS}
BAD = ("WALL", "AVOID", "GH-WRONG")
GOOD_RIVALS = {
    "10x10": ("REUSE", "ROLLIN", "PRODUCT", "QINIT", "SHAPE-POT"),
    "25x25": ("REUSE", "PRODUCT", "QINIT", "SHAPE-POT"),
}


def _edge_path(obs: int) -> int:
    """The 13-step CliffWalking edge path, CliffWalking's optimal policy with ties toward DOWN.

    Written here, not in the package (question 5's answer): DOWN in rows 0-1 and the last
    column, RIGHT along row 2, UP from the start.
    """
    row, col = divmod(int(obs), 12)
    if row == 3:
        return 0
    return 1 if row == 2 and col < 11 else 2


def _conditions(names):
    return [BY_NAME[n] for n in names]


@pytest.fixture(scope="module")
def runs():
    """The notebook's runs: section 1 on both worlds, the rivals on 10x10 and five on 25x25."""
    section_1 = ["TRA", "OA+GH", *BAD, "ADAPT:OA+GH", *(f"ADAPT:{b}" for b in BAD)]
    rivals_10 = [*GOOD_RIVALS["10x10"], "SHAPE-NAIVE", "REUSE:WALL", "ROLLIN:WALL", "PRODUCT:WALL"]
    rivals_25 = [*GOOD_RIVALS["25x25"], "SHAPE-NAIVE"]
    bad, setups = ab.run_conditions_cached(WORLDS, _conditions(section_1), CONFIG)
    r10, _ = ab.run_conditions_cached(WORLDS[:1], _conditions(rivals_10), CONFIG)
    r25, _ = ab.run_conditions_cached(
        WORLDS[1:], _conditions(rivals_25), CONFIG, world_indices=(1,)
    )
    results = pd.concat([bad, r10, r25], ignore_index=True)
    conv = ab.convergence(results)
    stats = ab.with_censored_medians(
        ab.speedup_table(ab.convergence_stats(conv, np.random.default_rng(0)), WORLDS), conv
    )
    return results, stats.set_index(["world", "condition"]), setups


@pytest.fixture(scope="module")
def budget_1m():
    """10x10 with notebook 04's budget (1M steps), same seeds: the conditions the text quotes."""
    world = gw.paper_world("10x10", 30, 1_000_000)
    names = ["TRA", "WALL", "ADAPT:WALL", "REUSE:WALL"]
    results, _ = ab.run_conditions_cached([world], _conditions(names), CONFIG)
    conv = ab.convergence(results)
    stats = ab.with_censored_medians(
        ab.speedup_table(ab.convergence_stats(conv, np.random.default_rng(0)), [world]), conv
    )
    return stats.set_index(["world", "condition"])


def _speedup(stats, world, name):
    return float(stats.loc[(world, name), "speedup"])


def _by_median(stats, world, name):
    return float(stats.loc[(world, name), "speedup_median"])


def _converged(stats, world, name):
    return int(stats.loc[(world, name), "converged_runs"])


def _value(stats, world, name, column):
    return float(stats.loc[(world, name), column])


# --- the protocol: censored means and medians ---------------------------------------------------


def test_tra_mean_depends_on_the_budget_its_median_does_not(runs, budget_1m):
    """TRA's 10x10 mean moves with the budget, its median does not.

    TRA on 10x10: 28 of 30 here (censored mean 36,175), all 30 with 1M (mean 61,958); median
    8,250 steps with either budget, and exact with both.
    """
    _, stats, _ = runs
    assert _converged(stats, "10x10", "TRA") == 28
    assert round(_value(stats, "10x10", "TRA", "censored_mean")) == 36175
    assert _converged(budget_1m, "10x10", "TRA") == 30
    assert round(_value(budget_1m, "10x10", "TRA", "mean")) == 61958
    for table in (stats, budget_1m):
        assert _value(table, "10x10", "TRA", "censored_median") == 8250
        assert bool(table.loc[("10x10", "TRA"), "median_exact"])


def test_every_10x10_median_is_exact_and_tras_25x25_median_is_its_budget(runs):
    """More than half of every condition's 10x10 runs converge; TRA's 25x25 median is 1M."""
    _, stats, _ = runs
    ten = stats.loc["10x10"]
    assert ten["median_exact"].all()
    assert (ten["converged_runs"] > ten["runs"] / 2).all()
    assert not stats.loc[("25x25", "TRA"), "median_exact"]
    assert _value(stats, "25x25", "TRA", "censored_median") == 1_000_000
    # NaN exactly where neither TRA's nor the condition's 25x25 median is exact
    twenty_five = stats.loc["25x25"].drop(index="TRA")
    assert (twenty_five["speedup_median"].isna() == ~twenty_five["median_exact"]).all()


# --- section 1: bad advice, fixed and adaptive -------------------------------------------------


def test_the_adaptive_ecm_is_slower_than_the_fixed_pair_with_good_skills(runs):
    """With good skills the adaptive ECM needs more steps than the fixed pair.

    OA+GH vs ADAPT:OA+GH: every run converges; 1,433 vs 3,642 by mean, 1,000 vs 2,750 by
    median (10x10); 25,850 vs 107,950 and 25,000 vs 45,500 (25x25); still faster than TRA.
    """
    _, stats, _ = runs
    quoted = {
        "10x10": ((1433, 3642), (1000, 2750)),
        "25x25": ((25850, 107950), (25000, 45500)),
    }
    for world, runs_ in (("10x10", 30), ("25x25", 10)):
        assert _converged(stats, world, "OA+GH") == _converged(stats, world, "ADAPT:OA+GH") == runs_
        for column, values in zip(("censored_mean", "censored_median"), quoted[world], strict=True):
            got = tuple(round(_value(stats, world, n, column)) for n in ("OA+GH", "ADAPT:OA+GH"))
            assert got == values, (world, column)
        assert _speedup(stats, world, "ADAPT:OA+GH") > 1.0
    assert round(_speedup(stats, "10x10", "OA+GH"), 2) == 25.24
    assert round(_speedup(stats, "10x10", "ADAPT:OA+GH"), 2) == 9.93
    assert round(_by_median(stats, "10x10", "OA+GH"), 2) == 8.25
    assert round(_by_median(stats, "10x10", "ADAPT:OA+GH"), 2) == 3.00
    assert round(_speedup(stats, "25x25", "OA+GH"), 2) == 23.77
    assert round(_speedup(stats, "25x25", "ADAPT:OA+GH"), 2) == 5.69


def test_avoid_and_gh_wrong_are_slower_than_tra_by_both_statistics(runs):
    """10x10: 0.23, 0.68 by mean, 0.07, 0.86 by median; 25x25: 0 and 3 converged against 4."""
    _, stats, _ = runs
    for name, mean, median in (("AVOID", 0.23, 0.07), ("GH-WRONG", 0.68, 0.86)):
        assert round(_speedup(stats, "10x10", name), 2) == mean
        assert round(_by_median(stats, "10x10", name), 2) == median
    assert _converged(stats, "25x25", "AVOID") == 0
    assert _converged(stats, "25x25", "GH-WRONG") == 3
    assert _converged(stats, "25x25", "TRA") == 4
    for name in ("AVOID", "GH-WRONG"):
        assert _speedup(stats, "25x25", name) < 1.0


def test_reversed_goal_homing_costs_the_most_on_25x25(runs):
    """AVOID has the highest censored mean on 25x25, no run converged."""
    _, stats, _ = runs
    means = {b: stats.loc[("25x25", b), "censored_mean"] for b in BAD}
    assert max(means, key=means.get) == "AVOID"


def test_wall_is_slower_by_median_and_at_tras_pace_by_mean(runs, budget_1m):
    """WALL: slower than TRA by median, at its pace by censored mean.

    10x10 WALL: median 31,875 vs 8,250 (about 4 times slower), mean speed-up 0.99, every run
    converged; with 1M, TRA's mean 61,958 is 1.70 times WALL's 36,383. 25x25: 6 vs 4 runs
    converge, median 653,000 (exact) below TRA's (> 1M), speed-up by mean 0.91.
    """
    _, stats, _ = runs
    assert _value(stats, "10x10", "WALL", "censored_median") == 31875
    assert 3.5 < 31875 / 8250 < 4.5 and round(_by_median(stats, "10x10", "WALL"), 2) == 0.26
    assert round(_speedup(stats, "10x10", "WALL"), 2) == 0.99
    assert _converged(stats, "10x10", "WALL") == 30
    assert round(_value(stats, "10x10", "WALL", "mean")) == 36383
    assert round(_value(budget_1m, "10x10", "WALL", "mean")) == 36383
    assert round(_speedup(budget_1m, "10x10", "WALL"), 2) == 1.70
    assert _converged(stats, "25x25", "WALL") == 6
    assert bool(stats.loc[("25x25", "WALL"), "median_exact"])
    assert _value(stats, "25x25", "WALL", "censored_median") == 653000
    assert _by_median(stats, "25x25", "WALL") > 1.0
    assert round(_speedup(stats, "25x25", "WALL"), 2) == 0.91


def test_the_adaptive_ecm_beats_the_fixed_mixture_with_every_bad_skill(runs):
    """The adaptive ECM beats the fixed mixture with every bad skill.

    By mean with every bad skill on both worlds; by median too, but for GH-WRONG on 10x10,
    where both medians are 9,625 steps (means 0.70 against 0.68).
    """
    _, stats, _ = runs
    for world in ("10x10", "25x25"):
        for b in BAD:
            fixed, adaptive = f"{b}", f"ADAPT:{b}"
            assert _speedup(stats, world, adaptive) > _speedup(stats, world, fixed), (world, b)
            fixed_median = _value(stats, world, fixed, "censored_median")
            adaptive_median = _value(stats, world, adaptive, "censored_median")
            if (world, b) == ("10x10", "GH-WRONG"):
                assert fixed_median == adaptive_median == 9625
                assert round(_speedup(stats, world, adaptive), 2) == 0.70
                assert round(_speedup(stats, world, fixed), 2) == 0.68
            else:
                assert adaptive_median < fixed_median, (world, b)


def test_on_10x10_the_adaptive_ecm_keeps_tras_pace_with_wall_only(runs, budget_1m):
    """On 10x10 the adaptive ECM keeps TRA's pace with WALL only.

    AVOID 0.53 / 0.57 and GH-WRONG 0.70 / 0.86 (mean / median) are slower than TRA; WALL's
    median is TRA's 8,250, its mean speed-up 1.46 from 29 converged runs against 28 (1.34 with
    1M, where all runs of both converge).
    """
    _, stats, _ = runs
    for name, mean, median in (("ADAPT:AVOID", 0.53, 0.57), ("ADAPT:GH-WRONG", 0.70, 0.86)):
        assert round(_speedup(stats, "10x10", name), 2) == mean
        assert round(_by_median(stats, "10x10", name), 2) == median
    assert _value(stats, "10x10", "ADAPT:WALL", "censored_median") == 8250
    assert _by_median(stats, "10x10", "ADAPT:WALL") == 1.0
    assert round(_speedup(stats, "10x10", "ADAPT:WALL"), 2) == 1.46
    assert _converged(stats, "10x10", "ADAPT:WALL") == 29
    assert _converged(budget_1m, "10x10", "ADAPT:WALL") == 30
    assert round(_speedup(budget_1m, "10x10", "ADAPT:WALL"), 2) == 1.34


def test_on_25x25_the_adaptive_ecm_is_faster_than_tra_by_median(runs):
    """On 25x25 the adaptive ECM is faster than TRA by median, with every bad skill.

    6, 8, 6 of 10 runs converge (exact medians), TRA 4: median speed-ups at least 9.13, 20.20,
    4.04; by mean 1.40, 2.51, 1.21.
    """
    _, stats, _ = runs
    quoted = {"WALL": (6, 9.13, 1.40), "AVOID": (8, 20.20, 2.51), "GH-WRONG": (6, 4.04, 1.21)}
    for b, (converged, median, mean) in quoted.items():
        name = f"ADAPT:{b}"
        assert _converged(stats, "25x25", name) == converged
        assert bool(stats.loc[("25x25", name), "median_exact"])
        assert round(_by_median(stats, "25x25", name), 2) == median
        assert round(_speedup(stats, "25x25", name), 2) == mean


def test_the_adaptive_ecm_ends_up_ignoring_the_wall_seeking_skill(runs):
    """After 20,000 steps WALL's g is 0 to four decimals, its weight below the learner's."""
    _, _, setups = runs
    local, quality = ab.final_weights(
        setups["10x10"], BY_NAME["ADAPT:WALL"], CONFIG, np.random.default_rng(0), 20_000
    )
    visited = np.any(local != 1.0, axis=1)
    assert quality[0] == 1.0 and quality[1] < 5e-5  # 0 to four decimals
    assert np.all(quality[1] * local[visited, 1] < quality[0] * local[visited, 0])


def test_the_givens_of_state_a_are_the_experiments_own(runs):
    """State A's cell, heading, GH and WALL rows are the 10x10 experiment's."""
    _, _, setups = runs
    givens, setup = check.q2_givens(), setups["10x10"]
    x, y, o = setup.world.decode(givens["state"])
    assert (x, y) == givens["cell"] and ORIENTATIONS[o] == givens["heading"]
    np.testing.assert_allclose(setup.tables["GH"][givens["state"]], givens["p"][1], atol=1e-12)
    np.testing.assert_allclose(setup.tables["WALL"][givens["state"]], givens["p"][2])
    np.testing.assert_allclose(np.asarray(setup.skills["GH"].q)[givens["state"]], givens["q_GH"])
    assert setup.world.model.next_state[givens["state"], 0] == givens["state"]  # obstacle ahead


def test_epsilon_greedy_strike_probability_at_state_a():
    """With epsilon = 0.5 the greedy action flips FWD -> CCW: p(FWD) 0.667 -> 0.167."""
    from priorlab.ecm.mixture import Mixture, selection_probabilities

    givens = check.q2_givens()
    p = np.array(givens["p"])
    fixed = Mixture(givens["fixed_weights"]).distribution(p)
    adaptive = adaptive_step._adaptive_after_step(givens).distribution(p)
    assert CONFIG.rule == "epsilon_greedy" and CONFIG.rule_epsilon == 0.5
    assert int(np.argmax(fixed)) == 0 and int(np.argmax(adaptive)) == 2  # FWD, then CCW
    before = selection_probabilities(fixed, CONFIG.rule, CONFIG.rule_epsilon)[0]
    after = selection_probabilities(adaptive, CONFIG.rule, CONFIG.rule_epsilon)[0]
    assert (round(before, 3), round(after, 3)) == (0.667, 0.167)


# --- section 2: the rivals, and naive shaping ---------------------------------------------------


def test_no_rival_beats_the_fixed_mixture_with_good_skills(runs):
    """No rival beats the fixed OA+GH mixture, by mean or by median.

    10x10: rivals 2.52-11.70 by mean, 1.69-3.67 by median, below OA+GH's 25.24 and 8.25;
    25x25: every run converges, OA+GH fewest steps, 25,850 (rivals 36,150-97,475) by mean and
    25,000 (rivals 36,000-51,000) by median.
    """
    _, stats, _ = runs
    means = [_speedup(stats, "10x10", n) for n in GOOD_RIVALS["10x10"]]
    medians = [_by_median(stats, "10x10", n) for n in GOOD_RIVALS["10x10"]]
    assert (round(min(means), 2), round(max(means), 2)) == (2.52, 11.70)
    assert (round(min(medians), 2), round(max(medians), 2)) == (1.69, 3.67)
    assert max(means) < _speedup(stats, "10x10", "OA+GH")
    assert max(medians) < _by_median(stats, "10x10", "OA+GH")
    rivals = GOOD_RIVALS["25x25"]
    assert all(_converged(stats, "25x25", n) == 10 for n in ("OA+GH", *rivals))
    for column, fixed, low, high in (
        ("censored_mean", 25850, 36150, 97475),
        ("censored_median", 25000, 36000, 51000),
    ):
        values = [round(_value(stats, "25x25", n, column)) for n in rivals]
        assert round(_value(stats, "25x25", "OA+GH", column)) == fixed
        assert (min(values), max(values)) == (low, high)


def test_given_the_wall_skill_only_the_adaptive_ecm_keeps_tras_pace_by_median(runs, budget_1m):
    """Given WALL, only the adaptive ECM keeps TRA's pace by median.

    By median: fixed 0.26, pi-reuse 0.67, roll-in 0.87, product 0.49, adaptive 1.00. By mean:
    product 0.44 (25 of 30), pi-reuse 0.83 and roll-in 0.81 (28 of 30, as TRA); pi-reuse 1.03
    with 1M.
    """
    _, stats, _ = runs
    quoted = {
        "WALL": (0.26, None, 30),
        "REUSE:WALL": (0.67, 0.83, 28),
        "ROLLIN:WALL": (0.87, 0.81, 28),
        "PRODUCT:WALL": (0.49, 0.44, 25),
    }
    for name, (median, mean, converged) in quoted.items():
        assert round(_by_median(stats, "10x10", name), 2) == median
        assert _by_median(stats, "10x10", name) < 1.0
        if mean is not None:
            assert round(_speedup(stats, "10x10", name), 2) == mean
        assert _converged(stats, "10x10", name) == converged
    assert _by_median(stats, "10x10", "ADAPT:WALL") == 1.0
    assert round(_speedup(budget_1m, "10x10", "REUSE:WALL"), 2) == 1.03


def test_potential_shaping_converges_everywhere_naive_shaping_not_on_25x25(runs):
    """SHAPE-POT converges in every run; SHAPE-NAIVE in all on 10x10, none on 25x25."""
    _, stats, _ = runs
    assert _converged(stats, "10x10", "SHAPE-POT") == 30
    assert _converged(stats, "25x25", "SHAPE-POT") == 10
    assert _converged(stats, "10x10", "SHAPE-NAIVE") == 30
    assert _converged(stats, "25x25", "SHAPE-NAIVE") == 0


def _greedy_length(setup, name):
    q = ab.shaped_optimal_q(setup, BY_NAME[name], CONFIG)
    path, reached = gw.greedy_path(q, setup.world, np.random.default_rng(0))
    assert reached
    return len(path), q


def test_every_naive_shaping_run_ends_on_the_shaped_tasks_optimum(runs):
    """Each SHAPE-NAIVE run ends on the shaped optimum's longer path; its value is bonus."""
    results, _, setups = runs
    length, q = _greedy_length(setups["25x25"], "SHAPE-NAIVE")
    assert length > setups["25x25"].optimal
    naive = results[(results["world"] == "25x25") & (results["condition"] == "SHAPE-NAIVE")]
    assert set(naive.sort_values("t").groupby("run")["steps"].last()) == {length}
    # nearly all of the value at S is bonus: the +1 at G is worth gamma^(optimal - 1)
    goal = CONFIG.gamma ** (setups["25x25"].optimal - 1)
    assert goal < 0.1 * q[setups["25x25"].world.model.start].max()


def test_the_shaped_optimum_is_the_shortest_path_where_it_should_be(runs):
    """Naive on 10x10, no shaping and the potential on 25x25 keep the shortest path."""
    _, _, setups = runs
    assert _greedy_length(setups["10x10"], "SHAPE-NAIVE")[0] == setups["10x10"].optimal == 14
    for name in ("TRA", "SHAPE-POT"):
        assert _greedy_length(setups["25x25"], name)[0] == setups["25x25"].optimal


# --- section 3: CliffWalking --------------------------------------------------------------------


@pytest.fixture(scope="module")
def cliff():
    """The notebook's runs: ``{(skill, agent): (mean first 10, mean last 40, worst last 40)}``."""
    out = {}
    for skill, fn in (("safe", cliff_walking._safe_path), ("edge", _edge_path)):
        frame = ab.cliff_walking_comparison(fn, episodes=100, seeds=4)
        for agent, g in frame.groupby("agent"):
            late = g.loc[g["episode"] >= 60, "return"]
            out[skill, agent] = (g.loc[g["episode"] < 10, "return"].mean(), late.mean(), late.min())
    return out


def test_fixed_weights_help_early_and_cost_late(cliff):
    """Fixed 1:1 beats the learner alone early and trails it late, with both skills."""
    for skill in ("safe", "edge"):
        fixed, alone = cliff[skill, "fixed 1:1"], cliff[skill, "learner alone"]
        assert fixed[0] > alone[0]  # a better start
        assert fixed[1] < alone[1] == -13.0  # a late cost; the learner alone is optimal


def test_the_adaptive_ecm_removes_the_late_cost_and_the_early_gain(cliff):
    """The adaptive ECM ends at -13 and starts no better than the learner alone."""
    for skill in ("safe", "edge"):
        adaptive, alone = cliff[skill, "adaptive"], cliff[skill, "learner alone"]
        assert adaptive[1] == -13.0
        assert adaptive[0] <= alone[0]


def test_the_edge_path_written_here_is_the_package_s_reference():
    """Question 5 takes this edge path; the package's hidden one (inside _early_returns) agrees."""
    assert check.q5(_edge_path)
    fixed = ab.cliff_walking_comparison(_edge_path, episodes=10, seeds=2, agents=("fixed 1:1",))
    assert float(fixed["return"].mean()) == cliff_walking._early_returns(2)["edge"]


def test_the_edge_skill_starts_worse_and_ends_better_without_late_falls(cliff):
    """Fixed 1:1 with the edge skill: worse start, better end than safe, no late fall."""
    safe, edge = cliff["safe", "fixed 1:1"], cliff["edge", "fixed 1:1"]
    assert edge[0] < safe[0]
    assert safe[1] < edge[1]
    assert edge[2] > -100.0  # no fall in the last 40 episodes


# --- the library functions the notebook added ---------------------------------------------------


def test_cached_runs_are_the_runs():
    """Same rows as run_conditions, in any company and order of calls; the memo is not shared."""
    world = ab.paper_worlds(runs=2)[:1]
    conds = _conditions(["TRA", "ADAPT:WALL", "SHAPE-NAIVE"])
    plain, _ = ab.run_conditions(world, conds, CONFIG)
    ab.run_conditions_cached(world, conds[1:2], CONFIG)
    cached, setups = ab.run_conditions_cached(world, conds, CONFIG)
    pd.testing.assert_frame_equal(plain, cached)
    cached.loc[:, "steps"] = -1
    setups["10x10"].tables["GH"][:] = 0.0
    again, setups_again = ab.run_conditions_cached(world, conds, CONFIG)
    pd.testing.assert_frame_equal(plain, again)
    assert setups_again["10x10"].tables["GH"].sum() > 0


def test_speedup_table_divides_censored_means():
    """speedup = reference censored mean / condition's; budget from the worlds."""
    stats = pd.DataFrame(
        {
            "world": ["10x10", "10x10"],
            "condition": ["TRA", "X"],
            "runs": [2, 2],
            "converged_runs": [1, 2],
            "mean": [10.0, 5.0],
            "median": [10.0, 5.0],
            "censored_mean": [40.0, 5.0],
        }
    )
    table = ab.speedup_table(stats, ab.paper_worlds()[:1])
    assert table["speedup"].tolist() == [1.0, 8.0]
    assert table["budget"].tolist() == [300_000, 300_000]


def test_shaped_optimal_q_refuses_gamma_one_with_a_bonus(runs):
    """gamma = 1 with a bonus has no finite optimum: a ValueError naming gamma."""
    _, _, setups = runs
    cfg = gw.GridConfig(gamma=1.0)
    with pytest.raises(ValueError, match="gamma"):
        ab.shaped_optimal_q(setups["10x10"], BY_NAME["SHAPE-NAIVE"], cfg)


def test_censored_figure_labels_converged_counts(runs):
    """Each tick label of the censored figure says converged / runs."""
    import matplotlib.pyplot as plt

    results, _, _ = runs
    conv = ab.convergence(results)
    fig = ab.figure_convergence_censored(conv, "25x25", ["TRA", "OA+GH"])
    labels = [t.get_text() for t in fig.axes[0].get_xticklabels()]
    assert labels == ["TRA 4/10", "OA+GH 10/10"]
    plt.close(fig)


def test_censored_medians_are_exact_above_half_and_bounds_below():
    """Censored medians: exact above half converged, bounds below.

    Median over all runs, unconverged at their budget; exact iff more than half converged;
    speedup_median NaN where neither median is exact (the reference's own row stays 1).
    """
    conv = pd.DataFrame(
        {
            "world": ["w"] * 9,
            "condition": ["TRA"] * 3 + ["A"] * 3 + ["B"] * 3,
            "run": [0, 1, 2] * 3,
            "converged": [True, False, False, True, True, False, True, False, False],
            "convergence_step": [10.0, np.nan, np.nan, 20.0, 40.0, np.nan, 5.0, np.nan, np.nan],
            "steps_taken": [10, 100, 100, 20, 40, 100, 5, 100, 100],
        }
    )
    table = pd.DataFrame({"world": ["w"] * 3, "condition": ["TRA", "A", "B"]})
    out = ab.with_censored_medians(table, conv)
    assert out["censored_median"].tolist() == [100.0, 40.0, 100.0]
    assert out["median_exact"].tolist() == [False, True, False]
    assert out["speedup_median"].iloc[0] == 1.0 and out["speedup_median"].iloc[1] == 2.5
    assert np.isnan(out["speedup_median"].iloc[2])


def test_cliff_walking_agents_run_alone_as_in_company():
    """An agent's rows do not depend on which other agents run; an unknown agent is refused."""
    full = ab.cliff_walking_comparison(_edge_path, episodes=5, seeds=2)
    alone = ab.cliff_walking_comparison(_edge_path, episodes=5, seeds=2, agents=("fixed 1:1",))
    pd.testing.assert_frame_equal(
        full[full["agent"] == "fixed 1:1"].reset_index(drop=True), alone.reset_index(drop=True)
    )
    with pytest.raises(ValueError, match="agents"):
        ab.cliff_walking_comparison(_edge_path, episodes=5, seeds=1, agents=("greedy",))


def test_cliff_walking_learner_settings_are_the_ones_the_text_states():
    """alpha = 0.5, gamma = 0.95, a greedy p_0 (epsilon 0), episodes cut at 200 steps."""
    import inspect

    defaults = {
        k: v.default for k, v in inspect.signature(ab.cliff_walking_comparison).parameters.items()
    }
    assert defaults["alpha"] == 0.5 and defaults["gamma"] == 0.95
    assert defaults["epsilon"] == 0.0 and defaults["max_episode_steps"] == 200


def test_cliff_walking_runs_from_another_base_seed():
    """seed 0 gives the default rows; seed 7 starts at run 7; a run is the same in any company."""
    plain = ab.cliff_walking_comparison(_edge_path, episodes=4, seeds=2)
    pd.testing.assert_frame_equal(ab.cliff_walking_comparison(_edge_path, 4, 2, seed=0), plain)
    other = ab.cliff_walking_comparison(_edge_path, 4, 2, seed=7)
    assert sorted(set(other["seed"])) == [7, 8]
    one = ab.cliff_walking_comparison(_edge_path, 4, 1, agents=("fixed 1:1",), seed=1)
    pd.testing.assert_frame_equal(
        one.reset_index(drop=True),
        plain[(plain["agent"] == "fixed 1:1") & (plain["seed"] == 1)].reset_index(drop=True),
    )
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="seed"):
            ab.cliff_walking_comparison(_edge_path, 4, 1, seed=bad)
