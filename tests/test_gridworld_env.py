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


def _room(width, height):
    """A walled room map of ``width`` x ``height`` cells, S top left and G bottom right."""
    rows = ["#" * width] + ["#" + "." * (width - 2) + "#" for _ in range(height - 2)]
    rows[1] = "#S" + "." * (width - 3) + "#"
    rows.append("#" * width)
    rows[-2] = "#" + "." * (width - 3) + "G#"
    return "\n".join(rows) + "\n"


def test_map_at_the_cell_cap_builds_and_one_cell_over_is_refused(tmp_path):
    """MAX_MAP_CELLS cells build, as text and as a file; one more cell is refused, saying why."""
    from priorlab.envs.gridworld import MAX_MAP_CELLS

    assert MAX_MAP_CELLS == 100 * 250 == 25_000
    world = GridWorld(map_text=_room(100, 250))
    assert (world.width, world.height) == (100, 250)
    path = tmp_path / "cap.txt"
    path.write_text(_room(250, 100), encoding="utf-8")
    assert GridWorld.from_file(path).n_states == MAX_MAP_CELLS * 8
    over = _room(23, 1087)  # 25,001 cells
    with pytest.raises(ValueError, match=r"23 x 1087 = 25,001 cells.*MAX_MAP_CELLS = 25,000"):
        GridWorld(map_text=over)
    with pytest.raises(ValueError, match="MAX_MAP_CELLS"):
        parse_map(over)
    path.write_text(over, encoding="utf-8")
    with pytest.raises(ValueError, match=r"cap\.txt: the map is 23 x 1087"):
        GridWorld.from_file(path)


def test_the_cell_cap_counts_the_widest_row_and_refuses_a_huge_map_at_once():
    """A 1000x1000 map, or one long row on a small map, is refused before any model is built."""
    with pytest.raises(ValueError, match=r"1000 x 1000 = 1,000,000 cells"):
        GridWorld(map_text=_room(1000, 1000))
    ragged = TINY + "." * 30_000 + "\n"
    with pytest.raises(ValueError, match=r"30000 x 5 = 150,000 cells"):
        GridWorld.from_text(ragged)


