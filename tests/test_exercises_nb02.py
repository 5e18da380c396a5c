"""Notebook 02: every reference solution passes its checker; wrong answers fail, nothing raises."""

import contextlib
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.envs.baird import baird_counterexample
from priorlab.exercises import nb02
from priorlab.exercises.answers import article
from priorlab.exercises.predictions import BOOK
from priorlab.exercises.variants import question_variant
from priorlab.experiments import divergence as dv

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "02-off-policy-divergence.ipynb"

ANSWERS = {
    1: "k_threshold",
    2: "epsilon_threshold",
    3: "shrink",
    4: "bounded_prediction",
    5: "gamma_star",
}
#: The questions with variants (question 4 is a prediction, the same for everyone).
VARYING = (1, 2, 3, 5)
#: The notebook's cells that print each question's givens (and define the names the solutions
#: use: ``gamma_1``, ``given_2``, ``given_3``, ``beta_5``).
GIVENS_CELLS = ("q1givens", "q2givens", "q3givens", "q5givens")


def _k_star(gamma):
    """Question 1's threshold, the test's own closed form (the checker computes none)."""
    return 1 / gamma


def _epsilon_star(k, gamma):
    """Question 2's threshold: where k (1 + k (1 - eps)) gamma = 1 + k^2."""
    return 1 - ((1 + k * k) / (k * gamma) - 1) / k


def _gamma_star(beta):
    """Question 5's threshold: p* = beta + (1 - beta) / 7 solved for gamma."""
    p = beta + (1 - beta) / 7
    return (5 + 10 * p) / (6 + 9 * p)


K_STAR = _k_star(0.4)
EPS_STAR = _epsilon_star(3.0, 0.95)
GAMMA_STAR = _gamma_star(0.5)

#: Wrong answers that are not garbage, per question: near misses, numbers printed elsewhere in
#: the notebook, the usual slips, trivial answers.
WRONG = {
    1: [2.0, 0.4, 1.25, 1 / 3, K_STAR - 2e-3, K_STAR + 2e-3, 0.0, -2.5],  # 2: S&B's w -> 2w
    2: [
        (6 - 5 / 0.95) / 4,  # the 2w chain's threshold at gamma 0.95
        1 - EPS_STAR,  # the probability of staying
        EPS_STAR + 2e-3,
        EPS_STAR - 2e-3,
        0.1,  # the old question's epsilon
        10 / 11.1,  # the old question's answer (a gamma)
        1.0,
        0.0,
        1.5,
    ],
    3: [
        [0.9999, 0.9999**1000],  # ||x(7)||^2 left out
        [1 - 0.01 * 0.01 * 5**0.5, 0.8],  # ||x(7)|| instead of its square
        [0.95, 0.95**1000],  # alpha left out
        [0.9995, 0.9995],  # the fraction is not c
        [0.9995, 0.6085],  # fraction off by more than 0.001
        [0.9995 + 3e-5, 0.6065],  # c off in the fifth decimal
        [0.9995, 60.65],  # a percentage
        [1.0, 1.0],
    ],
    5: [
        0.39655,  # the old question's answer (a beta)
        10 / 10.5,  # p = beta, the static controller's solid share forgotten
        0.99,
        45 / 51,  # where even beta = 0 is stable
        GAMMA_STAR + 2e-3,
        GAMMA_STAR - 2e-3,
        0.0,
        1.0,
    ],
}

GARBAGE = [
    None,
    ...,
    "0.5",
    True,
    False,
    {},
    float("nan"),
    [None, None],
    [[1.0]],
    np.zeros((2, 2)),
    np.zeros(3),
    object(),
]


#: Every test starts with no prediction recorded and no experiment run (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("fresh_book")


def _cells():
    return json.loads(NOTEBOOK.read_text())["cells"]


def _namespace(check=nb02):
    """The names the solution cells see: the imports, ``problem``, ``check`` and the givens."""
    import nbformat

    namespace = {"np": np, "dv": dv, "baird_counterexample": baird_counterexample}
    namespace["problem"] = baird_counterexample()  # defined in the notebook's Sec. 4
    namespace["check"] = check
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    with contextlib.redirect_stdout(io.StringIO()):  # the givens cells print them
        for cid in GIVENS_CELLS:
            exec(cells[cid].source, namespace)
    return namespace


