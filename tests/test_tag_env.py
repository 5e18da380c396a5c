"""Tests of the tag game (Sec. 4.1): geometry, sensor bins, reward rules, Gymnasium conformance."""

import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import priorlab  # noqa: F401  (registers the environments)
from priorlab.envs.tag import (
    ABSENT,
    NONE,
    OUT,
    SCORED,
    TAGGED,
    TagConfig,
    TagGame,
    advance,
    game_outcome,
    object_code,
    ring_of,
    sense,
    state_index,
    wedge_of,
)

EDGES = TagConfig().edges_array()


def _game(**kw):
    env = TagGame(**kw)
    env.reset(seed=0)
    return env


def _place(env, runners, defender=(0.0, 0.0)):
    env.runners[:] = np.asarray(runners, dtype=float)
    env.defender[:] = defender


@pytest.mark.parametrize(
    ("d", "ring"), [(0.0, 0), (1.49, 0), (1.5, 1), (2.2, 2), (3.9, 4), (7.99, 6), (8.0, 7), (50, 7)]
)
def test_ring_of_hand_distances(d, ring):
    """Rings: 0 below the first edge, +1 at each edge reached, 7 beyond the last."""
    assert ring_of(d, EDGES) == ring


@pytest.mark.parametrize(
    ("dx", "dy", "wedge"),
    [
        (1, 0, 0),
        (1, 1, 1),
        (0, 1, 2),
        (-1, 0, 4),
        (-1, -1e-9, 4),
        (0, -1, 6),
        (1, -1, 7),
        (math.cos(math.radians(22.4)), math.sin(math.radians(22.4)), 0),
        (math.cos(math.radians(22.6)), math.sin(math.radians(22.6)), 1),
        (math.cos(math.radians(-22.6)), math.sin(math.radians(-22.6)), 7),
    ],
)
def test_wedge_of_hand_bearings(dx, dy, wedge):
    """Wedge k is centred on k * 45 degrees (east = 0, counter-clockwise), 45 degrees wide."""
    assert wedge_of(dx, dy, 8) == wedge


def test_sense_hand_placed_objects():
    """Runner at (3, 4): goal 5 m away at 233 deg; Defender 2 m due north; other Runner east."""
    runners = np.array([[3.0, 4.0], [9.0, 4.0]])
    out = np.zeros(3, dtype=np.int64)
    sense(runners, np.array([3.0, 6.0]), True, 0, EDGES, 8, out)
    assert out.tolist() == [5 * 8 + 5, 6 * 8 + 0, 2 * 8 + 2]
    assert state_index(out) == (45 * 64 + 48) * 64 + 18
    one = np.array([[3.0, 4.0]])
    sense(one, np.zeros(2), False, 0, EDGES, 8, out)
    assert out.tolist() == [45, ABSENT, ABSENT]


def test_object_code_is_ring_times_8_plus_wedge():
    """Every one of the 64 bins is reachable and codes are ring * 8 + wedge."""
    radii = [0.5, 1.7, 2.2, 2.7, 3.5, 5.0, 7.0, 9.0]
    codes = {
        object_code(r * math.cos(k * math.pi / 4), r * math.sin(k * math.pi / 4), EDGES, 8)
        for r in radii
        for k in range(8)
    }
    assert codes == set(range(64))


def test_state_index_rejects_absent_objects():
    """A state number exists only when all three objects are present."""
    with pytest.raises(ValueError, match="three present objects"):
        state_index([1, ABSENT, 2])


def test_tag_radius():
    """Within 1 m of the Defender after its move is a tag (-1); 1.4 m is not."""
    env = _game(n_runners=1)
    _place(env, [[6.0, 0.0]], (5.45, 0.0))  # Runner -> (7, 0); Defender -> (6.05, 0): 0.95 m
    _, _, terminated, _, info = env.step(np.array([0]))
    assert terminated and info["outcomes"].tolist() == [TAGGED]
    assert info["rewards"].tolist() == [-1.0]
    env = _game(n_runners=1)
    _place(env, [[6.0, 0.0]], (5.0, 0.0))  # Defender -> (5.6, 0): 1.4 m
    _, _, terminated, _, info = env.step(np.array([0]))
    assert not terminated and info["rewards"].tolist() == [0.0]


