"""Notebook 04's widget (priorlab.widgets.gridworld): built, run on creation, rerun on a move."""

import numpy as np
import pytest

from priorlab.experiments import gridworld as gw

SMALL = "#######\n#S..#.#\n#..#..#\n#....G#\n#######\n"


@pytest.fixture(scope="module")
def small():
    """The small world prepared (GH learned) with the default config."""
    return gw.prepare(SMALL, None, gw.GridConfig(), np.random.default_rng(0))


def test_widget_builds_runs_and_reruns_on_a_move(small, monkeypatch, capsys):
    """The TRA and SBA run once, SBA* on creation and again on each move; zero weights refused."""
    pytest.importorskip("ipywidgets")
    import matplotlib

    matplotlib.use("Agg")
    from priorlab.widgets import gridworld as widget

    calls = []
    real = widget.run_variant

    def recording(setup, weights, temperature, use_oa, use_gh, *args):
        calls.append((tuple(weights), temperature, use_oa, use_gh))
        return real(setup, weights, temperature, use_oa, use_gh, *args)

    monkeypatch.setattr(widget, "run_variant", recording)
    box = widget.skill_mixing_widget(small, runs=2, budget=3_000)
    controls, _ = box.children
    w0, w_oa, w_gh, temperature = controls.children[0].children
    use_oa, use_gh = controls.children[1].children
    assert all(c.continuous_update is False for c in (w0, w_oa, w_gh, temperature))
    assert calls == [
        ((1.0, 1.0, 1.0), 1.0, False, False),  # the TRA
        ((1.0, 1.0, 1.0), 1.0, True, True),  # the default SBA
        ((1.0, 1.0, 1.0), 1.0, True, True),  # SBA* as the sliders start
    ]
    w0.value = 2.0
    use_gh.value = False
    assert calls[-2:] == [((2.0, 1.0, 1.0), 1.0, True, True), ((2.0, 1.0, 1.0), 1.0, True, False)]
    out = capsys.readouterr().out
    assert out.count("censored mean:") == 3 and "SBA*" in out
    w0.value = 0.0
    w_oa.value = 0.0
    assert "cannot run this mixture" in capsys.readouterr().out


def test_widget_runs_with_the_notebooks_config(small, monkeypatch):
    """Every run of the widget (TRA, SBA, SBA*) gets the config it was given."""
    pytest.importorskip("ipywidgets")
    import matplotlib

    matplotlib.use("Agg")
    from priorlab.widgets import gridworld as widget

    configs = []
    real = widget.run_variant

    def recording(*args):
        configs.append(args[-1])
        return real(*args)

    monkeypatch.setattr(widget, "run_variant", recording)
    mine = gw.GridConfig(rule_epsilon=0.3)
    widget.skill_mixing_widget(small, runs=2, budget=3_000, config=mine)
    assert len(configs) == 3 and all(c is mine for c in configs)
