"""Notebook 05: every reference solution passes its checker; wrong answers fail; nothing raises.

The by-hand questions (1, 3, 4, 5) have a variant per student; the predictions (2, 6, 7) are
recorded before their experiment and revealed by it, and every question is graded on the setting
it states, whatever ``config`` the notebook hands its checker.
"""

import contextlib
import io
from dataclasses import replace
from pathlib import Path

import nbformat
import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.ecm import Mixture
from priorlab.ecm.mixture import select_by_rule, selection_probabilities
from priorlab.envs.gridworld import ACTIONS, GridWorld
from priorlab.exercises import nb05 as check
from priorlab.exercises import nb05_family
from priorlab.exercises.predictions import BOOK
from priorlab.exercises.sending import to_data
from priorlab.exercises.variants import question_variant
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf
from priorlab.skills.gridworld import softmax

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "05-ablations.ipynb"
CONFIG = gw.GridConfig()
WORLDS = ab.paper_worlds(sizes=gw.PAPER_WORLDS)
#: The notebook's cells that print the givens of questions 1, 3, 4 and 5 (``g1`` ... ``g5``).
GIVENS_CELLS = ("q1givens", "q3givens", "q4givens", "q5givens")
#: Each question's answer variable.
NAMES = {
    1: "p_fwd",
    2: "prediction_2",
    3: "greedy_by_w_oa",
    4: "greedy_by_t",
    5: "p_leave",
    6: "prediction_6",
    7: "prediction_7",
}
PREDICTIONS = (2, 6, 7)
BY_HAND = (1, 3, 4, 5)


#: Every test starts with no prediction recorded and no experiment run (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("fresh_book")


def _namespace(checker=check) -> dict:
    """The names the solution cells see: the imports, ``config``, ``worlds``, the givens cells'."""
    cells = {c.get("id"): c for c in nbformat.read(NOTEBOOK, as_version=4).cells}
    ns = {
        "np": np,
        "ab": ab,
        "gw": gw,
        "mf": mf,
        "check": checker,
        "Mixture": Mixture,
        "selection_probabilities": selection_probabilities,
        "softmax": softmax,
        "ACTIONS": ACTIONS,
        "replace": replace,
        "config": CONFIG,
        "seed": 0,
        "worlds": WORLDS,
        "world10": GridWorld.from_text(WORLDS[0].map_text),
        "A": check.state_a(),
        "B": check.state_b(),
    }
    with contextlib.redirect_stdout(io.StringIO()):  # the givens cells print them
        for cid in GIVENS_CELLS:
            exec(cells[cid].source, ns)  # the notebook is ours
    return ns


def solve(k: int, checker=check) -> object:
    """Run the instructor notebook's solution of question ``k`` and return its answer."""
    ns = _namespace(checker)
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), ns)  # the notebook is ours
    return ns[NAMES[k]]


@pytest.fixture(scope="module")
def answers():
    """The reference answers of the seven questions (the published ones)."""
    return {k: solve(k) for k in NAMES}


def grade(k: int, answer: object, config: object = CONFIG) -> bool:
    """Question ``k`` in a fresh kernel: a prediction is checked, then its experiment run."""
    fn = getattr(check, f"q{k}")
    if k not in PREDICTIONS:
        return fn(answer)
    BOOK.recorded.clear()
    BOOK.ran.clear()
    fn(answer, config)  # the check cell: records a valid prediction, or hints on its form
    return check.reveal(f"q{k}", config)  # the experiment's cell


@pytest.mark.parametrize("k", range(1, 8))
def test_reference_solutions_pass(answers, capsys, k):
    """Each reference answer is accepted with a 'Correct!' verdict."""
    assert grade(k, answers[k]) is True
    assert "Correct!" in capsys.readouterr().out


def test_reference_values():
    """The reference answers are the values the notebook's text reads off them (published)."""
    p_fwd = solve(1)
    assert p_fwd == pytest.approx({"TRA": 1 / 3, "OA": 1 / 6, "GH": 2 / 3, "OA+GH": 1 / 6})
    assert solve(3) == {0.0: "CW", 0.5: "CW", 1.0: "CW", 2.0: "FWD", 4.0: "FWD"}
    assert solve(4) == {0.05: "FWD", 0.1: "FWD", 0.3: "CCW", 1.0: "CCW"}
    assert solve(5)["TRA"] == 0.0


