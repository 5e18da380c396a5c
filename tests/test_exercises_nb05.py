"""Notebook 05: every reference solution passes its checker; wrong answers fail; nothing raises."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from priorlab.course import solution_source
from priorlab.ecm import Mixture
from priorlab.ecm.mixture import select_by_rule, selection_probabilities
from priorlab.envs.gridworld import ACTIONS
from priorlab.exercises import nb05 as check
from priorlab.exercises import nb05_family
from priorlab.experiments import ablations as ab
from priorlab.experiments import gridworld as gw
from priorlab.experiments import mapfamily as mf
from priorlab.skills.gridworld import softmax

NOTEBOOK = Path(__file__).resolve().parent.parent / "notebooks" / "05-ablations.ipynb"
CONFIG = gw.GridConfig()


def solve(k: int, name: str) -> object:
    """Run the instructor notebook's solution of question ``k`` and return ``name``."""
    ns = {
        "np": np,
        "ab": ab,
        "gw": gw,
        "mf": mf,
        "check": check,
        "Mixture": Mixture,
        "selection_probabilities": selection_probabilities,
        "softmax": softmax,
        "ACTIONS": ACTIONS,
        "replace": replace,
        "config": CONFIG,
        "worlds": ab.paper_worlds(sizes=gw.PAPER_WORLDS),
        "A": check.state_a(),
        "B": check.state_b(),
    }
    exec(solution_source(NOTEBOOK, f"q{k}-answer"), ns)  # the notebook is ours
    return ns[name]


@pytest.fixture(scope="module")
def answers():
    """The reference answers of the seven questions."""
    names = [
        "p_fwd",
        "prediction_2",
        "greedy_by_w_oa",
        "greedy_by_t",
        "p_leave",
        "prediction_6",
        "prediction_7",
    ]
    return {k: solve(k, name) for k, name in enumerate(names, start=1)}


def grade(k: int, answer: object) -> bool:
    """Question ``k``'s checker on ``answer`` (with the notebook's config where it takes one)."""
    fn = getattr(check, f"q{k}")
    return fn(answer, CONFIG) if k in (1, 2, 6, 7) else fn(answer)


@pytest.mark.parametrize("k", range(1, 8))
def test_reference_solutions_pass(answers, capsys, k):
    """Each reference answer is accepted with a 'Correct!' verdict."""
    assert grade(k, answers[k]) is True
    assert capsys.readouterr().out.startswith("Correct!")


def test_reference_values():
    """The reference answers are the values the notebook's text reads off them."""
    p_fwd = solve(1, "p_fwd")
    assert p_fwd == pytest.approx({"TRA": 1 / 3, "OA": 1 / 6, "GH": 2 / 3, "OA+GH": 1 / 6})
    assert solve(3, "greedy_by_w_oa") == {0.0: "CW", 0.5: "CW", 1.0: "CW", 2.0: "FWD", 4.0: "FWD"}
    assert solve(4, "greedy_by_t") == {0.05: "FWD", 0.1: "FWD", 0.3: "CCW", 1.0: "CCW"}
    assert solve(5, "p_leave")["TRA"] == 0.0


def p_ecm_fwd_a() -> dict:
    """p_ECM(FWD | A) itself, without the selection rule (a typical mistake in question 1)."""
    a = check.state_a()
    return {
        c.name: float(
            Mixture(c.weights).distribution(np.array([a["p0"], *(a[k] for k in c.skills)]))[0]
        )
        for c in ab.PAPER_CONDITIONS
    }


def test_q1_wrong_answers(answers, capsys):
    """p_ECM without the rule, swapped conditions, rounding misses and garbage are refused."""
    right = answers[1]
    assert check.q1(p_ecm_fwd_a(), CONFIG) is False
    assert "p_ECM(FWD) itself" in capsys.readouterr().out
    swapped = {**right, "GH": right["OA+GH"], "OA+GH": right["GH"]}
    assert check.q1(swapped, CONFIG) is False
    assert check.q1({**right, "GH": right["GH"] + 0.002}, CONFIG) is False
    assert check.q1({k: 1 / 3 for k in right}, CONFIG) is False  # uniform
    assert check.q1({**right, "OA": "0.167"}, CONFIG) is False
    assert check.q1({**right, "OA": True}, CONFIG) is False
    assert check.q1(list(right.values()), CONFIG) is False
    assert check.q1({"TRA": 0.333}, CONFIG) is False
    assert check.q1(right, "not a config") is False
    # another epsilon is another truth: the checker follows the notebook's config
    assert check.q1(right, replace(CONFIG, epsilon=0.2)) is False


