"""The claims notebook 04's text makes about its numbers, checked with the same library calls.

The notebook itself asserts nothing about run outcomes (a student who changes a seed, a weight or
a ``GridConfig`` field must meet no AssertionError); its sentences are checked here, on the
notebook's own settings: ``GridConfig()``, base seed 0, the paper's worlds and run counts.
"""

import io
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from priorlab import GridWorld, paper_facts
from priorlab.course import solution_source
from priorlab.exercises import nb04
from priorlab.experiments import gridworld as gw
from priorlab.skills.gridworld import softmax

PAPER = paper_facts("gridworld")
CONFIG = gw.GridConfig()
NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "04-skill-mixing.ipynb"


@pytest.fixture(scope="module")
def experiment():
    """Sec. 5: the full experiment, as the notebook runs it."""
    specs = [gw.paper_world(size, runs, budget) for size, runs, budget in gw.PAPER_WORLDS]
    results, setups = gw.run_experiment(specs, CONFIG, seed=0)
    return results, setups, gw.summarise(results, setups)


def test_worlds_match_the_paper():
    """Sec. 1: counts as in the paper; the obstacles lengthen the shortest path."""
    for size in ("10x10", "25x25"):
        facts, world = PAPER["sizes"][size], GridWorld(map_name=f"gridworld-{size}")
        assert world.n_states == facts["states"]
        assert world.free_cells == facts["free_cells"]
        assert world.reachable_pairs() == facts["reachable_pairs"]
        homing = GridWorld(map_name=f"homing-{size}")
        assert world.optimal_path_length() > homing.optimal_path_length()


def test_cell_behind_is_five_actions_away():
    """Sec. 1: in open space the cell behind the agent is five actions away."""
    world = GridWorld(map_name="homing-10x10")
    far = world.steps_from(world.encode(4, 4, 0))
    assert min(far[world.encode(4, 5, o)] for o in range(8)) == 5


def test_gh_is_nearly_flat_far_from_goal():
    """Sec. 2 (Question 2): at T = 1 GH's largest probability far from G is barely above 1/3."""
    g = nb04.q2_givens()
    q = g["gamma"] ** (np.array(g["actions_to_goal"]) - 1.0)
    assert 1 / 3 < softmax(q, 1.0).max() < 0.34
    assert softmax(q, 0.01).max() > 0.75  # a low temperature sharpens it


def test_illustration_gh_is_exact_only_along_its_paths():
    """Sec. 2: the illustration's GH is exact along its paths, not off them.

    Its Q-values differ from Q* in most homing states, and its most likely action (every action
    tied for it) starts a shortest path in only about two thirds of them.
    """
    world = GridWorld(map_name="gridworld-10x10")
    setup = gw.prepare(world.map_text, None, CONFIG, np.random.default_rng(0))
    homing, q = setup.homing, setup.skills["GH"].q
    m, v_star = homing.model, gw.optimal_values(homing.distance_to_goal(), CONFIG.gamma)
    q_star = np.where(m.terminal, m.reward, m.reward + CONFIG.gamma * v_star[m.next_state])
    states = [
        s for s in range(homing.n_states) if m.free[s] and homing.decode(s)[:2] != homing.goal_cell
    ]
    differ = np.mean([not np.allclose(q[s], q_star[s]) for s in states])
    best = np.mean([np.allclose(q_star[s, q[s] == q[s].max()], q_star[s].max()) for s in states])
    assert differ > 0.5  # "in most states"
    assert 0.6 < best < 0.72  # "about two thirds"
    # along the path learned from S, the values are exact
    s = homing.model.start
    while True:
        a = int(np.argmax(q[s]))
        assert np.isclose(q[s, a], q_star[s].max())
        if m.terminal[s, a]:
            break
        s = int(m.next_state[s, a])


def test_reference_and_fast_forms_agree():
    """Sec. 4: the readable and the compiled runner give the same numbers."""
    setup = gw.prepare(
        GridWorld(map_name="gridworld-10x10").map_text, None, CONFIG, np.random.default_rng(0)
    )
    a = gw.run_reference(setup, gw.AGENTS[1], CONFIG, np.random.default_rng(3), 3_000)
    b = gw.run_fast(setup, gw.AGENTS[1], CONFIG, np.random.default_rng(3), 3_000)
    assert all(np.array_equal(x, y) for x, y in zip(a[:3], b[:3], strict=True)) and a[3] == b[3]