# --- question 1 -----------------------------------------------------------------------------


def p_ecm_fwd(g: dict) -> dict:
    """p_ECM(FWD) itself, without the selection rule (a typical mistake in question 1)."""
    return {
        c.name: float(
            Mixture(c.weights).distribution(np.array([g["p0"], *(g[k] for k in c.skills)]))[0]
        )
        for c in ab.PAPER_CONDITIONS
    }


def q1_at(g: dict, eps: float) -> dict:
    """Question 1's answer at ``g``'s state with another epsilon."""
    out = {}
    for c in ab.PAPER_CONDITIONS:
        p = Mixture(c.weights).distribution(np.array([g["p0"], *(g[k] for k in c.skills)]))
        out[c.name] = float(selection_probabilities(p, "epsilon_greedy", eps)[0])
    return out


def test_q1_wrong_answers(answers, capsys):
    """p_ECM without the rule, swapped conditions, rounding misses and garbage are refused."""
    right = answers[1]
    assert check.q1(p_ecm_fwd(check.state_a())) is False
    assert "p_ECM(FWD) itself" in capsys.readouterr().out
    swapped = {**right, "GH": right["OA+GH"], "OA+GH": right["GH"]}
    assert check.q1(swapped) is False
    assert check.q1({**right, "GH": right["GH"] + 0.002}) is False
    assert check.q1({k: 1 / 3 for k in right}) is False  # uniform
    assert check.q1({**right, "OA": "0.167"}) is False
    assert check.q1({**right, "OA": True}) is False
    assert check.q1(list(right.values())) is False
    assert check.q1({"TRA": 0.333}) is False
    # another epsilon is another truth
    assert check.q1(q1_at(check.state_a(), 0.2)) is False


def test_q1_is_about_its_own_epsilon_not_the_config(capsys):
    """A variant's epsilon is printed with its state; the answer at config.rule_epsilon is named."""
    for seed in range(20):
        c = check.variant(seed)
        g = c.q1_givens()
        assert g["epsilon"] != CONFIG.rule_epsilon
        assert c.q1(q1_at(g, CONFIG.rule_epsilon)) is False
        assert "the rule at config.rule_epsilon" in capsys.readouterr().out


def test_q1_rounded_answer_passes(answers):
    """An answer to 3 decimals is accepted."""
    assert check.q1({k: round(v, 3) for k, v in answers[1].items()}) is True


# --- question 2 -----------------------------------------------------------------------------


@pytest.mark.parametrize("answer", ["GH", "gh", "", "OA+GH", None, 1, True, ["OA"]])
def test_q2_wrong_answers(answer):
    """The slower skill (by censored mean), the pair, and garbage are refused."""
    assert grade(2, answer) is False


def test_q2_answer_is_the_censored_mean_not_the_median():
    """On 10x10 GH alone has the lower median but OA alone the lower censored mean."""
    results, _ = ab.run_conditions([WORLDS[0]], ab.PAPER_CONDITIONS[1:3], CONFIG)
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    s = stats.set_index("condition")
    assert s.loc["GH", "median"] < s.loc["OA", "median"]
    assert s.loc["OA", "censored_mean"] < s.loc["GH", "censored_mean"]
    assert grade(2, "OA") is True


# --- questions 3 and 4 ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "answer",
    [
        {0.0: "CW", 0.5: "CW", 1.0: "FWD", 2.0: "FWD", 4.0: "FWD"},  # tie at 1 broken the wrong way
        {0.0: "CW", 0.5: "CW", 1.0: "CW", 2.0: "CW", 4.0: "CW"},  # the learner always wins
        {0.0: "FWD", 0.5: "FWD", 1.0: "FWD", 2.0: "FWD", 4.0: "FWD"},  # OA always wins
        {0: 1, 0.5: 1, 1: 1, 2: 0, 4: 0},  # action indices, not names
        {"0": "CW", "0.5": "CW", "1": "CW", "2": "FWD", "4": "FWD"},  # string keys
        {0.0: "CW", 1.0: "CW", 2.0: "FWD", 4.0: "FWD"},  # a weight missing
        ["CW", "CW", "CW", "FWD", "FWD"],
        "CWCWCWFWDFWD",
        None,
    ],
)
def test_q3_wrong_answers(answer):
    """Wrong greedy actions, indices instead of names, a missing weight and garbage fail."""
    assert check.q3(answer) is False


