"""Notebook 03: each reference solution passes its checker; wrong answers fail; nothing raises."""

import contextlib
import io
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.ecm import Multiplexor
from priorlab.ecm.multiplexor import active_source
from priorlab.exercises import nb03
from priorlab.exercises.nb03 import curriculum as nb03_curriculum
from priorlab.exercises.nb03 import schedule as nb03_schedule
from priorlab.exercises.predictions import BOOK
from priorlab.exercises.sending import to_data
from priorlab.exercises.variants import question_variant
from priorlab.experiments.tag import Increment, paper_curriculum

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "03-multiplexor-curriculum.ipynb"


def reference(grade_id: str, check=nb03) -> dict:
    """The names the instructor notebook's solution cell ``grade_id`` defines."""
    namespace = {"check": check, "Increment": Increment, "np": np}
    exec(solution_source(NOTEBOOK, grade_id), namespace)  # our own notebook, not user input
    return namespace


#: Every test starts with no prediction recorded and no experiment run (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("fresh_book")


def judge(answer) -> bool:
    """Question 3's checker itself, as the grader and the reveal call it (no recording)."""
    return nb03.q3.question.check(answer)


def outcome(summary: dict) -> str:
    """The checker's private reading of a measurement (the tests' only way to it)."""
    return nb03_curriculum._outcome(summary)


def measure(curriculum) -> dict:
    """The checker's private measurement (it does not mark the experiment as run)."""
    return nb03_curriculum._measure(tuple(curriculum))


def verdict(capsys) -> str:
    """What the checker printed since the last call."""
    return capsys.readouterr().out


JUNK = [None, ..., "1", True, False, 0, 0.5, float("nan"), {}, [], {"a": 1}, np.zeros(3)]


# --- Question 1 --------------------------------------------------------------------------------


def test_q1_reference_passes(capsys):
    """The instructor's answer to Question 1 is accepted."""
    assert nb03.q1(reference("q1-answer")["active_at"]) is True
    assert "Correct!" in verdict(capsys)


def test_q1_solution_agrees_with_the_library():
    """The by-hand solution is what the library's multiplexor does."""
    g = nb03.q1_givens()
    mux = Multiplexor(periods=g["periods"], start=g["start"])
    assert reference("q1-answer")["active_at"] == [mux.active(t) for t in g["steps"]]


def _q1_truth() -> list[int]:
    g = nb03.q1_givens()
    return [Multiplexor(periods=g["periods"], start=g["start"]).active(t) for t in g["steps"]]


def _q1_learner_first() -> list[int]:
    g = nb03.q1_givens()
    return [Multiplexor(periods=g["periods"], start=0).active(t) for t in g["steps"]]


def _q1_one_off() -> list[int]:
    truth = _q1_truth()
    return [(truth[0] + 1) % 3, *truth[1:]]


def _q1_boundary_late() -> list[int]:
    """Each turn taken to last one step more than its period (a turn's end counted in)."""
    g = nb03.q1_givens()
    mux = Multiplexor(periods=tuple(p + 1 for p in g["periods"]), start=g["start"])
    return [mux.active(t) for t in g["steps"]]


@pytest.mark.parametrize(
    "answer",
    [
        _q1_learner_first(),
        _q1_one_off(),
        _q1_boundary_late(),
        [0] * 6,
        [1] * 6,
        [float(x) for x in _q1_truth()],
        [bool(x) for x in _q1_truth()],
        [str(x) for x in _q1_truth()],
        _q1_truth()[:-1],
        np.array(_q1_learner_first()),
        np.array(_q1_truth(), dtype=float),
        np.array([_q1_truth()]),
        *JUNK,
    ],
)
def test_q1_wrong_answers_fail_without_raising(answer, capsys):
    """Learner-first, one-off, late boundaries, trivial and wrong-type answers get a hint."""
    assert nb03.q1(answer) is False
    assert "Not yet" in verdict(capsys)


def test_q1_accepts_a_numpy_integer_array(capsys):
    """A 1-D integer array of the right indices is a right answer too."""
    assert nb03.q1(np.array(_q1_truth())) is True
    assert nb03.q1(np.array(_q1_truth(), dtype=np.int8)) is True
    assert verdict(capsys).count("Correct!") == 2


