"""Tests of notebook 03's widget bodies (priorlab.widgets.tag), the runs replaced by a tiny one."""

import pandas as pd
import pytest

from priorlab.experiments import tag
from priorlab.experiments.tag import (
    Increment,
    TagExperimentConfig,
    paper_curriculum,
    tabula_rasa_curriculum,
)
from priorlab.widgets.tag import WIDGET_PERIODS, curriculum_widget


@pytest.fixture(scope="module", name="rows")
def tiny_rows() -> pd.DataFrame:
    """A tiny real run: one learning game per increment, 3 seeds of 5 evaluation games."""
    config = TagExperimentConfig(
        curriculum=paper_curriculum(scale=0.0),
        baseline=tabula_rasa_curriculum(scale=0.0),
        eval_games=5,
        seeds=3,
    )
    return tag.run_experiment(config, seed=3)


@pytest.fixture
def agg():
    """Draw off-screen."""
    import matplotlib

    matplotlib.use("Agg")


def test_curriculum_widget_builds_and_runs_the_moved_curriculum(monkeypatch, capsys, agg, rows):
    """The box has three sliders, the rest of the games and a Run button; Run uses the sliders."""
    pytest.importorskip("ipywidgets")
    calls = []

    def fake(curriculum, period, seeds, eval_games, seed, game=None, learning=None):
        calls.append((tuple(curriculum), period, seeds, eval_games, seed))
        assert game is None and learning is None  # the notebook's settings, passed through
        return rows

    monkeypatch.setattr(tag, "compare_curriculum", fake)
    box = curriculum_widget(seeds=3, eval_games=10, seed=tag.EXPLORATION_BASE_SEED)
    controls, _ = box.children
    solo, vs_defender, period = controls.children[0].children
    rest, button = controls.children[1].children
    assert period.options == WIDGET_PERIODS and period.value == 25
    assert calls == [(paper_curriculum(), 25, 3, 10, tag.EXPLORATION_BASE_SEED)]
    assert "2,000" in rest.value
    vs_defender.value = 0
    assert "3,900" in rest.value
    period.value = 5
    button.click()
    assert calls[-1][:2] == ((Increment(1, False, 100), Increment(2, True, 3900)), 5)
    out = capsys.readouterr().out
    assert "learned once in" in out and "learned, evaluated and drawn in" in out


def test_curriculum_widget_refuses_a_curriculum_without_the_target_task(
    monkeypatch, capsys, agg, rows
):
    """Sliders that leave no games for two Runners say so and run nothing."""
    pytest.importorskip("ipywidgets")
    calls = []
    monkeypatch.setattr(tag, "compare_curriculum", lambda *a, **k: calls.append(a) or rows)
    box = curriculum_widget(seeds=3, eval_games=10)
    controls, _ = box.children
    solo, vs_defender, _ = controls.children[0].children
    _, button = controls.children[1].children
    solo.value, vs_defender.value = 1000, 3000
    button.click()
    assert len(calls) == 1  # only the run on creation
    assert "Not run" in capsys.readouterr().out


def test_curriculum_widget_passes_the_notebooks_game_and_learning(monkeypatch, agg, rows):
    """The settings cell's game and learning reach every run; the period slider starts at its."""
    pytest.importorskip("ipywidgets")
    from priorlab.envs.tag import TagConfig

    seen = []

    def fake(curriculum, period, seeds, eval_games, seed, game=None, learning=None):
        seen.append((period, game, learning))
        return rows

    monkeypatch.setattr(tag, "compare_curriculum", fake)
    game, learning = TagConfig(defender_speed=0.7), tag.LearningConfig(period=7)
    box = curriculum_widget(seeds=2, eval_games=10, game=game, learning=learning)
    period = box.children[0].children[0].children[2]
    assert period.value == 7 and 7 in period.options
    assert seen == [(7, game, learning)]
