"""Notebook 03's computed prose on small hand-made summaries: each branch's words."""

from priorlab import paper_facts
from priorlab.narration import nb03 as narrate
from priorlab.notebooks import numbers_in
from priorlab.prose import Prose

PAPER = paper_facts("tag")


def _summary(tr, inc, ci, better=9, days=(3.0, 1.0)):
    """A summarise()-like dict: P(score) of each method, the difference's interval."""

    def method(p, d):
        return {
            "p_score": p,
            "p_score_ci95_seeds": (p - 0.07, p + 0.07),
            "ci95": (p - 0.006, p + 0.006),
            "learning_sim_days": d,
        }

    return {
        "tabula_rasa": method(tr, days[0]),
        "incremental": method(inc, days[1]),
        "difference": {
            "mean": inc - tr,
            "ci95_seeds": ci,
            "better_seeds": better,
            "seeds": 10,
            "sign_test_p": 0.0107,
        },
    }


BETTER = _summary(0.30, 0.56, (0.16, 0.35))
WORSE = _summary(0.30, 0.01, (-0.40, -0.18), better=0, days=(3.0, 4.0))
UNCLEAR = _summary(0.30, 0.33, (-0.02, 0.08), better=6)


def _claims(text: Prose) -> dict:
    return {c.what: c for c in text.claims}


def _no_typed_number(text: Prose) -> None:
    printed = {n for c in text.claims for n in numbers_in(c.words)}
    assert set(numbers_in(text.markdown)) <= printed, text.markdown
    assert all(c.holds() for c in text.claims)


def test_outcome_by_the_interval():
    """Above zero: better; below: worse; across: unclear."""
    assert [narrate.outcome(s) for s in (BETTER, WORSE, UNCLEAR)] == ["better", "worse", "unclear"]


def test_scripted_hard_and_winnable_both_ways():
    """The game's verdicts follow the two Runners' rates."""
    good = narrate.scripted({1: {}, 2: {"straight_in": 0.005, "dodger": 0.99}}, 200)
    _no_typed_number(good)
    assert "score in 1 of 200 two-Runner games and the dodger in 198" in good.markdown
    assert "the game is hard" in good.markdown and "winnable for" in good.markdown
    bad = narrate.scripted({1: {}, 2: {"straight_in": 0.2, "dodger": 0.1}}, 200)
    assert "not hard" in bad.markdown and "hardly winnable" in bad.markdown


def test_what_we_see_in_each_direction():
    """Better: above zero, intervals apart, less time; worse: below zero, more time."""
    text = narrate.what_we_see(BETTER, PAPER)
    _no_typed_number(text)
    md, claims = text.markdown, _claims(text)
    assert "better in 9 of 10 seeds" in md and "[+0.160, +0.350] above zero" in md
    assert "do not overlap" in md and "learn in less simulated time" in md
    assert claims["difference above zero"].left == 1.0
    assert "the Wilson interval is narrower" in md
    worse = narrate.what_we_see(WORSE, PAPER)
    _no_typed_number(worse)
    assert "below zero" in worse.markdown and "learn in more simulated time" in worse.markdown
    assert "smaller than the paper's" in worse.markdown
    unclear = narrate.what_we_see(UNCLEAR, PAPER)
    assert "do not tell the two methods apart" in unclear.markdown
    assert "overlap" in unclear.markdown and "do not overlap" not in unclear.markdown


def test_period_one_and_conclusions():
    """Below or above tabula rasa with a period of 1; the conclusions' comparisons."""
    low = narrate.period_one(WORSE, 1)
    _no_typed_number(low)
    assert "score 0.010, below tabula rasa's 0.300" in low.markdown
    high = narrate.period_one(BETTER, 1)
    assert "above tabula rasa's" in high.markdown
    rates = {1: {}, 2: {"straight_in": 0.005, "dodger": 0.99}}
    end = narrate.conclusions(BETTER, rates, 200)
    _no_typed_number(end)
    assert "score more often than tabula rasa" in end.markdown
    assert "less simulated time" in end.markdown
    assert "score less often" in narrate.conclusions(WORSE, rates, 200).markdown
