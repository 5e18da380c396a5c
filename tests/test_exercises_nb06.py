"""Notebook 06: the reference solutions pass their checkers; wrong answers fail.

Each reference solution is read from the instructor notebook; the wrong answers are near misses,
neighbouring quantities, trivial answers and wrong types.
"""

from pathlib import Path

import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.exercises import nb06 as check
from priorlab.exercises.nb06 import bad_advice, cliff_walking
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "06-beyond-the-paper.ipynb"
CONFIG = gw.GridConfig()
#: Question 1 graded on the first 4 of the 10 runs of the 25x25 world (same streams), for speed.
FEW_WORLDS = ab.paper_worlds(runs=4)
UP, RIGHT, DOWN, LEFT = 0, 1, 2, 3
GARBAGE = [None, Ellipsis, "0.5", True, False, float("nan"), {"a": 1}, object()]


def safe_path(obs):
    """The notebook's safe CliffWalking skill (17 steps)."""
    row, col = divmod(int(obs), 12)
    if col == 11:
        return DOWN
    return UP if row > 0 else RIGHT


def solve(k: int, **names) -> dict:
    """Run the reference solution of question ``k`` in a namespace holding ``names``."""
    namespace = {"np": np, "ab": ab, "gw": gw, "check": check, **names}
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), namespace)  # our own notebook's code
    return namespace


@pytest.fixture(scope="module")
def givens():
    """The givens of questions 2 and 3."""
    return check.adaptive_step_givens()


@pytest.fixture(scope="module")
def weights_after(givens):
    """The reference answer of question 2."""
    return solve(2, givens=givens)["weights_after"]


def _ok(capsys, verdict: bool) -> bool:
    out = capsys.readouterr().out
    assert out.startswith(("Correct!", "Not yet:")), out
    return verdict


# --- question 1 ---------------------------------------------------------------------------------


def test_q1_solution_passes(capsys):
    """The reference prediction (AVOID) is right on the recomputed runs."""
    answer = solve(1)["prediction_1"]
    assert _ok(capsys, check.q1(answer, CONFIG, FEW_WORLDS)) is True


@pytest.mark.parametrize("answer", ["WALL", "GH-WRONG", "TRA", "avoid the goal", 3, *GARBAGE])
def test_q1_wrong_answers_fail(capsys, answer):
    """The cheaper bad skills, a non-bad condition, near strings and garbage fail."""
    assert _ok(capsys, check.q1(answer, CONFIG, FEW_WORLDS)) is False


def test_q1_reads_the_answer_leniently(capsys):
    """Case and spaces do not matter."""
    assert _ok(capsys, check.q1(" avoid ", CONFIG, FEW_WORLDS)) is True


@pytest.mark.parametrize(
    ("config", "worlds", "hint"),
    [
        ("not a config", FEW_WORLDS, "GridConfig"),
        ({"gamma": 0.9}, FEW_WORLDS, "GridConfig"),
        (CONFIG, FEW_WORLDS[:1], "25x25"),
        (CONFIG, "worlds", "25x25"),
    ],
)
def test_q1_and_q4_refuse_a_bad_config_or_worlds_with_a_hint(capsys, config, worlds, hint):
    """A wrong config or worlds argument is not replaced by the defaults: a hint and False."""
    assert check.q1("AVOID", config, worlds) is False
    assert hint in capsys.readouterr().out
    assert check.q4(44, config, worlds) is False
    assert hint in capsys.readouterr().out


# --- questions 2 and 3 --------------------------------------------------------------------------


def test_q2_solution_passes(capsys, weights_after):
    """The reference weights pass."""
    assert _ok(capsys, check.q2(weights_after)) is True


def test_q2_accepts_numpy_numbers(capsys, weights_after):
    """An array, numpy scalars and 0-d arrays are numbers."""
    assert _ok(capsys, check.q2(np.array(weights_after))) is True
    assert _ok(capsys, check.q2([np.array(w) for w in weights_after])) is True
    assert _ok(capsys, check.q2(tuple(np.float64(w) for w in weights_after))) is True