def test_log_axis_hides_slow_convergence(experiment):
    """Sec. 5: at 3,000 steps the TRA's mean path is near optimal; most runs have not converged."""
    results, setups, _ = experiment
    optimal = setups["10x10"].optimal
    curves = gw.learning_curves(results, "10x10")
    tra = gw.convergence_table(results).query("world == '10x10' and agent == 'TRA'")
    assert curves.query("agent == 'TRA' and t == 3000")["mean"].iloc[0] < 1.5 * optimal
    assert (tra["convergence_step"] <= 3_000).mean() < 0.5


def test_numbers_beside_the_paper(experiment):
    """Sec. 5, 'What agrees' and 'Where we differ'."""
    _, _, s = experiment
    for size in ("10x10", "25x25"):
        assert s[size]["SBA"]["converged_runs"] == s[size]["SBA"]["runs"]
        assert s[size]["ratio_median"] > 4
    paper = PAPER["sizes"]
    tra10 = s["10x10"]["TRA"]
    assert (
        s["10x10"]["SBA"]["convergence_steps_mean"]
        < paper["10x10"]["SBA_convergence_steps"]["value"]
    )
    assert tra10["converged_runs"] == 30  # censored mean = plain mean at 10x10
    assert tra10["convergence_steps_mean_floor"] == tra10["convergence_steps_mean"]
    assert round(tra10["convergence_steps_mean"], -3) == 62_000  # "about 62,000"
    assert round(s["10x10"]["SBA"]["convergence_steps_mean"], -2) == 1_400  # "about 1,400"
    assert tra10["convergence_steps_median"] == 8_250  # "its median is 8,250"
    assert tra10["convergence_steps_max"] == 931_000  # "one very slow run (931,000 steps)"
    assert round(931_000 / tra10["runs"], -3) == 31_000  # "contributes about 31,000"
    assert round(s["10x10"]["ratio_mean"]) == 43 and round(s["25x25"]["ratio_mean"]) == 25
    assert round(s["25x25"]["ratio_median"], 1) == 4.8
    assert round(s["25x25"]["ratio_mean_floor"], 1) == 42.9  # "at least 42.9x"
    assert round(s["25x25"]["SBA"]["convergence_steps_mean"], -3) == 26_000  # "about 26,000"
    assert s["10x10"]["ratio_mean"] > paper["10x10"]["ratio"]["value"]
    assert s["10x10"]["ratio_median"] == pytest.approx(8.25)
    assert s["25x25"]["ratio_is_lower_bound"] and s["25x25"]["TRA"]["converged_runs"] == 16
    assert (
        s["25x25"]["SBA"]["convergence_steps_mean"]
        > paper["25x25"]["SBA_convergence_steps"]["value"]
    )
    # the gap does not grow with size (the paper's does): it shrinks on medians and on means of
    # converged runs, and the censored ratio stays about the same, short of the paper's 75
    assert s["25x25"]["ratio_median"] < s["10x10"]["ratio_median"] < 10
    assert s["25x25"]["ratio_mean"] < s["10x10"]["ratio_mean"]
    assert s["25x25"]["ratio_mean_floor"] < 1.05 * s["10x10"]["ratio_mean"]
    assert s["25x25"]["ratio_mean_floor"] < paper["25x25"]["ratio"]["value"]


def test_the_curve_reading(experiment):
    """Sec. 5: the other reading, Fig. 14's averaged curve, gives the slowest run's step.

    5,750 (SBA) and 931,000 (TRA) at 10x10, so the SBA is not within the paper's 2,500; at 25x25
    the SBA's is 60,500 and the TRA's curve never stays at the optimum.
    """
    results, setups, s = experiment
    reach = {}
    for size in ("10x10", "25x25"):
        curves = gw.learning_curves(results, size)
        for agent in ("TRA", "SBA"):
            c = curves.query("agent == @agent")
            reach[size, agent] = gw.convergence_step(
                c["t"].to_numpy(), c["mean"].to_numpy(), setups[size].optimal
            )
            if s[size][agent]["converged_runs"] == s[size][agent]["runs"]:
                assert reach[size, agent] == s[size][agent]["convergence_steps_max"]
    assert reach["10x10", "SBA"] == 5_750 and reach["10x10", "TRA"] == 931_000
    assert reach["10x10", "SBA"] > PAPER["sizes"]["10x10"]["SBA_convergence_steps"]["value"]
    assert reach["25x25", "SBA"] == 60_500 and reach["25x25", "TRA"] is None


