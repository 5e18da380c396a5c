"""Tests of the tag-game experiment (Sec. 4.1): curriculum, summary, fast == reference."""

import importlib
import json

import numpy as np
import pandas as pd
import pytest

from priorlab.envs.tag import SCORED, TagConfig
from priorlab.experiments import tag
from priorlab.experiments.common import ReproduceOptions
from priorlab.experiments.tag import (
    N_FEATURES,
    Increment,
    LearningConfig,
    TagExperimentConfig,
    paper_curriculum,
    play_games,
    play_games_reference,
    run_curriculum,
    run_experiment,
    summarise,
    tabula_rasa_curriculum,
)
from priorlab.learners.linear_q import LinearQ
from priorlab.paper import paper_facts
from priorlab.stats import wilson_interval

# the modules whose names the tests replace (the package re-exports the same objects)
EXPERIMENT = importlib.import_module("priorlab.experiments.tag.experiment")
REPRODUCE = importlib.import_module("priorlab.experiments.tag.reproduce")


def test_curricula_are_the_papers():
    """100 solo, 1,900 vs the Defender, 2,000 two Runners; baseline 4,000 two Runners."""
    assert paper_curriculum() == (
        Increment(1, False, 100),
        Increment(1, True, 1900),
        Increment(2, True, 2000),
    )
    assert tabula_rasa_curriculum() == (Increment(2, True, 4000),)
    assert sum(i.games for i in paper_curriculum()) == paper_facts("tag")["tabula_rasa_games"]


def _fake_play_games(calls):
    def fake(rng, game, w, priors, n_games, learning, learn, t0=0):
        calls.append({"w": w.copy(), "priors": None if priors is None else priors.copy()})
        w[:] = len(calls)  # mark the learned weights with the increment number
        return np.full(n_games, SCORED), np.full(n_games, 3), 0

    return fake


def test_curriculum_hands_each_greedy_controller_to_the_next(monkeypatch):
    """Increment k+1's prior is increment k's learned weights; 1 -> 2 Runners copies Runner 0."""
    calls = []
    monkeypatch.setattr(EXPERIMENT, "play_games", _fake_play_games(calls))
    incs = (Increment(1, False, 2), Increment(1, True, 3), Increment(2, True, 4))
    w, log = run_curriculum(np.random.default_rng(0), incs, TagConfig(), LearningConfig())
    assert calls[0]["priors"] is None and not calls[0]["w"].any()
    assert calls[1]["priors"].shape == (1, 1, 8, N_FEATURES) and (calls[1]["priors"] == 1).all()
    assert calls[2]["priors"].shape == (1, 2, 8, N_FEATURES) and (calls[2]["priors"] == 2).all()
    assert not calls[2]["w"].any()  # a fresh learner: knowledge passes through the ECM only
    assert (w == 3).all()
    assert log["games"].tolist() == [2, 3, 4] and log["steps"].tolist() == [6, 9, 12]
    assert log["n_runners"].tolist() == [1, 1, 2]


def test_carry_weights_starts_from_the_previous_weights(monkeypatch):
    """With carry_weights the learner also starts from the previous increment's weights."""
    calls = []
    monkeypatch.setattr(EXPERIMENT, "play_games", _fake_play_games(calls))
    incs = (Increment(1, False, 1), Increment(2, True, 1))
    run_curriculum(
        np.random.default_rng(0), incs, TagConfig(), LearningConfig(), carry_weights=True
    )
    assert (calls[1]["w"] == 1).all()


@pytest.mark.parametrize("learn", [True, False])
def test_fast_equals_reference_for_one_seed(learn):
    """The numba kernel and the readable loop give the same games and weights, bit for bit."""
    learning = LearningConfig(period=3)
    game = TagConfig()
    prior_w = np.random.default_rng(7).normal(size=(1, 2, 8, N_FEATURES))
    w = np.random.default_rng(8).normal(size=(2, 8, N_FEATURES)) * (0.0 if learn else 1.0)
    learners = [LinearQ(N_FEATURES, 8, learning.alpha, learning.gamma) for _ in range(2)]
    priors = [LinearQ(N_FEATURES, 8) for _ in range(2)]
    for i in range(2):
        learners[i].w = w[i].copy()
        priors[i].w = prior_w[0, i].copy()
    fast = play_games(
        np.random.default_rng(3), game, w, prior_w if learn else None, 25, learning, learn
    )
    ref = play_games_reference(
        np.random.default_rng(3), game, learners, [priors] if learn else [], 25, learning, learn
    )
    assert np.array_equal(fast[0], ref[0]) and np.array_equal(fast[1], ref[1])
    assert fast[2] == ref[2]
    for i in range(2):
        assert np.array_equal(w[i], learners[i].w)


