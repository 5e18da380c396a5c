"""Notebook 04's computed prose on small hand-made summaries: each branch's words."""

import pandas as pd

from priorlab import paper_facts
from priorlab.narration import nb04 as narrate
from priorlab.notebooks import numbers_in
from priorlab.prose import Prose

PAPER = paper_facts("gridworld")["sizes"]


def _agent(mean, median, slowest, runs=10, converged=10):
    return {
        "runs": runs,
        "converged_runs": converged,
        "convergence_steps_mean": mean,
        "convergence_steps_median": median,
        "convergence_steps_max": slowest,
        "convergence_steps_mean_floor": mean,
    }


def _world(tra, sba):
    return {
        "TRA": tra,
        "SBA": sba,
        "ratio_mean": tra["convergence_steps_mean"] / sba["convergence_steps_mean"],
        "ratio_median": tra["convergence_steps_median"] / sba["convergence_steps_median"],
        "ratio_mean_floor": tra["convergence_steps_mean_floor"]
        / sba["convergence_steps_mean_floor"],
    }


#: A run like the paper's: the gap grows on both measures, the SBA within the paper's counts.
GROWS = {
    "10x10": _world(_agent(40_000, 30_000, 90_000), _agent(1_000, 1_000, 2_000)),
    "25x25": _world(_agent(400_000, 300_000, 900_000), _agent(3_000, 2_000, 6_000)),
}
#: The gap shrinks on both; the SBA above the paper's counts; a TRA run at 25x25 unconverged.
SHRINKS = {
    "10x10": _world(_agent(60_000, 8_000, 900_000), _agent(3_000, 1_000, 6_000)),
    "25x25": _world(_agent(500_000, 20_000, 2e6, converged=9), _agent(30_000, 25_000, 60_000)),
}
#: Censored means grow, medians shrink (as with GridConfig(rule_epsilon=0.3)).
MIXED = {
    "10x10": _world(_agent(30_000, 17_000, 90_000), _agent(1_000, 1_000, 2_000)),
    "25x25": _world(_agent(870_000, 114_000, 2e6), _agent(10_000, 10_000, 60_000)),
}


def _claims(text: Prose) -> dict:
    return {c.what: c for c in text.claims}


def _no_typed_number(text: Prose) -> None:
    printed = {n for c in text.claims for n in numbers_in(c.words)}
    assert set(numbers_in(text.markdown)) <= printed, text.markdown
    assert all(c.holds() for c in text.claims)


def test_the_gap_that_grows_on_both_measures_holds():
    """Both ratios grow: "holds", each measure "grows"; the paper's 75x compared."""
    text = Prose()
    sentence = narrate.gap_grows(text, GROWS, "these maps", PAPER)
    text.add(sentence)
    _no_typed_number(text)
    assert "holds on these maps" in sentence and "shrinks" not in sentence
    assert "on medians the gap grows, from 30.0× to 150.0×" in sentence
    assert "above the paper's 75×" in sentence
    assert _claims(text)["these maps"].left == 1.0


def test_the_gap_that_shrinks_does_not_hold():
    """Both ratios shrink: "does not hold"; below the paper's 75x."""
    text = Prose()
    sentence = narrate.gap_grows(text, SHRINKS, "these maps", PAPER)
    text.add(sentence)
    _no_typed_number(text)
    assert "does not hold on these maps" in sentence and "grows" not in sentence
    assert "below the paper's 75×" in sentence
    assert _claims(text)["these maps"].left == 0.0


def test_a_mixed_gap_names_the_measure_it_holds_on():
    """Censored means grow, medians shrink: "holds only on censored means"."""
    text = Prose()
    sentence = narrate.gap_grows(text, MIXED, "these maps", None)
    text.add(sentence)
    _no_typed_number(text)
    assert "holds only on censored means on these maps" in sentence
    assert "on medians the gap shrinks" in sentence and "on censored means it grows" in sentence
    assert narrate.gap_grows(Prose(), {"a": {}, "b": {}}, "x", None) == ""


def test_beside_the_paper_both_ways():
    """Within and above the paper's step counts; the curve reading; the unconverged runs."""
    reach = {("10x10", "SBA"): 2_000, ("10x10", "TRA"): 90_000}
    good = narrate.beside_the_paper(GROWS, reach, PAPER)
    _no_typed_number(good)
    assert "Every skill-based run converges" in good.markdown
    assert "needs 1,000 steps, within the paper's 2,500" in good.markdown
    assert "our 10×10 SBA is within the paper's count" in good.markdown
    assert "0 of the 10 tabula rasa runs" in good.markdown
    far = {("10x10", "SBA"): 6_000, ("10x10", "TRA"): None}
    bad = narrate.beside_the_paper(SHRINKS, far, PAPER)
    _no_typed_number(bad)
    assert "needs 3,000 steps, above the paper's 2,500" in bad.markdown
    assert "never stays at the optimum for the TRA" in bad.markdown
    assert "1 of the 10 tabula rasa runs do not converge" in bad.markdown
    assert "does not hold on these maps" in bad.markdown
    assert "ratio of means of converged runs is 20.0×, equal to the paper's 20×" in bad.markdown


def test_second_maps_and_conclusions():
    """The second maps' convergence verdict and gap; the conclusions on both maps."""
    text = narrate.second_maps(GROWS, SHRINKS)
    _no_typed_number(text)
    assert text.markdown.startswith("On the second maps every run of both agents converges")
    assert "holds on the second maps" in text.markdown
    other = narrate.second_maps(SHRINKS, GROWS)
    assert other.markdown.startswith("On the second maps not every run converges")
    reach = {("10x10", "SBA"): None, ("10x10", "TRA"): None}
    end = narrate.conclusions(SHRINKS, reach, GROWS, PAPER)
    _no_typed_number(end)
    assert "does not hold on the first maps" in end.markdown
    assert "holds on the second maps" in end.markdown
    assert "Fig. 14" not in end.markdown  # no curve reading to report


def test_boltzmann_met_and_not_met():
    """Either regime meets the paper's 25x25 result or not, by its own numbers."""
    text = narrate.boltzmann(SHRINKS, GROWS, PAPER)
    _no_typed_number(text)
    claims = _claims(text)
    assert claims["paper 25x25 met, greedy selection"].words == "met"  # 3,000 steps, 133x
    assert claims["paper 25x25 met, sampling"].words == "not met"
    assert "not every run converges" in text.markdown


def test_variants_words_follow_the_table():
    """GH's median lower or higher than OA's; the TRA's unconverged runs counted."""
    columns = ["runs", "converged", "median (converged)", "censored mean", "seconds"]
    table = pd.DataFrame(
        [[10, 9, 6_000, 15_000, 0.02], [10, 10, 2_000, 2_000, 0.01], [10, 10, 1_500, 3_000, 0.01]],
        index=["no skill (TRA)", "OA only", "GH only"],
        columns=columns,
    )
    text = narrate.variants(table)
    _no_typed_number(text)
    assert text.markdown.startswith("1 of the 10 TRA runs")
    assert "leaves them out; its censored mean (a run that did not converge" in text.markdown
    assert "a floor) is 15,000" in text.markdown
    assert "GH alone has a lower median than OA alone (1,500 against 2,000)" in text.markdown
    assert "a higher censored mean (3,000 against 2,000)" in text.markdown
    table.loc["no skill (TRA)", "converged"] = 10
    table.loc["GH only", "median (converged)"] = 2_500
    other = narrate.variants(table)
    assert "leaves them out" not in other.markdown and "a floor) is 15,000" in other.markdown
    assert "GH alone has a higher median" in other.markdown