def test_q1_hint_says_how_many_but_not_which():
    """The hint counts the wrong entries and does not point at the first one."""
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        nb03.q1(_q1_one_off())
    text = out.getvalue()
    assert "1 of 6 are wrong" in text
    assert "first" not in text and "step 2" not in text


def test_q1_near_misses_differ_from_the_truth():
    """The wrong answers above are really wrong (the givens separate them)."""
    truth = _q1_truth()
    assert _q1_learner_first() != truth and _q1_boundary_late() != truth


# --- Question 2 --------------------------------------------------------------------------------


def test_q2_reference_passes(capsys):
    """The instructor's schedule is accepted."""
    assert nb03.q2(reference("q2-answer")["schedule"]) is True
    assert "Correct!" in verdict(capsys)


def _arithmetic(periods=(6, 2, 3), start=2):
    """A schedule written as a student would (arithmetic on t), for any periods and start."""
    n, cycle = len(periods), sum(periods)
    order = [(start + k) % n for k in range(n)]

    def schedule(t):
        position = t % cycle
        for j in order:
            if position < periods[j]:
                return j
            position -= periods[j]
        return order[-1]

    return schedule


_right = _arithmetic()


def test_q2_stand_ins_agree_with_the_library():
    """The arithmetic stand-in with the givens is the library's multiplexor."""
    g = nb03.q2_givens()
    mux = Multiplexor(periods=g["periods"], start=g["start"])
    assert all(_right(t) == mux.active(t) for t in range(200))
    assert _arithmetic(start=0)(0) == 0 != mux.active(0)


@pytest.mark.parametrize(
    "schedule",
    [
        _arithmetic(start=0),  # learner first
        _arithmetic(start=1),  # the wrong prior first
        _arithmetic(periods=(2, 6, 3)),  # periods swapped
        lambda t: 2 if t % 11 <= 3 else 0 if t % 11 < 9 else 1,  # a turn one step too long
        lambda t: _right(t) if t < 10**5 else 0,  # right only near the start
        lambda t: _right(t) if t < 2**32 else 0,  # right except at 2**40 (32-bit overflow)
        lambda t: 0,
        lambda t: str(_right(t)),
        lambda t: bool(_right(t)),
        lambda t: float(_right(t)),
        lambda t: None,
        lambda t: 1 / 0,
        lambda: 1,
        int,
        *JUNK,
    ],
)
def test_q2_wrong_answers_fail_without_raising(schedule, capsys):
    """Wrong starts, periods, boundaries, types and functions that raise get a hint."""
    assert nb03.q2(schedule) is False
    assert "Not yet" in verdict(capsys)


def test_q2_accepts_any_right_arithmetic_and_numpy_ints(capsys):
    """Any function that agrees everywhere without the library is right, whatever int type."""
    assert nb03.q2(_right) is True
    assert nb03.q2(lambda t: np.int64(_right(t))) is True
    assert verdict(capsys).count("Correct!") == 2


_MUX = Multiplexor(**nb03.q2_givens())


def _global_instance(t):
    return _MUX.active(t)


def _helper_with_library(t):
    return active_source(t, np.array([6, 2, 3]), 2)


def _calls_helper(t):
    return _helper_with_library(t)


def _closure():
    mux = Multiplexor(**nb03.q2_givens())
    return lambda t: mux.active(t)


def _default(t, rule=_MUX.active):
    return rule(t)


@pytest.mark.parametrize(
    "schedule",
    [
        Multiplexor(**nb03.q2_givens()).active,  # the bound method itself
        lambda t: Multiplexor(**nb03.q2_givens()).active(t),
        lambda t: active_source(t, np.array([6, 2, 3]), 2),
        partial(active_source, periods=np.array([6, 2, 3]), start=2),
        _global_instance,
        _calls_helper,
        _closure(),
        _default,
    ],
)
def test_q2_refuses_the_library_multiplexor(schedule, capsys):
    """A schedule that asks the library instead of computing is refused, with a hint."""
    assert nb03.q2(schedule) is False
    out = verdict(capsys)
    assert "Not yet: your schedule uses the library" in out and "t % cycle" in out


def _stepping(t):
    """Right, but walks through t one step at a time: hopeless at t = 2**40."""
    periods, source, left = {2: 3, 0: 6, 1: 2}, 2, 3
    for _ in range(t):
        left -= 1
        if left == 0:
            source = {2: 0, 0: 1, 1: 2}[source]
            left = periods[source]
    return source


