"""The grid-world skills of Sec. 4.2.2: OA on hand-drawn neighbourhoods, GH learned and saved."""

import json
import pickle
import sys
import zipfile
from fractions import Fraction

import numpy as np
import pytest

from priorlab.envs.gridworld import GridWorld
from priorlab.experiments.gridworld import GridConfig, kernel, learn_goal_homing, optimal_values
from priorlab.jit import compiled
from priorlab.skills import GoalHoming, ObstacleAvoidance, load_skill
from priorlab.skills.gridworld import boltzmann_distribution, oa_rule, softmax

# Each formula on both forms: the readable function and its compiled twin (priorlab.jit).
FORMS = {"ids": ["readable", "compiled"]}
OA_RULE = pytest.mark.parametrize("rule", [oa_rule, compiled(oa_rule)], **FORMS)
_BOLTZMANN = compiled(boltzmann_distribution)
BOLTZMANN = pytest.mark.parametrize("boltzmann", [boltzmann_distribution, _BOLTZMANN], **FORMS)

# occupied[k]: the neighbour k steps clockwise from the heading (0 ahead, 4 behind)
FREE = [False] * 8


def occ(*blocked):
    """Eight readings with the given relative directions occupied."""
    return [k in blocked for k in range(8)]


@pytest.mark.parametrize(
    ("reading", "expected"),
    [
        (FREE, [1.0, 0.0, 0.0]),  # nothing ahead: FWD
        (occ(4, 5, 6), [1.0, 0.0, 0.0]),  # obstacles behind do not matter
        (occ(0, 7), [0.0, 1.0, 0.0]),  # ahead-right free (k=1): CW
        (occ(0, 1), [0.0, 0.0, 1.0]),  # ahead-left free (k=7): CCW
        (occ(0), [0.0, 0.5, 0.5]),  # both diagonals free: tie
        (occ(0, 1, 2, 7), [0.0, 0.0, 1.0]),  # right side blocked to k=2, left free at k=6
        (occ(0, 1, 7, 6), [0.0, 1.0, 0.0]),  # nearest free is right at k=2
        (occ(0, 1, 2, 3, 5, 6, 7), [0.0, 0.5, 0.5]),  # only behind is free: tie
        ([True] * 8, [0.0, 0.5, 0.5]),  # boxed in: tie (our choice)
    ],
)
@OA_RULE
def test_oa_rule_on_hand_drawn_neighbourhoods(rule, reading, expected):
    """FWD when free ahead, else turn toward the nearest free neighbour; ties 1/2 each."""
    np.testing.assert_array_equal(rule(np.array(reading)), expected)


@OA_RULE
def test_oa_rule_checks_its_input(rule):
    """A reading that is not 8 values is refused."""
    with pytest.raises(ValueError, match="8 neighbour"):
        rule(np.array([False] * 7))
    with pytest.raises(ValueError, match="8 neighbour"):
        oa_rule([False] * 9)  # the readable form also takes a list


@BOLTZMANN
def test_boltzmann_row_by_hand(boltzmann):
    """Q = (0, ln 2, 0), T = 1: exp(Q / T) = (1, 2, 1), p = (1/4, 1/2, 1/4); so too 2Q at T = 2."""
    q = np.array([0.0, np.log(2.0), 0.0])
    np.testing.assert_allclose(boltzmann(q, 1.0), [0.25, 0.5, 0.25])
    out = np.empty(3)
    assert boltzmann(2.0 * q, 2.0, out) is None  # only Q / T matters
    np.testing.assert_allclose(out, [0.25, 0.5, 0.25])


def test_boltzmann_forms_and_softmax_agree_bit_for_bit():
    """The compiled row, the readable row and softmax over a table give the same bits."""
    q = np.random.default_rng(0).normal(size=(50, 3))
    table = softmax(q, 0.3)
    for s in range(50):
        np.testing.assert_array_equal(boltzmann_distribution(q[s], 0.3), table[s])
        np.testing.assert_array_equal(_BOLTZMANN(q[s], 0.3), table[s])


