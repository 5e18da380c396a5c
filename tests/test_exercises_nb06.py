"""Notebook 06: the reference solutions pass their checkers; wrong answers fail, nothing raises.

Each reference solution is read from the instructor notebook and run in a namespace built from
the notebook's own import and givens cells; the wrong answers are near misses, neighbouring
quantities, the usual slips, trivial answers and wrong types. Then the variants (issue 22): each
student's solution is right for that student and wrong for nearly every other, every draw a good
question; the predictions (questions 1 and 6) recorded before their experiment and revealed by
it; no function of the checker one call away from question 5's answer; and the questions about
the stated setting checked there whatever the notebook's config (issue 23).
"""

import contextlib
import inspect
import io
from pathlib import Path

import nbformat
import numpy as np
import pandas as pd
import pytest

from priorlab.course import solution_source
from priorlab.exercises import nb06
from priorlab.exercises.nb06 import adaptive_step, bad_advice, cliff_walking, shaping
from priorlab.exercises.predictions import BOOK
from priorlab.exercises.variants import question_variant
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "06-beyond-the-paper.ipynb"
CONFIG = gw.GridConfig()
UP, RIGHT, DOWN, LEFT = 0, 1, 2, 3
GARBAGE = [None, Ellipsis, "0.5", True, False, float("nan"), {"a": 1}, object()]

#: The answer variables of each question's solution cell.
ANSWERS = {
    1: ("prediction_1",),
    2: ("weights_after",),
    3: ("p_strike",),
    4: ("shaped_length", "shaped_value"),
    5: ("edge_path",),
    6: ("prediction_6",),
}
#: The notebook's cells that define the names the solutions use: the import cell, the givens of
#: questions 2, 3 and 4, and the CliffWalking actions and safe path.
GIVENS_CELLS = ("c2ba3ace", "settings6", "worlds06", "604f6a31", "q3givens", "q4givens", "497357ab")


def _edge(obs):
    """The 13-step edge path (the notebook's solution of question 5, the test's own copy)."""
    row, col = divmod(int(obs), 12)
    if col == 11 or row < 2:
        return DOWN
    return UP if row == 3 else RIGHT


def _safe(obs):
    """The notebook's safe CliffWalking skill (17 steps)."""
    row, col = divmod(int(obs), 12)
    if col == 11:
        return DOWN
    return UP if row > 0 else RIGHT


@pytest.fixture(scope="module")
def setups():
    """The notebook's setups of both worlds (its runs share them through the library's memo)."""
    return {
        w.key: ab.prepare_world_cached(w, CONFIG, 0, i)[0] for i, w in enumerate(ab.paper_worlds())
    }


#: Every test starts with no prediction recorded and no experiment run (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("fresh_book")


def _namespace(setups, check=nb06):
    """The names the solution cells see: the notebook's imports, ``check``, the givens cells'."""
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    namespace = {}
    with contextlib.redirect_stdout(io.StringIO()):  # the givens cells print them
        for cid in GIVENS_CELLS:
            source = cells[cid].source.replace("%matplotlib inline", "")
            if cid == "c2ba3ace":  # the import cell binds the unbound checker: bind it after
                exec(source, namespace)
                namespace["check"] = check
            else:
                exec(source, namespace)
    namespace["setups"] = setups
    return namespace


def _reference(k, setups, check=nb06):
    """The answers of question ``k``'s solution cell, run in the notebook's namespace."""
    namespace = _namespace(setups, check)
    if k == 3:  # question 3's solution uses question 2's rule (its function)
        exec(solution_source(NOTEBOOK, "q2-answer"), namespace)
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), namespace)  # our own notebook's code
    return tuple(namespace[name] for name in ANSWERS[k])


def _raw(k):
    """Question ``k``'s checker on answer values (what the grader calls; no prediction book)."""
    return getattr(nb06, f"q{k}").question.check


def _ok(capsys, verdict: bool) -> bool:
    out = capsys.readouterr().out
    assert out.startswith(("Correct!", "Not yet:")), out
    return verdict


# --- the published questions: solutions pass, stubs and wrong answers fail ----------------------


@pytest.mark.parametrize("k", [2, 3, 4, 5])
def test_reference_solution_passes(k, setups, capsys):
    """The solution cell's answer is accepted with a 'Correct!' verdict."""
    assert getattr(nb06, f"q{k}")(*_reference(k, setups)) is True
    assert capsys.readouterr().out.startswith("Correct!")