def test_goal_radius_and_scoring_beats_tagging():
    """Within the goal radius is a score (+1), even with the Defender next to the goal."""
    env = _game(n_runners=1)
    _place(env, [[1.9, 0.0]], (0.0, 0.5))  # Runner -> (0.9, 0): scored, though 1 m from Defender
    _, reward, terminated, _, info = env.step(np.array([4]))
    assert terminated and info["outcomes"].tolist() == [SCORED] and reward == 1.0
    env = _game(n_runners=1, defender=False)
    _place(env, [[2.1, 0.0]])  # -> (1.1, 0): not yet
    _, _, terminated, _, info = env.step(np.array([4]))
    assert not terminated and info["outcomes"].tolist() == [NONE]


def test_out_of_bounds_is_strictly_beyond_10_m():
    """Farther than 10 m from the goal is out (-1); exactly 10 m is not."""
    env = _game(n_runners=1, defender=False)
    _place(env, [[9.0, 0.0]])
    _, _, terminated, _, info = env.step(np.array([0]))  # -> (10, 0)
    assert not terminated and info["rewards"].tolist() == [0.0]
    _, _, terminated, _, info = env.step(np.array([0]))  # -> (11, 0)
    assert terminated and info["outcomes"].tolist() == [OUT] and info["rewards"].tolist() == [-1.0]


def test_rewards_are_not_shared():
    """When one Runner is tagged the game ends; the other Runner gets 0, not -1."""
    env = _game()
    _place(env, [[6.0, 0.0], [-6.0, 0.0]], (5.45, 0.0))
    _, reward, terminated, _, info = env.step(np.array([0, 4]))
    assert terminated
    assert info["outcomes"].tolist() == [TAGGED, NONE]
    assert info["rewards"].tolist() == [-1.0, 0.0] and reward == -1.0
    assert game_outcome(info["outcomes"]) == TAGGED


def test_defender_chases_the_runner_closest_to_the_goal():
    """The Defender moves defender_step straight at the Runner nearest the goal."""
    runners = np.array([[0.0, 8.0], [5.0, 0.0]])
    defender = np.zeros(2)
    outcome = np.zeros(2, dtype=np.int64)
    c = TagConfig()
    advance(runners, defender, True, np.array([2, 2]), 1.0, 0.6, 1.0, 1.0, 10.0, 8, outcome)
    # after the Runners' moves: (0, 9) and (5, 1); the second is closer
    target = np.array([5.0, 1.0])
    assert np.allclose(defender, c.defender_step * target / np.linalg.norm(target))


def test_game_outcome_precedence():
    """A game in which one Runner scores counts as scored, whatever the other did."""
    assert game_outcome(np.array([TAGGED, SCORED])) == SCORED
    assert game_outcome(np.array([OUT, TAGGED])) == TAGGED
    assert game_outcome(np.array([NONE, NONE])) == NONE


def test_time_cap_truncates_as_a_draw():
    """At max_time the game is truncated, not terminated, with all rewards 0."""
    env = _game(n_runners=1, defender=False, max_time=2.0)
    _place(env, [[5.0, 0.0]])
    env.step(np.array([0]))
    _, reward, terminated, truncated, info = env.step(np.array([4]))
    assert truncated and not terminated and reward == 0.0 and info["time"] == 2.0


def test_reset_starts_on_the_circle_with_the_defender_on_the_goal():
    """Runners start start_radius from the goal at random bearings; the Defender on the goal."""
    env = TagGame()
    obs, info = env.reset(seed=3)
    assert np.allclose(np.hypot(*env.runners.T), 10.0)
    assert env.defender.tolist() == [0.0, 0.0] and info["time"] == 0.0
    assert obs.shape == (2, 3) and env.observation_space.contains(obs)


@pytest.mark.parametrize("kw", [{}, {"n_runners": 1}, {"n_runners": 1, "defender": False}])
def test_check_env_via_gymnasium_make(kw):
    """Every game setup of the curriculum passes Gymnasium's check_env, rendering included."""
    env = gymnasium.make("priorlab/TagGame-v0", render_mode="rgb_array", **kw)
    check_env(env.unwrapped)
    assert env.unwrapped.render().ndim == 3


@pytest.mark.parametrize(
    "kw",
    [
        {"n_runners": 3},
        {"defender": 1},
        {"tag_radius": -1.0},
        {"start_radius": 12.0},
        {"goal_radius": 10.0},
        {"ring_edges": (1.0, 2.0)},
        {"ring_edges": (1.0, 3.0, 2.0, 4.0, 5.0, 6.0, 7.0)},
        {"n_wedges": 6},
    ],
)
def test_bad_config_is_refused(kw):
    """Bad parameters raise ValueError at the door."""
    with pytest.raises(ValueError):
        TagConfig(**kw)