def _reference(k: int, check=nb02):
    namespace = _namespace(check)
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), namespace)  # our own notebook's solution
    return namespace[ANSWERS[k]]


@pytest.mark.parametrize("k", VARYING)
def test_reference_solution_passes(k, capsys):
    """The solution cell's answer is accepted with a 'Correct!' verdict."""
    assert getattr(nb02, f"q{k}")(_reference(k)) is True
    assert capsys.readouterr().out.startswith("Correct!")


def test_grade_ids_are_in_notebook_order():
    """q1..q5 and their answer cells, in notebook order, each answer cell before its check."""
    ids = [c["metadata"]["nbgrader"]["grade_id"] for c in _cells() if "nbgrader" in c["metadata"]]
    assert ids == [x for k in range(1, 6) for x in (f"q{k}-answer", f"q{k}")]
    points = {
        c["metadata"]["nbgrader"]["grade_id"]: c["metadata"]["nbgrader"]["points"]
        for c in _cells()
        if c["metadata"].get("nbgrader", {}).get("grade")
    }
    assert points == {"q1": 2, "q2": 2, "q3": 2, "q4": 1, "q5": 2}
    assert sum(points[f"q{k}"] for k in VARYING) >= sum(points.values()) / 2
    assert "Five graded questions, 9 points" in "".join(_cells()[0]["source"])


def test_q5_verdict_compares_with_gamma_099(capsys):
    """Question 5's verdict says the weight is not enough at S&B's gamma 0.99, and why."""
    assert nb02.q5(_reference(5))
    out = capsys.readouterr().out
    assert "gamma = 0.99 this beta is not enough" in out and "Why" in out


@pytest.mark.parametrize(("k", "answer"), [(k, a) for k, answers in WRONG.items() for a in answers])
def test_wrong_answers_are_refused(k, answer, capsys):
    """Near misses, neighbouring values and the usual slips score False with a hint."""
    assert getattr(nb02, f"q{k}")(answer) is False
    assert capsys.readouterr().out.startswith("Not yet:")


@pytest.mark.parametrize("k", VARYING)
@pytest.mark.parametrize("answer", GARBAGE, ids=repr)
def test_garbage_never_raises(k, answer, capsys):
    """Anything at all is refused with a hint, never an exception."""
    assert getattr(nb02, f"q{k}")(answer) is False
    assert capsys.readouterr().out.startswith("Not yet:")


@pytest.mark.parametrize("answer", GARBAGE, ids=repr)
def test_q4_garbage_gets_its_format_hint_and_is_not_recorded(answer, capsys):
    """A malformed prediction is told its form before the experiment, and not recorded."""
    assert nb02.q4(answer) is False
    assert capsys.readouterr().out.startswith("Not yet:")
    assert not BOOK.recorded


def test_slips_get_their_own_hints(capsys):
    """The 2w chain's threshold, 1 - epsilon, and p = beta each name the slip."""
    assert not nb02.q2((6 - 5 / 0.95) / 4)
    assert "the 2w chain's threshold" in capsys.readouterr().out
    assert not nb02.q2(1 - EPS_STAR)
    assert "you gave 1 - epsilon" in capsys.readouterr().out
    assert not nb02.q5(10 / 10.5)
    assert "probability of solid to be beta" in capsys.readouterr().out


def test_type_hints_name_the_shape(capsys):
    """'an ndarray', not 'a ndarray'; arrays of the wrong shape are told the shape expected."""
    assert not nb02.q1(np.zeros(3))
    assert "not an array of shape (3,)" in capsys.readouterr().out
    assert not nb02.q3(np.zeros((2, 2)))
    assert "(shape (2,)), not an array of shape (2, 2)" in capsys.readouterr().out
    assert article(np.zeros(2)) == "an ndarray"


def test_q3_percentage_gets_its_own_hint(capsys):
    """Giving the fraction as a percentage (60.6) is told so."""
    for percent in (60.6, 60.65):
        assert not nb02.q3([0.9995, percent])
        assert "give the fraction (0.5 for 50%), not a percentage" in capsys.readouterr().out


# -- question 4: predict, then run (issue 22 B) -------------------------------------------------

OPTIONS = [(a, b) for a in (True, False) for b in (True, False)]