@pytest.mark.parametrize("k", [1, 6])
def test_reference_predictions_are_right(k, setups, capsys):
    """The reference predictions (AVOID, safe) are right on the recomputed runs."""
    assert _raw(k)(*_reference(k, setups)) is True
    assert capsys.readouterr().out.startswith("Correct!")


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5, 6])
def test_stub_is_refused(k, capsys):
    """The stub the student edition keeps (``None``) runs and scores False with a hint."""
    assert _raw(k)(*([None] * len(ANSWERS[k]))) is False
    assert capsys.readouterr().out.startswith("Not yet:")


def test_q1_and_q6_wrong_predictions_fail(capsys):
    """The other predictions, near strings and non-strings fail."""
    for answer in ["WALL", "GH-WRONG", "TRA", "avoid the goal", 3, *GARBAGE]:
        assert _ok(capsys, _raw(1)(answer)) is False
    for answer in ["edge", "both", "safe path", 1, *GARBAGE]:
        assert _ok(capsys, _raw(6)(answer)) is False
    assert _ok(capsys, _raw(1)(" avoid ")) is True  # case and spaces do not matter


def test_q2_accepts_numpy_numbers(capsys, setups):
    """An array, numpy scalars and 0-d arrays are numbers."""
    (weights,) = _reference(2, setups)
    assert _ok(capsys, nb06.q2(np.array(weights))) is True
    assert _ok(capsys, nb06.q2([np.array(w) for w in weights])) is True
    assert _ok(capsys, nb06.q2(tuple(np.float64(w) for w in weights))) is True


def test_q2_and_q3_give_a_set_a_specific_hint(capsys):
    """A set has no order: the hint says so."""
    assert nb06.q2({1.0, 0.717, 0.43}) is False
    assert "set" in capsys.readouterr().out
    assert nb06.q3({0.461, 0.328}) is False
    assert "set" in capsys.readouterr().out
    assert nb06.q2(np.array(0.717)) is False
    assert "single number" in capsys.readouterr().out


def test_q2_solution_agrees_with_the_library(setups):
    """The by-hand arithmetic of the solution is the library's rule."""
    (weights,) = _reference(2, setups)
    truth = adaptive_step._adaptive_after_step(nb06.q2_givens()).weights_at(0)
    np.testing.assert_allclose(weights, truth, atol=1e-12)


@pytest.mark.parametrize(
    ("answer", "hint"),
    [
        ((1.0, 0.855, 0.72), "before the step"),
        ((1.0, 1.0, 1.0), "fixed mixture"),
        ((1.0, 0.729, 0.576), "g_j changes too"),
        ((1.0, 0.842, 0.538), "l_j(s) changes too"),
        ((1.0, 0.717, 0.373), "clipped"),  # WALL's regret 1.531 not clipped to 1
        ((1.0, 0.767, 0.576), "with E_j"),
        ((1.0, 0.717, 0.432), "with E_j"),  # a near miss (0.002 off)
        ((0.717, 0.43, 1.0), "with E_j"),  # the right numbers in the wrong order
        ((1.0, 0.717), "3 numbers"),
        ([1.0, 0.717, "0.43"], "number"),
        ([True, 0.717, 0.43], "number"),
        ([1.0, 0.717, float("nan")], "number"),
    ],
)
def test_q2_wrong_answers_fail_with_their_hint(capsys, answer, hint):
    """Weights before the step, half-updated, unclipped, near misses, bad types: their hints."""
    assert nb06.q2(answer) is False
    out = capsys.readouterr().out
    assert out.startswith("Not yet:") and hint in out, out


@pytest.mark.parametrize(
    "answer",
    [
        (0.328, 0.461),  # swapped
        (0.461, 0.407),  # adaptive with the weights before the step
        (1 / 3, 1 / 3),  # uniform
        (0.461, 0.330),  # a near miss
        (0.461, 1.0),  # WALL's own probability
        (0.3825, 0.328),  # GH's FWD, printed in the givens
        (0.461,),
        ["0.461", "0.328"],
        *GARBAGE,
    ],
)
def test_q3_wrong_answers_fail(capsys, answer):
    """Swapped, stale, uniform, near-miss and WALL-only answers, and bad types fail."""
    assert _ok(capsys, nb06.q3(answer)) is False


