"""Tests of the ablations experiment: fast == reference, same protocol as gridworld, summary."""

import json

import numpy as np
import pandas as pd
import pytest

from priorlab.envs.gridworld import GridWorld
from priorlab.experiments import EXPERIMENTS
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import ReproduceOptions, world_seeds
from priorlab.skills.bad import moved_goal_map_text

SMALL = gw.paper_world("10x10", 2, 4000)


@pytest.fixture(scope="module")
def prepared():
    """The 10x10 world with all skills, and its run seeds."""
    return ab.prepare_world(SMALL, gw.GridConfig(), 0, 0)


NEW_RULES = [c for c in ab.CONDITIONS if not c.is_paper_mixture]
assert NEW_RULES and len(NEW_RULES) < len(ab.CONDITIONS)  # the paper's conditions are covered too

#: Every kind of ``p_0`` under both selection rules: each form must follow the config.
P0_CONFIGS = {
    "default": gw.GridConfig(),
    "boltzmann-sample": gw.GridConfig(p0="boltzmann", p0_temperature=0.3, rule="sample"),
    "boltzmann": gw.GridConfig(p0="boltzmann", p0_temperature=0.3),
    "epsilon-greedy-sample": gw.GridConfig(p0="epsilon_greedy", p0_epsilon=0.2, rule="sample"),
}


@pytest.mark.parametrize("config", P0_CONFIGS.values(), ids=P0_CONFIGS)
@pytest.mark.parametrize("cond", ab.CONDITIONS, ids=[c.name for c in ab.CONDITIONS])
def test_fast_equals_reference_for_every_condition(prepared, cond, config):
    """Same seed, same evaluations, same Q-table, bit for bit, for every condition and p_0."""
    setup, seeds = prepared
    fast = ab.run_fast(setup, cond, config, np.random.default_rng(seeds[1]), 2500)
    ref = ab.run_reference(setup, cond, config, np.random.default_rng(seeds[1]), 2500)
    for f, r in zip(fast[:3], ref[:3], strict=True):
        np.testing.assert_array_equal(f, r)
    assert fast[3] == ref[3]


def test_boltzmann_p0_is_used_by_both_forms(prepared):
    """A Boltzmann p_0 changes the runs of the paper's mixture and the new rules alike.

    Both forms once read it as a greedy ``p_0`` in the new rules (and agreed, wrongly).
    """
    setup, seeds = prepared
    by_name = {c.name: c for c in ab.CONDITIONS}
    hot = P0_CONFIGS["boltzmann-sample"]
    greedy = gw.GridConfig(rule="sample")
    for name in ("TRA", "ADAPT:OA+GH", "PRODUCT"):
        for run in (ab.run_fast, ab.run_reference):
            a = run(setup, by_name[name], hot, np.random.default_rng(seeds[0]), 2500)
            b = run(setup, by_name[name], greedy, np.random.default_rng(seeds[0]), 2500)
            assert not np.array_equal(a[2], b[2]), (name, run.__name__)


def test_sample_rule_fast_equals_reference(prepared):
    """The new rules under the sampling rule too."""
    setup, seeds = prepared
    config = gw.GridConfig(rule="sample")
    for name in ("ADAPT:WALL", "PRODUCT", "REUSE"):
        cond = {c.name: c for c in ab.CONDITIONS}[name]
        fast = ab.run_fast(setup, cond, config, np.random.default_rng(seeds[0]), 1500)
        ref = ab.run_reference(setup, cond, config, np.random.default_rng(seeds[0]), 1500)
        np.testing.assert_array_equal(fast[2], ref[2])


def test_same_protocol_and_seeds_as_the_gridworld_experiment():
    """TRA and OA+GH here give exactly the rows gridworld.run_experiment gives."""
    conds = ab.PAPER_CONDITIONS[0], ab.PAPER_CONDITIONS[3]
    ours, _ = ab.run_conditions([SMALL], conds)
    agents = tuple(gw.AgentSpec(c.name, c.skills, c.weights) for c in conds)
    theirs, _ = gw.run_experiment([SMALL], gw.GridConfig(), agents)
    np.testing.assert_array_equal(ours["steps"], theirs["steps"])
    np.testing.assert_array_equal(ours["t"], theirs["t"])


