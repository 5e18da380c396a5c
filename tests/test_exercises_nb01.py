"""Notebook 01: every reference solution passes its checker; wrong answers fail, nothing raises."""

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.exercises import nb01
from priorlab.exercises.answers import article
from priorlab.mdp import three_state_mdp, value_iteration

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "01-mdp-basics.ipynb"

#: The names the solution cells use from the notebook's import cell.
NAMESPACE = {"np": np, "three_state_mdp": three_state_mdp, "value_iteration": value_iteration}

ANSWERS = {1: "v_lazy", 2: "gamma_switch", 3: "target_and_new", 4: "p_travel"}

#: Answers that are wrong but not garbage, per question: near misses, numbers printed elsewhere
#: in the notebook, the usual slips.
WRONG = {
    1: [
        [10.0, 8.8, 10.0],  # the gamma = 0.9 values worked in the notebook
        [2.0, 1.0, 2.0],  # road without the slip's -1
        [2.0, 0.8, 2.002],  # off in the third decimal
        [0.0, 0.0, 0.0],
    ],
    2: [0.5, 0.9, 0.483, 0.4865, 0.49, 0.0],
    3: [
        [2.6, 4.8],  # Q-hat(s~, a) instead of the max
        [4.4, 5.6],  # max over the row of s
        [4.95, 5.7375],  # no reward
        [3.95, 4.4625],  # alpha and 1 - alpha swapped
        [3.95, 3.95],  # new value = target
        [3.951, 5.4875 + 0.002],
        [8.55, 6.6375],  # the library demo's other transition (road -> summit)
    ],
    4: [
        [1.0, 0.5, 0.625],  # greedy without epsilon
        [0.8, 0.5, 0.575],  # epsilon not given back to the greedy action
        [0.5, 0.5, 0.5],  # uniform
        [0.9, 0.5, 0.7],  # equal weights
        [0.9, 0.5, 2.4],  # not normalised
        [0.5, 0.9, 0.6],  # controllers swapped
        [0.1, 0.5, 0.4],  # the probability of rest, not of travel
        [0.9, 0.5, 0.8],  # weights (3, 1), as in the library demo, instead of (1, 3)
        [0.9, 0.5, 0.602],  # off in the third decimal by more than 0.001
    ],
}

GARBAGE = [
    None,
    ...,
    "0.5",
    True,
    False,
    {},
    {"a": 1},
    float("nan"),
    [None],
    [[1.0]],
    np.zeros((1, 3)),
    np.zeros((2, 2)),
    object(),
]


#: The notebook's cells that print each question's givens (and define the names the solutions
#: use: ``mdp_q2``, ``given``, ``given_4``).
GIVENS_CELLS = ("q1givens", "q2givens", "eea49a65", "q4givens")


def _namespace(check=nb01):
    """The names the solution cells see: the imports, ``check`` and the givens cells' names."""
    import nbformat

    namespace = dict(NAMESPACE, check=check)
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    with contextlib.redirect_stdout(io.StringIO()):  # the givens cells print them
        for cid in GIVENS_CELLS:
            exec(cells[cid].source, namespace)
    return namespace


def _reference(k: int, check=nb01):
    namespace = _namespace(check)
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), namespace)  # our own notebook's solution
    return namespace[ANSWERS[k]]


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_reference_solution_passes(k, capsys):
    """The solution cell's answer is accepted with a 'Correct!' verdict."""
    assert getattr(nb01, f"q{k}")(_reference(k)) is True
    assert capsys.readouterr().out.startswith("Correct!")


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_stub_is_refused(k):
    """The stub line the student edition keeps (``None``) runs and scores False."""
    assert getattr(nb01, f"q{k}")(None) is False


@pytest.mark.parametrize(("k", "answer"), [(k, a) for k, answers in WRONG.items() for a in answers])
def test_wrong_answers_are_refused(k, answer, capsys):
    """Near misses, neighbouring values and the usual slips score False with a hint."""
    assert getattr(nb01, f"q{k}")(answer) is False
    assert capsys.readouterr().out.startswith("Not yet:")


