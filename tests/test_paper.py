"""Tests of priorlab.paper: the paper's numbers are read from one data file."""

import pytest

from priorlab.paper import format_fact, paper_facts


def test_headline_numbers_are_the_papers():
    """Spot-check the file against FACTS.md."""
    tag = paper_facts("tag")
    assert tag["p_score"]["incremental"]["value"] == 0.5724
    assert tag["p_score"]["tabula_rasa"]["value"] == 0.2916
    grid = paper_facts("gridworld")["sizes"]
    assert grid["10x10"]["reachable_pairs"] == grid["10x10"]["free_cells"] * 8 * 3 == 1224
    assert grid["25x25"]["reachable_pairs"] == grid["25x25"]["free_cells"] * 8 * 3 == 9744


def test_format_fact_and_unknown_section():
    """Relations are shown; unknown sections are a ValueError."""
    assert format_fact({"value": 2500, "relation": "<"}) == "< 2,500"
    assert format_fact({"value": 0.5724, "relation": "="}) == "0.5724"
    with pytest.raises(ValueError, match="unknown section"):
        paper_facts("nope")


def test_copies_are_independent():
    """Modifying a returned dict does not change later reads."""
    paper_facts("tag")["evaluation_games"] = 0
    assert paper_facts("tag")["evaluation_games"] == 2500
