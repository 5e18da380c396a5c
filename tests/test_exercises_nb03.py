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


def test_wrong_prediction_is_refused(solutions):
    """The right curriculum with the wrong prediction is not accepted."""
    answer = dict(solutions("03")["answer"], beats_tabula_rasa=False)
    assert nb03.check_decomposition(answer) is False


@pytest.mark.parametrize(
    "answer",
    [
        None,
        "skip the solo step",
        {"curriculum": (), "beats_tabula_rasa": True},
        {"curriculum": (Increment(2, True, 3000),), "beats_tabula_rasa": True},
        {"curriculum": (Increment(1, True, 4000),), "beats_tabula_rasa": True},
        {"curriculum": paper_curriculum(), "beats_tabula_rasa": True},
        {"curriculum": (Increment(2, True, 4000),), "beats_tabula_rasa": "yes"},
        {"curriculum": [1, 2], "beats_tabula_rasa": True},
    ],
)
def test_bad_answers_are_refused_without_raising(answer, capsys):
    """Malformed answers get a 'Not yet' and no exception."""
    assert nb03.check_decomposition(answer) is False
    assert "Not yet" in capsys.readouterr().out
