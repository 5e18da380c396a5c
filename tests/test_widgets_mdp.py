"""Tests of priorlab.widgets.mdp: notebook 01's slider callback learns, draws and prints."""

from priorlab.experiments.mdp import QLearningConfig, run_controllers
from priorlab.widgets.mdp import show_q_learning


def test_show_q_learning_is_one_run_per_controller(capsys):
    """The widget shows the runs that run_controllers makes, and prints each final error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = show_q_learning(gamma=0.9, alpha=1.0, alpha_decay=0.6, steps=500, seed=3)
    config = QLearningConfig(gamma=0.9, alpha=1.0, alpha_decay=0.6, steps=500, every=100)
    assert curves.equals(run_controllers(config, runs=1, seed=3))
    assert plt.gcf().axes[0].get_title() == "gamma=0.90, alpha=1.00/n^0.6"
    printed = capsys.readouterr().out
    assert printed.startswith("final max|Q - Q*|:") and "on-policy" in printed
    plt.close("all")


def test_show_q_learning_keeps_the_notebooks_other_settings():
    """A config with another epsilon: the sliders set four fields, the run keeps epsilon."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mine = QLearningConfig(epsilon=0.5, episode_steps=20)
    curves = show_q_learning(0.9, 1.0, 0.6, steps=500, seed=3, config=mine)
    expected = QLearningConfig(
        gamma=0.9, alpha=1.0, alpha_decay=0.6, steps=500, every=100, epsilon=0.5, episode_steps=20
    )
    assert curves.equals(run_controllers(expected, runs=1, seed=3))
    assert not curves.equals(show_q_learning(0.9, 1.0, 0.6, steps=500, seed=3))
    plt.close("all")