def test_oa_sensor_in_a_world():
    """In a drawn world the sensor reads the map relative to the heading."""
    world = GridWorld.from_text("#####\n#S..#\n#..G#\n#####\n")
    oa = ObstacleAvoidance(world)
    s = world.encode(1, 1, 0)  # facing N into the wall; NE blocked, E free (k=2), W blocked
    assert oa.sensor(s).tolist() == [True, True, False, False, False, True, True, True]
    np.testing.assert_array_equal(oa(s), [0.0, 1.0, 0.0])
    table = oa.table()
    assert table.shape == (world.n_states, 3)
    np.testing.assert_allclose(table.sum(axis=1), 1.0)
    with pytest.raises(ValueError):
        oa.probabilities(world.n_states)


def test_softmax_is_a_weak_preference_at_temperature_one():
    """Sec. 4.2.2's Boltzmann distribution: close Q-values give nearly uniform probabilities."""
    p = softmax(np.array([0.5, 0.45, 0.45]), 1.0)
    np.testing.assert_allclose(p.sum(), 1.0)
    assert p[0] == pytest.approx(1.05127 / 3.05127, abs=1e-4)  # e^0.05 / (e^0.05 + 2)
    assert softmax(np.array([0.5, 0.45, 0.45]), 0.01)[0] > 0.98  # sharp at T = 0.01


@pytest.fixture(scope="module")
def homing():
    """A small homing world and GH learned on it."""
    world = GridWorld.from_text("#######\n#....G#\n#.....#\n#S....#\n#######\n")
    return world, learn_goal_homing(world, np.random.default_rng(3), GridConfig())


def test_goal_homing_is_optimal_from_the_start(homing):
    """GH training stops once every greedy path from S is a shortest path."""
    world, gh = homing
    dist = world.distance_to_goal()
    m = world.model
    assert kernel.greedy_is_optimal(
        gh.q, m.next_state, m.terminal, dist, m.start, optimal_values(dist, 0.9), True
    )
    s, steps = m.start, 0
    while True:
        a = int(np.argmax(gh.q[s]))
        steps += 1
        if m.terminal[s, a]:
            break
        s = int(m.next_state[s, a])
    assert steps == world.optimal_path_length()
    assert gh.metadata["learning_steps"] > 0
    np.testing.assert_allclose(gh(m.start), softmax(gh.q[m.start], 1.0))


def test_save_load_round_trip(homing, tmp_path):
    """A saved skill loads with the same table, temperature and metadata."""
    _, gh = homing
    path = gh.with_temperature(0.5).save(tmp_path / "gh")
    assert path.suffix == ".npz"
    back = load_skill(path)
    np.testing.assert_array_equal(back.q, gh.q)
    assert back.temperature == 0.5
    assert back.metadata == json.loads(json.dumps(gh.metadata))


def test_truncated_and_foreign_files_are_refused(homing, tmp_path):
    """Truncated, non-npz, foreign npz and missing files raise ValueError, not deep tracebacks."""
    _, gh = homing
    path = gh.save(tmp_path / "gh.npz")
    data = path.read_bytes()
    cut = tmp_path / "cut.npz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="cut.npz"):
        load_skill(cut)
    text = tmp_path / "text.npz"
    text.write_text("hello", encoding="utf-8")
    with pytest.raises(ValueError, match="text.npz"):
        load_skill(text)
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(ValueError, match="not a priorlab skill"):
        load_skill(other)
    with pytest.raises(ValueError, match="missing.npz cannot be read: no such file"):
        load_skill(tmp_path / "missing.npz")


def test_crafted_pickle_file_is_refused(tmp_path):
    """An .npz holding pickled objects is refused (allow_pickle=False), never unpickled."""
    evil = tmp_path / "evil.npz"
    with zipfile.ZipFile(evil, "w") as z:
        with z.open("q.npy", "w") as f:
            np.lib.format.write_array(f, np.array([{"boom": 1}], dtype=object), allow_pickle=True)
        with z.open("header.npy", "w") as f:
            np.lib.format.write_array(f, np.array(json.dumps({"format": "priorlab-skill"})))
    with pytest.raises(ValueError, match="evil.npz"):
        load_skill(evil)
    raw = tmp_path / "raw.npz"
    raw.write_bytes(pickle.dumps({"q": 1}))
    with pytest.raises(ValueError, match="raw.npz"):
        load_skill(raw)


def test_goal_homing_checks_its_table():
    """Wrong shapes, non-finite values and bad temperatures are refused."""
    with pytest.raises(ValueError, match="shape"):
        GoalHoming(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="finite"):
        GoalHoming(np.full((4, 3), np.nan))
    with pytest.raises(ValueError, match="temperature"):
        GoalHoming(np.zeros((4, 3)), temperature=0.0)