def test_q4_before_the_sweep_says_nothing_of_right_or_wrong(capsys):
    """Every option is recorded and none is judged; the sweep's reveal judges the last one."""
    for option in OPTIONS:
        assert nb02.q4(option) is False
        out = capsys.readouterr().out
        assert out.startswith("Prediction recorded:")
        assert "Correct" not in out and "Not yet" not in out and "grows" not in out
    assert nb02.reveal("q4") is False  # the last one recorded, (False, False), is wrong
    assert capsys.readouterr().out.startswith("Not yet:")
    BOOK.recorded.clear()
    BOOK.ran.clear()
    assert nb02.q4(_reference(4)) is False
    assert "Prediction recorded" in capsys.readouterr().out
    assert nb02.reveal("q4") is True
    out = capsys.readouterr().out
    assert out.startswith("Correct!") and "beta = 0.7: grows" in out


def test_q4_after_the_sweep_is_judged_on_the_recorded_prediction(capsys):
    """A prediction changed after the sweep is judged as it was recorded before it."""
    nb02.q4((False, True))
    nb02.reveal("q4")
    capsys.readouterr()
    assert nb02.q4((True, True)) is True
    out = capsys.readouterr().out
    assert "as recorded before the experiment: (False, True)" in out and "Correct!" in out


def test_q4_without_a_recorded_prediction(capsys):
    """The sweep without a recorded prediction says so; a prediction after it is marked late."""
    assert nb02.reveal("q4") is False
    assert "no prediction was recorded" in capsys.readouterr().out
    assert nb02.q4((False, True)) is True
    assert "comes after its result" in capsys.readouterr().out


def test_q4_with_a_students_seed_records_and_reveals(capsys):
    """Through a bound checker the record and the reveal use the same key."""
    check = nb02.variant(424242)
    assert check.q4((False, True)) is False
    assert "Prediction recorded" in capsys.readouterr().out
    assert check.reveal("q4") is True
    assert capsys.readouterr().out.startswith("Correct!")


def test_q4_wants_booleans(capsys):
    """0/1 or 'yes'/'no' are not predictions the checker guesses at; NumPy bools are."""
    assert not nb02.q4((0, 1))
    assert "True (bounded) or False" in capsys.readouterr().out
    assert not nb02.q4(("no", "yes"))
    assert "string 'no'" in capsys.readouterr().out
    nb02.q4((np.False_, np.True_))
    assert "Prediction recorded" in capsys.readouterr().out
    assert nb02.reveal("q4") is True


def test_q4_graded_by_the_grader_is_right_or_wrong():
    """The grader decides a prediction in its own process: right, wrong, or made."""
    from priorlab.exercises.sending import to_data

    question = nb02.q4.question
    right, _ = question.grade([to_data((False, True))], [None])
    wrong, _ = question.grade([to_data((True, True))], [None])
    made, _ = question.grade([to_data((True, True))], [None], predictions="made")
    assert right and not wrong and made


def test_q4_truth_is_the_eigenvalue_criterion():
    """beta 0.7 still grows and 0.9 is bounded, on either side of the exact 0.8394."""
    problem = baird_counterexample()
    assert dv.expected_growth_rate(problem, 0.7) > 0 >= dv.expected_growth_rate(problem, 0.9)
    assert 0.7 < dv.beta_threshold_from_eigenvalues(problem) < 0.9


def test_the_cells_before_the_sweep_do_not_answer_question_4():
    """No stored output or markdown before the sweep's cell tells how 0.7 or 0.9 fare."""
    text = []
    for cell in _cells():
        source = "".join(cell["source"])
        if "check.reveal(" in source:
            break
        text.append(source)
        for out in cell.get("outputs", []):
            text.append("".join(out.get("text", "")))
    text = "\n".join(text)
    assert "0.8394" not in text and "lies between 0.7 and 0.9" not in text
    assert "Correct! beta = 0.7" not in text and "Prediction recorded" in text


# -- questions 1, 2 and 5: thresholds verified, never computed -----------------------------------

THRESHOLDS = [(nb02.q1, K_STAR, True), (nb02.q2, EPS_STAR, False), (nb02.q5, GAMMA_STAR, True)]