def test_bad_arguments_are_refused():
    """Unknown overrides, render modes and bad actions raise ValueError."""
    with pytest.raises(ValueError, match="unknown TagConfig"):
        TagGame(speed=3)
    with pytest.raises(ValueError, match="render_mode"):
        TagGame(render_mode="human")
    env = _game()
    with pytest.raises(ValueError, match="one per Runner"):
        env.step(np.array([0]))
    with pytest.raises(ValueError, match="integers in 0..7"):
        env.step(np.array([0, 8]))


def test_env_draws_its_arena():
    """render draws the arena with envs.tag_draw alone: boundary, goal, tag disc, the players."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from priorlab.envs.tag_draw import draw_arena

    env = _game()
    fig = draw_arena(env.config, env.runners, env.defender, legend=True)
    ax = fig.axes[0]
    labels = ax.get_legend_handles_labels()[1]
    assert labels == [
        "10 m boundary",
        "goal (radius 1 m)",
        "Runner 1",
        "Runner 2",
        "tag disc (radius 1 m)",
        "Defender",
    ]
    assert ax.get_xlim() == (-11.0, 11.0) and ax.get_aspect() == 1.0
    plt.close(fig)
    image = TagGame(render_mode="rgb_array").render()
    assert image.dtype == np.uint8 and image.shape[2] == 3
    assert TagGame().render() is None  # no render mode, no image


def test_sensor_drawing_names_each_objects_bin():
    """The sensor figure's legend gives each object's (ring, wedge) as the sensor reports it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from priorlab.envs.tag_draw import draw_sensor

    config = TagConfig()
    fig = draw_sensor(config, (4.0, 3.0), {"goal": (0.0, 0.0), "defender": (4.0, 4.0)})
    labels = fig.axes[0].get_legend_handles_labels()[1]
    goal = object_code(-4.0, -3.0, EDGES, 8)  # 5 m away, south-west
    assert labels[1] == f"goal: ring {goal // 8}, wedge {goal % 8}" == "goal: ring 5, wedge 5"
    assert labels[2] == "defender: ring 0, wedge 2"  # 1 m due north
    plt.close(fig)


@pytest.mark.parametrize(
    "action",
    [[1, 2], (1, 2), [np.int64(1), np.uint8(2)], [np.array(1), 2], np.array([1, 2]),
     np.array([1, 2], dtype=np.uint8), np.array([1, 2], dtype=np.int32)],
)  # fmt: skip
def test_every_valid_action_type_steps_like_an_int_array(action):
    """Lists, tuples and integer arrays of per-Runner actions all play the same step."""
    env = _game()
    expected = env.step(np.array([1, 2]))
    env = _game()
    obs, reward, terminated, truncated, info = env.step(action)
    np.testing.assert_array_equal(obs, expected[0])
    assert (reward, terminated, truncated) == expected[1:4]
    np.testing.assert_array_equal(info["rewards"], expected[4]["rewards"])


@pytest.mark.parametrize(
    ("action", "problem"),
    [([True, 0], "integers in 0..7"), ([1.0, 2], "integers in 0..7"), (["1", 2], "integers"),
     ([None, 2], "integers"), ([1, 8], "integers in 0..7"), (np.array([True, False]), "integers"),
     (np.array([1.0, 2.0]), "integers"), (np.array([-1, 2]), "integers in 0..7"),
     ([1, 2, 3], "one per Runner"), (np.array([[1, 2]]), "one per Runner"),
     (3, "one per Runner"), (None, "one per Runner")],
)  # fmt: skip
def test_invalid_actions_are_refused_naming_value_and_range(action, problem):
    """Bools, floats, strings, None, wrong shapes and out-of-range actions raise ValueError."""
    env = _game()
    with pytest.raises(ValueError, match=problem):
        env.step(action)


def test_one_runner_takes_a_single_action_by_the_same_rule():
    """With one Runner an int, numpy integer, 0-d array or one-item list all work; True fails."""
    results = []
    for action in (3, np.int64(3), np.array(3), [3], np.array([3])):
        env = _game(n_runners=1)
        results.append(env.step(action)[0])
    for obs in results[1:]:
        np.testing.assert_array_equal(obs, results[0])
    for bad in (True, np.bool_(True), 3.0, np.array(3.0), 8):
        with pytest.raises(ValueError, match=r"actions must be integers in 0\.\.7; got"):
            _game(n_runners=1).step(bad)
