"""Tests of priorlab.report: a summary.json the report cannot read is noted and skipped."""

import pytest

from priorlab.report import build_report


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("[" * 100_000, "RecursionError"),
        ('{"figures": null}', "could not be read"),
        ("[1, 2]", "expected a JSON object"),
        ("not json", "JSONDecodeError"),
        ("\xff\xfe", "could not be read"),
        ('{"tabula_rasa": 3}', "could not be read"),
    ],
)
def test_a_malformed_or_foreign_summary_is_noted_and_skipped(tmp_path, text, reason):
    """Each bad summary gets one note naming the file and what to rerun; the others report."""
    (tmp_path / "tag").mkdir()
    (tmp_path / "tag" / "summary.json").write_text(text, encoding="utf-8")
    report = build_report(tmp_path)
    section = report.split("## tag", 1)[1]
    assert reason in section
    assert "tag/summary.json` could not be read" in section
    assert section.rstrip().endswith("rerun `priorlab reproduce tag`.")
    assert len(section.strip().splitlines()) == 1  # one line of note under the heading


def test_a_folder_without_summaries_says_so(tmp_path):
    """No experiment run yet: the report says so."""
    assert "No experiment has been run into this folder yet." in build_report(tmp_path)