def test_adaptive_down_weights_the_wall_seeking_skill(prepared):
    """After learning with WALL, its weight is below the learner's in most visited states."""
    setup, seeds = prepared
    cond = {c.name: c for c in ab.CONDITIONS}["ADAPT:WALL"]
    local, quality = ab.final_weights(
        setup, cond, gw.GridConfig(), np.random.default_rng(seeds[0]), 4000
    )
    touched = np.any(local != 1.0, axis=1)
    assert touched.sum() > 50
    assert quality[1] < quality[0] == 1.0
    assert np.mean(quality[1] * local[touched, 1] < local[touched, 0]) > 0.9


def test_summary_keys_and_censored_mean():
    """Each world and condition has the keys of summary.json; censored mean >= mean."""
    results, _ = ab.run_conditions([SMALL], ab.PAPER_CONDITIONS[:2])
    summary = ab.summarise(results)
    for name in ("TRA", "OA"):
        entry = summary["10x10"][name]
        assert {"convergence_steps_mean", "converged_runs", "runs"} <= set(entry)
        assert entry["runs"] == 2
        if entry["convergence_steps_mean"] is not None:
            assert entry["convergence_steps_censored_mean"] >= entry["convergence_steps_mean"]
    text = ab.report_section(summary, {})
    assert "| TRA |" in text and "lower bound" in text


def test_registered_and_condition_names_unique():
    """``priorlab reproduce ablations`` finds the module; condition names are unique."""
    assert EXPERIMENTS["ablations"] == "priorlab.experiments.ablations"
    names = [c.name for c in ab.CONDITIONS]
    assert len(names) == len(set(names))
    assert {"TRA", "OA", "GH", "OA+GH", "WALL", "AVOID", "GH-WRONG"} <= set(names)


def test_condition_door_checks():
    """Bad conditions are refused with a message."""
    with pytest.raises(ValueError, match="method"):
        ab.Condition("X", ("OA",), (1.0, 1.0), "magic")
    with pytest.raises(ValueError, match="weights"):
        ab.Condition("X", ("OA",), (1.0,))
    with pytest.raises(ValueError, match="skill"):
        ab.Condition("X", (), (1.0,), "product")


def test_bootstrap_interval_brackets_the_mean():
    """The 95% interval of a sample's mean contains it; empty samples give NaN; checks."""
    x = np.arange(10.0)
    low, high = ab.bootstrap_ci(x, np.random.default_rng(0))
    assert low < x.mean() < high
    assert np.isnan(ab.bootstrap_ci([], np.random.default_rng(0))[0])
    with pytest.raises(ValueError, match="level"):
        ab.bootstrap_ci(x, np.random.default_rng(0), level=1.5)


def test_reproduce_writes_summary(tmp_path):
    """reproduce writes summary.json with every condition of both worlds (tiny budgets here)."""
    tiny = (("10x10", 1, 1000), ("25x25", 1, 1000))
    summary = ab.reproduce(tmp_path, ReproduceOptions(seed=0), sizes=tiny)
    data = json.loads((tmp_path / "ablations" / "summary.json").read_text())
    for size in ("10x10", "25x25"):
        for cond in ab.CONDITIONS:
            assert data[size][cond.name]["runs"] == 1
    assert (tmp_path / "ablations" / "convergence_25x25.png").exists()
    assert summary["seed"] == 0


def test_misplaced_goal_homing_heads_for_the_wrong_goal():
    """Learned on the moved-goal homing world, its greedy path from S ends at the wrong goal."""
    world = GridWorld(map_text="#####\n#S..#\n#.#.#\n#..G#\n#####\n")
    skill = ab.misplaced_goal_homing(world, (1, 3), np.random.default_rng(0), gw.GridConfig())
    assert skill.name == "GH-WRONG"
    target = GridWorld(map_text=moved_goal_map_text(world.map_text, (1, 3)))
    s = target.start_state
    for _ in range(20):
        a = int(np.argmax(skill.q[s]))
        if target.model.terminal[s, a]:
            break
        s = int(target.model.next_state[s, a])
    x, y, _ = target.decode(int(target.model.next_state[s, a]))
    assert (x, y) == (1, 3)


