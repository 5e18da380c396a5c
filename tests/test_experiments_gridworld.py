"""The grid-world experiment (Sec. 4.2): replay order, fast == reference, convergence, summary."""

import json
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import ReproduceOptions
from priorlab.experiments.gridworld import kernel
from priorlab.paper import paper_facts
from priorlab.skills import FunctionSkill
from priorlab.stats import Z95

SMALL = "#######\n#S..#.#\n#..#..#\n#....G#\n#######\n"
CORRIDOR = "######\n#S..G#\n######\n"


@pytest.fixture(scope="module")
def small():
    """The small world prepared (GH learned) with the default config."""
    return gw.prepare(SMALL, None, gw.GridConfig(), np.random.default_rng(0))


def test_replay_runs_the_episode_in_reverse():
    """One 3-step episode down a corridor gives Q(S, FWD) = gamma**2: only reverse replay can."""
    config = gw.GridConfig(rule_epsilon=0.0, eval_every=1000)
    setup = gw.prepare(CORRIDOR, None, config, np.random.default_rng(0))
    setup = replace(setup, world=gw.GridWorld.from_text(CORRIDOR, start_orientation="E"))
    setup.skills["F"] = FunctionSkill(lambda s: 0, 3, "forward")
    setup.tables["F"] = np.tile([1.0, 0.0, 0.0], (setup.world.n_states, 1))
    agent = gw.AgentSpec("F", ("F",), (0.0, 1.0))
    for runner in (gw.run_reference, gw.run_fast):
        _, _, q, t = runner(
            setup, agent, replace(config, stop="never"), np.random.default_rng(1), 3
        )
        s0 = setup.world.start_state
        assert t == 3
        assert q[s0, 0] == pytest.approx(0.9**2)


@pytest.mark.parametrize(
    "config",
    [
        gw.GridConfig(),
        gw.GridConfig(rule_epsilon=0.1, rule="sample", p0="epsilon_greedy", p0_epsilon=0.2),
        gw.GridConfig(alpha=0.5, gamma=0.95, episode_cap=40, stop="never", eval_cap=30),
        gw.GridConfig(p0="boltzmann", p0_temperature=0.1, rule="sample"),
    ],
)
def test_fast_equals_reference_exactly(small, config):
    """Same seed: the compiled kernel and the readable loop give identical evaluations and Q."""
    for agent in gw.AGENTS:
        for r in range(3):
            a = gw.run_reference(small, agent, config, np.random.default_rng(r), 2000)
            b = gw.run_fast(small, agent, config, np.random.default_rng(r), 2000)
            np.testing.assert_array_equal(a[0], b[0])
            np.testing.assert_array_equal(a[1], b[1])
            np.testing.assert_array_equal(a[2], b[2])
            assert a[3] == b[3]


def test_certificate_is_safe(small):
    """After a run stops at the certificate, running on never gives a non-optimal evaluation."""
    config = gw.GridConfig()
    for agent in gw.AGENTS:
        for r in range(4):
            t_stop, s_stop, _, taken = gw.run_fast(
                small, agent, config, np.random.default_rng(r), 200_000
            )
            assert taken < 200_000, "expected the small world to be certified"
            t_on, s_on, _, _ = gw.run_fast(
                small,
                agent,
                replace(config, stop="never"),
                np.random.default_rng(r),
                taken + 20_000,
            )
            n = len(t_stop)
            np.testing.assert_array_equal(t_on[:n], t_stop)
            np.testing.assert_array_equal(s_on[:n], s_stop)
            assert np.all(s_on[n - 1 :] == small.optimal)


@pytest.mark.parametrize(
    ("steps", "expected"),
    [
        ([30, 9, 7, 7, 7], 500),  # optimal from the third evaluation on
        ([7, 7, 7], 0),  # optimal from the start
        ([30, 7, 9, 7, 7], 750),  # a relapse resets the point
        ([30, 7, 7, 9], None),  # not optimal at the end: not converged
        ([], None),
    ],
)
def test_convergence_definition(steps, expected):
    """Converged = first evaluation from which every later one is optimal (here 7 steps)."""
    t = np.arange(len(steps)) * 250
    assert gw.convergence_step(t, np.array(steps), 7) == expected


