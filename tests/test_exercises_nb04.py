"""Notebook 04: every reference solution passes its checker; wrong answers fail; nothing raises.

The reference solutions are read from the instructor notebook's solution cells (grade ids
``qK-answer``) and run in a namespace holding what the notebook defines before them.
"""

import contextlib
import io
from functools import cache
from pathlib import Path

import nbformat
import numpy as np
import pandas as pd
import pytest

from priorlab.course import solution_source
from priorlab.ecm.mixture import select_by_rule, selection_probabilities
from priorlab.envs.gridworld import ACTIONS, HEADINGS, GridWorld
from priorlab.exercises import nb04
from priorlab.exercises.nb04 import givens
from priorlab.exercises.nb04 import skill as nb04_skill
from priorlab.exercises.variants import question_variant
from priorlab.experiments.gridworld import GridConfig
from priorlab.skills.gridworld import softmax

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "04-skill-mixing.ipynb"
WORLD = GridWorld(map_name="gridworld-10x10")

#: Odd things a student may hand a checker; none may make it raise, none may pass.
ODD = [None, Ellipsis, "0.5", b"0.5", True, False, {"FWD": 0.3}, {0.3, 0.4}, float("nan"), [], 7]


#: The notebook's cells that print the givens of questions 1-4 (and define ``g1`` ... ``g4``).
GIVENS_CELLS = ("e3e5d6aa", "03d7dcf1", "3dc25e4f", "75b697e6")


def _namespace(check=nb04) -> dict:
    """The names the solution cells see: the imports, ``check``, ``world`` and ``g1`` ... ``g4``.

    The givens are those the notebook's own givens cells define (run here with ``check``, a
    student's bound checker or the module).
    """
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    namespace = {
        "np": np,
        "pd": pd,
        "ACTIONS": ACTIONS,
        "display": lambda *args: None,
        "check": check,
        "world": WORLD,
    }
    with contextlib.redirect_stdout(io.StringIO()):  # the givens cells print them
        for cid in GIVENS_CELLS:
            exec(cells[cid].source, namespace)  # our own notebook's code
    return namespace


def solution(k: int, check=nb04) -> dict:
    """Run question ``k``'s reference solution as the notebook does; return its namespace."""
    namespace = _namespace(check)
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), namespace)  # our own notebook's code
    return namespace


def verdict(capsys) -> str:
    """What the checker printed."""
    return capsys.readouterr().out


# --- question 1: a Boltzmann row ------------------------------------------------------------------


def test_q1_reference_passes(capsys):
    """The reference Boltzmann row passes."""
    assert nb04.q1(solution(1)["p_gh"]) is True
    assert verdict(capsys).startswith("Correct!")


@pytest.mark.parametrize(
    "answer",
    [
        [0.332, 0.360, 0.309],  # the row at T = 1 (the temperature ignored)
        [0.270, 0.601, 0.129],  # a near miss: 0.002 off
        [1 / 3, 1 / 3, 1 / 3],  # uniform
        [0.0, 1.0, 0.0],  # the greedy action only
        list(np.exp(np.array([0.729, 0.81, 0.6561]) / 0.1)),  # not normalised
        [0.268, 0.603],  # too short
        ["0.268", "0.603", "0.129"],  # strings
        [True, False, False],  # bools are not numbers
        *ODD,
    ],
)
def test_q1_wrong_answers_fail(answer, capsys):
    """Another temperature, a near miss, trivial rows and wrong types fail."""
    assert nb04.q1(answer) is False
    assert verdict(capsys).startswith("Not yet")


# --- question 2: GH far from G --------------------------------------------------------------------


def test_q2_reference_passes(capsys):
    """The reference largest probability passes, and so does the printed value."""
    assert nb04.q2(solution(2)["p_max_far"]) is True
    out = verdict(capsys)
    assert out.startswith("Correct!")
    assert nb04.q2(float(out.split()[1].rstrip(","))) is True  # the printed value passes


@pytest.mark.parametrize(
    "answer",
    [
        1 / 3,  # uniform
        0.3384,  # Q = gamma^k instead of gamma^(k-1)
        0.3391,  # a near miss
        0.354,  # p_GH(.|S) of the illustration, printed in the notebook
        0.3707,  # the same row near G (k = 2, 3, 5)
        1.0,
        np.array([0.3389, 0.3344]),  # the whole row is not one number
        *ODD,
    ],
)
def test_q2_wrong_answers_fail(answer, capsys):
    """Uniform, off by one in the exponent, near misses and wrong types fail."""
    assert nb04.q2(answer) is False
    assert verdict(capsys).startswith("Not yet")