def test_q4_accepts_numpy_numbers(capsys):
    """np.int64 and a 0-d array count as the whole number they hold; an array does not."""
    assert _ok(capsys, nb06.q4(np.int64(44), np.float64(0.6702))) is True
    assert _ok(capsys, nb06.q4(np.array(44.0), np.array(0.670))) is True
    assert _ok(capsys, nb06.q4(np.array([44]), 0.670)) is False


@pytest.mark.parametrize(
    ("length", "value", "hint"),
    [
        (33, 0.670, "shortest path"),  # the task's own shortest path
        (45, 0.670, "off by one"),
        (43, 0.670, "off by one"),
        (14, 0.670, "shaped_optimal_q"),  # 10x10's shortest path
        (1000, 0.670, "shaped_optimal_q"),
        (44, 0.034, "without the bonus"),  # the task's own value at S
        (44, 0.672, "max_a Q(S, a)"),  # a near miss
        (44, 0.0, "max_a Q(S, a)"),
        (44.5, 0.670, "whole number"),
        ("44", 0.670, "whole number"),
        (44, "0.670", "number"),
        (44, None, "number"),
        (None, None, "whole number"),
    ],
)
def test_q4_wrong_answers_fail_with_their_hint(capsys, length, value, hint):
    """The shortest path, off-by-one, the unshaped value, near misses and bad types: hints."""
    assert nb06.q4(length, value) is False
    out = capsys.readouterr().out
    assert out.startswith("Not yet:") and hint in out, out


@pytest.mark.parametrize("answer", GARBAGE, ids=repr)
def test_garbage_never_raises(answer, capsys):
    """Anything at all is refused with a hint, never an exception (q1 and q6 at their form)."""
    for k in range(1, 7):
        args = [answer] * len(ANSWERS[k])
        assert getattr(nb06, f"q{k}")(*args) is False
        assert capsys.readouterr().out.startswith("Not yet:"), k


# --- question 5 ---------------------------------------------------------------------------------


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
        _safe,  # the 17-step path
        _edge_but_jumps,
        lambda obs: RIGHT,  # falls at once
        lambda obs: DOWN,  # never leaves the start
        lambda obs: True,
        lambda obs: 4,
        lambda obs: "UP",
        lambda obs: np.array([0.25, 0.25, 0.25, 0.25]),
        _raises,
        3,
        np.array([_edge(s) for s in range(48)]),  # an action table is not a function
        *GARBAGE,
    ],
)
def test_q5_wrong_skills_fail(capsys, skill):
    """The safe path, skills that fall, loop, raise or return non-actions fail."""
    assert _ok(capsys, nb06.q5(skill)) is False


def test_q5_accepts_numpy_actions(capsys):
    """A skill returning np.int64 or 0-d arrays is a skill."""
    assert _ok(capsys, nb06.q5(lambda obs: np.array(_edge(obs)))) is True
    assert _ok(capsys, nb06.q5(lambda obs: np.int64(_edge(obs)))) is True


@pytest.mark.parametrize("skill", [_safe, _edge_but_jumps, _raises, None, 3, "edge"])
def test_the_edge_path_note_is_printed_unless_the_skill_is_right(capsys, skill):
    """The note tells a student whose edge_path is not yet right what the "edge" rows show."""
    assert nb06.edge_path_note(skill) is False
    assert capsys.readouterr().out.startswith("Note: your edge_path is not yet")


def test_the_edge_path_note_is_silent_for_the_edge_path(capsys):
    """Nothing is printed for a right edge_path."""
    assert nb06.edge_path_note(_edge) is True
    assert capsys.readouterr().out == ""


def _simple_calls(fn):
    """``fn`` called with no argument or one simple one, where its signature allows it."""
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return []
    required = [p for p in params if p.default is p.empty and p.kind <= p.POSITIONAL_OR_KEYWORD]
    if len(required) == 0:
        argument_lists = [(), *((a,) for a in (0, 1, 4, 36, "edge", "safe", "q5"))]
    elif len(required) == 1:
        argument_lists = [(a,) for a in (0, 1, 4, 36, 47, "edge", "safe", "q5", None)]
    else:
        return []
    out = []
    for args in argument_lists:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(Exception):
            out.append(fn(*args))
    return out