def test_map_file_at_the_byte_cap_loads_and_one_byte_over_is_refused_unread(tmp_path):
    """A file of exactly MAX_MAP_BYTES (blank-line padding) loads; one byte more is refused."""
    from priorlab.envs.gridworld import MAX_MAP_BYTES

    body = TINY.encode("utf-8")
    pad = MAX_MAP_BYTES - 2 * len(body)
    path = tmp_path / "big.txt"
    path.write_bytes(b"\n" * (pad // 2) + body + b" " * len(body) + b"\n" * (pad - pad // 2))
    assert path.stat().st_size == MAX_MAP_BYTES
    assert GridWorld.from_file(path).free_cells == 5
    path.write_bytes(path.read_bytes() + b"\n")
    with pytest.raises(ValueError, match=r"big\.txt is 262,145 bytes.*MAX_MAP_BYTES = 262,144"):
        GridWorld.from_file(path)


def test_map_paths_that_are_not_files_are_named_not_called_missing(tmp_path):
    """A folder, a FIFO, a dangling link and a link loop each get their own reason."""
    import os

    folder = tmp_path / "folder"
    folder.mkdir()
    dangling = tmp_path / "dangling.txt"
    dangling.symlink_to(tmp_path / "gone.txt")
    loop = tmp_path / "loop.txt"
    loop.symlink_to(loop)
    cases = [(folder, "is a folder"), (dangling, "dangling symbolic link"), (loop, "loop.txt: ")]
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "fifo.txt"
        os.mkfifo(fifo)  # opening it would block: the check must refuse it unopened
        cases.append((fifo, "FIFO"))
    for path, reason in cases:
        with pytest.raises(ValueError, match=reason) as info:
            GridWorld.from_file(path)
        assert "does not exist" not in str(info.value) and str(path) in str(info.value)
    with pytest.raises(ValueError, match="nope.txt does not exist"):
        GridWorld.from_file(tmp_path / "nope.txt")


def test_a_leading_bom_is_accepted_and_one_elsewhere_is_named(tmp_path):
    """A UTF-8 BOM at the start is ignored (file and text); elsewhere it is named with its cell."""
    path = tmp_path / "bom.txt"
    path.write_text(TINY.lstrip(), encoding="utf-8-sig")
    assert path.read_bytes().startswith(b"\xef\xbb\xbf")
    world = GridWorld.from_file(path)
    assert world.map_text == TINY.lstrip() and world.free_cells == 5
    assert GridWorld.from_text("\ufeff" + TINY).render_text() == GridWorld(TINY).render_text()
    with pytest.raises(ValueError, match=r"row 1, column 2: a byte-order mark \(U\+FEFF\)"):
        GridWorld.from_text("#####\n#S\ufeff.#\n#.#G#\n#####\n")
    path.write_text("\n\ufeff" + TINY.lstrip(), encoding="utf-8")
    with pytest.raises(ValueError, match=r"bom\.txt: row 0, column 0: a byte-order mark"):
        GridWorld.from_file(path)


def test_a_tab_inside_a_row_is_named_not_a_length_mismatch(tmp_path):
    """A tab is reported with its row and column, not as a row of the wrong length."""
    with pytest.raises(ValueError, match="row 1, column 2: a tab; maps use one character per"):
        GridWorld.from_text("#####\n#S\t#\n#.#G#\n#####\n")
    path = tmp_path / "tab.txt"
    path.write_text("\t#####\n#S..#\n#.#G#\n#####\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"tab\.txt: row 0, column 0: a tab"):
        GridWorld.from_file(path)
    assert GridWorld.from_text("#####\t\n#S..#\n#.#G#\n#####\n").free_cells == 5  # trailing


def test_map_files_with_crlf_and_bad_bytes(tmp_path):
    """CRLF line ends load to the same map text as LF; a non-UTF-8 file says so and where."""
    path = tmp_path / "crlf.txt"
    path.write_bytes(TINY.encode("utf-8").replace(b"\n", b"\r\n"))
    assert GridWorld.from_file(path).map_text == TINY
    path.write_bytes(b"#####\n#S\xff.#\n")
    with pytest.raises(ValueError, match=r"crlf\.txt is not UTF-8 text \(byte 8 is 0xff\)"):
        GridWorld.from_file(path)


@pytest.mark.parametrize(
    "action", [1, np.int64(1), np.int32(1), np.uint8(1), np.array(1), np.array(1, dtype=np.int8)]
)
def test_every_valid_action_type_steps_like_an_int(action):
    """An int, a numpy integer scalar and a 0-d integer array give exactly what int 1 gives."""
    world = GridWorld.from_text(TINY)
    world.reset(seed=0)
    expected = world.step(1)
    world.reset(seed=0)
    assert world.step(action) == expected


@pytest.mark.parametrize(
    "action",
    [True, False, np.bool_(True), 1.0, np.float64(1.0), "1", None, np.array([1]),
     np.array(1.0), np.array(True), -1, 3, np.int64(3), np.array(3)],
)  # fmt: skip
def test_invalid_actions_are_refused_naming_value_and_range(action):
    """Bools, floats, strings, None, shaped arrays and out-of-range values raise ValueError."""
    world = GridWorld.from_text(TINY)
    world.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be 0 \(FWD\), 1 \(CW\) or 2 \(CCW\); got"):
        world.step(action)
    assert world.state == world.start_state


# -- bad input at the door (audit P13, P14, P23/P24 map half) ---------------------------------


@pytest.mark.parametrize("steps", [2.7, True, "5", float("inf"), float("nan"), 0, -1, np.True_])
def test_max_episode_steps_must_be_a_positive_integer_or_none(steps):
    """2.7, True, '5', inf and nan are refused by name (not truncated, not an OverflowError)."""
    with pytest.raises(ValueError, match="max_episode_steps must be"):
        GridWorld(map_text=TINY, max_episode_steps=steps)


@pytest.mark.parametrize("steps", [None, 1, np.int64(5)])
def test_max_episode_steps_just_inside_is_accepted(steps):
    """Near misses: None, 1 and a numpy integer are accepted."""
    env = GridWorld(map_text=TINY, max_episode_steps=steps)
    assert env.max_episode_steps == (None if steps is None else int(steps))


@pytest.mark.parametrize("value", ["no", 0, 1, None])
def test_diagonal_past_corners_must_be_a_bool(value):
    """'no' is not True and 0/1 are not bools: refused, naming the option."""
    with pytest.raises(ValueError, match="diagonal_past_corners must be True or False"):
        GridWorld(map_text=TINY, diagonal_past_corners=value)


def test_diagonal_past_corners_accepts_bools():
    """Near miss: True, False and np.bool_ are accepted."""
    for value in (True, False, np.False_):
        assert GridWorld(map_text=TINY, diagonal_past_corners=value).diagonal_past_corners is bool(
            value
        )


def test_state_methods_refuse_states_out_of_range():
    """render_text, decode and steps_from refuse -1 (not the last state) and n_states."""
    env = GridWorld(map_text=TINY)
    n = env.n_states
    for bad in (-1, n, 10**9, 2.0, True, "3"):
        with pytest.raises(ValueError, match="state must be an integer >= 0 and < 160"):
            env.render_text(bad)
        with pytest.raises(ValueError, match="s must be an integer >= 0 and < 160"):
            env.decode(bad)
        with pytest.raises(ValueError, match="state must be an integer >= 0 and < 160"):
            env.steps_from(bad)
        with pytest.raises(ValueError, match="state must be an integer >= 0 and < 160"):
            env.render_rgb(bad)
    assert env.decode(n - 1) == (4, 3, 7) and env.decode(np.int64(0)) == (0, 0, 0)
    assert env.steps_from(env.start_state)[env.start_state] == 0
    assert env.render_text(0).startswith("↑")


def test_render_rgb_cell_is_bounded():
    """cell must be an integer in 1..MAX_RENDER_CELL, checked before the image is allocated."""
    from priorlab.envs.gridworld import MAX_RENDER_CELL

    env = GridWorld(map_text=TINY)
    for bad in (-3, 0, MAX_RENDER_CELL + 1, 20000, 12.0, True):
        with pytest.raises(ValueError, match="cell must be an integer >= 1 and < 33"):
            env.render_rgb(env.start_state, cell=bad)
    assert env.render_rgb(env.start_state, cell=MAX_RENDER_CELL).shape == (4 * 32, 5 * 32, 3)
    assert env.render_rgb(None, cell=1).shape == (4, 5, 3)


@pytest.mark.parametrize("path", [None, 3, b"map.txt"])
def test_from_file_refuses_what_is_not_a_path(path):
    """from_file(None), a number or bytes: a ValueError, not a TypeError."""
    with pytest.raises(ValueError, match="path must be a"):
        GridWorld.from_file(path)


def test_from_file_refuses_an_empty_path(tmp_path):
    """'' is not 'the current folder': the message says the path is empty."""
    with pytest.raises(ValueError, match="path is empty"):
        GridWorld.from_file("")
    (tmp_path / "m.txt").write_text(TINY, encoding="utf-8")
    assert GridWorld.from_file(str(tmp_path / "m.txt")).n_states == 160


@pytest.mark.parametrize(
    ("char", "name"),
    [
        ("\x0c", "a form feed"),
        ("\x0b", "a vertical tab"),
        ("\u2028", "a line separator"),
        ("\x85", "a next-line character NEL"),
        ("\u2029", "a paragraph separator"),
        ("\x1c", "a file separator"),
    ],
)
def test_line_break_characters_inside_a_row_are_named(char, name):
    """A form feed, VT, U+2028 or NEL inside a row is named with its row and column."""
    text = f"#####\n#S{char}..#\n#..G#\n#####\n"
    with pytest.raises(ValueError, match=f"row 1, column 2: {name}"):
        parse_map(text)
    with pytest.raises(ValueError, match=f"row 1, column 2: {name}"):
        GridWorld(map_text=text)


def test_real_line_ends_still_split_rows():
    """Near miss: LF, CRLF and CR end rows as before, and a unit separator is just unknown."""
    for end in ("\n", "\r\n", "\r"):
        blocked, start, goal = parse_map(end.join(["#####", "#S..#", "#..G#", "#####"]) + end)
        assert blocked.shape == (4, 5) and start == (1, 1) and goal == (3, 2)
    with pytest.raises(ValueError, match="unknown character"):
        parse_map("#####\n#S\x1f.#\n#..G#\n#####\n")


def test_encode_and_is_blocked_check_their_cells():
    """encode(-1, 0, 0) is refused (not -8); is_blocked(1.5, 1) is a ValueError, not IndexError."""
    world = GridWorld()
    assert world.encode(1, 2, 3) == (2 * world.width + 1) * 8 + 3
    assert world.decode(world.encode(np.int64(1), 2, 3)) == (1, 2, 3)
    for args, name in (
        ((-1, 0, 0), "x"),
        ((world.width, 0, 0), "x"),
        ((0, world.height, 0), "y"),
        ((0, 0, 8), "o"),
        ((0, 0, -1), "o"),
        ((1.0, 0, 0), "x"),
        ((True, 0, 0), "x"),
    ):
        with pytest.raises(ValueError, match=f"^{name} must be an integer"):
            world.encode(*args)
    assert world.is_blocked(-1, 0) and world.is_blocked(0, world.height)  # outside: the wall
    assert world.is_blocked(np.int64(0), np.int32(0))
    for args, name in (((1.5, 1), "x"), ((1, 1.5), "y"), ((None, 1), "x"), ((1, True), "y")):
        with pytest.raises(ValueError, match=f"^{name} must be an integer"):
            world.is_blocked(*args)