def test_learning_curves_and_summary_keys(small):
    """A tiny experiment: tidy rows, curves with a band, every summary key the issue asks for."""
    spec = gw.WorldSpec("7x5", SMALL, None, 3, 20_000)
    results, setups = gw.run_experiment([spec], gw.GridConfig(), seed=1)
    assert list(results.columns) == ["world", "agent", "run", "t", "steps", "optimal", "certified"]
    assert set(results["agent"]) == {"TRA", "SBA"}
    curves = gw.learning_curves(results, "7x5")
    assert np.all(curves["low"] <= curves["mean"]) and np.all(curves["mean"] <= curves["high"])
    summary = gw.summarise(results, setups)
    for agent in ("TRA", "SBA"):
        entry = summary["7x5"][agent]
        for key in ("runs", "converged_runs", "convergence_steps_mean", "convergence_steps_median"):
            assert key in entry
        assert entry["runs"] == 3
    assert "ratio_mean" in summary["7x5"]
    table = gw.summary_table(summary)
    assert table.loc["TRA converged", "7x5"] == summary["7x5"]["TRA"]["converged_runs"]
    again, _ = gw.run_experiment([spec], gw.GridConfig(), seed=1)
    pd.testing.assert_frame_equal(results, again)


def test_reproduce_on_a_user_map(tmp_path):
    """--map runs one world keyed WxH and writes results.csv, the figure and summary.json."""
    path = tmp_path / "mine.txt"
    path.write_text(SMALL, encoding="utf-8")
    summary = gw.reproduce(tmp_path / "out", ReproduceOptions(seed=2, runs=2, map_file=path))
    folder = tmp_path / "out" / "gridworld"
    assert (folder / "results.csv").is_file() and (folder / "figure_14_7x5.png").is_file()
    on_disk = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert on_disk["7x5"]["TRA"]["runs"] == 2
    assert summary["7x5"]["SBA"]["runs"] == 2
    text = gw.report_section(on_disk, paper_facts())
    assert "gridworld/figure_14_7x5.png" in text and "| 7x5 | TRA |" in text


def test_report_section_sets_paper_numbers_beside_ours():
    """The paper's numbers come from data/paper.json."""
    summary = {
        "10x10": {
            "TRA": {
                "runs": 30,
                "converged_runs": 30,
                "convergence_steps_mean": 5e4,
                "convergence_steps_median": 1e4,
            },
            "SBA": {
                "runs": 30,
                "converged_runs": 30,
                "convergence_steps_mean": 2e3,
                "convergence_steps_median": 1e3,
            },
            "ratio_mean": 25.0,
        }
    }
    text = gw.report_section(summary, paper_facts())
    assert "< 2,500" in text and "~ 47,500" in text and "25.0" in text


def test_config_and_agents_are_checked():
    """Bad settings raise ValueError naming the field."""
    with pytest.raises(ValueError, match="epsilon"):
        gw.GridConfig(rule_epsilon=2.0)
    with pytest.raises(ValueError, match="rule"):
        gw.GridConfig(rule="softmax")
    with pytest.raises(ValueError, match="weights"):
        gw.AgentSpec("X", ("OA",), (1.0,))
    with pytest.raises(ValueError, match="same size"):
        gw.prepare(SMALL, "#####\n#S.G#\n#####\n", gw.GridConfig(), np.random.default_rng(0))


def test_goal_homing_learned_alike_by_both_forms():
    """GH training gives the same table with the QLearner loop and with the kernel."""
    homing = gw.GridWorld.from_text(gw.homing_map_text(SMALL))
    q_fast, n_fast = gw.learn_homing_q(homing, np.random.default_rng(5), gw.GridConfig(), 50_000)
    q_ref, n_ref = gw.learn_homing_q(
        homing, np.random.default_rng(5), gw.GridConfig(), 50_000, fast=False
    )
    np.testing.assert_array_equal(q_fast, q_ref)
    assert n_fast == n_ref


