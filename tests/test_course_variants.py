"""Tests of priorlab.course.variants and priorlab.exercises.variants: rosters, secrets, seeds."""

import pytest

from priorlab.course.variants import (
    MIN_SECRET_BYTES,
    notebook_seed,
    read_roster,
    read_secret,
)
from priorlab.exercises import nb01
from priorlab.exercises.variants import MAX_SEED, Checker, question_variant


def _file(tmp_path, text, name="f"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_roster_keeps_its_order_and_columns(tmp_path):
    """Ids in order, every column kept, spaces trimmed, a BOM ignored."""
    roster = read_roster(_file(tmp_path, "\ufeffid,name,email\nbob, Bob B ,b@x\nalice,Alice,a@x\n"))
    assert roster.ids == ("bob", "alice")
    assert roster.columns == ("id", "name", "email")
    assert roster.rows["bob"]["name"] == "Bob B"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("name\nbob\n", "no column 'id'"),
        ("id\n\n", "no students"),
        ("id\nbob\nbob\n", "appears twice"),
        ("id\n../etc\n", "not a folder-safe name"),
        ("id\nbo b\n", "not a folder-safe name"),
        ("id\n" + "x" * 101 + "\n", "not a folder-safe name"),
    ],
)
def test_bad_rosters_are_refused_with_the_line(tmp_path, text, message):
    """A roster that cannot name folders safely, or has no ids, is a one-line ValueError."""
    with pytest.raises(ValueError, match=message):
        read_roster(_file(tmp_path, text))


def test_a_secret_must_be_long_enough(tmp_path):
    """A short or missing secret is refused, saying how to make one."""
    with pytest.raises(ValueError, match="secrets.token_hex"):
        read_secret(_file(tmp_path, "x" * (MIN_SECRET_BYTES - 1)))
    with pytest.raises(ValueError, match="no such file"):
        read_secret(tmp_path / "missing")
    assert read_secret(_file(tmp_path, "s" * 40 + "\n")) == b"s" * 40


def test_seeds_are_keyed_by_secret_id_and_notebook():
    """Each of the three changes the seed; the same three give the same seed."""
    base = notebook_seed(b"k" * 32, "alice", "01")
    assert base == notebook_seed(b"k" * 32, "alice", "01")
    others = {
        notebook_seed(b"j" * 32, "alice", "01"),
        notebook_seed(b"k" * 32, "bob", "01"),
        notebook_seed(b"k" * 32, "alice", "02"),
    }
    assert base not in others and len(others) == 3
    assert 0 <= base <= MAX_SEED


def test_question_variants_differ_by_question_and_none_stays_none():
    """One notebook seed gives each question its own variant; no seed, the published one."""
    assert question_variant(None, "q1") is None
    assert question_variant(5, "q1") != question_variant(5, "q2")
    with pytest.raises(ValueError, match="seed"):
        question_variant(-1, "q1")


def test_a_checker_binds_the_students_variant(capsys):
    """check.variant(seed).q1_givens() is q1_givens(variant of q1); other names are the module's."""
    check = nb01.variant(1234)
    assert isinstance(check, Checker)
    assert check.q1_givens() == nb01.q1_givens(question_variant(1234, "q1"))
    assert check.DECIMALS_3 == nb01.DECIMALS_3
    with pytest.raises(ValueError):
        nb01.variant(MAX_SEED + 1)