def test_q3_accepts_int_keys_and_lower_case(answers):
    """Keys 0, 1, 2, 4 (ints) and lower-case names are the same answer."""
    relaxed = {int(k) if k == int(k) else k: v.lower() for k, v in answers[3].items()}
    assert check.q3(relaxed) is True


@pytest.mark.parametrize(
    "answer",
    [
        {0.05: "FWD", 0.1: "CCW", 0.3: "CCW", 1.0: "CCW"},  # flips too early
        {0.05: "FWD", 0.1: "FWD", 0.3: "FWD", 1.0: "CCW"},  # flips too late
        {0.05: "CCW", 0.1: "CCW", 0.3: "CCW", 1.0: "CCW"},  # the T = 1 answer everywhere
        {0.05: "FWD", 0.1: "FWD", 0.3: "CW", 1.0: "CW"},  # the wrong turn
        {0.05: 0, 0.1: 0, 0.3: 2, 1.0: 2},
        {0.05: "FWD", 0.1: "FWD", 0.3: "CCW"},
        "FWD",
        None,
    ],
)
def test_q4_wrong_answers(answer):
    """Wrong actions at some temperature, indices, a missing temperature and garbage fail."""
    assert check.q4(answer) is False


def test_a_classmates_keys_are_named_as_such(capsys):
    """Question 3's answer for another student's w_OA: the keys asked are named in the hint."""
    mine, theirs = check.variant(1), check.variant(2)
    answer = solve(3, theirs)
    if set(answer) != set(mine.q3_givens()["w_oa"]):
        assert mine.q3(answer) is False
        out = capsys.readouterr().out
        assert "is not one of them" in out or "missing" in out


# --- question 5 -----------------------------------------------------------------------------


def p_leave_epsilon_greedy() -> dict:
    """P(not CW | B) under the epsilon-greedy rule (the other rule: a neighbouring quantity)."""
    b = check.state_b()
    out = {}
    for c in ab.PAPER_CONDITIONS:
        p = Mixture(c.weights).distribution(np.array([b["p0"], *(b[k] for k in c.skills)]))
        out[c.name] = float(
            1 - selection_probabilities(p, "epsilon_greedy", CONFIG.rule_epsilon)[1]
        )
    return out


def test_q5_wrong_answers(answers):
    """The epsilon-greedy values, P(CW) instead of P(not CW), near misses and garbage fail."""
    right = answers[5]
    assert check.q5(p_leave_epsilon_greedy()) is False
    assert check.q5({k: 1 - v for k, v in right.items()}) is False
    assert check.q5({**right, "OA+GH": right["OA+GH"] + 0.002}) is False
    assert check.q5({k: 0.0 for k in right}) is False
    assert check.q5({**right, "TRA": "0"}) is False
    assert check.q5({**right, "TRA": False}) is False
    assert check.q5({**right, "GH": float("nan")}) is False
    assert check.q5(None) is False


def test_q5_rounded_answer_passes(answers):
    """An answer to 3 decimals is accepted."""
    assert check.q5({k: round(v, 3) for k, v in answers[5].items()}) is True


# --- question 6 -----------------------------------------------------------------------------


@pytest.mark.parametrize("answer", [4, 6, 27, 30, -1, 1.5, "0", False, None, [0]])
def test_q6_wrong_answers(answer):
    """Counts more than 3 runs off (OA's 6, TRA's 27 under epsilon-greedy), non-counts fail."""
    assert grade(6, answer) is False


@pytest.mark.parametrize("answer", [0, 3, 2.0, np.int64(1)])
def test_q6_close_predictions_pass(answer):
    """Predictions within 3 runs of the outcome (0 of 30) count."""
    assert grade(6, answer) is True


def test_q6_truth_is_the_rule_comparison():
    """Question 6's truth is the sampling half of the notebook's rule_comparison call."""
    spec = replace(WORLDS[0], budget=check.RULE_BUDGET)
    rules = ab.rule_comparison(spec, ab.PAPER_CONDITIONS[:1], CONFIG)
    sample = rules[rules["rule"] == "sample"]
    truth = (int(sample["converged"].sum()), len(sample))
    assert nb05_family._tra_sample_converged() == truth