@pytest.mark.parametrize("answer", [[0.3389, 0.3344, 0.3267], list(np.linspace(0.30, 0.34, 40))])
def test_q2_list_hint_is_not_cut_mid_number(answer, capsys):
    """A list where one number is asked fails with its length, not a repr cut mid-number."""
    assert nb04.q2(answer) is False
    out = verdict(capsys)
    assert out == f"Not yet: give one number, not a list of {len(answer)} items.\n"


# --- question 3: p_ECM ----------------------------------------------------------------------------


def test_q3_reference_passes(capsys):
    """The reference p_ECM passes."""
    assert nb04.q3(solution(3)["p_ecm_q3"]) is True
    assert verdict(capsys).startswith("Correct!")


@pytest.mark.parametrize(
    "answer",
    [
        [0.6, 1.62, 1.78],  # w^T p, not divided by sum w
        [0.1, 0.437, 0.463],  # equal weights (the plain average)
        [0.152, 0.405, 0.443],  # a near miss
        [0.552, 0.229, 0.219],  # p_ECM at S, printed in the notebook
        [0.0, 0.0, 1.0],  # one-hot on the greedy action
        *ODD,
    ],
)
def test_q3_wrong_answers_fail(answer, capsys):
    """Unnormalised, equally weighted, near and neighbouring rows fail."""
    assert nb04.q3(answer) is False
    assert verdict(capsys).startswith("Not yet")


# --- question 4: the two selection rules ----------------------------------------------------------


def test_q4_reference_passes(capsys):
    """The reference probabilities under both rules pass."""
    ns = solution(4)
    assert nb04.q4(ns["p_sample"], ns["p_eps_greedy"]) is True
    assert verdict(capsys).startswith("Correct!")


RIGHT_SAMPLE = [0.15, 0.405, 0.445]
RIGHT_GREEDY = [0.2 / 3, 0.2 / 3, 1 - 0.4 / 3]


@pytest.mark.parametrize(
    ("p_sample", "p_eps_greedy"),
    [
        (RIGHT_SAMPLE, [0.1, 0.1, 0.8]),  # 1 - eps for the greedy action, eps / (N - 1) others
        (RIGHT_SAMPLE, [1 / 6, 1 / 6, 2 / 3]),  # the notebook's epsilon 0.5, not 0.2
        (RIGHT_SAMPLE, [0.0, 0.0, 1.0]),  # greedy only
        (RIGHT_SAMPLE, [0.07, 0.065, 0.865]),  # a near miss
        ([1 / 3] * 3, RIGHT_GREEDY),  # sampling is not uniform
        (RIGHT_GREEDY, RIGHT_SAMPLE),  # swapped
        (RIGHT_SAMPLE, None),
        (None, RIGHT_GREEDY),
        ("0.15, 0.405, 0.445", RIGHT_GREEDY),
        (RIGHT_SAMPLE, [True, False, False]),
        (RIGHT_SAMPLE, {"CCW": 0.867}),
    ],
)
def test_q4_wrong_answers_fail(p_sample, p_eps_greedy, capsys):
    """The naive epsilon-greedy split, another epsilon, swaps, wrong types fail."""
    assert nb04.q4(p_sample, p_eps_greedy) is False
    assert verdict(capsys).startswith("Not yet")


def test_selection_probabilities_match_select_by_rule():
    """The library's exact probabilities are what select_by_rule draws (ties included)."""
    rng = np.random.default_rng(0)
    for p in (np.array([0.15, 0.405, 0.445]), np.array([0.2, 0.4, 0.4])):
        for rule, eps in (("sample", 0.0), ("epsilon_greedy", 0.2), ("epsilon_greedy", 0.5)):
            draws = np.bincount([select_by_rule(rng, p, rule, eps) for _ in range(40_000)], None, 3)
            exact = selection_probabilities(p, rule, eps)
            assert np.isclose(exact.sum(), 1.0)
            assert np.all(np.abs(draws / 40_000 - exact) < 0.01)
    n, eps = 3, 0.2
    greedy = selection_probabilities(np.array([0.15, 0.405, 0.445]), "epsilon_greedy", eps)
    assert np.allclose(greedy, [eps / n, eps / n, (n - eps * (n - 1)) / n])  # the paper's formula