def test_with_skill_plugs_a_function_into_the_ecm(small):
    """A plain function becomes a tabulated skill an AgentSpec can mix in."""
    mine = gw.with_skill(small, "left", FunctionSkill(lambda s: 2, 3, "left"))
    assert "left" not in small.tables
    assert mine.tables["left"][small.world.start_state].tolist() == [0.0, 0.0, 1.0]
    agent = gw.AgentSpec("OA+left", ("OA", "left"), (1.0, 1.0, 1.0))
    t, steps, _, _ = gw.run_fast(mine, agent, gw.GridConfig(), np.random.default_rng(0), 5_000)
    assert len(t) == len(steps) > 0
    with pytest.raises(ValueError, match="skill 'bad'"):
        gw.with_skill(small, "bad", FunctionSkill(lambda s: [0.5, 0.5, 0.5], 3, "bad"))


def test_learner_choices_do_not_depend_on_gamma(small):
    """With alpha = 1 and q0 = 0 only the order of gamma**k matters: TRA runs alike, any gamma."""
    runs = [
        gw.run_fast(
            small,
            gw.AGENTS[0],
            gw.GridConfig(gamma=g, stop="never"),
            np.random.default_rng(4),
            20_000,
        )
        for g in (0.5, 0.9, 0.99)
    ]
    for t, steps, _, _ in runs[1:]:
        np.testing.assert_array_equal(t, runs[0][0])
        np.testing.assert_array_equal(steps, runs[0][1])


def test_evaluation_counts_the_greedy_path():
    """A corridor facing E, Q preferring FWD: 3 steps to G; turning on the spot hits the cap."""
    world = gw.GridWorld.from_text(CORRIDOR, start_orientation="E")
    forward = np.tile([1.0, 0.0, 0.0], (world.n_states, 1))
    states, reached = gw.greedy_path(forward, world, np.random.default_rng(0))
    assert reached and [world.decode(s) for s in states] == [(1, 1, 2), (2, 1, 2), (3, 1, 2)]
    assert gw.evaluate_greedy(forward, world, np.random.default_rng(0), 10) == 3
    turning = np.tile([0.0, 1.0, 0.0], (world.n_states, 1))
    states, reached = gw.greedy_path(turning, world, np.random.default_rng(0), 10)
    assert not reached and [world.decode(s)[2] for s in states] == [o % 8 for o in range(2, 12)]
    assert gw.evaluate_greedy(turning, world, np.random.default_rng(0), 10) == 10


def test_learning_band_is_the_normal_one():
    """The curves' band is mean -+ Z95 sd / sqrt(runs) (priorlab.stats), here over 2 runs."""
    rows = [
        ("TRA", r, t, s)
        for r, series in enumerate(([9, 7], [5, 7]))
        for t, s in zip((0, 250), series, strict=True)
    ]
    results = pd.DataFrame(rows, columns=["agent", "run", "t", "steps"]).assign(
        world="w", optimal=7, certified=False
    )
    curves = gw.learning_curves(results, "w")
    half = Z95 * np.sqrt(8.0) / np.sqrt(2.0)  # sd of (9, 5) is sqrt(8)
    np.testing.assert_allclose(curves["mean"], [7.0, 7.0])
    np.testing.assert_allclose(curves["low"], [7.0 - half, 7.0])
    np.testing.assert_allclose(curves["high"], [7.0 + half, 7.0])


