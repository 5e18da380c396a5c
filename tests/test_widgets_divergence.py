"""Tests of notebook 02's widget body (priorlab.widgets.divergence)."""

import pytest

from priorlab.widgets.divergence import show_weight_trajectories


def test_show_weight_trajectories_draws_and_judges(capsys):
    """The widget's body returns the figure and a verdict that follows the expected rate."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, verdict = show_weight_trajectories(0.0, 0.01, 0.99, steps=100)
    assert len(fig.axes) == 2 and "grows without bound" in verdict
    assert verdict in capsys.readouterr().out
    _, verdict = show_weight_trajectories(1.0, 0.01, 0.99, steps=100)
    assert "stays bounded" in verdict and "+0.00e+00" in verdict
    _, verdict = show_weight_trajectories(0.0, 0.01, 0.85, steps=100)
    assert "stays bounded" in verdict  # gamma <= 45/51: even off-policy is stable
    with pytest.raises(ValueError, match="beta"):
        show_weight_trajectories(1.5, 0.01, 0.99)
    plt.close("all")