@pytest.mark.parametrize(
    ("p", "rule", "eps"),
    [([0.5, 0.5], "boltzmann", 0.1), ([0.5, 0.5], "sample", 1.5), ([], "sample", 0)],
)
def test_selection_probabilities_check_at_the_door(p, rule, eps):
    """An unknown rule, a bad epsilon or an empty p is refused."""
    with pytest.raises(ValueError):
        selection_probabilities(np.array(p), rule, eps)


# --- question 5: a skill of your own --------------------------------------------------------------


def _aim(state: int) -> tuple[int, int]:
    x, y, o = WORLD.decode(state)
    gx, gy = WORLD.goal_cell
    return HEADINGS.index((int(np.sign(gx - x)), int(np.sign(gy - y)))), o


def cw_only(state: int) -> int:
    """Goal-aware, but always turns clockwise (passed the old checker, 3,200 steps)."""
    target, o = _aim(state)
    return 0 if target == o else 1


def ccw_only(state: int) -> int:
    """Goal-aware, but always turns counter-clockwise."""
    target, o = _aim(state)
    return 0 if target == o else 2


def wrong_way(state: int) -> int:
    """Turns the longer way round."""
    target, o = _aim(state)
    turns = (target - o) % 8
    return 0 if turns == 0 else 2 if turns <= 4 else 1


def fixed_ne(state: int) -> int:
    """Goal-blind: turn CW until facing NE, then FWD (S->G is an exact NE diagonal)."""
    return 0 if WORLD.decode(state)[2] == 1 else 1


@cache
def reference_skill():
    """The notebook's reference skill (question 5)."""
    return solution(5)["my_skill"]


def soft(state: int) -> np.ndarray:
    """The reference rule as a distribution: 0.6 on its action, 0.2 on each other."""
    p = np.full(3, 0.2)
    p[reference_skill()(state)] = 0.6
    return p


def test_q5_reference_passes(capsys):
    """The notebook's 'face the goal, then go' skill passes."""
    assert nb04.q5(reference_skill()) is True
    out = verdict(capsys)
    assert out.startswith("Correct!") and "OA alone" in out and "one-hot" in out
    assert out.count("\n") == 1  # one verdict, one line


def test_skill_table_shows_the_checkers_runs(capsys):
    """Sec. 7: the table under the checker uses its runs: the mean it printed is the table's."""
    nb04.q5(reference_skill())
    printed = verdict(capsys).split(" learning steps on average")[0].split()[-1]
    table = nb04.skill_table(reference_skill())
    assert list(table.index) == ["TRA (no skill)", "OA alone", "OA + yours (1, 1, 1)"]
    assert f"{table.loc['OA + yours (1, 1, 1)', 'censored mean']:,.0f}" == printed
    runs = nb04.skill_runs(reference_skill())
    assert (
        table.loc["TRA (no skill)", "converged"]
        == f"{sum(c is not None for c in runs['TRA'])} of 10"
    )
    lower = nb04.skill_table(reference_skill(), weights=(1.0, 1.0, 0.5))
    assert lower.loc["OA + yours (1, 1, 0.5)", "censored mean"] != float(printed.replace(",", ""))
    assert nb04.skill_table(lambda s: None) is None  # a broken skill: a hint, no exception
    assert "missing return" in verdict(capsys)


def nearest_heading(state: int) -> int:
    """Another rounding: the heading nearest in angle to the goal (ties to the smaller index)."""
    x, y, o = WORLD.decode(state)
    gx, gy = WORLD.goal_cell
    angle = np.arctan2(gx - x, -(gy - y))  # clockwise from North, y growing South
    target = int(np.round(angle / (np.pi / 4))) % 8
    turns = (target - o) % 8
    return 0 if turns == 0 else 1 if turns <= 4 else 2


def behind_ccw_or_split(state: int) -> np.ndarray:
    """The reference, but CCW (as a 0.5/0.5 split with CW) when the goal is directly behind."""
    target, o = _aim(state)
    turns = (target - o) % 8
    p = np.zeros(3)
    if turns == 4:
        p[1:] = 0.5
    else:
        p[0 if turns == 0 else 1 if turns < 4 else 2] = 1.0
    return p


@pytest.mark.parametrize("skill", [nearest_heading, behind_ccw_or_split])
def test_q5_accepts_either_choice_where_the_question_leaves_one(skill, capsys):
    """Sec. 7: another rounding off the exact headings, and either turn when G is behind, pass."""
    assert nb04.q5(skill) is True
    assert verdict(capsys).startswith("Correct!")