def test_variant_without_skills_is_the_tabula_rasa_agent(small):
    """run_variant with both skills off runs the TRA on the r-th spawned stream, run by run."""
    variant = gw.run_variant(small, (1.0, 1.0, 1.0), 1.0, False, False, runs=2, budget=5_000)
    assert set(variant["agent"]) == {"SBA*"} and set(variant["world"]) == {"variant"}
    for r, ss in enumerate(np.random.SeedSequence(0).spawn(2)):
        t, steps, _, _ = gw.run_fast(
            small, gw.AGENTS[0], gw.GridConfig(), np.random.default_rng(ss), 5_000
        )
        run = variant[variant["run"] == r]
        np.testing.assert_array_equal(run["t"], t)
        np.testing.assert_array_equal(run["steps"], steps)
    table = gw.variants_table(small, {"no skill": {"use_oa": False, "use_gh": False}}, 2, 5_000)
    conv = gw.convergence_table(variant)
    assert table.loc["no skill", "converged"] == conv["converged"].sum()
    text = gw.variant_text(variant, variant.assign(agent="TRA"))
    assert text.splitlines()[1].startswith("TRA") and text.splitlines()[2].startswith("SBA*")


def test_pictures_on_the_map(small):
    """A FWD-only skill: an arrow per drawn cell in both pictures, a uniform one 3; a path."""
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    world = small.world
    cells = world.free_cells - 1  # every free cell but G
    ahead = FunctionSkill(lambda s: 0, 3, "ahead")
    uniform = FunctionSkill(lambda s: [1 / 3, 1 / 3, 1 / 3], 3, "uniform")
    assert len(gw.figure_skill(world, ahead).axes[0].patches) == cells
    assert len(gw.figure_skill_likely(world, ahead, "E").axes[0].patches) == cells
    assert len(gw.figure_skill_likely(world, uniform).axes[0].patches) == 3 * cells
    q = np.zeros((world.n_states, 3))
    path = gw.greedy_path(q, world, np.random.default_rng(0), cap=5)
    (line,) = gw.figure_paths(world, {"untrained": path}).axes[0].lines
    assert line.get_label() == "untrained: G not reached" and len(line.get_xdata()) == 5
    plt.close("all")


def test_convergence_table_equals_convergence_step_run_by_run():
    """The all-runs-at-once table is convergence_step applied to each run, in first-seen order."""
    import pandas as pd

    rng = np.random.default_rng(4)
    frames = []
    for world, agent, run in [
        ("10x10", "SBA", 1),
        ("10x10", "TRA", 0),
        ("25x25", "SBA", 0),
        ("10x10", "SBA", 0),
    ]:
        k = int(rng.integers(1, 6))
        steps = rng.choice([18, 18, 25], size=k)
        frames.append(
            pd.DataFrame(
                {
                    "world": world,
                    "agent": agent,
                    "run": run,
                    "t": rng.permutation(np.arange(1, k + 1) * 250),
                    "steps": steps,
                    "optimal": 18,
                }
            )
        )
    results = pd.concat(frames, ignore_index=True)
    table = gw.convergence_table(results)
    for i, ((world, agent, run), g) in enumerate(
        results.groupby(["world", "agent", "run"], sort=False)
    ):
        g = g.sort_values("t")
        c = gw.convergence_step(g["t"].to_numpy(), g["steps"].to_numpy(), 18)
        row = table.iloc[i]
        assert (row["world"], row["agent"], row["run"]) == (world, agent, run)
        assert row["converged"] == (c is not None)
        assert np.isnan(row["convergence_step"]) if c is None else row["convergence_step"] == c
        assert row["steps_taken"] == g["t"].max()
    assert gw.convergence_table(results.iloc[:0]).empty


def test_with_skill_refuses_a_skill_of_another_world(small):
    """A skill tabulated for another world size cannot be added to this world's agents."""
    from priorlab.skills import GoalHoming

    other = GoalHoming(np.zeros((small.world.n_states + 8, 3)))
    with pytest.raises(ValueError, match=r"defined over \d+ states but the \d+x\d+ world has"):
        gw.with_skill(small, "GH-25", other)