# --- answers' forms -------------------------------------------------------------------------


def test_float32_keys_match_within_tolerance(answers, capsys):
    """np.float32 keys (0.1 is 0.10000000149...) are the weights and temperatures themselves."""
    assert check.q3({np.float32(k): v for k, v in answers[3].items()}) is True
    assert check.q4({np.float32(k): v for k, v in answers[4].items()}) is True
    capsys.readouterr()
    # a key that is no temperature is named as such, not reported as a missing entry
    off = {(0.11 if k == 0.1 else k): v for k, v in answers[4].items()}
    assert check.q4(off) is False
    out = capsys.readouterr().out
    assert "0.11 is not one of them" in out and "missing" not in out
    # two keys for the same temperature are refused
    twice = {**answers[4], np.float32(0.1): answers[4][0.1]}
    assert check.q4(twice) is False
    assert "two entries" in capsys.readouterr().out
    assert check.q3({**answers[3], float("nan"): "CW"}) is False


def test_zero_d_arrays_are_numbers(answers):
    """np.array(0.5) (a 0-d array, what numpy reductions may give) counts as its number."""
    assert check.q1({k: np.array(v) for k, v in answers[1].items()}) is True
    assert check.q5({k: np.array(v) for k, v in answers[5].items()}) is True
    assert grade(6, np.array(answers[6])) is True
    # but not a 1-element vector, a 0-d bool array, or a 0-d array of a wrong value
    assert check.q1({**answers[1], "OA": np.array([answers[1]["OA"]])}) is False
    assert check.q5({**answers[5], "TRA": np.array(False)}) is False
    assert check.q5({**answers[5], "GH": np.array(answers[5]["GH"] + 0.01)}) is False
    assert grade(6, np.array(27)) is False


def test_epsilon_greedy_probabilities_match_the_rule():
    """The rule's probabilities at A (question 1's truth) are those of select_by_rule."""
    a = check.state_a()
    rng = np.random.default_rng(0)
    for c in ab.PAPER_CONDITIONS:
        p = Mixture(c.weights).distribution(np.array([a["p0"], *(a[k] for k in c.skills)]))
        draws = [
            select_by_rule(rng, p, "epsilon_greedy", CONFIG.rule_epsilon) for _ in range(20_000)
        ]
        freq = np.bincount(draws, minlength=3) / len(draws)
        exact = selection_probabilities(p, "epsilon_greedy", CONFIG.rule_epsilon)
        assert np.allclose(freq, exact, atol=0.015)


GARBAGE = [None, ..., "x", True, 0.5, float("nan"), [1, 2], {"a": 1}, {1.0: None}, object()]


@pytest.mark.parametrize("k", range(1, 8))
@pytest.mark.parametrize("answer", GARBAGE)
def test_checkers_never_raise(k, answer, capsys):
    """Whatever they are handed, the checkers print 'Not yet' and return False."""
    assert grade(k, answer) is False
    assert capsys.readouterr().out.startswith("Not yet")


# --- question 7 -----------------------------------------------------------------------------


def family_medians_by_hand(config: gw.GridConfig) -> dict[str, float]:
    """Question 7's truth recomputed apart: the notebook's family run afresh, medians by size."""
    runs, _ = mf.run_family(check.FAMILY, config, nb05_family.FAMILY_SEED)
    table = mf.per_map(runs)
    return {size: float(np.median(table.loc[table["size"] == size, "ratio"])) for size in mf.SIZES}


def test_the_predictions_and_states_are_re_exported():
    """check.q2, q6, q7, FAMILY and the states are nb05_family's; the family is a small one."""
    for name in ("q2", "q6", "q7", "FAMILY", "state_a", "state_b", "kind_a_states"):
        assert getattr(check, name) is getattr(nb05_family, name) and name in check.__all__
    assert check.FAMILY.sizes == tuple(mf.SIZES) and nb05_family.FAMILY_SEED == 0
    assert check.FAMILY.maps * check.FAMILY.runs < mf.FamilyConfig().maps * mf.FamilyConfig().runs
    assert not hasattr(nb05_family, "family_medians")  # no public call returns q7's truth