def test_no_function_of_the_checker_returns_an_answer_of_question_5(capsys):
    """No public or private function of the checker, called simply, returns a right q5 skill.

    Every function of the four checker modules is called with no argument or one simple one,
    and whatever it returns (a function, or an action table read as one) is tried as q5's
    answer. The edge path question 6 needs never leaves its computation (issue 22 C).
    """
    modules = (nb06, bad_advice, adaptive_step, shaping, cliff_walking)
    tried = 0
    for module in modules:
        for name, fn in vars(module).items():
            if not callable(fn) or isinstance(fn, type) or name in ("variant", "reveal"):
                continue
            if getattr(fn, "__module__", "").startswith("priorlab.exercises.nb06"):
                for value in _simple_calls(fn):
                    tried += 1
                    candidates = [value] if callable(value) else []
                    if isinstance(value, np.ndarray | list | tuple) and len(value) >= 37:
                        candidates.append(lambda obs, v=value: v[int(obs)])  # noqa: B023
                    for skill in candidates:
                        assert cliff_walking._edge_verdict(skill)[0] is False, name
    assert tried > 20
    assert not hasattr(cliff_walking, "_edge_path")
    capsys.readouterr()


def test_q6_truth_is_the_notebooks_experiment():
    """The checker's numbers are the first 10 episodes of the notebook's runs, with its skills.

    Its edge path (CliffWalking's optimal policy, ties toward DOWN) acts as the notebook's
    solution of question 5 wherever the agent can be; its published numbers are the notebook's.
    """
    frame = ab.cliff_walking_comparison(_edge, episodes=20, seeds=2, agents=("fixed 1:1",))
    first = frame[frame["episode"] < 10]["return"].mean()
    assert cliff_walking._early_returns(2)["edge"] == pytest.approx(first, abs=1e-12)
    means = cliff_walking._early_returns(nb06.CLIFF_SEEDS)
    assert (round(means["safe"], 1), round(means["edge"], 1)) == (-166.3, -183.2)


def test_the_checkers_safe_path_is_the_notebooks():
    """The checker's safe path is the notebook's ``safe_path``."""
    namespace = {}
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    exec(cells["497357ab"].source, namespace)
    assert all(cliff_walking._safe_path(s) == namespace["safe_path"](s) for s in range(48))


# --- predictions (issue 22 B): recorded before the experiment, revealed by it -------------------

PREDICTIONS = {1: (nb06.BAD_SKILLS, (CONFIG, ab.paper_worlds())), 6: (nb06.CLIFF_SKILLS, (4,))}


@pytest.mark.parametrize("k", [1, 6])
def test_a_prediction_is_recorded_and_tells_nothing_before_its_experiment(k, capsys):
    """Every option in the check cell before the run: recorded, never right or wrong."""
    options, context = PREDICTIONS[k]
    check = getattr(nb06, f"q{k}")
    for option in (*options, *(o.lower() for o in options)):
        assert check(option, *context) is False
        out = capsys.readouterr().out
        assert out.startswith("Prediction recorded:"), out
        assert "Correct" not in out and "Not yet" not in out, out
    for malformed in ("neither", 3, None):  # a malformed prediction gets its format hint only
        assert check(malformed, *context) is False
        out = capsys.readouterr().out
        assert out.startswith("Not yet: answer") and "recorded" not in out, out


@pytest.mark.parametrize("k", [1, 6])
def test_the_experiment_reveals_the_verdict_on_the_recorded_prediction(k, setups, capsys):
    """The run's reveal judges what was recorded; a later change is judged on the record."""
    options, context = PREDICTIONS[k]
    (right,) = _reference(k, setups)
    wrong = next(o for o in options if o != right)
    check = getattr(nb06, f"q{k}")
    check(wrong, *context)
    check(right, *context)  # the last prediction before the run counts
    capsys.readouterr()
    assert nb06.reveal(f"q{k}", *context) is True
    assert capsys.readouterr().out.startswith("Correct!")
    assert check(wrong, *context) is True  # after the run: judged on the recorded prediction
    assert "as recorded before the experiment" in capsys.readouterr().out
    BOOK.recorded.clear()
    BOOK.ran.clear()
    check(wrong, *context)
    assert nb06.reveal(f"q{k}", *context) is False
    assert capsys.readouterr().out.splitlines()[-1].startswith("Not yet:")