def test_evaluate_point_is_the_kernel_s():
    """The readable evaluation point gives the compiled one's steps, stop and later draws."""
    world = gw.GridWorld.from_text(CORRIDOR, start_orientation="E")
    m = world.model
    dist = world.distance_to_goal()
    v_star = gw.optimal_values(dist, 0.9)
    q_star = np.zeros((world.n_states, 3))
    for s in range(world.n_states):  # FWD is worth V* on the way to G, the turns nothing
        q_star[s, 0] = v_star[s]
    cases = [(q_star, True), (q_star, False), (np.zeros((world.n_states, 3)), True)]
    for q, stops in cases:
        gen_a, gen_b = np.random.default_rng(3), np.random.default_rng(3)
        got = gw.evaluate_point(q, world, gen_a, 10, dist, v_star, stops)
        code = kernel.STOP_CERTIFIED if stops else kernel.STOP_NEVER
        args = (m.next_state, m.terminal, m.start, 10, dist, v_star, code)
        want = kernel.evaluate_point(gen_b, q, *args)
        assert got == want
        assert gen_a.random() == gen_b.random()
    done = gw.evaluate_point(q_star, world, np.random.default_rng(0), 10, dist, v_star, True)
    assert done == (3, True)


def test_learn_goal_homing_follows_the_config_and_records_how_it_trained():
    """Its step limit and temperature default to the config's; it records alpha = 1, q0 <= 0."""
    homing = gw.GridWorld.from_text(gw.homing_map_text(SMALL))
    config = gw.GridConfig(alpha=0.5, q0=0.5, gh_temperature=0.3)
    skill = gw.learn_goal_homing(homing, np.random.default_rng(0), config)
    assert skill.temperature == 0.3
    assert skill.metadata["alpha"] == 1.0 and skill.metadata["q0"] == 0.0
    hot = gw.learn_goal_homing(homing, np.random.default_rng(0), config, temperature=2.0)
    assert hot.temperature == 2.0
    with pytest.raises(ValueError, match="within 10 learning steps"):
        gw.learn_goal_homing(homing, np.random.default_rng(0), replace(config, gh_max_steps=10))


def test_prepare_learns_goal_homing_by_learn_goal_homing(small):
    """prepare's GH is learn_goal_homing's skill, learned from the same generator."""
    homing = gw.GridWorld.from_text(gw.homing_map_text(SMALL))
    skill = gw.learn_goal_homing(homing, np.random.default_rng(0), gw.GridConfig())
    np.testing.assert_array_equal(small.skills["GH"].q, skill.q)
    np.testing.assert_array_equal(small.tables["GH"], skill.table())
    assert small.skills["GH"].metadata == skill.metadata
    assert small.gh_steps == skill.metadata["learning_steps"] > 0


def test_goal_homing_failure_says_what_happened_for_python_and_the_cli():
    """Too few steps: the message names the world, the limit, GridConfig and the map cap."""
    homing = gw.GridWorld.from_text(gw.homing_map_text(SMALL))
    config = replace(gw.GridConfig(), gh_max_steps=10)
    with pytest.raises(ValueError) as info:
        gw.learn_goal_homing(homing, np.random.default_rng(0), config)
    message = str(info.value)
    assert "did not converge on the 7x5 homing world" in message
    assert "within 10 learning steps" in message and "too large" in message
    assert "GridConfig(gh_max_steps=20)" in message and "command line" in message
    assert "MAX_MAP_CELLS = 25,000" in message and "raise gh_max_steps" not in message


def test_the_heavy_tail_sentence_follows_the_runs():
    """Slowest run >= 10x the median: "heavy-tailed", with both numbers; otherwise "not"."""
    from priorlab.experiments.gridworld.reproduce import _why_we_differ

    def summary(slowest, median):
        tra = {"convergence_steps_max": slowest, "convergence_steps_median": median}
        return {"10x10": {"TRA": tra}}

    heavy = _why_we_differ(summary(931_000.0, 8_250.0), ["10x10"])
    assert "heavy-tailed (at 10x10 its slowest converged run took 931,000 steps" in heavy
    assert "median 8,250" in heavy and "not heavy-tailed" not in heavy
    light = _why_we_differ(summary(9_000.0, 8_250.0), ["10x10"])
    assert "not heavy-tailed" in light
    assert "cannot be compared" in _why_we_differ(summary(None, None), ["10x10"])