def test_run_spread_sentences(experiment):
    """Sec. 5, under the run-spread figure: the SBA's band is narrow, the TRA's wide.

    The SBA's censored mean is under 1.5x its median, the TRA's 7-10x; the TRA's runs spread
    over two to three orders of magnitude (10x10: 1,000 to 931,000).
    """
    results, _, s = experiment
    conv = gw.convergence_table(results)
    for size in ("10x10", "25x25"):
        sba, tra = s[size]["SBA"], s[size]["TRA"]
        assert sba["convergence_steps_mean_floor"] < 1.5 * sba["convergence_steps_median"]
        assert 7 < tra["convergence_steps_mean_floor"] / tra["convergence_steps_median"] < 10
        steps = conv.query("world == @size and agent == 'TRA'")["convergence_step"]
        assert 100 < steps.max() / steps.min() < 1000
    assert round(s["10x10"]["SBA"]["convergence_steps_mean_floor"]) == 1_433
    assert s["10x10"]["SBA"]["convergence_steps_median"] == 1_000
    assert s["25x25"]["SBA"]["convergence_steps_mean_floor"] == 25_800
    assert s["25x25"]["SBA"]["convergence_steps_median"] == 23_125
    assert s["10x10"]["SBA"]["convergence_steps_max"] == 5_750
    assert s["25x25"]["SBA"]["convergence_steps_max"] == 60_500
    tra10 = conv.query("world == '10x10' and agent == 'TRA'")["convergence_step"]
    assert tra10.min() == 1_000 and tra10.max() == 931_000


def test_run_spread_figure(experiment):
    """Sec. 5: the run-by-run figure has one panel per world with the standard colours."""
    results, _, _ = experiment
    fig = gw.figure_run_spread(results)
    assert len(fig.axes) == 2 and fig.legends
    colours = {tuple(c.get_facecolor()[0][:3]) for ax in fig.axes for c in ax.collections[:1]}
    assert colours  # drawn


def test_second_maps(experiment):
    """Sec. 5: second maps: every run converges; speed-ups 6-8x on means, 4-7x on medians."""
    specs = [
        gw.WorldSpec(f"alt {size}", gw.map_path(f"alt-{size}").read_text(), None, runs, budget)
        for size, runs, budget in gw.PAPER_WORLDS
    ]
    results, setups = gw.run_experiment(specs, CONFIG, seed=0)
    alt = gw.summarise(results, setups)
    for v in alt.values():
        assert v["SBA"]["converged_runs"] == v["SBA"]["runs"]
        assert v["TRA"]["converged_runs"] == v["TRA"]["runs"]
        assert 5.5 < v["ratio_mean"] < 8.5
        assert 3.5 < v["ratio_median"] < 7.5
    # here the gap grows with size: medians 3.9 -> 7.3, means 6.3 -> 8.0 (map-dependent)
    small, large = alt["alt 10x10"], alt["alt 25x25"]
    assert (round(small["ratio_median"], 1), round(large["ratio_median"], 1)) == (3.9, 7.3)
    assert (round(small["ratio_mean"], 1), round(large["ratio_mean"], 1)) == (6.3, 8.0)


def test_boltzmann_reading(experiment):
    """Sec. 5: sampling with a Boltzmann learner: every run converges, skills help about 3x."""
    _, _, s = experiment
    specs = [gw.paper_world(size, runs, budget) for size, runs, budget in gw.PAPER_WORLDS]
    config = gw.GridConfig(p0="boltzmann", p0_temperature=1.0, rule="sample", rule_epsilon=0.0)
    results, setups = gw.run_experiment(specs, config, seed=0)
    for v in gw.summarise(results, setups).values():
        assert v["TRA"]["converged_runs"] == v["TRA"]["runs"]
        assert v["SBA"]["converged_runs"] == v["SBA"]["runs"]
        assert 2.5 < v["ratio_mean"] < 3.6 and v["ratio_mean"] < s["10x10"]["ratio_mean"]
        # neither regime meets the paper's 25x25 numbers
        assert v["SBA"]["convergence_steps_mean"] > 4_000 or v["ratio_mean"] < 75