@pytest.mark.parametrize("k", sorted(ANSWERS))
@pytest.mark.parametrize("answer", GARBAGE, ids=repr)
def test_garbage_never_raises(k, answer, capsys):
    """Anything at all is refused with a hint, never an exception."""
    assert getattr(nb01, f"q{k}")(answer) is False
    assert capsys.readouterr().out.startswith("Not yet:")


def test_strings_and_bools_get_a_type_hint(capsys):
    """A string or bool where a number is asked says so."""
    assert not nb01.q2("0.485")
    assert "not the string '0.485'" in capsys.readouterr().out
    assert not nb01.q2(True)
    assert "not True" in capsys.readouterr().out
    assert not nb01.q1(["2", 0.8, 2])
    assert "string" in capsys.readouterr().out


def _switch(mdp=None, tol=1e-10):
    """The switch point of question 2 by bisection (the test's own; the checker computes none)."""
    low, high = 0.01, 0.99
    while high - low > tol:
        mid = (low + high) / 2
        if value_iteration(three_state_mdp(mid, **(mdp or {}))).policy[0] == 0:
            low = mid
        else:
            high = mid
    return (low + high) / 2


def test_q2_tolerance_is_the_stated_one_on_both_sides(capsys):
    """Within 0.001 of the switch point on either side passes; just beyond it fails."""
    truth = _switch()
    assert abs(truth - 0.48491) < 1e-5
    for answer in (0.48491, 0.485, round(truth, 3), truth - 0.99e-3, truth + 0.99e-3):
        assert nb01.q2(answer), answer
    for answer in (truth - 1.01e-3, truth + 1.01e-3):
        assert not nb01.q2(answer), answer


def test_q2_explains_a_right_answer_on_the_wrong_side(capsys):
    """0.484 is right to 3 decimals, but resting is still optimal there: the verdict says so."""
    assert nb01.q2(0.484)
    out = capsys.readouterr().out
    assert "resting is still (barely) optimal" in out
    assert value_iteration(three_state_mdp(0.484)).policy[0] == 0
    assert nb01.q2(0.485)
    assert "still (barely)" not in capsys.readouterr().out


def test_q2_names_no_switch_point(capsys):
    """No verdict prints the switch point (0.48491); no function of the checker returns it."""
    for answer in (0.3, 0.484, 0.485, 0.7):
        nb01.q2(answer)
    assert "0.48491" not in capsys.readouterr().out
    assert not any(name.endswith("switch_gamma") for name in dir(nb01))


def test_q3_givens_are_a_transition_of_the_mdp():
    """The transition of question 3 can happen: p(road, push on, home) > 0 with reward -1."""
    g = nb01.q3_givens()
    mdp = three_state_mdp(g["gamma"])
    assert mdp.P[g["s"], g["a"], g["s_next"]] > 0
    assert mdp.R[g["s"], g["a"], g["s_next"]] == g["r"]


def test_checkers_trust_their_own_givens():
    """Changing the givens a student was handed does not change what the checker expects."""
    g = nb01.q3_givens()
    g["q"][:] = 0.0
    assert nb01.q3([3.95, 5.4875])
    assert nb01.q4_givens()["q_home"].tolist() == [4.0, 5.5]


def test_success_messages_do_not_answer_a_later_question(capsys):
    """Question 3's verdict prints no probability of question 4."""
    nb01.q3(_reference(3))
    out = capsys.readouterr().out
    assert "0.9" not in out and "0.6" not in out


def test_type_hints_name_the_shape(capsys):
    """'an ndarray', not 'a ndarray'; a 2-D array is told the shape expected."""
    assert not nb01.q2(np.array([0.5, 0.5]))
    assert "not an array of shape (2,)" in capsys.readouterr().out
    assert not nb01.q4(np.full((1, 3), 0.5))
    out = capsys.readouterr().out
    assert "(shape (3,)), not an array of shape (1, 3)" in out and "not a ndarray" not in out
    assert article(np.zeros(2)) == "an ndarray" and article([]) == "a list"