@pytest.mark.parametrize(("check", "truth", "above"), THRESHOLDS)
def test_tolerance_is_the_stated_one_on_both_sides(check, truth, above, capsys):
    """Within 0.001 either side is right; a right answer short of the threshold is told so."""
    for answer in (truth, truth + 0.99e-3, truth - 0.99e-3, round(truth, 3)):
        assert check(answer), answer
    capsys.readouterr()
    calm, wild = (truth - 0.5e-3, truth + 0.5e-3) if above else (truth + 0.5e-3, truth - 0.5e-3)
    assert check(calm)
    assert "short of the threshold" in capsys.readouterr().out
    assert check(wild)
    assert "short of" not in capsys.readouterr().out
    for answer in (truth - 1.01e-3, truth + 1.01e-3):
        assert not check(answer), answer


@pytest.mark.parametrize(("check", "truth", "above"), THRESHOLDS)
def test_no_verdict_prints_the_threshold(check, truth, above, capsys):
    """Right or wrong, no verdict names the exact threshold; no function returns one."""
    for answer in (truth, truth - 0.5e-3, truth + 0.004, truth - 0.1, truth + 0.1):
        check(answer)
    out = capsys.readouterr().out
    assert f"{truth:.4f}" not in out and f"{truth:.3f}" not in out
    assert not any("threshold" in name or "star" in name for name in dir(nb02))


def test_the_published_answers_are_the_closed_forms(capsys):
    """k* = 1 / gamma, epsilon* from the least-squares factor, gamma* from p* (by hand)."""
    assert nb02.q1(2.5) and nb02.q2(0.164) and nb02.q5(0.962)
    assert dv.beta_threshold_closed_form(GAMMA_STAR) == pytest.approx(0.5)
    from priorlab.envs.counterexamples import tsitsiklis_van_roy_gamma_threshold

    assert tsitsiklis_van_roy_gamma_threshold(EPS_STAR, 3.0) == pytest.approx(0.95)


def test_q3_printed_values_pass(capsys):
    """c = 0.99950 and the 60.6% the verdict prints are accepted answers."""
    assert nb02.q3(_reference(3))
    assert "0.99950" in capsys.readouterr().out
    assert nb02.q3([0.9995, 0.606])


def test_fraction_agrees_compares_without_printing_numbers(capsys):
    """The notebook's comparison after Question 3 says agree / not, and prints no fraction."""
    left = 0.9995**1000
    assert nb02.fraction_agrees([0.9995, 0.606], left)
    out = capsys.readouterr().out
    assert "agrees" in out and not re.search(r"0\.6\d", out)
    assert not nb02.fraction_agrees([0.9995, 0.7], left)
    assert "does NOT agree" in capsys.readouterr().out
    for garbage in (None, "x", [None, None], [[1.0]]):
        assert not nb02.fraction_agrees(garbage, left)
        assert "nothing to compare" in capsys.readouterr().out


def test_the_expected_run_at_a_variants_givens_gives_its_fraction():
    """The notebook's comparison run (DP at question 3's givens) leaves c ** n of v(7)."""
    g = nb02.q3_givens(question_variant(7, "q3"))
    run = dv.run_baird(np.random.default_rng(0), 1.0, g["alpha"], g["gamma"], n_steps=g["updates"])
    dp = run[run.method == "semi-gradient DP"].pivot(index="step", columns="component", values="w")
    v7 = dp.to_numpy() @ baird_counterexample().features[6]
    c = 1 - g["alpha"] * (1 - g["gamma"]) * 5
    assert v7[-1] / v7[0] == pytest.approx(c ** g["updates"], rel=1e-9)


def _source_before(grade_id: str) -> str:
    """Everything (source and stored output) above the solution cell of ``grade_id``."""
    text = []
    for cell in _cells():
        if cell["metadata"].get("nbgrader", {}).get("grade_id") == f"{grade_id}-answer":
            return "\n".join(text)
        text.append("".join(cell["source"]))
        for out in cell.get("outputs", []):
            text.append("".join(out.get("text", "")))
    raise AssertionError(grade_id)


def test_answering_functions_are_not_shown_before_their_questions():
    """No cell above a question calls a library threshold function."""
    assert "gamma_threshold" not in _source_before("q1")
    assert "gamma_threshold" not in _source_before("q2")
    assert "beta_threshold" not in _source_before("q5")