@pytest.mark.parametrize("k", [1, 6])
def test_a_bound_checker_records_and_reveals_under_one_key(k, setups, capsys):
    """With a student's seed, the check cell's record is the one the reveal finds."""
    options, context = PREDICTIONS[k]
    (right,) = _reference(k, setups)
    check = nb06.variant(7)
    getattr(check, f"q{k}")(right, *context)
    assert check.reveal(f"q{k}", *context) is True
    assert capsys.readouterr().out.splitlines()[-1].startswith("Correct!")


def test_a_reveal_without_a_recorded_prediction_says_so(capsys):
    """Running the experiment first: the reveal says no prediction was recorded."""
    assert nb06.reveal("q6", 4) is False
    assert "no prediction was recorded" in capsys.readouterr().out


# --- the stated setting (issue 23): the question's, whatever the notebook's config ----------------


def test_q1_is_checked_on_the_stated_setting_whatever_the_config(capsys, monkeypatch):
    """A changed config or worlds gets a note; the verdict is the stated setting's, not rerun."""
    calls = []
    original = ab.run_conditions_cached

    def spy(worlds, conditions, config, **kwargs):
        calls.append(config)
        return original(worlds, conditions, config, **kwargs)

    monkeypatch.setattr(ab, "run_conditions_cached", spy)
    assert _raw(1)("AVOID", CONFIG, ab.paper_worlds()) is True
    assert not capsys.readouterr().out.startswith("Note")
    changed = (gw.GridConfig(rule_epsilon=0.3), ab.paper_worlds(runs=4))
    for config, worlds in ((changed[0], None), (None, changed[1]), changed, ("config", "w")):
        assert _raw(1)("AVOID", config, worlds) is True
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].startswith("Note: your") and "stated setting" in lines[0], lines
        assert lines[1].startswith("Correct!")
    assert all(c == CONFIG for c in calls)


def test_q4_is_checked_on_the_stated_setting_whatever_the_config(capsys):
    """The stated setting's answer is right with a changed config, after a note."""
    assert nb06.q4(44, 0.6702, gw.GridConfig(gamma=0.95), ab.paper_worlds()) is True
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("Note: your config differs") and lines[1].startswith("Correct!")
    assert nb06.q4(44, 0.6702, CONFIG, ab.paper_worlds()) is True
    assert capsys.readouterr().out.startswith("Correct!")


def test_q6_is_checked_on_the_stated_runs_whatever_cliff_seeds(capsys):
    """Another cliff_seeds gets a note; the verdict is the stated 4 runs'."""
    for seeds in (10, 2.5, "4", True):
        assert _raw(6)("safe", seeds) is True
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].startswith("Note: your cliff_seeds") and "4 seeds" in lines[1], lines
    assert _raw(6)("safe", 4) is True
    assert capsys.readouterr().out.startswith("Correct! Recomputed")


# --- variants (issue 22 A): each student's own numbers ------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(22).integers(0, 2**56, 60)]
VARYING = (2, 3, 4)


@pytest.fixture(scope="module")
def references(setups):
    """``{(k, seed): the solution cell's answers for that student}``."""
    return {(k, s): _reference(k, setups, nb06.variant(s)) for k in VARYING for s in SEEDS}