def test_q7_truth_is_an_independent_recomputation(answers):
    """The checker's medians are those of run_family + per_map + np.median; smaller at 25x25."""
    by_hand = family_medians_by_hand(CONFIG)
    assert nb05_family._family_medians() == pytest.approx(by_hand, rel=1e-12)
    assert by_hand["25x25"] < by_hand["10x10"]
    assert answers[7] == "smaller"


def test_q7_memo_returns_copies():
    """The family runs once per (family, config, seed); changing the copies leaves the memo."""
    runs, maps = mf.run_family_cached(check.FAMILY, CONFIG, 0)
    runs["converged"] = False
    maps["map_text"] = ""
    again, maps_again = mf.run_family_cached(check.FAMILY, CONFIG, 0)
    assert again["converged"].any() and (maps_again["map_text"] != "").all()


@pytest.mark.parametrize("answer", ["smaller", "Smaller", " SMALLER\n"])
def test_q7_right_answer_passes_whatever_its_case_and_spaces(answer, capsys):
    """Case and surrounding spaces are ignored (answers.choice); the outcome is printed."""
    assert grade(7, answer) is True
    out = capsys.readouterr().out
    assert "Correct!" in out and "smaller" in out
    medians = nb05_family._family_medians()
    assert f"{medians['25x25']:.1f}" in out and f"{medians['10x10']:.1f}" in out


@pytest.mark.parametrize(
    "answer", ["larger", "LARGER ", "bigger", "", "same", None, 1, True, ["larger"], ("smaller",)]
)
def test_q7_wrong_answers(answer, capsys):
    """The other answer (any case), other words and non-strings are refused, never raised."""
    assert grade(7, answer) is False
    out = capsys.readouterr().out
    assert "Not yet" in out
    if not isinstance(answer, str) or answer.strip().lower() not in ("larger", "smaller"):
        assert out.startswith('Not yet: predict "larger" or "smaller"')


# --- issue 22 B: predictions that cannot be brute-forced --------------------------------------

#: Every option of each prediction, and a malformed one.
OPTIONS = {2: ["OA", "GH"], 6: list(range(31)), 7: ["larger", "smaller"]}
MALFORMED = {2: "OA+GH", 6: 31, 7: "bigger"}


@pytest.mark.parametrize("k", PREDICTIONS)
def test_before_the_experiment_no_option_is_told_right_or_wrong(k, capsys):
    """Every option, tried in the check cell before the experiment, is only recorded."""
    fn = getattr(check, f"q{k}")
    for option in OPTIONS[k]:
        assert fn(option, CONFIG) is False
        out = capsys.readouterr().out
        assert out.startswith("Prediction recorded") and out.count("\n") == 1, out
        assert "Correct" not in out and "Not yet" not in out
    assert fn(MALFORMED[k], CONFIG) is False
    assert capsys.readouterr().out.startswith("Not yet: ")  # its form hint
    # the last valid option tried is the one recorded; the experiment reveals its verdict
    last = OPTIONS[k][-1]
    right = getattr(nb05_family, f"q{k}").question.check(last)
    capsys.readouterr()
    assert check.reveal(f"q{k}", CONFIG) is right
    assert ("Correct!" in capsys.readouterr().out) is right


@pytest.mark.parametrize("k", PREDICTIONS)
def test_after_the_experiment_the_recorded_prediction_is_judged(k, answers, capsys):
    """A prediction changed after the experiment is judged as recorded before it."""
    fn = getattr(check, f"q{k}")
    wrong = {2: "GH", 6: 20, 7: "larger"}[k]
    fn(wrong, CONFIG)
    assert check.reveal(f"q{k}", CONFIG) is False
    capsys.readouterr()
    assert fn(answers[k], CONFIG) is False  # the right answer, now: too late
    out = capsys.readouterr().out
    assert "as recorded before the experiment" in out and "Not yet" in out


def test_a_reveal_without_a_prediction_says_so(capsys):
    """An experiment run before its check cell: the reveal says no prediction was recorded."""
    assert check.reveal("q2", CONFIG) is False
    assert "no prediction was recorded" in capsys.readouterr().out
    assert check.q2("OA", CONFIG) is True  # judged at once, with a note
    assert "after its result" in capsys.readouterr().out