def test_q2_a_stepping_schedule_is_stopped_with_a_hint(capsys):
    """A loop over t is right for small t; the check stops it far out and says use t % cycle.

    The check stops at the first step it cannot afford and calls the schedule no further:
    checked by the steps the schedule was called with, not by a clock (a loaded machine only
    moves where the limit strikes, never whether the check ends).
    """
    assert all(_stepping(t) == _right(t) for t in range(100))
    called = []

    def recorded(t):
        called.append(t)
        return _stepping(t)

    assert nb03.q2(recorded) is False
    out = verdict(capsys)
    assert "took too long" in out and "t % cycle" in out
    assert f"schedule({called[-1]:,})" in out  # the call it stopped was the last one made
    assert called[-1] >= 10**6  # it stopped on a far step, not on the first cycles


def _exits(t):
    raise SystemExit(3)


class _Odd(Exception):
    def __str__(self):
        raise RuntimeError("no message for you")


def _raises_odd(t):
    raise _Odd


@pytest.mark.parametrize("schedule", [_exits, _raises_odd])
def test_q2_base_exceptions_of_the_students_code_are_caught(schedule, capsys):
    """SystemExit and exceptions whose str() fails are reported, not raised."""
    assert nb03.q2(schedule) is False
    assert "Not yet: schedule(0) raised" in verdict(capsys)


def test_q2_keyboard_interrupt_still_stops_the_check():
    """Only KeyboardInterrupt (the student pressing stop) gets through."""

    def interrupted(t):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        nb03.q2(interrupted)


# --- Question 3 --------------------------------------------------------------------------------


def test_q3_reference_passes(capsys):
    """The instructor's curriculum and prediction: recorded, then right by the 10-seed run."""
    answer = reference("q3-answer")["answer"]
    assert nb03.q3(answer) is False
    assert verdict(capsys).startswith("Prediction recorded")
    assert nb03.q3_run(answer) is not None
    assert nb03.reveal("q3") is True
    assert "Correct!" in verdict(capsys)
    right, text = nb03.q3.question.grade([to_data(answer)], [None])  # the grader's way
    assert right and text.startswith("Correct!")


def test_q3_before_the_run_says_nothing_of_right_or_wrong(capsys):
    """Every prediction is recorded and none judged; the run's reveal judges the last one."""
    import matplotlib.pyplot as plt

    answer = reference("q3-answer")["answer"]
    truth = outcome(measure(answer["curriculum"]))
    for prediction in (*nb03.PREDICTIONS, " Better "):
        assert nb03.q3(dict(answer, prediction=prediction)) is False
        out = verdict(capsys)
        assert out.startswith("Prediction recorded")
        assert "Correct" not in out and "Not yet" not in out and "P(score)" not in out
    plt.close(nb03.q3_run(answer))
    assert nb03.reveal("q3") is (truth == "better")  # " Better " was recorded last
    assert verdict(capsys).splitlines()[-1].startswith("Correct!" if truth == "better" else "No")


def test_q3_a_prediction_after_the_run_is_judged_as_recorded(capsys):
    """A prediction changed after the run is judged on the one recorded before it."""
    import matplotlib.pyplot as plt

    answer = reference("q3-answer")["answer"]
    nb03.q3(dict(answer, prediction="worse"))
    plt.close(nb03.q3_run(answer))
    assert nb03.reveal("q3") is False
    verdict(capsys)
    assert nb03.q3(answer) is False
    out = verdict(capsys)
    assert "as recorded before the experiment" in out and "'worse'" in out


def test_q3_measuring_counts_as_the_experiment(capsys):
    """After check.q3_measure, a prediction is reported as made after the run."""
    answer = reference("q3-answer")["answer"]
    summary = nb03.q3_measure(answer["curriculum"])
    assert "difference" in summary and "outcome" not in summary
    assert nb03.q3(answer) is True
    assert "comes after its result" in verdict(capsys)
    assert not hasattr(nb03, "outcome") and not hasattr(nb03, "measure_curriculum")