@pytest.mark.parametrize("k", VARYING)
def test_each_variant_is_solved_by_the_notebooks_solution(k, references, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        check = nb06.variant(seed)
        assert getattr(check, f"q{k}")(*references[k, seed]) is True, (k, seed)
    capsys.readouterr()


@pytest.mark.parametrize("k", VARYING)
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, references, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(nb06.variant(b), f"q{k}")(*references[k, a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    capsys.readouterr()


def test_the_varying_questions_are_worth_half_the_points():
    """Questions 2, 3 and 4 vary: 6 of the notebook's 11 points."""
    from priorlab.course import questions

    points = {q.grade_id: q.points for q in questions(NOTEBOOK)}
    assert sum(points.values()) == 11
    assert sum(points[f"q{k}"] for k in VARYING) >= sum(points.values()) / 2


def test_variants_are_good_questions():
    """Over 100 seeds, each draw of questions 2, 3 and 4 is a good question.

    Questions 2 and 3: a state of the 10x10 world with an obstacle ahead, WALL saying FWD; the
    learner's weights stay 1 and the largest; every slip the hints name more than
    ``CLEAR_GAP`` from the truth; the strike clearly less likely after the step. Question 4: one
    of the validated settings (:func:`test_every_setting_of_question_4_is_a_good_question`).
    """
    gap = adaptive_step.CLEAR_GAP
    for seed in range(100):
        for k in (2, 3):
            g = getattr(nb06, f"q{k}_givens")(question_variant(seed, f"q{k}"))
            assert g["p"][2] == (1.0, 0.0, 0.0) and g["q_row"][0] == -1.0
            assert sorted(g["q_row"][1:])[0] == 0.0 and 0 < max(g["q_row"]) < 1
            truth = adaptive_step._adaptive_after_step(g).weights_at(0)
            assert truth[0] == 1.0 and np.all(truth[1:] < 1.0)
            for slip in adaptive_step._slips(g).values():
                assert np.max(np.abs(slip - truth)) > gap, (seed, k)
            fixed, adaptive, before = adaptive_step._strike(g)
            assert fixed - adaptive > gap and abs(before - adaptive) > gap
        g4 = nb06.q4_givens(question_variant(seed, "q4"))
        assert (g4["world"], g4["skills"], g4["scale"]) in shaping.q4_settings()


def test_every_setting_of_question_4_is_a_good_question():
    """Each setting's greedy path reaches G, is a detour, has no near-tie; answers are apart.

    Two settings whose paths take as many steps have values at S more than twice the tolerance
    apart, so no 3-decimal answer is right for both.
    """
    truths = {s: shaping._truth(*s) for s in shaping.q4_settings()}
    assert len(truths) >= 30
    for setting, t in truths.items():
        assert t["reached"] and t["length"] > t["optimal"], setting
        assert t["least_lead"] > 1e-3, setting
    items = list(truths.items())
    for i, (a, ta) in enumerate(items):
        for b, tb in items[i + 1 :]:
            if ta["length"] == tb["length"]:
                assert abs(ta["value"] - tb["value"]) > 2 * nb06.TOLERANCE, (a, b)


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the numbers are those every public edition prints."""
    g = nb06.q2_givens()
    assert (g["state"], g["cell"], g["heading"]) == (361, (5, 4), "NE")
    assert g["q_row"] == (-1.0, 0.0, 0.9**6)
    assert (g["l"], g["g"], g["eta"], g["eta_quality"]) == (
        (1.0, 0.9, 0.8),
        (1.0, 0.95, 0.9),
        0.2,
        0.3,
    )
    assert nb06.q3_givens() == g
    g4 = nb06.q4_givens()
    assert g4["world"] == "25x25" and g4["bonus"] == "a bonus 0.1 p_OA+GH(a|s)"
    assert g4["condition"] == {c.name: c for c in ab.CONDITIONS}["SHAPE-NAIVE"]


def test_the_givens_cells_print_the_students_own_numbers(setups):
    """With a seed, the givens cells print that student's numbers, not the published ones."""
    namespace = _namespace(setups, nb06.variant(SEEDS[0]))
    assert namespace["givens"] == nb06.variant(SEEDS[0]).q2_givens()
    assert namespace["givens"] != nb06.q2_givens()
    assert isinstance(pd.DataFrame(namespace["givens"]["p"]), pd.DataFrame)


def test_another_seed_gets_a_note_and_the_stated_settings_verdict(capsys):
    """With the notebook's seed changed, q1, q4 and q6 note it and print the stated setting's."""
    for call in (
        lambda: _raw(1)("AVOID", CONFIG, ab.paper_worlds(), 7),
        lambda: nb06.q4(44, 0.6702, CONFIG, ab.paper_worlds(), 7),
        lambda: _raw(6)("safe", 4, 7),
    ):
        assert call() is True
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].startswith("Note: your seed") and "not your run's" in lines[0], lines
        assert lines[1].startswith("Correct!") and "stated setting" in lines[1], lines
    for seed in (0, np.int64(0)):
        assert _raw(1)("AVOID", CONFIG, ab.paper_worlds(), seed) is True
        assert capsys.readouterr().out.startswith("Correct! In the stated setting")


def test_q4_setup_is_the_stated_settings_world(setups):
    """q4_setup is the notebook's own setup with the stated settings; a wrong world is refused."""
    for key, setup in setups.items():
        ours = nb06.q4_setup(key)
        assert ours.optimal == setup.optimal
        np.testing.assert_array_equal(ours.tables["GH"], setup.tables["GH"])
    with pytest.raises(ValueError, match="world"):
        nb06.q4_setup("5x5")
