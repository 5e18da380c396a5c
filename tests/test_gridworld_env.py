"""The oriented grid world of Sec. 4.2.2: Gymnasium conformance, map parsing, counts, the model."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import priorlab  # noqa: F401  (registers the environments)
from priorlab.envs.gridworld import CCW, CW, FWD, GridWorld, homing_map_text, parse_map

TINY = """
#####
#S..#
#.#G#
#####
"""


def test_check_env_direct_and_through_make():
    """The env passes check_env, built directly and through gymnasium.make with a map option."""
    check_env(GridWorld(map_name="gridworld-10x10", render_mode="rgb_array"))
    env = gymnasium.make("priorlab/GridWorld-v0", map_text=TINY, render_mode="ansi")
    check_env(env.unwrapped)
    env = gymnasium.make("priorlab/GridWorld-v0", map_name="gridworld-25x25")
    assert env.unwrapped.n_states == 25 * 25 * 8
    env.close()


@pytest.mark.parametrize(
    ("name", "free", "pairs", "states"),
    [
        ("gridworld-10x10", 51, 1224, 800),
        ("gridworld-25x25", 406, 9744, 5000),
        ("alt-10x10", 51, 1224, 800),
        ("alt-25x25", 406, 9744, 5000),
    ],
)
def test_map_counts_match_the_paper(name, free, pairs, states):
    """Sec. 4.2.3: 51 / 406 free cells, 1,224 / 9,744 reachable state-action pairs."""
    world = GridWorld(map_name=name)
    assert world.n_states == states
    assert world.free_cells == free
    assert world.reachable_pairs() == pairs


@pytest.mark.parametrize("size", ["10x10", "25x25"])
def test_obstacles_matter_and_homing_worlds_fit(size):
    """Avoiding obstacles costs steps; the homing world is the map without interior obstacles."""
    world = GridWorld(map_name=f"gridworld-{size}")
    homing = GridWorld(map_name=f"homing-{size}")
    assert homing.map_text == homing_map_text(world.map_text)
    assert (homing.start_cell, homing.goal_cell) == (world.start_cell, world.goal_cell)
    assert world.optimal_path_length() > homing.optimal_path_length()
    assert homing.blocked[1:-1, 1:-1].sum() == 0


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("#####\n#S.x#\n#..G#\n#####\n", "row 1, column 3"),
        ("#####\n#S..#\n#..G\n#####\n", "row 2"),
        ("#####\n#S.S#\n#..G#\n#####\n", "exactly one S"),
        ("#####\n#...#\n#..G#\n#####\n", "exactly one S"),
        ("#####\n#S..#\n#...#\n#####\n", "exactly one G"),
        ("#####\n#S#.#\n###G#\n#####\n", "cannot be reached"),
        ("\n\n", "empty"),
    ],
)
def test_bad_maps_say_where(text, where):
    """Unknown characters, ragged rows, S/G counts and an unreachable goal name the place."""
    with pytest.raises(ValueError, match=where):
        GridWorld.from_text(text)


def test_from_file_and_missing_file(tmp_path):
    """A map file loads; a missing one or a bad one says which file."""
    path = tmp_path / "m.txt"
    path.write_text(TINY, encoding="utf-8")
    assert GridWorld.from_file(path).free_cells == 5
    with pytest.raises(ValueError, match="does not exist"):
        GridWorld.from_file(tmp_path / "nope.txt")
    path.write_text("#S?G#\n", encoding="utf-8")
    with pytest.raises(ValueError, match="m.txt"):
        GridWorld.from_file(path)


def test_parse_map_reports_cells():
    """parse_map returns obstacles and the (x, y) cells of S and G."""
    blocked, start, goal = parse_map(TINY)
    assert blocked.shape == (4, 5)
    assert start == (1, 1) and goal == (3, 2)


def test_model_arrays_agree_with_step():
    """next_state, reward and terminal are exactly what step() does, state by state."""
    world = GridWorld(map_name="gridworld-10x10")
    m = world.model
    for s in np.flatnonzero(m.free):
        for a in range(3):
            world._state = int(s)
            s2, r, terminated, truncated, _ = world.step(a)
            assert (s2, r, terminated, truncated) == (
                m.next_state[s, a],
                m.reward[s, a],
                m.terminal[s, a],
                False,
            )


def test_hand_checked_moves():
    """Turns cycle the 8 orientations; FWD into a wall is -1 and stays; entering G is +1, ends."""
    world = GridWorld.from_text(TINY)
    s = world.encode(1, 1, 0)  # at S facing N: a wall ahead
    assert world.model.next_state[s, FWD] == s and world.model.reward[s, FWD] == -1
    assert world.decode(world.model.next_state[s, CW]) == (1, 1, 1)
    assert world.decode(world.model.next_state[s, CCW]) == (1, 1, 7)
    s = world.encode(2, 1, 3)  # facing SE toward G at (3, 2)
    assert world.model.reward[s, FWD] == 1 and world.model.terminal[s, FWD]
    assert world.optimal_path_length() == 5  # CW, CW (facing E), FWD, CW (SE), FWD
    assert world.distance_to_goal()[world.encode(2, 1, 3)] == 1


def test_corner_option_blocks_diagonals_between_obstacles():
    """With diagonal_past_corners=False a diagonal move past a blocked corner is a strike."""
    text = "#####\n#S..#\n#.#.#\n#..G#\n#####\n"
    s_open = GridWorld.from_text(text)
    s_closed = GridWorld.from_text(text, diagonal_past_corners=False)
    s = s_open.encode(2, 1, 3)  # SE from (2,1) to (3,2) passes the obstacle at (2,2)
    assert s_open.model.reward[s, FWD] == 0
    assert s_closed.model.reward[s, FWD] == -1


def test_options_checked_and_start_orientation():
    """Bad options raise ValueError; the start orientation is a parameter."""
    assert GridWorld.from_text(TINY, start_orientation="E").decode(
        GridWorld.from_text(TINY, start_orientation="E").start_state
    ) == (1, 1, 2)
    bad = ({"start_orientation": "UP"}, {"start_orientation": 9}, {"max_episode_steps": 0})
    for kwargs in (*bad, {"render_mode": "human"}):
        with pytest.raises(ValueError):
            GridWorld.from_text(TINY, **kwargs)


def test_truncation_and_renders():
    """max_episode_steps truncates; ansi draws the agent, rgb_array is an image."""
    world = GridWorld.from_text(TINY, max_episode_steps=2, render_mode="ansi")
    world.reset(seed=0)
    assert world.step(CW)[3] is False
    assert world.step(CW)[3] is True
    assert "↗" not in world.render() and "→" in world.render()
    img = GridWorld.from_text(TINY, render_mode="rgb_array")
    img.reset()
    frame = img.render()
    assert frame.shape == (4 * 12, 5 * 12, 3) and frame.dtype == np.uint8


@pytest.mark.parametrize(
    "name", ["../../../etc/passwd", "../maps/gridworld-10x10", "/etc/hostname", "", "nonsense", 3]
)
def test_map_name_is_a_shipped_name_never_a_path(name):
    """A map name that is a path (or no map's name) is refused; nothing outside data/maps/ loads."""
    with pytest.raises(ValueError, match="unknown map"):
        GridWorld(map_name=name)