def test_q5_soft_skill_passes_and_is_not_called_one_hot(capsys):
    """A soft skill passes; the message does not call it one-hot."""
    assert nb04.q5(soft) is True
    out = verdict(capsys)
    assert out.startswith("Correct!") and "one-hot" not in out


@pytest.mark.parametrize("skill", [cw_only, ccw_only, wrong_way, fixed_ne])
def test_q5_always_turn_and_goal_blind_skills_fail(skill, capsys):
    """Always-turn, wrong-way and goal-blind skills fail, with the aim hint."""
    assert nb04.q5(skill) is False
    assert "the shorter way" in verdict(capsys)


@pytest.mark.parametrize(
    "answer",
    [
        None,
        "not a function",
        lambda s: 0,  # always FWD
        lambda s: 1,  # turns forever
        lambda s: 7,  # not an action
        lambda s: 1 / 0,  # raises
        lambda s: [0.5, 0.5, 0.5],  # not a distribution
        lambda s: [1 / 3, 1 / 3, 1 / 3],  # no preference at all
        lambda s: True,  # a bool is not an action
    ],
)
def test_q5_wrong_skills_fail_without_raising(answer, capsys):
    """Broken or goal-less skills are 'not yet', with a message; nothing raises."""
    assert nb04.q5(answer) is False
    assert verdict(capsys).startswith("Not yet:")


def test_q5_uniform_skill_is_told_it_has_no_preference(capsys):
    """A uniform skill is not told its most likely action is FWD (that would be a tie-break)."""
    assert nb04.q5(lambda s: [1 / 3, 1 / 3, 1 / 3]) is False
    out = verdict(capsys)
    assert "no preference" in out and "most likely action is" not in out


def test_q5_tie_with_a_wrong_action_fails(capsys):
    """A tie of the right turn with FWD is no 'most likely action': it fails, named as a tie."""

    def fwd_tie(state):
        p = np.zeros(3)
        p[reference_skill()(state)] = 0.5
        p[0] += 0.5
        return p

    assert nb04.q5(fwd_tie) is False
    assert "ties FWD and" in verdict(capsys)


def test_q5_skill_returning_none_is_told_to_return(capsys):
    """A function that forgets its return gets 'missing return?', not float()'s message."""

    def forgot(state):
        reference_skill()(state)

    assert nb04.q5(forgot) is False
    out = verdict(capsys)
    assert out.startswith("Not yet:") and "returned None - missing return?" in out
    assert "NoneType" not in out


@pytest.mark.parametrize(
    ("runs", "expected"),
    [
        ([1_000] * 9 + [None], "1 of 10 runs did not converge"),  # one run does not converge
        ([50_000] * 10, "no faster"),  # converges, but slower than the TRA
    ],
)
def test_q5_slow_mixtures_fail(runs, expected, monkeypatch, capsys):
    """An aimed skill whose mixture does not converge, or is no faster than TRA, fails."""
    fake = {"TRA": [20_000] * 10, "OA": [2_000] * 10, "OA+yours": runs}
    monkeypatch.setattr(nb04_skill, "skill_runs", lambda *args, **kwargs: fake)
    assert nb04.q5(reference_skill()) is False
    out = verdict(capsys)
    assert out.startswith("Not yet:") and expected in out


# --- variants (issue 22): each student's own numbers ----------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(4).integers(0, 2**56, 60)]
#: The answer variables of questions 1-4.
ANSWERS = {1: ("p_gh",), 2: ("p_max_far",), 3: ("p_ecm_q3",), 4: ("p_sample", "p_eps_greedy")}


