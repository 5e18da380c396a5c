"""Notebook 03's claims about its runs, checked with the same library calls and seeds.

The notebook narrates these numbers; it asserts none of them (a student who changes a seed must
meet no AssertionError), so they are checked here.
"""

import numpy as np
import pandas as pd
import pytest

from priorlab.envs.tag import TagConfig
from priorlab.exercises.nb03 import curriculum as nb03_curriculum
from priorlab.experiments import tag
from priorlab.experiments.tag import Increment, TagExperimentConfig, paper_curriculum


def _sorted(rows: pd.DataFrame) -> pd.DataFrame:
    return rows.sort_values(["method", "seed"]).reset_index(drop=True)


@pytest.fixture(scope="module")
def main_run() -> dict:
    """Sec. 6 of the notebook: the paper's curriculum vs tabula rasa, 10 reported seeds."""
    return tag.summarise(tag.compare_curriculum(paper_curriculum()))


def _scripted(runner_speed: float, defender_speed: float, n_runners: int) -> dict:
    game = TagConfig(runner_speed=runner_speed, defender_speed=defender_speed)
    return tag.scripted_score_rates(
        game.with_setup(n_runners, True), np.random.default_rng(0), n_games=200
    )


def test_hard_but_winnable():
    """Sec. 1 and the summary: straight in almost always loses (1 of 200 two-Runner games)."""
    for n in (1, 2):
        rates = _scripted(1.0, 0.6, n)
        assert rates["straight_in"] <= 0.01 and rates["dodger"] >= 0.99
    assert _scripted(1.0, 0.6, 2)["straight_in"] == 1 / 200  # "1 of 200 two-Runner games"


def test_the_speeds_we_left():
    """Sec. 1: the dodger at Defender 0.8 m/s (Runners 1 m/s) and with Runners at 0.5 m/s."""
    assert _scripted(1.0, 0.8, 1)["dodger"] == 1.0
    assert round(_scripted(1.0, 0.8, 2)["dodger"], 2) == 0.55
    for defender_speed in (0.6, 0.8):
        assert _scripted(0.5, defender_speed, 1)["dodger"] == 0.0


def test_a_defender_at_0_8_was_too_hard_to_learn():
    """Sec. 1: Runners 1 m/s, Defender 0.8 m/s: neither method scores in more than 1% of games."""
    config = TagExperimentConfig(game=TagConfig(defender_speed=0.8), seeds=3)
    rows = tag.run_experiment(config, seed=tag.TUNING_BASE_SEED)
    assert len(rows) == 6 and rows["p_score"].max() <= 0.01


def test_slow_runners_learned_too_little_in_100_solo_games():
    """Sec. 1: after 100 solo games, 17-22% of greedy games reach the goal at 0.5 m/s, 61-98% at 1.

    Greedy evaluation, 500 solo games, the 4 tuning seeds.
    """
    rates = {}
    for speed in (0.5, 1.0):
        game = TagConfig(runner_speed=speed)
        rates[speed] = []
        for k, seq in enumerate(np.random.SeedSequence(tag.TUNING_BASE_SEED).spawn(4)):
            w, _ = tag.run_curriculum(
                np.random.default_rng(seq), (Increment(1, False, 100),), game, tag.LearningConfig()
            )
            result = tag.evaluate(np.random.default_rng(k), game.with_setup(1, False), w, 500)
            rates[speed].append(result["scored"] / 500)
    assert round(min(rates[0.5]), 2) == 0.17 and round(max(rates[0.5]), 2) == 0.22
    assert round(min(rates[1.0]), 2) == 0.61 and round(max(rates[1.0]), 2) == 0.98


def test_compare_curriculum_gives_the_rows_of_run_experiment():
    """The notebook's and the checker's runs are the rows of run_experiment (3 seeds here)."""
    config = TagExperimentConfig(seeds=3, eval_games=200)
    expected = tag.run_experiment(config, seed=tag.EVALUATION_BASE_SEED)
    rows = tag.compare_curriculum(paper_curriculum(), seeds=3, eval_games=200)
    pd.testing.assert_frame_equal(_sorted(rows), _sorted(expected))
    by_method = pd.concat(
        [
            tag.run_method(tag.tabula_rasa_curriculum(), "tabula_rasa", config),
            tag.run_method(paper_curriculum(), "incremental", config),
        ]
    )
    pd.testing.assert_frame_equal(_sorted(by_method), _sorted(expected))