def test_q4_names_the_probability_of_rest(capsys):
    """[0.1, 0.5, 0.4] is p(rest) under each weighting: the hint says so."""
    assert not nb01.q4([0.1, 0.5, 0.4])
    assert "you gave the probability of rest" in capsys.readouterr().out
    assert not nb01.q4([0.1, 0.5, 0.6])
    assert "you gave its probability of rest" in capsys.readouterr().out


def test_q4_weights_reversed_is_not_the_generic_hint(capsys):
    """Weights (3, 1) instead of (1, 3) fail; the verdict reminds of the formula."""
    assert not nb01.q4([0.9, 0.5, 0.8])
    assert "p_ECM = (w_0 p_learner + w_1 p_static)" in capsys.readouterr().out


ANSWER_TEXTS = [
    "3.95",
    "5.487",
    "5.488",
    "[0.1 0.9]",
    "[0.4 0.6]",
    "0.9 0.5 0.6",
    "0.485",
    "0.4849",
]


def test_no_stored_output_outside_the_check_cells_shows_an_answer():
    """The library demos after Questions 3 and 4 print other values than the answers."""
    import json

    cells = json.loads(NOTEBOOK.read_text())["cells"]
    printed = []
    for cell in cells:
        if cell["cell_type"] != "code" or cell["metadata"].get("nbgrader", {}).get("grade"):
            continue
        for out in cell.get("outputs", []):
            printed.append("".join(out.get("text", "")))
            printed.append("".join(out.get("data", {}).get("text/plain", "")))
    text = "\n".join(printed)
    assert "q_learning_update: 6.6375" in text and "[0.8 0.2]" in text  # the demos ran
    for answer in ANSWER_TEXTS:
        assert answer not in text, answer


def test_docstrings_do_not_give_question_2_away():
    """help(three_state_mdp) names no switch point."""
    doc = three_state_mdp.__doc__
    assert "0.48" not in doc and "0.49" not in doc


# -- variants (issue 22): each student's own numbers -------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(22).integers(0, 2**56, 60)]


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_each_variant_is_solved_by_the_notebooks_solution(k, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        check = nb01.variant(seed)
        assert getattr(check, f"q{k}")(_reference(k, check)) is True, (k, seed)
    capsys.readouterr()


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    answers = {seed: _reference(k, nb01.variant(seed)) for seed in SEEDS}
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(nb01.variant(b), f"q{k}")(answers[a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    capsys.readouterr()


def test_variants_are_good_questions():
    """Over 100 seeds, each question's draw is a good question.

    q1's discount in [0.2, 0.8]; q2's switch inside [0.1, 0.9]; q3's slips apart from the truth
    by more than the tolerance; q4 without a tie.
    """
    from priorlab.exercises.variants import question_variant

    for seed in range(100):
        g1 = nb01.q1_givens(question_variant(seed, "q1"))
        assert 0.2 <= g1["gamma"] <= 0.8
        mdp = nb01.q2_givens(question_variant(seed, "q2"))["mdp"]
        assert 0.1 < _switch(mdp, tol=1e-4) < 0.9
        g3 = nb01.q3_givens(question_variant(seed, "q3"))
        q, sn, s_, a = g3["q"], g3["s_next"], g3["s"], g3["a"]
        target = g3["r"] + g3["gamma"] * q[sn].max()
        slips = [
            g3["r"] + g3["gamma"] * q[sn, a],
            g3["r"] + g3["gamma"] * q[s_].max(),
            g3["gamma"] * q[sn].max(),
        ]
        assert all(abs(x - target) > 2e-3 for x in slips), (seed, g3)
        g4 = nb01.q4_givens(question_variant(seed, "q4"))
        assert g4["q_home"][0] != g4["q_home"][1] and g4["weights"][2][0] != g4["weights"][2][1]


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the numbers are those every public edition prints."""
    assert nb01.q1_givens() == {"gamma": 0.5}
    assert nb01.q2_givens()["mdp"] == {"travel_success": 0.9, "push_success": 0.8}
    assert nb01.q3_givens()["q"].tolist() == [[4.0, 5.5], [6.0, 3.0], [8.0, 9.5]]
    assert nb01.q4_givens()["weights"][2] == (1.0, 3.0)