def test_variants_table(experiment):
    """Sec. 6: the variants table's sentences (10 runs each on the 10x10 world)."""
    _, setups, _ = experiment
    variants = {
        "OA + GH (default)": dict(use_oa=True, use_gh=True),
        "OA only": dict(use_oa=True, use_gh=False),
        "GH only": dict(use_oa=False, use_gh=True),
        "no skill (TRA)": dict(use_oa=False, use_gh=False),
    }
    t = gw.variants_table(setups["10x10"], variants, runs=10, budget=100_000)
    assert t.loc["OA + GH (default)", "converged"] == 10
    assert t.loc["no skill (TRA)", "converged"] == 9
    assert round(t.loc["no skill (TRA)", "censored mean"], -2) == 15_800
    gh, oa = t.loc["GH only"], t.loc["OA only"]
    assert gh["median (converged)"] < oa["median (converged)"]  # GH alone: the lower median
    assert oa["mean (converged)"] < gh["mean (converged)"]  # OA alone: the lower mean
    assert 0.5 < gh["median (converged)"] / oa["median (converged)"] < 1.5  # close
    assert (t["seconds"] < 1.0).all()  # "well under a second"


def test_widget_redraw_is_quick_and_distinct(experiment):
    """Sec. 6: one widget move (rerun + figure + table) takes under a second; SBA* stands apart."""
    import matplotlib.pyplot as plt

    _, setups, _ = experiment
    setup = setups["10x10"]
    base = pd.concat(
        [
            gw.run_variant(setup, (1.0, 1.0, 1.0), 1.0, False, False).assign(agent="TRA"),
            gw.run_variant(setup, (1.0, 1.0, 1.0), 1.0, True, True).assign(agent="SBA"),
        ],
        ignore_index=True,
    )
    gw.figure_variant_curves(base.query("agent == 'SBA'").assign(agent="SBA*"), base, "warm-up")
    plt.close("all")
    start = time.process_time()  # CPU time: the machine may be shared; wall time would vary
    variant = gw.run_variant(setup, (1.25, 1.0, 1.0), 1.0, True, True)
    fig = gw.figure_variant_curves(variant, base, "w_0 1.25")
    fig.savefig(io.BytesIO(), format="png")  # what the notebook's display does
    text = gw.variant_text(variant, base)
    assert time.process_time() - start < 1.0
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    star = next(v for k, v in lines.items() if k.startswith("SBA*"))
    sba = next(v for k, v in lines.items() if k.startswith("SBA ("))
    assert star.get_color() != sba.get_color() and star.get_linestyle() != sba.get_linestyle()
    assert [line.split()[0] for line in text.splitlines()[1:4]] == ["TRA", "SBA", "SBA*"]
    plt.close(fig)


def _steps(skill_fn, weights):
    """OA + a function skill on the checker's seeds and budget (``nb04.skill_runs``)."""
    runs = nb04.skill_runs(skill_fn, weights)
    return {
        name: float(np.mean([nb04.BUDGET if c is None else c for c in found]))
        for name, found in runs.items()
    }


def test_question_5_discussion():
    """Sec. 7: the reference solution's comments, on the checker's own runs.

    About 2.4x faster than the TRA, slower than OA alone; a softer skill about 2,500 steps; a
    lower weight helps, still behind OA alone.
    """
    world = GridWorld(map_name="gridworld-10x10")
    namespace = {"np": np, "world": world}
    exec(solution_source(NOTEBOOK, "q5-answer"), namespace)  # our own notebook's code
    reference = namespace["my_skill"]

    def soft(state):
        p = np.full(3, 0.2)
        p[reference(state)] = 0.6
        return p

    one_hot = _steps(reference, (1.0, 1.0, 1.0))
    softer = _steps(soft, (1.0, 1.0, 1.0))["OA+yours"]
    lower = _steps(reference, (1.0, 1.0, 0.5))["OA+yours"]
    oa_mean, mine = one_hot["OA"], one_hot["OA+yours"]
    assert round(one_hot["TRA"] / mine, 1) == 2.4
    assert oa_mean < softer < mine and round(softer, -2) == 2_500
    assert oa_mean < lower < mine


def test_variants_table_takes_the_notebooks_config(experiment):
    """Sec. 6: the table runs with the notebook's config (issue 23: it ignored it)."""
    _, setups, _ = experiment
    variants = {"no skill (TRA)": dict(use_oa=False, use_gh=False)}
    config = gw.GridConfig(rule_epsilon=0.3)
    default = gw.variants_table(setups["10x10"], variants, runs=10, budget=100_000)
    ours = gw.variants_table(setups["10x10"], variants, runs=10, budget=100_000, config=config)
    direct = gw.run_variant(setups["10x10"], (1.0, 1.0, 1.0), 1.0, False, False, config=config)
    assert default.loc["no skill (TRA)", "censored mean"] == 15_825  # GridConfig()
    assert ours.loc["no skill (TRA)", "censored mean"] != 15_825
    conv = gw.convergence_table(direct)
    assert ours.loc["no skill (TRA)", "converged"] == conv["converged"].sum()
