"""The grid world's pictures (priorlab.envs.gridworld_draw): map, headings, worlds side by side."""

import numpy as np
import pytest

from priorlab.envs.gridworld import HEADINGS, GridWorld
from priorlab.envs.gridworld_draw import draw_heading, draw_world, figure_worlds

TINY = "#####\n#S..#\n#.#G#\n#####\n"


@pytest.fixture
def plt():
    """matplotlib's pyplot on the Agg backend; every figure closed afterwards."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_draw_world_shows_the_map_with_s_and_g(plt):
    """The axis shows the world's own RGB picture, one pixel a cell, S and G written on it."""
    world = GridWorld.from_text(TINY)
    _, ax = plt.subplots()
    draw_world(ax, world, "tiny")
    np.testing.assert_array_equal(ax.images[0].get_array(), world.render_rgb(None, cell=1))
    labels = {t.get_text(): t.get_position() for t in ax.texts}
    assert labels == {"S": (1, 1), "G": (3, 2)}
    assert ax.get_title() == "tiny"


@pytest.mark.parametrize("heading", range(8))
@pytest.mark.parametrize("centred", [False, True])
def test_draw_heading_points_along_the_orientation(plt, heading, centred):
    """The tip lies ``length`` cells from the tail along HEADINGS[heading] (y grows South)."""
    _, ax = plt.subplots()
    draw_heading(ax, 2, 1, heading, 0.8, "black", centred=centred)
    (arrow,) = ax.patches
    dx, dy = HEADINGS[heading]
    unit = np.array([dx, dy]) / np.hypot(dx, dy)
    tail = np.array([2.0, 1.0]) - (0.4 * unit if centred else 0.0)
    tip = tail + 0.8 * unit
    assert np.min(np.linalg.norm(arrow.get_xy() - tip, axis=1)) < 1e-9


def test_figure_worlds_one_panel_each_with_the_counts(plt):
    """Figs. 11 and 13 side by side: a panel per world, its free cells and pairs in the title."""
    worlds = {"10x10": GridWorld(map_name="gridworld-10x10"), "tiny": GridWorld.from_text(TINY)}
    fig = figure_worlds(worlds)
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0] == "10x10\n51 free cells, 1,224 pairs"
    assert titles[1].startswith("tiny\n5 free cells")