def test_q1_rounded_answer_passes(answers):
    """An answer to 3 decimals is accepted."""
    assert check.q1({k: round(v, 3) for k, v in answers[1].items()}, CONFIG) is True


@pytest.mark.parametrize("answer", ["GH", "gh", "", "OA+GH", None, 1, True, ["OA"]])
def test_q2_wrong_answers(answer):
    """The slower skill (by censored mean), the pair, and garbage are refused."""
    assert check.q2(answer, CONFIG) is False


def test_q2_answer_is_the_censored_mean_not_the_median():
    """On 10x10 GH alone has the lower median but OA alone the lower censored mean."""
    spec = ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0]
    results, _ = ab.run_conditions([spec], ab.PAPER_CONDITIONS[1:3], CONFIG)
    stats = ab.convergence_stats(ab.convergence(results), np.random.default_rng(0))
    s = stats.set_index("condition")
    assert s.loc["GH", "median"] < s.loc["OA", "median"]
    assert s.loc["OA", "censored_mean"] < s.loc["GH", "censored_mean"]
    assert check.q2("OA", CONFIG) is True and check.q2("GH", CONFIG) is False


def test_q2_refuses_a_config_that_is_not_one(capsys):
    """The checker recomputes from a GridConfig only."""
    assert check.q2("OA", {"epsilon": 0.5}) is False
    assert "GridConfig" in capsys.readouterr().out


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


def p_leave_epsilon_greedy() -> dict:
    """P(not CW | B) under the epsilon-greedy rule (the other rule: a neighbouring quantity)."""
    b = check.state_b()
    out = {}
    for c in ab.PAPER_CONDITIONS:
        p = Mixture(c.weights).distribution(np.array([b["p0"], *(b[k] for k in c.skills)]))
        out[c.name] = float(1 - selection_probabilities(p, "epsilon_greedy", CONFIG.epsilon)[1])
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


@pytest.mark.parametrize("answer", [4, 6, 27, 30, -1, 1.5, "0", False, None, [0]])
def test_q6_wrong_answers(answer):
    """Counts more than 3 runs off (OA's 6, TRA's 27 under epsilon-greedy), non-counts fail."""
    assert check.q6(answer, CONFIG) is False


@pytest.mark.parametrize("answer", [0, 3, 2.0, np.int64(1)])
def test_q6_close_predictions_pass(answer):
    """Predictions within 3 runs of the outcome (0 of 30) count."""
    assert check.q6(answer, CONFIG) is True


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
    assert check.q1({k: np.array(v) for k, v in answers[1].items()}, CONFIG) is True
    assert check.q5({k: np.array(v) for k, v in answers[5].items()}) is True
    assert check.q6(np.array(answers[6]), CONFIG) is True
    # but not a 1-element vector, a 0-d bool array, or a 0-d array of a wrong value
    assert check.q1({**answers[1], "OA": np.array([answers[1]["OA"]])}, CONFIG) is False
    assert check.q5({**answers[5], "TRA": np.array(False)}) is False
    assert check.q5({**answers[5], "GH": np.array(answers[5]["GH"] + 0.01)}) is False
    assert check.q6(np.array(27), CONFIG) is False


def test_epsilon_greedy_probabilities_match_the_rule():
    """The rule's probabilities at A (question 1's truth) are those of select_by_rule."""
    a = check.state_a()
    rng = np.random.default_rng(0)
    for c in ab.PAPER_CONDITIONS:
        p = Mixture(c.weights).distribution(np.array([a["p0"], *(a[k] for k in c.skills)]))
        draws = [select_by_rule(rng, p, "epsilon_greedy", CONFIG.epsilon) for _ in range(20_000)]
        freq = np.bincount(draws, minlength=3) / len(draws)
        exact = selection_probabilities(p, "epsilon_greedy", CONFIG.epsilon)
        assert np.allclose(freq, exact, atol=0.015)