def test_q3_with_a_students_seed_records_runs_and_reveals(capsys):
    """Through a bound checker the record, the run and the reveal use the same key."""
    import matplotlib.pyplot as plt

    check = nb03.variant(314159)
    answer = reference("q3-answer", check)["answer"]
    assert check.q3(answer) is False
    assert "Prediction recorded" in verdict(capsys)
    plt.close(check.q3_run(answer))
    assert check.reveal("q3") is True
    assert "Correct!" in verdict(capsys)
    assert check.q3(answer) is True  # after the run: judged on the recorded prediction


def test_q3_a_measurement_through_a_bound_checker_counts_too(capsys):
    """check.q3_measure on a student's checker marks that student's experiment as run."""
    check = nb03.variant(314159)
    answer = reference("q3-answer", check)["answer"]
    check.q3_measure(answer["curriculum"])
    assert check.q3(answer) is True
    assert "comes after its result" in verdict(capsys)


def test_q3_wrong_predictions_of_the_reference_curriculum_fail(capsys):
    """The reference curriculum with either other prediction is refused (the run is cached)."""
    answer = reference("q3-answer")["answer"]
    for prediction in set(nb03.PREDICTIONS) - {answer["prediction"]}:
        assert judge(dict(answer, prediction=prediction)) is False
        assert "is not what the measurement" in verdict(capsys)


def test_q3_a_wrong_prediction_is_not_told_the_outcome(capsys):
    """A wrong prediction of the reference curriculum gets no measured number or category."""
    answer = reference("q3-answer")["answer"]
    truth = outcome(measure(answer["curriculum"]))
    for prediction in set(nb03.PREDICTIONS) - {truth}:
        assert judge(dict(answer, prediction=prediction)) is False
        out = verdict(capsys)
        assert truth not in out and "P(score)" not in out and "interval over seeds [" not in out


