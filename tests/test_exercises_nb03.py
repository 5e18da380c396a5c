"""Notebook 03: the reference solutions pass the checker; wrong answers fail, nothing raises."""

import pytest

from priorlab.exercises import nb03
from priorlab.experiments.tag import Increment, paper_curriculum


def test_reference_solutions_pass(capsys, solutions):
    """Both reference decompositions, with their predictions, are accepted."""
    ns = solutions("03")
    assert nb03.check_decomposition(ns["answer"])
    assert nb03.check_decomposition(ns["answer_skip_defender"])
    assert capsys.readouterr().out.count("Correct") == 2


def test_wrong_prediction_is_refused(solutions, capsys):
    """The right curriculum with the wrong prediction is not accepted (the run is cached)."""
    answer = dict(solutions("03")["answer_skip_defender"], beats_tabula_rasa=True)
    assert nb03.check_decomposition(answer) is False
    assert "Not quite" in capsys.readouterr().out


def test_a_tie_is_inconclusive_not_correct(monkeypatch, capsys):
    """A difference whose interval includes zero gets 'Inconclusive', for either prediction."""
    summary = {
        "incremental": {"p_score": 0.31},
        "tabula_rasa": {"p_score": 0.30},
        "difference": {"mean": 0.01, "ci95_seeds": [-0.1, 0.12], "better_seeds": 3},
    }
    monkeypatch.setattr(nb03, "_measure", lambda curriculum: summary)
    for prediction in (True, False):
        answer = {
            "curriculum": (Increment(1, True, 2000), Increment(2, True, 2000)),
            "beats_tabula_rasa": prediction,
        }
        assert nb03.check_decomposition(answer) is False
    out = capsys.readouterr().out
    assert out.count("Inconclusive") == 2 and "Correct" not in out


@pytest.mark.parametrize(
    "answer",
    [
        None,
        "skip the solo step",
        {"curriculum": (), "beats_tabula_rasa": True},
        {"curriculum": (Increment(2, True, 3000),), "beats_tabula_rasa": True},
        {"curriculum": (Increment(1, True, 4000),), "beats_tabula_rasa": True},
        {"curriculum": (Increment(2, True, 4000),), "beats_tabula_rasa": False},
        {
            "curriculum": (Increment(2, True, 2000), Increment(2, True, 2000)),
            "beats_tabula_rasa": False,
        },
        {"curriculum": paper_curriculum(), "beats_tabula_rasa": True},
        {"curriculum": (Increment(2, True, 4000),), "beats_tabula_rasa": "yes"},
        {"curriculum": [1, 2], "beats_tabula_rasa": True},
    ],
)
def test_bad_answers_are_refused_without_raising(answer, capsys):
    """Malformed answers, tabula rasa itself and no sub-task get a 'Not yet' and no exception."""
    assert nb03.check_decomposition(answer) is False
    assert "Not yet" in capsys.readouterr().out