@pytest.mark.parametrize(
    "temperature",
    [None, "1.0", [1.0], True, np.True_, 1 + 0j, np.nan, np.inf, -np.inf, 0, 0.0, -1.0, 10**400],
    ids=repr,
)
def test_goal_homing_refuses_a_bad_temperature(temperature):
    """None, strings, lists, bools, complex, non-finite and non-positive temperatures: refused."""
    gh = GoalHoming(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="temperature must be a"):
        GoalHoming(np.zeros((2, 3)), temperature=temperature)
    with pytest.raises(ValueError, match="temperature must be a"):
        gh.with_temperature(temperature)


def test_goal_homing_accepts_real_temperatures():
    """Ints, numpy floats and fractions are real numbers; the stored temperature is a float."""
    for temperature in (2, np.float32(0.5), np.int64(3), Fraction(1, 4)):
        gh = GoalHoming(np.array([[0.5, 0.45, 0.45]]), temperature=temperature)
        assert type(gh.temperature) is float and gh.temperature == float(temperature)


def test_a_temperature_too_small_for_the_table_is_refused():
    """T = 1e-320 makes Q/T overflow and the Boltzmann rows NaN: refused, at the door."""
    q = np.array([[0.5, 0.45, 0.45]])
    with np.errstate(all="ignore"):
        assert np.isnan(softmax(q, 1e-320)).any()  # what the check prevents
    with pytest.raises(ValueError, match="too small for this Q-table"):
        GoalHoming(q, temperature=1e-320)
    with pytest.raises(ValueError, match="too small for this Q-table"):
        GoalHoming(q).with_temperature(1e-320)
    tiny = GoalHoming(np.zeros((2, 3)), temperature=1e-320)  # Q/T = 0: rows are uniform
    np.testing.assert_array_equal(tiny.table(), np.full((2, 3), 1 / 3))


def test_the_temperature_bound_near_miss():
    """Largest Q = float max: T = 1 keeps Q/T finite (rows finite); one ulp below 1 is refused."""
    big = sys.float_info.max
    q = np.array([[big, 0.0, -big], [-big, 0.0, 0.0]])
    with np.errstate(over="ignore"):  # -max - max = -inf inside a row; exp(-inf) = 0
        table = GoalHoming(q, temperature=1.0).table()
    assert np.all(np.isfinite(table))
    np.testing.assert_array_equal(table.sum(axis=1), 1.0)
    with pytest.raises(ValueError, match="too small"):
        GoalHoming(q, temperature=np.nextafter(1.0, 0.0))


@pytest.mark.parametrize(
    "q",
    [
        np.zeros((2, 3), dtype=complex),
        np.ones((2, 3), dtype=bool),
        [["0.5", "1", "2"]],
        np.array([[None, 0, 0]], dtype=object),
        np.zeros((2, 3), dtype="datetime64[s]"),
    ],
    ids=lambda q: str(np.asarray(q).dtype),
)
def test_goal_homing_refuses_a_table_that_is_not_real_numbers(q):
    """Complex (imaginary part dropped), bool, strings, objects, dates: refused, not converted."""
    with pytest.raises(ValueError, match="q must hold real numbers"):
        GoalHoming(q)


def test_goal_homing_table_and_metadata_checks():
    """Integer tables are converted to float; ragged tables and list metadata are refused."""
    gh = GoalHoming(np.array([[1, 2, 3]]))
    assert gh.q.dtype == np.float64 and gh.q.tolist() == [[1.0, 2.0, 3.0]]
    with pytest.raises(ValueError, match="q must"):
        GoalHoming([[1.0, 2.0, 3.0], [1.0]])
    with pytest.raises(ValueError, match="metadata must be a dict"):
        GoalHoming(np.zeros((1, 3)), metadata=[("a", 1)])


def test_save_refuses_metadata_that_is_not_json(tmp_path):
    """Metadata that JSON cannot hold is refused by name before a file is written."""
    with pytest.raises(ValueError, match="metadata is not JSON"):
        GoalHoming(np.zeros((1, 3)), metadata={"rng": object()}).save(tmp_path / "gh.npz")
    assert not (tmp_path / "gh.npz").exists()
