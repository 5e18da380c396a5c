"""Notebook 06's computed prose (priorlab.narration.nb06) on small hand-made results.

Each builder is given tables whose every comparison is known, both ways: the printed word must
be the one the numbers call for, every number of the text must come from a claim, and each
verdict must read its branch.
"""

import numpy as np
import pandas as pd
import pytest

from priorlab.narration import nb06 as narrate
from priorlab.notebooks import numbers_in

BAD = ("WALL", "AVOID", "GH-WRONG")


def _row(world, name, converged, mean, median, runs=10):
    return {
        "world": world,
        "condition": name,
        "runs": runs,
        "converged_runs": converged,
        "censored_mean": float(mean),
        "censored_median": float(median),
        "median_exact": converged > runs / 2,
    }


def _stats(adaptive_better=True, rivals_lose=True):
    """Two worlds: TRA, OA+GH, the bad skills and their adaptive versions, the rivals."""
    rows = []
    for world in ("10x10", "25x25"):
        rows += [_row(world, "TRA", 8, 40_000, 9_000), _row(world, "OA+GH", 10, 1_000, 900)]
        rows += [_row(world, "ADAPT:OA+GH", 10, 3_000, 2_000)]
        for k, bad in enumerate(BAD):
            rows.append(_row(world, bad, 4, 600_000 + k, 1_000_000))
            steps = 20_000 if adaptive_better else 900_000
            rows.append(_row(world, f"ADAPT:{bad}", 10, steps + k, steps))
        rival = 5_000 if rivals_lose else 500
        rows += [_row(world, n, 10, rival, rival) for n in ("REUSE", "PRODUCT", "SHAPE-POT")]
        rows.append(_row(world, "SHAPE-NAIVE", 10 if world == "10x10" else 0, 1e6, 1e6))
    rows += [_row("10x10", n, 9, 50_000, 12_000) for n in ("ROLLIN", "REUSE:WALL")]
    return pd.DataFrame(rows)


def _words(text, what):
    found = [c for c in text.claims if c.what == what]
    assert found, (what, [c.what for c in text.claims])
    return found[0].words


def _sound(text):
    """Every claim holds, and every number of the text is one a claim printed."""
    assert all(c.holds() for c in text.claims), [c for c in text.claims if not c.holds()]
    stated = {n for c in text.claims for n in numbers_in(c.words)}
    assert [n for n in numbers_in(text.markdown) if n not in stated] == []


@pytest.mark.parametrize("better", [True, False])
def test_bad_advice_says_whether_the_adaptive_ecm_beats_the_fixed_mixture(better):
    """Both branches: faster with every bad skill, or not, with the case counts."""
    text = narrate.bad_advice(_stats(adaptive_better=better))
    _sound(text)
    word = _words(text, "adaptive beats fixed with every bad skill")
    assert word.startswith("faster") if better else word.startswith("not faster")
    assert _words(text, "10x10 ADAPT:WALL vs WALL by mean") == (
        "faster than" if better else "slower than"
    )
    # the fixed skills against TRA: slower by mean; by median the bound 1M against 9,000 decides
    assert _words(text, "25x25 AVOID vs TRA by median") == "slower"
    assert _words(text, "25x25 AVOID vs TRA converged") == "fewer than"
    assert "6 of the 6 cases" in text.markdown if better else "0 of the 6 cases" in text.markdown


def test_medians_decide_only_where_the_smaller_is_exact():
    """Two bounds, or a smaller bound, give no verdict; equal exact medians are 'as fast'."""
    stats = _stats()
    stats.loc[stats["condition"] == "TRA", ["converged_runs", "median_exact"]] = (3, False)
    stats.loc[stats["condition"] == "TRA", "censored_median"] = 1e6
    text = narrate.bad_advice(stats)
    _sound(text)
    assert _words(text, "10x10 WALL vs TRA by median decided") == "by median no verdict"
    assert _words(text, "10x10 ADAPT:WALL vs TRA by median") == "faster"
    stats.loc[stats["condition"] == "ADAPT:AVOID", "censored_median"] = 1e6
    stats.loc[stats["condition"] == "AVOID", ["converged_runs", "median_exact"]] = (10, True)
    text = narrate.bad_advice(stats)
    assert _words(text, "10x10 ADAPT:AVOID vs AVOID by median") == "as fast"


def test_a_mean_against_a_lower_bound_is_flagged_as_a_rough_guide():
    """'rough guide' exactly where the smaller censored mean has unconverged runs."""
    text = narrate.bad_advice(_stats())
    line = next(x for x in text.markdown.splitlines() if "`ADAPT:WALL` is" in x and "`TRA`" in x)
    assert "rough guide" not in line  # ADAPT:WALL always converges and is the smaller
    line = next(x for x in text.markdown.splitlines() if "`AVOID` is" in x and "`TRA`" in x)
    assert "rough guide" in line  # TRA (8 of 10) is the smaller


@pytest.mark.parametrize("all_converge", [True, False])
def test_reading_says_where_tras_statistics_are_bounds(all_converge):
    """TRA all converged: its mean is exact; else a lower bound."""
    stats = _stats()
    if all_converge:
        stats.loc[stats["condition"] == "TRA", "converged_runs"] = 10
    text = narrate.reading(stats)
    _sound(text)
    word = _words(text, "10x10 TRA all converged")
    assert word == "its censored mean is its mean" if all_converge else "lower bound" in word