def test_q3_run_shows_the_measurement_after_the_prediction(capsys):
    """The cell after the grade cell runs the curriculum; the stub answer runs nothing."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    answer = reference("q3-answer")["answer"]
    fig = nb03.q3_run(answer)
    assert fig is not None
    plt.close(fig)
    truth = outcome(measure(answer["curriculum"]))
    assert verdict(capsys).strip().endswith(f": {truth}.")
    BOOK.ran.clear()
    for stub in (None, {"curriculum": None, "prediction": "better"}, "better"):
        assert nb03.q3_run(stub) is None
        assert verdict(capsys).startswith("Nothing to run yet")
    assert not BOOK.ran  # nothing ran: a prediction may still be recorded


def _summary(low: float, high: float) -> dict:
    return {
        "incremental": {"p_score": 0.31},
        "tabula_rasa": {"p_score": 0.30},
        "difference": {
            "mean": (low + high) / 2,
            "ci95_seeds": [low, high],
            "better_seeds": 6,
            "seeds": 10,
        },
    }


@pytest.mark.parametrize(
    ("interval", "right"),
    [((-0.1, 0.12), "unclear"), ((0.02, 0.2), "better"), ((-0.3, -0.01), "worse")],
)
def test_q3_grades_the_prediction_against_the_measurement(monkeypatch, capsys, interval, right):
    """Each of the three outcomes accepts its own prediction and only that one."""
    monkeypatch.setattr(nb03_curriculum, "_measure", lambda curriculum: _summary(*interval))
    curriculum = (Increment(1, True, 2000), Increment(2, True, 2000))
    for prediction in nb03.PREDICTIONS:
        ok = judge({"curriculum": curriculum, "prediction": prediction})
        assert ok is (prediction == right)
        out = verdict(capsys)
        assert ("Correct!" in out) is ok
        if not ok:  # the hint names neither the outcome nor a measured number
            assert right not in out and "0.3" not in out


@pytest.mark.parametrize(
    ("curriculum", "reason"),
    [
        ((Increment(1, False, 1), Increment(2, True, 3999)), "at least 100 games"),
        ((Increment(1, True, 1), Increment(2, True, 3999)), "at least 100 games"),
        ((Increment(1, True, 3901), Increment(2, True, 99)), "at least 100 games"),
        ((Increment(2, True, 2000), Increment(2, True, 2000)), "comes only at the end"),
        (
            (Increment(2, True, 1000), Increment(1, True, 1000), Increment(2, True, 2000)),
            "comes only at the end",
        ),
        (
            (Increment(1, True, 1000), Increment(1, True, 1000), Increment(2, True, 2000)),
            "at most once",
        ),
        (  # the review's way round "no two in a row": 19 x (solo, vs Defender), then the target
            (*[Increment(1, False, 100), Increment(1, True, 100)] * 19, Increment(2, True, 200)),
            "at most once",
        ),
        (
            (
                Increment(1, False, 1000),
                Increment(1, True, 1000),
                Increment(1, False, 1000),
                Increment(2, True, 1000),
            ),
            "at most once",
        ),
        ((Increment(1, False, 101), Increment(1, True, 1899), Increment(2, True, 2000)), "close"),
        ((Increment(1, False, 100), Increment(1, True, 1899), Increment(2, True, 2001)), "close"),
        ((Increment(1, False, 110), Increment(1, True, 1710), Increment(2, True, 2180)), "close"),
        ((Increment(2, True, 4000),), "tabula rasa itself"),
        ((Increment(1, True, 4000),), "last increment must be the target task"),
        ((Increment(1, True, 2000), Increment(2, False, 2000)), "target task"),
        ((Increment(1, True, 2000), Increment(2, True, 2001)), "add up to 4,000"),
        (paper_curriculum(), "paper's decomposition"),
        ((), "non-empty"),
        ([1, 2], "must be an Increment"),
        ("skip the solo step", "non-empty tuple"),
    ],
)
def test_q3_degenerate_curricula_are_refused_with_the_reason(curriculum, reason, capsys):
    """A throwaway increment, a restart, no sub-task: refused for any prediction, with why.

    Before the run too: a malformed answer is told its form, and nothing is recorded.
    """
    for prediction in nb03.PREDICTIONS:
        assert nb03.q3({"curriculum": curriculum, "prediction": prediction}) is False
        out = verdict(capsys)
        assert out.startswith("Not yet") and reason in out
        assert judge({"curriculum": curriculum, "prediction": prediction}) is False
        assert reason in verdict(capsys)
    assert not BOOK.recorded


@pytest.mark.parametrize(
    "answer",
    [
        *JUNK,
        "better",
        {"curriculum": (Increment(1, True, 2000), Increment(2, True, 2000))},
        {"curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)), "prediction": True},
        {"curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)), "prediction": "yes"},
        {"curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)), "prediction": None},
        {
            "curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)),
            "beats_tabula_rasa": True,
        },
        {
            "curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)),
            "prediction": "better",
            "why": "a guess",
        },
    ],
)
def test_q3_malformed_answers_fail_without_raising(answer, capsys):
    """Wrong shapes, keys and prediction types get a hint, never an exception."""
    assert nb03.q3(answer) is False
    assert "Not yet" in verdict(capsys)
    assert judge(answer) is False
    assert "Not yet" in verdict(capsys)
    assert not BOOK.recorded


@pytest.mark.parametrize(
    "curriculum",
    [
        (Increment(1, False, 111), Increment(1, True, 1889), Increment(2, True, 2000)),
        (Increment(1, False, 100), Increment(1, True, 1709), Increment(2, True, 2191)),
        (Increment(1, True, 1900), Increment(2, True, 2100)),  # two of the paper's increments
        (Increment(2, False, 1000), Increment(1, True, 1000), Increment(2, True, 2000)),
    ],
)
def test_q3_curricula_just_beyond_the_rules_are_graded(monkeypatch, capsys, curriculum):
    """Past 10% of the paper's games, or with other settings, a curriculum is graded."""
    monkeypatch.setattr(nb03_curriculum, "_measure", lambda curriculum: _summary(0.02, 0.2))
    assert judge({"curriculum": curriculum, "prediction": "better"}) is True
    assert "Correct!" in verdict(capsys)
    assert nb03.q3({"curriculum": curriculum, "prediction": "better"}) is False
    assert verdict(capsys).startswith("Prediction recorded")