def test_no_markdown_or_plain_output_states_question_3s_answer():
    """'5e-4', 'time constant 2,000' and 0.6065 appear nowhere outside the grade cell's verdict."""
    for cell in _cells():
        if cell["metadata"].get("nbgrader", {}).get("grade"):
            continue
        text = "".join(cell["source"]) + "".join(
            "".join(out.get("text", "")) for out in cell.get("outputs", [])
        )
        for answer in ("5\\cdot10^{-4}", "5e-4", "5.0e-04", "2{,}000", "2,000 updates", "0.6065"):
            assert answer not in text, (cell["id"], answer)


def test_no_markdown_states_a_given_that_varies():
    """The questions' text says 'printed below'; the givens cells print them."""
    text = {c["id"]: " ".join("".join(c["source"]).split()) for c in _cells()}
    assert "printed below" in text["e2a7094d"] and "0.4" not in text["e2a7094d"]
    assert "printed below" in text["db79bd40"] and "0.95" not in text["db79bd40"]
    assert "printed below" in text["ccd4ee4f"] and "1,000 updates" not in text["ccd4ee4f"]
    assert "printed below" in text["5bca08bc"] and "0.5" not in text["5bca08bc"]


# -- variants (issue 22): each student's own numbers ---------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(2202).integers(0, 2**56, 60)]


@pytest.mark.parametrize("k", VARYING)
def test_each_variant_is_solved_by_the_notebooks_solution(k, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        check = nb02.variant(seed)
        assert getattr(check, f"q{k}")(_reference(k, check)) is True, (k, seed)
    capsys.readouterr()


@pytest.mark.parametrize("k", VARYING)
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    answers = {seed: _reference(k, nb02.variant(seed)) for seed in SEEDS}
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(nb02.variant(b), f"q{k}")(answers[a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    capsys.readouterr()


def test_variants_are_good_questions():
    """Over 100 seeds, each question's draw is a good question.

    q1's discount in [0.2, 0.8], not S&B's 0.5; q2's threshold in [0.03, 0.6] and apart from
    its slips; q3's fraction in [0.1, 0.9] and its slips apart; q5's beta below question 4's
    0.7, its threshold inside (45/51, 0.99) and apart from the p = beta slip.
    """
    for seed in range(100):
        gamma = nb02.q1_givens(question_variant(seed, "q1"))["gamma"]
        assert 0.2 <= gamma <= 0.8 and gamma != 0.5
        assert abs(_k_star(gamma) - gamma) > 0.1 and abs(_k_star(gamma) - 2) > 0.01
        g2 = nb02.q2_givens(question_variant(seed, "q2"))
        eps = _epsilon_star(g2["k"], g2["gamma"])
        assert g2["k"] != 2 and 0.03 <= eps <= 0.6, (seed, g2)
        assert abs(eps - (6 - 5 / g2["gamma"]) / 4) > 5e-3 and abs(1 - 2 * eps) > 5e-3
        g3 = nb02.q3_givens(question_variant(seed, "q3"))
        c = 1 - g3["alpha"] * (1 - g3["gamma"]) * 5
        assert 0.1 <= c ** g3["updates"] <= 0.9, (seed, g3)
        for slip in (1 - g3["alpha"] * (1 - g3["gamma"]) * 5**0.5, 1 - (1 - g3["gamma"]) * 5):
            assert abs(slip - c) > 2e-5 and abs(slip ** g3["updates"] - c ** g3["updates"]) > 2e-3
        beta = nb02.q5_givens(question_variant(seed, "q5"))["beta"]
        assert 0.1 <= beta <= 0.6 < nb02.PREDICTION_BETAS[0]
        assert 45 / 51 < _gamma_star(beta) < 0.99
        assert abs(_gamma_star(beta) - (5 + 10 * beta) / (6 + 9 * beta)) > 2e-3


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the numbers are those every public edition prints."""
    assert nb02.q1_givens() == {"gamma": 0.4}
    assert nb02.q2_givens() == {"k": 3.0, "gamma": 0.95}
    assert nb02.q3_givens() == {"gamma": 0.99, "alpha": 0.01, "updates": 1000}
    assert nb02.q5_givens() == {"beta": 0.5}