def _small_config(seeds=2):
    return TagExperimentConfig(
        curriculum=paper_curriculum(scale=0.02),
        baseline=tabula_rasa_curriculum(scale=0.02),
        eval_games=40,
        seeds=seeds,
    )


def test_run_experiment_is_tidy_and_reproducible():
    """One row per method x seed; the same seed gives the same numbers."""
    a = run_experiment(_small_config(), seed=4)
    b = run_experiment(_small_config(), seed=4, workers=1)
    cols = ["method", "seed", "p_score", "eval_scored", "learning_steps", "learning_sim_days"]
    pd.testing.assert_frame_equal(a[cols], b[cols])
    assert sorted(a["method"].unique()) == ["incremental", "tabula_rasa"] and len(a) == 4
    assert (a["learning_games"] == 80).all()
    assert np.allclose(a["learning_sim_days"], a["learning_steps"] / 86400.0)


def _hand_rows(days_grow: bool) -> pd.DataFrame:
    """Three seeds of 10 evaluation games: tabula rasa scores 3, 5, 2; incremental 6, 4, 8.

    Learning takes 1 simulated day, or ``1 + seed`` days with ``days_grow``.
    """
    return pd.DataFrame(
        [
            {
                "method": method,
                "seed": seed,
                "p_score": k / 10,
                "eval_scored": k,
                "eval_games": 10,
                "eval_tagged": 0,
                "eval_out": 0,
                "eval_draws": 10 - k,
                "learning_sim_days": 1.0 + seed if days_grow else 1.0,
            }
            for seed, pair in enumerate([(3, 6), (5, 4), (2, 8)])
            for method, k in zip(("tabula_rasa", "incremental"), pair, strict=True)
        ]
    )


def test_summarise_by_hand():
    """Mean P over seeds, Wilson CI of the pooled games, count of seeds where incremental wins."""
    s = summarise(_hand_rows(days_grow=True))
    assert s["tabula_rasa"]["p_score"] == pytest.approx(1 / 3)
    assert s["incremental"]["ci95"] == list(wilson_interval(18, 30))
    assert s["incremental_better_seeds"] == 2 and s["incremental"]["seeds"] == 3
    assert s["tabula_rasa"]["learning_sim_days"] == pytest.approx(2.0)
    # over seeds: differences 0.3, -0.1, 0.6 -> mean 4/15, sd sqrt(37/300), t_{0.975, 2} = 4.3027
    d = s["difference"]
    half = 4.302653 * (37 / 300) ** 0.5 / 3**0.5
    assert d["mean"] == pytest.approx(4 / 15)
    assert d["ci95_seeds"] == pytest.approx([4 / 15 - half, 4 / 15 + half], abs=1e-5)
    assert d["t"] == pytest.approx((4 / 15) / ((37 / 300) ** 0.5 / 3**0.5))
    assert d["sign_test_p"] == pytest.approx(4 / 8) and d["dof"] == 2
    assert d["permutation_p"] == pytest.approx(2 / 8)  # +0.3 -0.1 +0.6 and +0.3 +0.1 +0.6
    low, high = s["tabula_rasa"]["p_score_ci95_seeds"]
    # tabula rasa 0.3, 0.5, 0.2: sd sqrt(0.21 / 9), half width t * sd / sqrt(3)
    assert (low + high) / 2 == pytest.approx(1 / 3)
    assert high - low == pytest.approx(2 * 4.302653 * (0.21 / 9) ** 0.5 / 3**0.5, abs=1e-5)


def test_report_says_when_the_seeds_do_not_show_a_difference():
    """A paired interval that includes zero is reported as such, with both kinds of interval."""
    text = tag.report_section(summarise(_hand_rows(days_grow=False)), paper_facts())
    assert "includes zero" in text and "do not show" in text
    assert "95% t interval over seeds" in text and "Wilson" in text