def test_q2_and_q3_give_a_set_a_specific_hint(capsys):
    """A set has no order: the hint says so."""
    assert check.q2({1.0, 0.717, 0.43}) is False
    assert "set" in capsys.readouterr().out
    assert check.q3({0.461, 0.328}) is False
    assert "set" in capsys.readouterr().out
    assert check.q2(np.array(0.717)) is False
    assert "single number" in capsys.readouterr().out


def test_q2_solution_agrees_with_the_library(weights_after):
    """The by-hand arithmetic of the solution is the library's rule."""
    np.testing.assert_allclose(weights_after, bad_advice._weights_truth(), atol=1e-12)


@pytest.mark.parametrize(
    "answer",
    [
        (1.0, 0.855, 0.72),  # the weights before the step
        (1.0, 1.0, 1.0),  # the fixed weights
        (1.0, 0.767, 0.576),  # l updated, g not
        (1.0, 0.855 * 0.984, 0.72 * 0.747),  # g updated, l not
        (1.0, 0.717, 0.432),  # a near miss (0.002 off)
        (0.717, 0.43, 1.0),  # the right numbers in the wrong order
        (1.0, 0.717),  # too short
        [1.0, 0.717, "0.43"],
        [True, 0.717, 0.43],
        [1.0, 0.717, float("nan")],
        *GARBAGE,
    ],
)
def test_q2_wrong_answers_fail(capsys, answer):
    """Weights before the step, half-updated ones, a near miss, a permutation, bad types fail."""
    assert _ok(capsys, check.q2(answer)) is False


def test_q3_solution_passes(capsys, givens, weights_after):
    """The reference strike probabilities pass."""
    answer = solve(3, givens=givens, weights_after=weights_after)["p_strike"]
    assert _ok(capsys, check.q3(answer)) is True


@pytest.mark.parametrize(
    "answer",
    [
        (0.328, 0.461),  # swapped
        (0.461, 0.407),  # adaptive with the weights before the step
        (1 / 3, 1 / 3),  # uniform
        (0.461, 0.330),  # a near miss
        (0.461, 1.0),  # WALL's own probability
        (0.461,),
        ["0.461", "0.328"],
        *GARBAGE,
    ],
)
def test_q3_wrong_answers_fail(capsys, answer):
    """Swapped, stale, uniform, near-miss and WALL-only answers, and bad types fail."""
    assert _ok(capsys, check.q3(answer)) is False


# --- question 4 ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def setups():
    """The 25x25 setup the notebook's question 4 uses (learned once, copied)."""
    return {"25x25": ab.prepare_world_cached(ab.paper_worlds()[1], CONFIG, 0, 1)[0]}


def test_q4_solution_passes(capsys, setups):
    """The reference path length passes."""
    names = {"setups": setups, "config": CONFIG, "by_name": {c.name: c for c in ab.CONDITIONS}}
    answer = solve(4, **names)["shaped_length"]
    assert _ok(capsys, check.q4(answer, CONFIG, ab.paper_worlds())) is True


def test_q4_accepts_numpy_whole_numbers(capsys):
    """np.int64 and a 0-d array count as the whole number they hold."""
    assert _ok(capsys, check.q4(np.int64(44), CONFIG, ab.paper_worlds())) is True
    assert _ok(capsys, check.q4(np.array(44.0), CONFIG, ab.paper_worlds())) is True
    assert _ok(capsys, check.q4(np.array([44]), CONFIG, ab.paper_worlds())) is False


@pytest.mark.parametrize("answer", [33, 14, 43, 45, 1000, 0, 44.5, "44", *GARBAGE])
def test_q4_wrong_answers_fail(capsys, answer):
    """The task's shortest path (33), 10x10's (14), near misses, a cap, fractions, types."""
    assert _ok(capsys, check.q4(answer, CONFIG, ab.paper_worlds())) is False


# --- question 5 ---------------------------------------------------------------------------------


