"""Computed prose: numbers, comparisons and verdicts recorded as claims beside the text."""

import math

import numpy as np
import pytest

from priorlab.prose import Claim, Prose, claims_from_metadata, relation_of


def test_a_comparison_prints_the_word_its_values_call_for():
    """left > right: ``more``; left < right: ``less``; equal (within tolerance): ``same``."""
    text = Prose()
    assert text.compare(3, 2, "faster", "slower", "as fast") == "faster"
    assert text.compare(2, 3, "faster", "slower", "as fast") == "slower"
    assert text.compare(2, 2, "faster", "slower", "as fast") == "as fast"
    assert text.compare(100, 101, "faster", "slower", "as fast", tolerance=0.02) == "as fast"
    assert [c.relation for c in text.claims] == [">", "<", "==", "=="]
    assert all(c.holds(0.02) for c in text.claims)


def test_a_claim_whose_word_is_wrong_does_not_hold():
    """A claim edited to the other word (or made by hand) is caught."""
    assert not Claim("compare", "faster", 1.0, 2.0, ">").holds()
    assert Claim("compare", "slower", 1.0, 2.0, "<").holds()
    assert Claim("number", "1", 1.0).holds()


def test_numbers_and_verdicts_are_recorded_as_printed():
    """num formats and records; verdict picks its words from a (numpy) boolean."""
    text = Prose()
    assert text.num(1433.25, "{:,.0f}", what="mean") == "1,433"
    assert text.verdict(np.bool_(False), "every run converged", "a run did not") == "a run did not"
    assert [(c.kind, c.words, c.left) for c in text.claims] == [
        ("number", "1,433", 1433.25),
        ("verdict", "a run did not", 0.0),
    ]


@pytest.mark.parametrize("bad", [math.nan, math.inf, "7", None, [1]])
def test_a_value_that_is_not_a_finite_number_is_refused(bad):
    """No sentence is built on a missing or infinite value."""
    with pytest.raises(ValueError, match="number|finite"):
        Prose().num(bad)
    with pytest.raises(ValueError, match="number|finite"):
        relation_of(bad, 1.0)


def test_a_verdict_needs_a_boolean_and_a_tolerance_is_not_negative():
    """1 is not a verdict; a negative tolerance is refused."""
    with pytest.raises(ValueError, match="boolean"):
        Prose().verdict(1, "yes", "no")
    with pytest.raises(ValueError, match="tolerance"):
        relation_of(1.0, 2.0, -0.1)


def test_the_claims_go_through_the_metadata_and_back():
    """Prose.metadata, then claims_from_metadata, gives the same claims (nan kept)."""
    text = Prose()
    text.add(f"{text.num(2.5, '{:.1f}x')} and {text.compare(1, 2, 'more', 'less', 'same')}")
    back = claims_from_metadata(text.metadata())
    assert text.markdown == "2.5x and less"
    assert back[1] == text.claims[1]
    assert back[0].words == "2.5x" and math.isnan(back[0].right)
    assert claims_from_metadata({}) == []