def test_main_run_claims(main_run):
    """Sec. 6's 'what we see' list and the summary."""
    tr, inc, d = main_run["tabula_rasa"], main_run["incremental"], main_run["difference"]
    assert d["better_seeds"] == 9 and round(d["sign_test_p"], 3) == 0.011
    assert round(d["mean"], 2) == 0.25
    assert [round(v, 2) for v in d["ci95_seeds"]] == [0.16, 0.35]
    assert inc["p_score_ci95_seeds"][0] > tr["p_score_ci95_seeds"][1]  # intervals apart
    assert round(inc["p_score"] / tr["p_score"], 1) == 1.8
    assert inc["learning_sim_days"] < tr["learning_sim_days"]

    def half(ci):
        return (ci[1] - ci[0]) / 2

    assert round(half(inc["p_score_ci95_seeds"]), 2) == 0.07
    assert round(half(inc["ci95"]), 3) == 0.006
    assert half(inc["p_score_ci95_seeds"]) > 5 * half(inc["ci95"])


def test_tuning_seeds_were_borderline():
    """Base seed 0: +0.191 [+0.004, +0.377], 8 of 10; sign test p = 0.055, permutation 0.021."""
    d = tag.summarise(tag.run_experiment(TagExperimentConfig(), seed=tag.TUNING_BASE_SEED))[
        "difference"
    ]
    assert round(d["mean"], 3) == 0.191
    assert [round(v, 3) for v in d["ci95_seeds"]] == [0.004, 0.377]
    assert d["ci95_seeds"][0] > 0  # "better" by Question 3's rule ...
    assert round(d["sign_test_p"], 3) == 0.055 > 0.05  # ... but not by the sign test
    assert d["better_seeds"] == 8 and round(d["permutation_p"], 3) == 0.021


SETTINGS = ((1, False), (1, True), (2, True))
ONE_GAME_MOVES = {
    (101, 1899, 2000): 0.478,
    (99, 1901, 2000): 0.475,
    (100, 1899, 2001): 0.509,
    (100, 1901, 1999): 0.518,
}


def test_moving_one_game_moves_p_score(main_run):
    """Sec. 6 and Question 3: one game moved gives 0.475-0.518 against the paper's 0.558."""
    assert round(main_run["incremental"]["p_score"], 3) == 0.558
    for counts, p in ONE_GAME_MOVES.items():
        curriculum = tuple(Increment(n, d, g) for (n, d), g in zip(SETTINGS, counts, strict=True))
        s = tag.summarise(tag.compare_curriculum(curriculum))
        assert round(s["incremental"]["p_score"], 3) == p
    drops = [main_run["incremental"]["p_score"] - p for p in ONE_GAME_MOVES.values()]
    assert round(max(drops), 2) == 0.08  # "up to 0.08"


def test_restarting_alone_costs_a_lot(main_run):
    """Two target-task increments of 2,000 games score 0.111, tabula rasa 0.304: same run."""
    restart = (Increment(2, True, 2000), Increment(2, True, 2000))
    rows = tag.compare_curriculum(restart)
    assert set(rows["eval_games"]) == {2500} and rows["seed"].nunique() == 10
    s = tag.summarise(rows)
    assert round(s["incremental"]["p_score"], 3) == 0.111
    assert (
        round(s["tabula_rasa"]["p_score"], 3)
        == 0.304
        == round(main_run["tabula_rasa"]["p_score"], 3)
    )


def test_the_solution_skip_and_the_paper_differ_by_noise(main_run):
    """Question 3's solution: skipping the solo games scores about 0.62 against 0.56."""
    s = nb03_curriculum._measure((Increment(1, True, 2000), Increment(2, True, 2000)))
    assert round(s["incremental"]["p_score"], 2) == 0.62
    assert round(main_run["incremental"]["p_score"], 2) == 0.56
    assert nb03_curriculum._outcome(s) == "better" == nb03_curriculum._outcome(main_run)


SENSITIVITY_TABLE = {  # (Defender speed, alpha): (tabula rasa, incremental, diff, low, high)
    (0.5, 0.1): (0.807, 0.846, 0.039, -0.010, 0.088),
    (0.5, 0.2): (0.727, 0.675, -0.051, -0.100, -0.002),
    (0.5, 0.4): (0.119, 0.026, -0.093, -0.124, -0.062),
    (0.6, 0.1): (0.028, 0.655, 0.627, 0.508, 0.745),
    (0.6, 0.2): (0.305, 0.562, 0.258, 0.164, 0.351),
    (0.6, 0.4): (0.056, 0.013, -0.043, -0.065, -0.022),
    (0.7, 0.1): (0.005, 0.644, 0.638, 0.557, 0.720),
    (0.7, 0.2): (0.041, 0.330, 0.289, 0.234, 0.344),
    (0.7, 0.4): (0.021, 0.010, -0.011, -0.027, 0.006),
}


