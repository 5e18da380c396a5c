"""Tests of the priorlab command line: one-line errors with exit code 2, complete outputs."""

import json
import subprocess
import sys

import numpy as np
import pytest

from priorlab.cli import main


def _run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "priorlab", *args], capture_output=True, text=True, cwd=cwd
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["reproduce", "--bogus"], "unrecognized arguments"),
        (["reproduce", "nonsense"], "unknown experiment"),
        (["reproduce", "mdp", "--seed", "x"], "invalid int"),
        (["reproduce", "mdp", "--seed", "-1"], "seed must be"),
        (["reproduce", "mdp", "--runs", "0"], "runs must be"),
        (["reproduce", "mdp", "--map", "m.txt"], "gridworld"),
        (["reproduce", "mdp", "--sensitivity"], "tag experiment only"),
        (["reproduce", "tag", "--sensitivity", "--sensitivity-seeds", "0"], "must be >= 1"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(args, message):
    """Each mistake prints exactly one line naming it and exits with code 2."""
    result = _run(*args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert message in lines[0]
    assert "Traceback" not in result.stderr


def test_output_folder_that_is_a_file(tmp_path):
    """--out pointing at a file is a one-line error."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = _run("reproduce", "mdp", "--out", str(blocker))
    assert result.returncode == 2
    assert "is a file" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_help_explains_every_option():
    """--help names each option."""
    result = _run("reproduce", "--help")
    assert result.returncode == 0
    for option in ("--out", "--seed", "--runs", "--map", "--homing-map", "--sensitivity"):
        assert option in result.stdout


def test_reproduce_mdp_writes_report(tmp_path, capsys):
    """A small run writes the experiment folder and report.md (reruns: test_reproducibility)."""
    out = tmp_path / "out"
    assert main(["reproduce", "mdp", "--out", str(out), "--runs", "1"]) == 0
    assert json.loads((out / "mdp" / "summary.json").read_text())["dp_methods_agree"]
    report = (out / "report.md").read_text()
    assert "## mdp" in report
    assert "mdp: done" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("#####\n#S..#\n#..#\n#..G#\n#####\n", "row 2 has 4 characters"),
        ("#####\n#S#.#\n###G#\n#...#\n#####\n", "cannot be reached"),
        ("#####\n#...#\n#..G#\n#####\n", "S"),
        ("#####\n#S.x#\n#..G#\n#####\n", "x"),
    ],
)
def test_bad_user_maps_are_one_line_errors(tmp_path, text, message):
    """A ragged map, an unreachable goal, a missing S, an unknown character: one line, code 2."""
    path = tmp_path / "map.txt"
    path.write_text(text)
    result = _run("reproduce", "gridworld", "--map", str(path), "--out", str(tmp_path / "o"))
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and message in errors[0], result.stderr
    assert "Traceback" not in result.stderr


def test_truncated_and_foreign_skill_files(tmp_path):
    """A truncated .npz and a text file are refused with a ValueError naming the file."""
    from priorlab.skills import load_skill

    junk = tmp_path / "junk.npz"
    junk.write_text("not a skill")
    with pytest.raises(ValueError, match="not a priorlab skill file"):
        load_skill(junk)
    np_file = tmp_path / "half.npz"
    np.savez(np_file, q=np.zeros((2, 3)))
    np_file.write_bytes(np_file.read_bytes()[:40])
    with pytest.raises(ValueError, match="half.npz"):
        load_skill(np_file)


def test_report_survives_a_stale_summary(tmp_path):
    """A summary.json from an older version gives a note in report.md, not a traceback."""
    from priorlab.report import build_report

    (tmp_path / "divergence").mkdir()
    (tmp_path / "divergence" / "summary.json").write_text('{"old": 1}')
    assert "rerun `priorlab reproduce divergence`" in build_report(tmp_path)


def test_tag_sensitivity_is_an_option_of_reproduce(tmp_path, monkeypatch):
    """``priorlab reproduce tag --sensitivity`` runs the tag experiment, then its grid."""
    import types

    import priorlab.cli as cli

    calls = []
    fake = types.SimpleNamespace(
        reproduce=lambda out, options, progress: calls.append(("reproduce", out)) or {},
        reproduce_sensitivity=lambda out, seeds, progress: calls.append(("grid", out, seeds)),
    )
    monkeypatch.setattr(cli, "load_experiment", lambda name: fake)
    monkeypatch.setattr("priorlab.report.write_report", lambda out: out / "report.md")
    args = ["reproduce", "tag", "--sensitivity", "--sensitivity-seeds", "2", "--out", str(tmp_path)]
    assert main(args) == 0
    assert calls == [("reproduce", tmp_path), ("grid", tmp_path, 2)]