# --- variants (issue 22): each student's own numbers -------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(2203).integers(0, 2**56, 60)]
ANSWERS = {1: "active_at", 2: "schedule"}


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_each_variant_is_solved_by_the_notebooks_solution(k, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        check = nb03.variant(seed)
        answer = reference(f"q{k}-answer", check)[ANSWERS[k]]
        assert getattr(check, f"q{k}")(answer) is True, (k, seed)
    verdict(capsys)


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    answers = {seed: reference(f"q{k}-answer", nb03.variant(seed))[ANSWERS[k]] for seed in SEEDS}
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(nb03.variant(b), f"q{k}")(answers[a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    verdict(capsys)


def test_the_questions_that_vary_are_worth_half_the_points():
    """Questions 1 and 2 vary (1 + 2 of the 6 points); question 3 is the same for everyone."""
    import json

    cells = json.loads(NOTEBOOK.read_text())["cells"]
    points = {
        c["metadata"]["nbgrader"]["grade_id"]: c["metadata"]["nbgrader"]["points"]
        for c in cells
        if c["metadata"].get("nbgrader", {}).get("grade")
    }
    assert points == {"q1": 1, "q2": 2, "q3": 3}
    assert points["q1"] + points["q2"] >= sum(points.values()) / 2


def test_variants_are_good_questions():
    """Over 100 seeds, each question's draw is a good question.

    q1: periods in 2..7, six distinct steps, every source in control at one of them, every
    slip (another start, turns one step longer or shorter, periods in turn order) wrong at two
    steps at least; q2: three different periods in 1..8, a cycle of 6 steps at least, so that
    another start and the periods given to other sources are other schedules.
    """
    for seed in range(100):
        g1 = nb03.q1_givens(question_variant(seed, "q1"))
        periods, start, steps = g1["periods"], g1["start"], g1["steps"]
        assert all(2 <= p <= 7 for p in periods) and start in (0, 1, 2)
        assert len(set(steps)) == 6 and list(steps) == sorted(steps)
        truth = nb03_schedule._active(periods, start, steps)
        assert set(truth) == {0, 1, 2}
        late = nb03_schedule._active(tuple(p + 1 for p in periods), start, steps)
        assert sum(a != b for a, b in zip(truth, late, strict=True)) >= 2
        for other in {0, 1, 2} - {start}:
            slip = nb03_schedule._active(periods, other, steps)
            assert sum(a != b for a, b in zip(truth, slip, strict=True)) >= 2
        g2 = nb03.q2_givens(question_variant(seed, "q2"))
        assert len(set(g2["periods"])) == 3 and all(1 <= p <= 8 for p in g2["periods"])
        assert sum(g2["periods"]) >= 6 and g2["start"] in (0, 1, 2)
        right = _arithmetic(g2["periods"], g2["start"])
        for other in {0, 1, 2} - {g2["start"]}:
            assert any(_arithmetic(g2["periods"], other)(t) != right(t) for t in range(30))
        swapped = (g2["periods"][1], g2["periods"][0], g2["periods"][2])
        assert any(_arithmetic(swapped, g2["start"])(t) != right(t) for t in range(30))


def test_the_schedule_probe_takes_its_cycle_from_the_variant():
    """The probe asks fifty whole cycles of the student's own multiplexor, then far steps."""
    for seed in (1, 2, 3):
        v = question_variant(seed, "q2")
        cycle = sum(nb03.q2_givens(v)["periods"])
        probe = nb03_schedule.schedule_probe(np.random.default_rng(0), v)
        near = [t for t in probe.inputs if t < 10**6]
        assert near == list(range(50 * cycle + 7))
        assert len(probe.inputs) == len(near) + 3 * 2 * cycle


def test_a_variants_schedule_is_checked_on_its_own_multiplexor(capsys):
    """The published schedule is wrong for a student whose multiplexor differs, and vice versa."""
    check = nb03.variant(99)
    g = check.q2_givens()
    assert g != nb03.q2_givens()
    assert check.q2(_arithmetic(g["periods"], g["start"])) is True
    assert check.q2(_right) is False
    assert nb03.q2(_arithmetic(g["periods"], g["start"])) is False
    out = verdict(capsys)
    assert f"Multiplexor(periods={g['periods']}" in out


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the numbers are those every public edition prints."""
    assert nb03.q1_givens() == {"periods": (4, 3, 5), "start": 1, "steps": (2, 3, 8, 12, 59, 1000)}
    assert nb03.q2_givens() == {"periods": (6, 2, 3), "start": 2}
    with contextlib.redirect_stdout(io.StringIO()):
        assert reference("q1-answer")["active_at"] == [1, 2, 0, 1, 0, 2]