def test_reproduce_writes_results_and_report(tmp_path, monkeypatch):
    """reproduce writes results.csv, both figures and summary.json; the report cites the paper."""
    monkeypatch.setattr(REPRODUCE, "TagExperimentConfig", _small_config)
    summary = tag.reproduce(tmp_path, ReproduceOptions(seed=1, runs=2), lambda m: None)
    folder = tmp_path / "tag"
    for name in ("results.csv", "figure_9.png", "figure_10.png", "summary.json"):
        assert (folder / name).is_file()
    saved = json.loads((folder / "summary.json").read_text())
    for method in ("tabula_rasa", "incremental"):
        assert set(saved[method]) >= {"p_score", "ci95", "seeds", "learning_sim_days"}
    assert saved["incremental_better_seeds"] in (0, 1, 2)
    assert saved["base_seed"] == tag.EVALUATION_BASE_SEED + 1 != tag.TUNING_BASE_SEED
    assert set(saved["difference"]) >= {"mean", "ci95_seeds", "sign_test_p", "permutation_p"}
    assert "sensitivity" not in saved  # a separate run (reproduce_sensitivity)
    text = tag.report_section(summary, paper_facts())
    assert "0.2916" in text and "0.5724" in text and "9.6" in text and "3.6" in text
    assert "tag/figure_9.png" in text and "interval over seeds" in text


def test_sensitivity_is_a_separate_run(tmp_path, monkeypatch):
    """reproduce_sensitivity writes the grid's files, its table one row per point."""
    monkeypatch.setattr(REPRODUCE, "SENSITIVITY_POINTS", ((0.5, 0.2),))
    real = tag.sensitivity
    monkeypatch.setattr(
        REPRODUCE, "sensitivity", lambda points, seeds, seed, progress: real(points, 1, 5, seed)
    )
    rows = tag.reproduce_sensitivity(tmp_path, seeds=1)
    for name in ("sensitivity.csv", "table.csv", "figure_sensitivity.png"):
        assert (tmp_path / "tag_sensitivity" / name).is_file()
    table = pd.read_csv(tmp_path / "tag_sensitivity" / "table.csv")
    assert "defender_speed" in table.columns and len(table) == 1
    assert set(rows["defender_speed"]) == {0.5}


def test_game_is_hard_but_winnable():
    """A straight-in Runner never beats the Defender; the hand-written dodger usually does."""
    rates = tag.scripted_score_rates(TagConfig(n_runners=1), np.random.default_rng(0), 40)
    assert rates["straight_in"] == 0.0 and rates["dodger"] > 0.8


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: Increment(3, True, 10), "1 or 2"),
        (lambda: Increment(1, True, 0), "games"),
        (lambda: LearningConfig(alpha=0.0), "alpha"),
        (lambda: LearningConfig(period=0), "period"),
        (lambda: TagExperimentConfig(curriculum=()), "curriculum"),
        (lambda: TagExperimentConfig(curriculum=(Increment(1, True, 5),)), "evaluation"),
        (lambda: TagExperimentConfig(seeds=0), "seeds"),
    ],
)
def test_bad_configuration_is_refused(make, match):
    """Bad increments or settings raise ValueError naming the problem."""
    with pytest.raises(ValueError, match=match):
        make()


def test_custom_curriculum_drops_empty_steps():
    """Zero games drop a step; the target task must have games."""
    assert tag.custom_curriculum(0, 5, 7) == (Increment(1, True, 5), Increment(2, True, 7))
    assert len(tag.custom_curriculum(1, 2, 3)) == 3
    with pytest.raises(ValueError, match="two_runners"):
        tag.custom_curriculum(5, 5, 0)


def test_sensitivity_changes_the_game_and_alpha_alike():
    """Each sensitivity point sets the Defender's speed and both methods' alpha."""
    rows = tag.sensitivity(points=((0.5, 0.3),), seeds=1, eval_games=5, seed=2)
    assert set(rows["defender_speed"]) == {0.5} and set(rows["alpha"]) == {0.3}
    table = tag.sensitivity_table(rows)
    assert table.shape[0] == 1 and table["seeds"].tolist() == [1]


def test_fast_equals_reference_with_two_priors():
    """With three sources (learner and two prior controllers) the two forms still agree."""
    learning = LearningConfig(period=2)
    game = TagConfig(n_runners=1)
    prior_w = np.random.default_rng(9).normal(size=(2, 1, 8, N_FEATURES))
    w = np.zeros((1, 8, N_FEATURES))
    learner = LinearQ(N_FEATURES, 8, learning.alpha, learning.gamma)
    sources = []
    for j in range(2):
        src = LinearQ(N_FEATURES, 8)
        src.w = prior_w[j, 0].copy()
        sources.append([src])
    fast = play_games(np.random.default_rng(4), game, w, prior_w, 15, learning, True)
    ref = play_games_reference(
        np.random.default_rng(4), game, [learner], sources, 15, learning, True
    )
    assert np.array_equal(fast[1], ref[1]) and fast[2] == ref[2]
    assert np.array_equal(w[0], learner.w)