def test_a_students_own_checker_records_and_reveals(capsys):
    """With a notebook seed (a student's edition), the check cell and the reveal meet."""
    mine = check.variant(123456789)
    for k, right in ((2, "OA"), (6, 0), (7, "smaller")):
        assert getattr(mine, f"q{k}")(right, CONFIG) is False
        assert "Prediction recorded" in capsys.readouterr().out
        assert mine.reveal(f"q{k}", CONFIG) is True
        assert "Correct!" in capsys.readouterr().out


def test_each_prediction_is_revealed_by_its_experiment_cell():
    """The notebook: each prediction's check cell comes before the cell that reveals it."""
    cells = nbformat.read(NOTEBOOK, as_version=4).cells
    ids = [c.get("id") for c in cells]
    for k, grade_id in ((2, "grade02a"), (6, "grade06a"), (7, "grade07a")):
        reveals = [
            i for i, c in enumerate(cells) if f'check.reveal("q{k}", config, seed)' in c.source
        ]
        assert len(reveals) == 1 and reveals[0] > ids.index(grade_id), k
        assert "_cached(" in cells[reveals[0]].source  # the experiment itself


def test_the_grader_decides_a_prediction_on_its_value():
    """The grader's path (no kernel, no book): the recorded value, right or wrong, or made."""
    q = check.q2.question
    assert q.grade([to_data("OA")], [None])[0] is True
    assert q.grade([to_data("GH")], [None])[0] is False
    assert q.grade([to_data("GH")], [None], predictions="made")[0] is True
    assert q.grade([to_data("OA+GH")], [None], predictions="made")[0] is False


# --- issue 23 B: every question on its stated setting --------------------------------------


@pytest.mark.parametrize(
    "config", [replace(CONFIG, rule_epsilon=0.3), replace(CONFIG, gh_max_steps=1), {"epsilon": 0.5}]
)
def test_a_changed_config_changes_no_verdict(config, answers, capsys):
    """A student's config changes no prediction's verdict: the stated setting's, with a note.

    Another epsilon, a config the runner would refuse, or no GridConfig at all.
    """
    for k in PREDICTIONS:
        assert grade(k, answers[k], config) is True
        out = capsys.readouterr().out
        assert out.count("is not the stated GridConfig()") == 1 and "Correct!" in out
        assert "GridConfig() and base seed 0" in out
    for k in PREDICTIONS:  # the stated config: no note
        assert grade(k, answers[k], CONFIG) is True
        assert "not the stated" not in capsys.readouterr().out


def test_a_changed_seed_is_named_and_changes_no_verdict(answers, capsys):
    """A student's seed changes no prediction's verdict, and the verdict says whose numbers."""
    for k in PREDICTIONS:
        BOOK.recorded.clear()
        BOOK.ran.clear()
        getattr(check, f"q{k}")(answers[k], CONFIG, 7)
        assert check.reveal(f"q{k}", CONFIG, 7) is True
        out = capsys.readouterr().out
        assert out.count("`seed` is not the stated base seed 0") == 1
        assert "GridConfig() and base seed 0" in out and "not your run's" in out
    for k in PREDICTIONS:  # the stated seed: no note
        getattr(check, f"q{k}")(answers[k], CONFIG, 0)
        check.reveal(f"q{k}", CONFIG, 0)
    assert "is not the stated" not in capsys.readouterr().out


def test_no_by_hand_question_takes_the_config():
    """Questions 1, 3, 4 and 5 take their setting from their givens only."""
    import inspect

    for k in BY_HAND:
        assert list(inspect.signature(getattr(check, f"q{k}")).parameters) == ["answer", "variant"]


# --- issue 22 A: variants ---------------------------------------------------------------------

SEEDS = [int(x) for x in np.random.default_rng(5).integers(0, 2**56, 60)]


@pytest.mark.parametrize("k", BY_HAND)
def test_each_variant_is_solved_by_the_notebooks_solution(k, capsys):
    """For 60 students' seeds, the solution cell (run on their givens) is right for them."""
    for seed in SEEDS:
        mine = check.variant(seed)
        assert getattr(mine, f"q{k}")(solve(k, mine)) is True, (k, seed)
    capsys.readouterr()