@pytest.mark.parametrize("lose", [True, False])
def test_rivals_say_whether_one_beats_the_fixed_mixture_and_list_those_run(lose):
    """Both verdicts; the rivals named are those of the table, per world."""
    stats = _stats(rivals_lose=lose)
    text = narrate.rivals(stats, {"25x25": [44] * 3, "10x10": [14]}, {"25x25": 33, "10x10": 14})
    _sound(text)
    assert _words(text, "no rival beats OA+GH").startswith("So no" if lose else "So some")
    assert _words(text, "25x25 naive path") == "a longer path than"
    assert _words(text, "10x10 naive path") == "the length of"
    # roll-in ran on 10x10 only: the 25x25 sentence does not name it
    line = text.markdown.split("On 25x25 (rivals run there:")[1].split(")")[0]
    assert "ROLLIN" not in line and "REUSE" in line
    assert "`ROLLIN:WALL`" not in text.markdown  # not in the table: not mentioned
    assert "`REUSE:WALL` is" in text.markdown


@pytest.mark.parametrize("g, word", [(0.0, "ignored everywhere"), (0.2, "still has a say")])
def test_ignored_skill_reads_the_quality_factor(g, word):
    """g at zero: ignored everywhere; above: still has a say."""
    text = narrate.ignored_skill(np.array([1.0, g]), 0.5, 12, 20_000)
    _sound(text)
    assert word in text.markdown and "50%" in text.markdown


def _cliff(fixed_early, fixed_late, adaptive_early, skill=None):
    """Runs of 100 episodes, 2 seeds; each agent's return constant within its window."""
    rows = []
    for agent, early, late in (
        ("learner alone", -200.0, -13.0),
        ("fixed 1:1", fixed_early, fixed_late),
        ("adaptive", adaptive_early, -13.0),
    ):
        for seed in (0, 1):
            for episode in range(100):
                value = early if episode < 10 else (late if episode >= 60 else -50.0)
                rows.append((agent, seed, episode, value, 20))
    frame = pd.DataFrame(rows, columns=["agent", "seed", "episode", "return", "length"])
    return frame if skill is None else frame.assign(skill=skill)


@pytest.mark.parametrize("adaptive_early, gives_up", [(-210.0, True), (-150.0, False)])
def test_cliff_safe_compares_the_agents_both_ways(adaptive_early, gives_up):
    """Better early, worse late; the adaptive ECM gives up the early gain or keeps some."""
    text = narrate.cliff_safe(_cliff(-160.0, -30.0, adaptive_early))
    _sound(text)
    assert _words(text, "safe fixed vs alone early") == "better than"
    assert _words(text, "safe fixed vs alone late") == "worse than"
    word = _words(text, "safe adaptive gives up early gain")
    assert ("gives up" in word) == gives_up
    assert "With 2 runs per agent" in text.markdown


@pytest.mark.parametrize("edge_early, worse", [(-180.0, True), (-150.0, False)])
def test_cliff_edge_and_the_conclusions_follow_the_two_skills(edge_early, worse):
    """The edge skill starts worse or better than the safe one; the conclusions say which."""
    both = pd.concat(
        [_cliff(-160.0, -30.0, -210.0, "safe"), _cliff(edge_early, -20.0, -210.0, "edge")]
    )
    text = narrate.cliff_edge(both)
    _sound(text)
    assert _words(text, "fixed edge vs safe early") == ("worse than" if worse else "better than")
    assert _words(text, "fixed edge vs safe late") == "better than"
    assert _words(text, "edge late fall") == "no fall"
    assert ("risky" in _words(text, "edge starts worse")) == worse
    end = narrate.conclusions(_stats(), both, {"25x25": [44] * 10}, {"25x25": 33}, 0.0)
    _sound(end)
    assert _words(end, "conclusion edge vs safe early") == (
        "worse than" if worse else "better than"
    )
    assert _words(end, "conclusion no rival beats OA+GH").startswith("No rival")


def test_conclusion_one_names_the_costliest_skill_and_every_comparison_with_tra():
    """The costliest by censored mean (fewest converged on a tie), then each skill against TRA."""
    stats = _stats()
    both = pd.concat([_cliff(-160.0, -30.0, -210.0, "safe"), _cliff(-180.0, -20.0, -210.0, "edge")])
    text = narrate.conclusions(stats, both, {}, {}, 0.0)
    _sound(text)
    assert "`GH-WRONG` costs the most" in text.markdown  # 600,002 steps, the highest mean
    stats.loc[(stats["world"] == "25x25") & (stats["condition"] == "WALL"), "censored_mean"] = 7e5
    text = narrate.conclusions(stats, both, {}, {}, 0.0)
    assert "`WALL` costs the most" in text.markdown
    for world in ("10x10", "25x25"):
        for bad in BAD:
            assert f"{world}: `{bad}` is" in text.markdown


@pytest.mark.parametrize("faster", [True, False])
def test_state_weights_says_which_is_faster_both_ways(faster):
    """STATE:OA+GH against OA+GH: the word follows the numbers, by mean and by median."""
    steps = 700 if faster else 2_000
    rows = [_row("10x10", "OA+GH", 10, 1_000, 900), _row("10x10", "STATE:OA+GH", 10, steps, steps)]
    text = narrate.state_weights(pd.DataFrame(rows))
    _sound(text)
    word = _words(text, "10x10 STATE:OA+GH vs OA+GH by mean")
    assert word == ("faster than" if faster else "slower than")
    assert "25x25" not in text.markdown  # a world without both conditions is left out