GARBAGE = [None, ..., "x", True, 0.5, float("nan"), [1, 2], {"a": 1}, {1.0: None}, object()]


@pytest.mark.parametrize("k", range(1, 8))
@pytest.mark.parametrize("answer", GARBAGE)
def test_checkers_never_raise(k, answer, capsys):
    """Whatever they are handed, the checkers print 'Not yet' and return False."""
    assert grade(k, answer) is False
    assert capsys.readouterr().out.startswith("Not yet")


@pytest.mark.parametrize("config", [CONFIG, replace(CONFIG, epsilon=0.3)])
def test_q6_truth_is_the_rule_comparison(config):
    """Question 6's truth is the sampling half of the notebook's rule_comparison call."""
    spec = replace(ab.paper_worlds(sizes=gw.PAPER_WORLDS)[0], budget=check.RULE_BUDGET)
    rules = ab.rule_comparison(spec, ab.PAPER_CONDITIONS[:1], config)
    sample = rules[rules["rule"] == "sample"]
    truth = (int(sample["converged"].sum()), len(sample))
    assert check._tra_sample_converged(config) == truth


def family_medians_by_hand(config: gw.GridConfig) -> dict[str, float]:
    """Question 7's truth recomputed apart: the notebook's family run afresh, medians by size."""
    runs, _ = mf.run_family(check.FAMILY, config, nb05_family.FAMILY_SEED)
    table = mf.per_map(runs)
    return {size: float(np.median(table.loc[table["size"] == size, "ratio"])) for size in mf.SIZES}


def test_q7_is_re_exported_with_its_family():
    """check.q7 and check.FAMILY are nb05_family's; the family is a small one of the study's."""
    assert check.q7 is nb05_family.q7 and check.FAMILY is nb05_family.FAMILY
    assert {"q7", "FAMILY"} <= set(check.__all__)
    assert check.FAMILY.sizes == tuple(mf.SIZES) and nb05_family.FAMILY_SEED == 0
    assert check.FAMILY.maps * check.FAMILY.runs < mf.FamilyConfig().maps * mf.FamilyConfig().runs


def test_q7_truth_is_an_independent_recomputation(answers):
    """The checker's medians are those of run_family + per_map + np.median; smaller at 25x25."""
    by_hand = family_medians_by_hand(CONFIG)
    assert nb05_family.family_medians(CONFIG) == pytest.approx(by_hand, rel=1e-12)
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
    assert check.q7(answer, CONFIG) is True
    out = capsys.readouterr().out
    assert out.startswith("Correct!") and "smaller" in out
    medians = nb05_family.family_medians(CONFIG)
    assert f"{medians['25x25']:.1f}" in out and f"{medians['10x10']:.1f}" in out


@pytest.mark.parametrize(
    "answer", ["larger", "LARGER ", "bigger", "", "same", None, 1, True, ["larger"], ("smaller",)]
)
def test_q7_wrong_answers(answer, capsys):
    """The other answer (any case), other words and non-strings are refused, never raised."""
    assert check.q7(answer, CONFIG) is False
    out = capsys.readouterr().out
    assert out.startswith("Not yet")
    if not isinstance(answer, str) or answer.strip().lower() not in ("larger", "smaller"):
        assert '"larger" or "smaller"' in out


def test_q7_refuses_a_config_that_is_not_one(capsys):
    """The checker recomputes from a GridConfig only."""
    assert check.q7("smaller", {"epsilon": 0.5}) is False
    assert "GridConfig" in capsys.readouterr().out


def test_q7_a_config_the_runner_refuses_gets_a_hint(capsys):
    """A GridConfig whose goal homing cannot be learned: 'Not yet' with the reason, no raise."""
    bad = replace(CONFIG, gh_max_steps=1)
    assert check.q7("smaller", bad) is False
    out = capsys.readouterr().out
    assert out.startswith("Not yet") and "could not run the family" in out