@pytest.mark.parametrize("k", BY_HAND)
def test_a_classmates_answer_is_wrong_for_nearly_everyone(k, capsys):
    """Student A's right answer is wrong for student B in at least 9 pairs of 10."""
    right = {seed: solve(k, check.variant(seed)) for seed in SEEDS}
    pairs = list(zip(SEEDS, SEEDS[1:] + SEEDS[:1], strict=True))
    wrong = sum(not getattr(check.variant(b), f"q{k}")(right[a]) for a, b in pairs)
    assert wrong >= 0.9 * len(pairs), (k, wrong)
    capsys.readouterr()


def _lead(p: np.ndarray) -> float:
    top = np.sort(p)[::-1]
    return top[0] - top[1]


def test_variants_are_good_questions():
    """Over 100 seeds, each by-hand question's draw is a good question.

    The states are of their kinds (A: an interior obstacle ahead, p_0 uniform; B: OA's FWD, the
    learner's greedy a turn); q1's epsilon has two decimals, away from the experiment's, each
    p_ECM's greedy action clear or tied exactly, the slips apart; q3 and q4 ask five and four
    keys with a clear greedy action at each and two actions or more; q5's answers pairwise apart.
    """
    kind_a = {g["state"]: g for g in check.kind_a_states()}
    kind_b = {g["state"]: g for g in check.kind_b_states()}
    for seed in range(100):
        g1 = check.q1_givens(question_variant(seed, "q1"))
        assert kind_a[g1["state"]] == {k: v for k, v in g1.items() if k != "epsilon"}
        assert (
            round(g1["epsilon"], 2) == g1["epsilon"] and abs(round(100 * g1["epsilon"]) - 50) >= 5
        )
        for c in ab.PAPER_CONDITIONS:
            p = Mixture(c.weights).distribution(np.array([g1["p0"], *(g1[s] for s in c.skills)]))
            assert _lead(p) > check.CLEAR_GAP or np.sort(p)[-1] == np.sort(p)[-2]
        truth = q1_at(g1, g1["epsilon"])
        for slip in (p_ecm_fwd(g1), q1_at(g1, CONFIG.rule_epsilon)):
            assert max(abs(truth[n] - slip[n]) for n in truth) > 2 * check.TOLERANCE
        g3 = check.q3_givens(question_variant(seed, "q3"))
        assert g3["state"] in kind_b and len(g3["w_oa"]) == 5
        rows = np.array([g3["p0"], g3["OA"], g3["GH"]])
        p3 = [Mixture([g3["w_0"], w, g3["w_GH"]]).distribution(rows) for w in g3["w_oa"]]
        assert min(_lead(p) for p in p3) > check.CLEAR_GAP
        assert len({int(np.argmax(p)) for p in p3}) > 1
        g4 = check.q4_givens(question_variant(seed, "q4"))
        assert g4["state"] in kind_a and len(g4["temperatures"]) == 4
        p4 = [
            Mixture(g4["weights"]).distribution(
                np.array([g4["p0"], g4["OA"], softmax(np.array(g4["q_GH"]), t)])
            )
            for t in g4["temperatures"]
        ]
        assert min(_lead(p) for p in p4) > check.CLEAR_GAP
        assert len({int(np.argmax(p)) for p in p4}) > 1
        g5 = check.q5_givens(question_variant(seed, "q5"))
        assert g5["state"] in kind_b
        values = sorted(
            1
            - Mixture(g5["weights"][c.name]).distribution(
                np.array([g5["p0"], *(g5[s] for s in c.skills)])
            )[ACTIONS.index(g5["greedy"])]
            for c in ab.PAPER_CONDITIONS
        )
        assert min(np.diff(values)) > 2 * check.TOLERANCE


def test_the_published_question_is_the_variant_none():
    """Without a roster (variant None) the givens are states A and B with today's numbers."""
    assert check.q1_givens() == {**check.state_a(), "epsilon": CONFIG.rule_epsilon}
    assert check.q3_givens() == {**check.state_b(), "w_0": 1.0, "w_GH": 1.0, "w_oa": check.W_OA}
    assert check.q4_givens()["temperatures"] == check.TEMPERATURES
    assert check.q4_givens()["weights"] == (1.0, 1.0, 1.0)
    assert check.q5_givens()["weights"] == {c.name: c.weights for c in ab.PAPER_CONDITIONS}
    # states A and B are states of their kinds, computed from the experiment's skills
    assert check.state_a() in check.kind_a_states() and check.state_b() in check.kind_b_states()
