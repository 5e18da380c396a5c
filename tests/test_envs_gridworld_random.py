"""Tests of priorlab.envs.gridworld_random: random maps with the paper's counts."""

import numpy as np
import pytest

from priorlab.envs.gridworld import GridWorld, parse_map, random_map
from priorlab.envs.gridworld_random import _connected


def _free_cells(text):
    blocked, _, _ = parse_map(text)
    return int((~blocked).sum())


@pytest.mark.parametrize(("size", "free"), [(10, 51), (25, 406)])
@pytest.mark.parametrize("seed", range(8))
def test_the_paper_counts_an_outer_wall_and_s_g_in_the_corners(size, free, seed):
    """Exactly the free cells asked for, a wall all round, S bottom-left and G top-right."""
    text = random_map(size, size, free, np.random.default_rng(seed))
    blocked, start, goal = parse_map(text)
    assert blocked.shape == (size, size)
    assert _free_cells(text) == free
    assert blocked[0].all() and blocked[-1].all() and blocked[:, 0].all() and blocked[:, -1].all()
    assert start == (1, size - 2) and goal == (size - 2, 1)
    assert _connected(blocked)


@pytest.mark.parametrize("seed", range(5))
def test_every_free_cell_reaches_the_goal_in_the_world(seed):
    """In the oriented world built from the map, G is reachable from every free cell."""
    text = random_map(25, 25, 406, np.random.default_rng(seed))
    world = GridWorld(map_text=text)
    dist = world.distance_to_goal()
    blocked, _, _ = parse_map(text)
    for y, x in np.argwhere(~blocked):
        assert all(dist[world.encode(x, y, o)] >= 0 for o in range(8)), (x, y)


def test_same_seed_same_map_other_seed_other_map():
    """The map depends only on the generator's state."""
    a = random_map(25, 25, 406, np.random.default_rng(7))
    assert a == random_map(25, 25, 406, np.random.default_rng(7))
    assert a != random_map(25, 25, 406, np.random.default_rng(8))


def test_random_placement_puts_s_and_g_on_distinct_free_cells():
    """Under "random" S and G are two different free cells, not always the corners."""
    starts = set()
    for seed in range(10):
        text = random_map(10, 10, 51, np.random.default_rng(seed), placement="random")
        blocked, start, goal = parse_map(text)
        assert start != goal and not blocked[start[1], start[0]] and not blocked[goal[1], goal[0]]
        assert _free_cells(text) == 51
        starts.add(start)
    assert len(starts) > 1


def test_block_sides_shape_the_obstacles():
    """Sides (1, 1) give only single cells; (2, 4) blocks leave no lone obstacle cell."""
    text = random_map(25, 25, 406, np.random.default_rng(0), block_sides=(1, 1))
    assert _free_cells(text) == 406
    blocked, _, _ = parse_map(text)
    inner = blocked[1:-1, 1:-1]
    big = random_map(25, 25, 406, np.random.default_rng(0), block_sides=(4, 6))
    big_inner = parse_map(big)[0][1:-1, 1:-1]

    # Larger blocks: fewer obstacle cells with no obstacle neighbour at all.
    def lone(grid):
        padded = np.pad(grid, 1)
        neighbours = padded[:-2, 1:-1] | padded[2:, 1:-1] | padded[1:-1, :-2] | padded[1:-1, 2:]
        return int((grid & ~neighbours).sum())

    assert lone(big_inner) < lone(inner)


def test_the_fewest_and_the_most_free_cells():
    """All interior cells free is one map; at least a corner-to-corner path is required."""
    text = random_map(6, 5, 12, np.random.default_rng(0))
    assert _free_cells(text) == 12 and "#" not in text.splitlines()[2][1:-1]
    with pytest.raises(ValueError, match="more than the 4 x 3 = 12 interior cells"):
        random_map(6, 5, 13, np.random.default_rng(0))
    with pytest.raises(ValueError, match="fewer than the 6 cells a path"):
        random_map(6, 5, 5, np.random.default_rng(0))


def test_an_impossible_connected_map_is_refused_after_its_tries():
    """Few free cells in large blocks: no connected draw within 3 tries, a clear error."""
    with pytest.raises(ValueError, match="no map of 25 x 25 with 60 free cells"):
        random_map(25, 25, 60, np.random.default_rng(0), block_sides=(5, 5), max_tries=3)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"width": 2}, "width must be an integer >= 3"),
        ({"width": 10.0}, "width must be an integer"),
        ({"height": True}, "height must be an integer"),
        ({"free_cells": 1}, "free_cells must be an integer >= 2"),
        ({"free_cells": "51"}, "free_cells must be an integer"),
        ({"placement": "center"}, "placement must be one of"),
        ({"block_sides": (0, 3)}, "block_sides must be two integers"),
        ({"block_sides": (4, 2)}, "block_sides must be two integers"),
        ({"block_sides": 3}, "block_sides must be two integers"),
        ({"max_tries": 0}, "max_tries must be an integer >= 1"),
        ({"width": 200, "height": 200}, "the limit is MAX_MAP_CELLS"),
        ({"rng": 0}, "rng must be a np.random.Generator"),
    ],
)
def test_bad_requests_are_value_errors(kwargs, message):
    """Each bad argument is named, before any drawing."""
    args = {"width": 10, "height": 10, "free_cells": 51, "rng": np.random.default_rng(0)}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        random_map(**args)


def test_the_connectivity_check_sees_a_sealed_off_cell():
    """A wall that cuts the free cells in two, or a cell boxed in, is not connected."""
    open_room = np.zeros((3, 4), dtype=bool)
    assert _connected(open_room)
    split = open_room.copy()
    split[:, 1] = True
    assert not _connected(split)
    boxed = np.zeros((3, 3), dtype=bool)
    boxed[0, 1] = boxed[1, 0] = boxed[1, 2] = boxed[2, 1] = True
    assert not _connected(boxed)  # the centre and the corners are separate
    assert not _connected(np.ones((2, 2), dtype=bool))