def test_prepare_world_uses_the_grid_world_s_seed_streams():
    """The runs' streams are ``world_seeds(seed, world_index)``'s, one spawned per run."""
    spec = gw.paper_world("10x10", 3, 1000)
    _, seeds = ab.prepare_world(spec, gw.GridConfig(), 7, 1)
    expected = world_seeds(7, 1)[1].spawn(3)
    assert [s.entropy for s in seeds] == [s.entropy for s in expected]
    assert [s.spawn_key for s in seeds] == [s.spawn_key for s in expected]


def test_cached_runs_are_the_runs():
    """run_conditions_cached gives run_conditions' rows, also when asked again in another mix."""
    conds = ab.PAPER_CONDITIONS[:2]
    fresh, _ = ab.run_conditions([SMALL], conds)
    cached, _ = ab.run_conditions_cached([SMALL], conds)
    pd.testing.assert_frame_equal(cached, fresh)
    again, _ = ab.run_conditions_cached([SMALL], conds[::-1])
    pd.testing.assert_frame_equal(
        again.sort_values(["condition", "run", "t"], ignore_index=True),
        fresh.sort_values(["condition", "run", "t"], ignore_index=True),
    )


def test_sweeps_label_their_rows_and_the_cached_rules_repeat_the_runs():
    """Each swept value labels its rows; rule_comparison_cached gives rule_comparison's rows."""
    tiny = gw.paper_world("10x10", 1, 1000)
    temps = ab.temperature_sweep(tiny, (0.1, 1.0), (ab.PAPER_CONDITIONS[2],))
    assert list(temps["temperature"]) == [0.1, 1.0]
    rules = ab.rule_comparison(tiny, ab.PAPER_CONDITIONS[:1])
    assert list(rules["rule"]) == list(ab.RULES)
    pd.testing.assert_frame_equal(ab.rule_comparison_cached(tiny, ab.PAPER_CONDITIONS[:1]), rules)


def test_with_gh_temperature_is_the_setup_learned_at_that_temperature(prepared):
    """Re-tabulating GH, AVOID and GH-WRONG at T gives prepare_world's tables at T exactly."""
    setup, _ = prepared
    before = {name: table.copy() for name, table in setup.tables.items()}
    for temp in (0.1, 0.3):
        learned, _ = ab.prepare_world(SMALL, gw.GridConfig(gh_temperature=temp), 0, 0)
        swapped = ab.with_gh_temperature(setup, temp)
        assert swapped.tables.keys() == learned.tables.keys()
        for name, table in learned.tables.items():
            np.testing.assert_array_equal(swapped.tables[name], table)
            want = learned.skills[name].table()
            np.testing.assert_array_equal(swapped.skills[name].table(), want)
        assert swapped.skills["GH-WRONG"].name == "GH-WRONG"
        assert swapped.skills["AVOID"].name == "AVOID"
    for name, table in before.items():  # the setup it was given is unchanged
        np.testing.assert_array_equal(setup.tables[name], table)


def test_temperature_sweep_repeats_the_runs_learned_at_each_temperature():
    """The sweep's rows are run_conditions' with goal homing learned at each temperature."""
    cond = ab.PAPER_CONDITIONS[2]
    temps = (0.1, 1.0)
    table = ab.temperature_sweep(SMALL, temps, (cond,))
    for temp in temps:
        results, _ = ab.run_conditions([SMALL], (cond,), gw.GridConfig(gh_temperature=temp))
        expected = ab.convergence(results).assign(temperature=temp)
        got = table[table["temperature"] == temp].reset_index(drop=True)
        pd.testing.assert_frame_equal(got, expected, check_exact=True)


def test_run_conditions_hands_out_copies_of_the_learned_setup():
    """Changing the setups run_conditions returns changes neither the memo nor the next runs."""
    conds = ab.PAPER_CONDITIONS[2:3]
    first, setups = ab.run_conditions([SMALL], conds)
    setups[SMALL.key].tables["GH"][:] = 0.0
    setups[SMALL.key].skills.clear()
    again, setups_again = ab.run_conditions([SMALL], conds)
    pd.testing.assert_frame_equal(again, first, check_exact=True)
    assert setups_again[SMALL.key].tables["GH"].any()