def test_sensitivity_table():
    """Sec. 6's table (about a minute on an idle 2-core machine): nine points, 10 seeds."""
    rows = tag.sensitivity(tuple(SENSITIVITY_TABLE), seeds=10, eval_games=1000, seed=100)
    for point, expected in SENSITIVITY_TABLE.items():
        r = rows[(rows["defender_speed"] == point[0]) & (rows["alpha"] == point[1])]
        s = tag.summarise(r)
        d = s["difference"]
        got = (
            s["tabula_rasa"]["p_score"],
            s["incremental"]["p_score"],
            d["mean"],
            *d["ci95_seeds"],
        )
        assert [round(v, 3) for v in got] == list(expected), point


def test_the_other_skip_is_far_worse():
    """Question 3's solution: 100 solo games then 3,900 two-Runner games score about 0.07."""
    s = nb03_curriculum._measure((Increment(1, False, 100), Increment(2, True, 3900)))
    assert round(s["incremental"]["p_score"], 2) == 0.07
    assert nb03_curriculum._outcome(s) == "worse"


def test_period_one_collapses():
    """Sec. 7: with a period of 1 the paper's curriculum falls far below tabula rasa (4 seeds).

    The widget's seeds (base 200), as in the notebook.
    """
    s = tag.summarise(
        tag.compare_curriculum(
            paper_curriculum(), 1, seeds=4, eval_games=300, seed=tag.EXPLORATION_BASE_SEED
        )
    )
    assert s["incremental"]["p_score"] < 0.1 < 0.25 < s["tabula_rasa"]["p_score"]
    assert s["difference"]["ci95_seeds"][1] < 0


def test_widget_reruns_on_run(monkeypatch, capsys):
    """The widget runs on creation, and again with the moved slider's curriculum on "Run"."""
    pytest.importorskip("ipywidgets")
    import matplotlib

    matplotlib.use("Agg")
    from priorlab.widgets.tag import curriculum_widget

    calls, bases = [], []
    real = tag.compare_curriculum

    def recording(curriculum, *args, **kwargs):
        calls.append(tuple(curriculum))
        bases.append(args[3] if len(args) > 3 else kwargs.get("seed"))
        return real(curriculum, *args, **kwargs)

    monkeypatch.setattr(tag, "compare_curriculum", recording)
    box = curriculum_widget(seeds=2, eval_games=50, seed=tag.EXPLORATION_BASE_SEED)
    controls, _ = box.children
    solo, vs_defender, period = controls.children[0].children
    rest, button = controls.children[1].children
    assert "Run" in button.description
    assert all(s.continuous_update is False for s in (solo, vs_defender, period))
    assert calls == [paper_curriculum()]
    solo.value += solo.step
    assert "1,950" in rest.value
    button.click()
    assert calls[-1] == (
        Increment(1, False, 150),
        Increment(1, True, 1900),
        Increment(2, True, 1950),
    )
    assert set(bases) == {tag.EXPLORATION_BASE_SEED}  # not the reported seeds
    assert tag.EXPLORATION_BASE_SEED not in (tag.TUNING_BASE_SEED, tag.EVALUATION_BASE_SEED)
    out = capsys.readouterr().out
    assert out.count("learned once in") == 1 and out.count("learned, evaluated and drawn in") == 1


def test_compare_curriculum_takes_the_notebooks_game_and_learners():
    """The notebook's settings cell reaches its runs: another game and alpha, as run_experiment."""
    game, learning = TagConfig(defender_speed=0.7), tag.LearningConfig(alpha=0.1)
    config = TagExperimentConfig(game=game, learning=learning, seeds=2, eval_games=100)
    expected = tag.run_experiment(config, seed=tag.EVALUATION_BASE_SEED + 7)
    rows = tag.compare_curriculum(
        paper_curriculum(), seeds=2, eval_games=100, seed=107, game=game, learning=learning
    )
    pd.testing.assert_frame_equal(_sorted(rows), _sorted(expected))
    with pytest.raises(ValueError, match="TagConfig"):
        tag.compare_curriculum(paper_curriculum(), seeds=1, game="fast")