# -- bad input at the door (audit P22) --------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("alpha", None, "alpha must be a real number"),
        ("alpha", "0.1", "alpha must be a real number"),
        ("alpha", 0.0, r"alpha must lie in \(0, 1\]"),
        ("gamma", True, "gamma must be a real number"),
        ("epsilon", None, "epsilon must be a real number"),
        ("epsilon", 1.01, r"epsilon must lie in \[0, 1\]"),
        ("w0", float("inf"), "w0 must be a finite real number"),
        ("w0", "0", "w0 must be a real number"),
        ("period", 2.5, "period must be an integer >= 1"),
        ("period", 0, "period must be an integer >= 1"),
    ],
)
def test_learning_config_checks_every_field(field, value, match):
    """LearningConfig refuses a field of the wrong type or range at construction."""
    with pytest.raises(ValueError, match=match):
        LearningConfig(**{field: value})


def test_learning_config_accepts_values_just_inside():
    """Near misses: alpha 1, epsilon 0, numpy numbers, period 1."""
    cfg = LearningConfig(alpha=1, gamma=np.float64(0.5), epsilon=0, w0=-1, period=np.int64(1))
    assert cfg.alpha == 1 and cfg.period == 1


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("seeds", 2.5, r"^seeds must be an integer in 1\.\.1000; got 2.5 \(float\)$"),
        ("seeds", "3", r"^seeds must be an integer in 1\.\.1000; got '3' \(str\)$"),
        ("seeds", None, r"^seeds must be an integer in 1\.\.1000; got None"),
        ("seeds", True, r"^seeds must be an integer in 1\.\.1000; got True \(bool\)$"),
        ("seeds", 0, r"^seeds must lie in 1\.\.1000 \(each seed learns both methods'.*; got 0$"),
        ("seeds", 1001, r"^seeds must lie in 1\.\.1000 \(.*\); got 1001$"),
        ("seeds", 10**9, r"^seeds must lie in 1\.\.1000 \(.*\); got 1000000000$"),
        ("eval_games", 10.0, "eval_games must be an integer >= 1"),
        ("eval_games", None, "eval_games must be an integer >= 1"),
        ("game", None, "game must be a TagConfig"),
        ("learning", {"alpha": 0.2}, "learning must be a LearningConfig"),
        ("curriculum", None, "curriculum must be a non-empty sequence of Increment"),
        ("baseline", "abc", "baseline must be a non-empty sequence of Increment"),
        ("eval_setup", (2, "yes"), "eval_setup must be a pair"),
        ("eval_setup", (3, True), "eval_setup must be a pair"),
        ("eval_setup", None, "eval_setup must be a pair"),
        ("carry_weights", "no", "carry_weights must be True or False"),
        ("carry_weights", 0, "carry_weights must be True or False"),
    ],
)
def test_tag_experiment_config_checks_every_field(field, value, match):
    """TagExperimentConfig refuses a field of the wrong type at construction, naming it."""
    with pytest.raises(ValueError, match=match):
        TagExperimentConfig(**{field: value})


def test_tag_experiment_config_accepts_values_just_inside():
    """Near misses: seeds 1 and np.int64, a list curriculum, carry_weights True."""
    cfg = TagExperimentConfig(
        seeds=np.int64(1), eval_games=1, curriculum=list(paper_curriculum()), carry_weights=True
    )
    assert cfg.seeds == 1 and isinstance(cfg.curriculum, tuple)


def test_tag_experiment_seeds_at_the_cap_are_accepted():
    """Near miss: MAX_RUNS seeds (a numpy integer too) is a valid experiment; one more is not."""
    from priorlab.checks import MAX_RUNS

    assert TagExperimentConfig(seeds=np.int64(MAX_RUNS)).seeds == MAX_RUNS
    with pytest.raises(ValueError, match=rf"^seeds must lie in 1\.\.{MAX_RUNS} "):
        TagExperimentConfig(seeds=MAX_RUNS + 1)
