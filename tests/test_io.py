"""Tests of priorlab.io: atomic writes leave the old file or the new one, never half of one."""

import json

import pandas as pd
import pytest

from priorlab.io import atomic_write, ensure_dir, write_csv, write_json


def test_write_json_and_csv(tmp_path):
    """Files written are complete and readable."""
    write_json(tmp_path / "a" / "s.json", {"x": 1})
    assert json.loads((tmp_path / "a" / "s.json").read_text()) == {"x": 1}
    write_csv(tmp_path / "r.csv", pd.DataFrame({"a": [1, 2]}))
    assert pd.read_csv(tmp_path / "r.csv")["a"].tolist() == [1, 2]


def test_interrupted_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    """An exception (or Ctrl-C) in the middle of a write leaves the previous content intact."""
    path = tmp_path / "summary.json"
    write_json(path, {"complete": True})

    def half_then_interrupt(f):
        f.write('{"complete": fa')
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(path, half_then_interrupt)
    assert json.loads(path.read_text()) == {"complete": True}
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def test_output_folder_that_is_a_file(tmp_path):
    """A file where a folder should be is a ValueError naming it."""
    blocker = tmp_path / "results"
    blocker.write_text("not a folder")
    with pytest.raises(ValueError, match="is a file"):
        ensure_dir(blocker / "mdp")
