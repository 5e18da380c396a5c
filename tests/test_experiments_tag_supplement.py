"""The tag runs the report cites beside the default run: a file a named command writes.

The file in ``data/`` records its command and date; a seed of each kind of run, rerun here,
gives the rows in the file bit for bit; the report's sentences are computed from the file.
"""

import copy
import subprocess
import sys

import pandas as pd
import pytest

from priorlab.experiments.tag import supplement as sup
from priorlab.experiments.tag.reproduce import report_section
from priorlab.paper import paper_facts

#: The module (the package's ``reproduce`` is the function of the same name).
REPRODUCE = sys.modules[report_section.__module__]


@pytest.fixture(scope="module")
def shipped():
    """The supplement shipped in ``priorlab.data``."""
    content = sup.read_supplement()
    assert content is not None, "data/tag-supplement.json is missing"
    return content


def test_the_file_records_its_command_date_and_every_run(shipped):
    """The command, an ISO date, and each run of SUPPLEMENT_RUNS with 2 rows per seed."""
    assert shipped["command"] == sup.SUPPLEMENT_COMMAND
    assert len(shipped["date"]) == 10 and shipped["date"][4] == "-"
    assert list(shipped["runs"]) == [r.name for r in sup.SUPPLEMENT_RUNS]
    for run in sup.SUPPLEMENT_RUNS:
        entry = shipped["runs"][run.name]
        assert (entry["seeds"], entry["seed"], entry["what"]) == (run.seeds, run.seed, run.what)
        rows = entry["rows"]
        assert len(rows) == 2 * run.seeds
        assert sorted(rows["method"].unique()) == ["incremental", "tabula_rasa"]


@pytest.mark.parametrize("name", ["twenty_seeds", "restart_only"])
def test_a_seed_rerun_gives_the_files_rows(shipped, name):
    """Seed 0 of a paper-experiment run and of a curriculum run, rerun: the same rows, exactly."""
    run = next(r for r in sup.SUPPLEMENT_RUNS if r.name == name)
    again = sup.run_one(run, seeds=1).reset_index(drop=True)
    stored = shipped["runs"][name]["rows"]
    stored = stored[stored["seed"] == 0].reset_index(drop=True)
    pd.testing.assert_frame_equal(again, stored[again.columns], check_dtype=False, rtol=0, atol=0)


def _summary():
    from priorlab.experiments.tag.analysis import summarise

    return summarise(sup.read_supplement()["runs"]["twenty_seeds"]["rows"])


def test_the_report_reads_its_numbers_from_the_file(shipped, monkeypatch):
    """Change a stored P(score): the report's sentence changes with it; the source is named."""
    summary = _summary()
    text = report_section(summary, paper_facts())
    assert sup.SUPPLEMENT_COMMAND in text and shipped["date"] in text
    tampered = copy.deepcopy(shipped)
    rows = tampered["runs"]["restart_only"]["rows"]
    rows.loc[rows["method"] == "incremental", "p_score"] = 0.987654
    monkeypatch.setattr(REPRODUCE, "read_supplement", lambda path=None: tampered)
    changed = report_section(summary, paper_facts())
    assert "P(score) 0.988 against" in changed and "P(score) 0.988 against" not in text
    assert "Restarting alone does not cost" in changed


def test_without_the_file_the_report_says_so(monkeypatch):
    """A missing file: one sentence naming the command, no numbers of its runs."""
    monkeypatch.setattr(REPRODUCE, "read_supplement", lambda path=None: None)
    text = report_section(_summary(), paper_facts())
    assert "missing from this install" in text and sup.SUPPLEMENT_COMMAND in text


def test_read_supplement_of_a_missing_path_is_none(tmp_path):
    """No file, no supplement."""
    assert sup.read_supplement(tmp_path / "none.json") is None


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["mdp", "--supplement", "x.json"], "--supplement applies to the tag experiment only"),
        (["tag", "--supplement", "x.txt"], "give a .json file"),
    ],
)
def test_the_supplement_option_is_checked_at_the_door(tmp_path, args, message):
    """One line, exit code 2, nothing run."""
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "reproduce", *args, "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2 and message in result.stderr


def test_a_tiny_sign_test_p_is_not_printed_as_zero(shipped):
    """20 seeds, 18 better: p is below 0.001, printed so, never "p = 0.000"."""
    text = report_section(_summary(), paper_facts())
    assert "sign test p < 0.001" in text and "sign test p = 0.000" not in text