def test_q5_solution_passes(capsys):
    """The reference edge-path skill passes."""
    names = {"safe_path": safe_path, "UP": UP, "RIGHT": RIGHT, "DOWN": DOWN, "LEFT": LEFT}
    assert _ok(capsys, check.q5(solve(5, **names)["edge_path"])) is True


def _raises(obs):
    raise RuntimeError("no")


def _edge_but_jumps(obs):
    """Right along row 2 but DOWN one column early: falls off the cliff."""
    row, col = divmod(int(obs), 12)
    if row == 3:
        return UP
    return DOWN if col >= 10 else RIGHT


@pytest.mark.parametrize(
    "skill",
    [
        safe_path,  # the 17-step path
        _edge_but_jumps,
        lambda obs: RIGHT,  # falls at once
        lambda obs: DOWN,  # never leaves the start
        lambda obs: True,
        lambda obs: 4,
        lambda obs: "UP",
        lambda obs: np.array([0.25, 0.25, 0.25, 0.25]),
        _raises,
        3,
        *GARBAGE,
    ],
)
def test_q5_wrong_skills_fail(capsys, skill):
    """The safe path, skills that fall, loop, raise or return non-actions fail."""
    assert _ok(capsys, check.q5(skill)) is False


def test_q5_accepts_numpy_actions(capsys):
    """A skill returning np.int64 or 0-d arrays is a skill."""
    assert _ok(capsys, check.q5(lambda obs: np.array(cliff_walking._edge_path(obs)))) is True
    assert _ok(capsys, check.q5(lambda obs: np.int64(cliff_walking._edge_path(obs)))) is True


@pytest.mark.parametrize("skill", [safe_path, _edge_but_jumps, _raises, None, 3, "edge"])
def test_the_edge_path_note_is_printed_unless_the_skill_is_right(capsys, skill):
    """The note tells a student whose edge_path is not yet right what the "edge" rows show."""
    assert check.edge_path_note(skill) is False
    assert capsys.readouterr().out.startswith("Note: your edge_path is not yet")


def test_the_edge_path_note_is_silent_for_the_edge_path(capsys):
    """Nothing is printed for a right edge_path."""
    assert check.edge_path_note(cliff_walking._edge_path) is True
    assert capsys.readouterr().out == ""


# --- question 6 ---------------------------------------------------------------------------------


def test_q6_solution_passes(capsys):
    """The reference prediction (safe) is right on the recomputed runs, and says what was run."""
    assert check.q6(solve(6)["prediction_6"], 4) is True
    out = capsys.readouterr().out
    assert out.startswith("Correct! Recomputed with the reference safe and edge paths")
    assert "4 seeds" in out


@pytest.mark.parametrize("seeds", [0, 21, 2.5, "4", None, True])
def test_q6_refuses_bad_seeds_with_a_hint(capsys, seeds):
    """The number of runs must be the notebook's whole number; no silent default."""
    assert check.q6("safe", seeds) is False
    assert "number of CliffWalking runs" in capsys.readouterr().out


@pytest.mark.parametrize("answer", ["edge", "both", "safe path", 1, *GARBAGE])
def test_q6_wrong_answers_fail(capsys, answer):
    """The other skill, other strings and garbage fail."""
    assert _ok(capsys, check.q6(answer)) is False


def test_q6_truth_is_the_notebooks_experiment():
    """The checker's numbers are the first 10 episodes of the library's longer, full runs."""
    frame = ab.cliff_walking_comparison(cliff_walking._edge_path, episodes=20, seeds=2)
    first = frame[(frame["agent"] == "fixed 1:1") & (frame["episode"] < 10)]["return"].mean()
    assert cliff_walking._early_returns(2)["edge"] == pytest.approx(first, abs=1e-12)


def test_the_reference_skills_are_what_the_questions_say(capsys):
    """The checker's safe path is the notebook's, and its edge path answers question 5."""
    assert all(cliff_walking._safe_path(s) == safe_path(s) for s in range(48))
    assert check.q5(cliff_walking._edge_path) is True
    capsys.readouterr()