def _answers(k: int, check) -> tuple:
    ns = solution(k, check)
    return tuple(ns[name] for name in ANSWERS[k])


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_each_variant_is_solved_by_the_notebooks_solution(k, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        check = nb04.variant(seed)
        assert getattr(check, f"q{k}")(*_answers(k, check)) is True, (k, seed)
    capsys.readouterr()


@pytest.mark.parametrize("k", sorted(ANSWERS))
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    answers = {seed: _answers(k, nb04.variant(seed)) for seed in SEEDS}
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(nb04.variant(b), f"q{k}")(*answers[a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    capsys.readouterr()


def _clear(p: np.ndarray) -> bool:
    top = np.sort(p)
    return top[-1] - top[-2] > givens.CLEAR_GAP


def test_variants_are_good_questions():
    """Over 100 seeds, each question's draw is a good question.

    q1: Q = gamma^(k-1) to 4 decimals, one shortest first action, the row at T far from 0, 1,
    1/3 and from the row at T = 1; q2: the largest probability clearly above 1/3 and apart from
    the gamma^k slip; q3/q4: a one-hot learner, GH's lean of distinct entries in [0.25, 0.45],
    weights not all equal, one clear greedy action of p_ECM, the plain average another row; q4's
    epsilon not the notebook's, the naive 1 - eps split another answer.
    """
    for seed in range(100):
        g1 = nb04.q1_givens(question_variant(seed, "q1"))
        k = np.array(g1["actions_to_goal"])
        assert sorted(k - k.min())[1] >= 1 and g1["gamma"] in givens.GAMMAS
        assert np.allclose(g1["q"], np.round(g1["gamma"] ** (k - 1.0), 4))
        row, flat = softmax(np.array(g1["q"]), g1["temperature"]), softmax(np.array(g1["q"]), 1)
        assert 0.01 < row.min() and row.max() < 0.99 and np.abs(row - 1 / 3).min() > 0.01
        assert g1["temperature"] < 1 and np.abs(row - flat).max() > 0.01
        g2 = nb04.q2_givens(question_variant(seed, "q2"))
        k2 = np.array(g2["actions_to_goal"], dtype=float)
        truth = softmax(g2["gamma"] ** (k2 - 1), 1.0).max()
        assert g2["temperature"] == 1.0 and min(k2) >= 12
        assert 1 / 3 + 5e-4 < truth < 0.345
        assert abs(truth - softmax(g2["gamma"] ** k2, 1.0).max()) > 2.5e-4
        for q in (3, 4):
            g = getattr(nb04, f"q{q}_givens")(question_variant(seed, f"q{q}"))
            rows, w = np.array(g["p_sources"]), np.array(g["weights"])
            assert sorted(rows[0]) == [0, 0, 1] and np.allclose(rows.sum(axis=1), 1)
            assert len(set(rows[2])) == 3 and 0.25 <= rows[2].min() <= rows[2].max() <= 0.45
            assert len(set(w)) > 1 and set(w) <= set(givens.WEIGHTS)
            p = w @ rows / w.sum()
            assert _clear(p) and np.abs(p - rows.mean(axis=0)).max() > 0.01
        g4 = nb04.q4_givens(question_variant(seed, "q4"))
        assert g4["epsilon"] in givens.EPSILONS and g4["epsilon"] != GridConfig().rule_epsilon


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the numbers are those every public edition prints."""
    assert nb04.q1_givens()["q"] == (0.729, 0.81, 0.6561)
    assert nb04.q1_givens()["temperature"] == 0.1
    assert nb04.q2_givens() == {"gamma": 0.9, "actions_to_goal": (20, 21, 23), "temperature": 1.0}
    assert nb04.q3_givens()["p_sources"] == ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.30, 0.31, 0.39))
    assert nb04.q3_givens()["weights"] == (1.0, 1.0, 2.0)
    assert nb04.q4_givens() == {**nb04.q3_givens(), "epsilon": 0.2}


def test_the_notebooks_epsilon_is_named_as_a_slip(capsys):
    """Question 4 at the experiment's epsilon (0.5) instead of the one given: the hint says so."""
    assert nb04.q4(RIGHT_SAMPLE, [1 / 6, 1 / 6, 2 / 3]) is False
    assert "experiment's epsilon (0.5)" in verdict(capsys)


def test_a_variants_slips_get_their_hints(capsys):
    """A variant's T = 1 row (q1), gamma^k slip (q2) and plain average (q3) are named."""
    for seed in SEEDS[:10]:
        check = nb04.variant(seed)
        g1, g2, g3 = check.q1_givens(), check.q2_givens(), check.q3_givens()
        assert check.q1(softmax(np.array(g1["q"]), 1.0).tolist()) is False
        assert "row at T = 1" in verdict(capsys)
        k = np.array(g2["actions_to_goal"], dtype=float)
        assert check.q2(float(softmax(g2["gamma"] ** k, 1.0).max())) is False
        assert "gamma^(k - 1)" in verdict(capsys)
        assert check.q3(np.array(g3["p_sources"]).mean(axis=0).tolist()) is False
        assert "plain average" in verdict(capsys)
