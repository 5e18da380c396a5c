"""Tests of the priorlab command line: one-line errors with exit code 2, complete outputs."""

import errno
import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd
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
        (["reproduce", "mdp", "--runs", "0"], "runs must lie in 1..1000"),
        (["reproduce", "mdp", "--runs", "1000000000"], "runs must lie in 1..1000"),
        (["reproduce", "mdp", "--map", "m.txt"], "gridworld"),
        (["reproduce", "mdp", "--sensitivity"], "tag experiment only"),
        (["reproduce", "tag", "--sensitivity", "--sensitivity-seeds", "0"], "lie in 1..1000"),
        (
            ["reproduce", "tag", "--sensitivity", "--sensitivity-seeds", "1001"],
            "sensitivity_seeds must lie in 1..1000 (each seed learns both curricula",
        ),
        (["reproduce", "mdp", "--sensitivity-seeds", "5"], "tag --sensitivity only"),
        (["reproduce", "tag", "--sensitivity-seeds", "5"], "tag --sensitivity only"),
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


def test_report_skips_a_summary_too_large_to_be_ours(tmp_path):
    """A summary.json over MAX_SUMMARY_BYTES is noted and skipped unread; one at the cap is read.

    (A 1.5 GB file was read whole: a MemoryError traceback after all the work, no report.)
    """
    from priorlab.report import MAX_SUMMARY_BYTES, build_report

    (tmp_path / "tag").mkdir()
    big = tmp_path / "tag" / "summary.json"
    with open(big, "wb") as f:
        f.truncate(2**31)  # sparse: 2 GB on paper, nothing on disk
    report = build_report(tmp_path)
    assert f"larger than the {MAX_SUMMARY_BYTES:,} bytes" in report
    assert "rerun `priorlab reproduce tag`" in report
    big.write_text(" " * (MAX_SUMMARY_BYTES - 2) + "{}")  # at the cap: read, then found foreign
    report = build_report(tmp_path)
    assert "larger than" not in report and "rerun `priorlab reproduce tag`" in report


def test_tag_sensitivity_is_an_option_of_reproduce(tmp_path, monkeypatch, capsys):
    """``priorlab reproduce tag --sensitivity`` runs the tag experiment, then its grid."""
    import types

    import priorlab.cli as cli

    calls = []
    fake = types.SimpleNamespace(
        reproduce=lambda out, options, progress: calls.append(("reproduce", out)) or {},
        SENSITIVITY_SEEDS=4,
        SENSITIVITY_BASE_SEED=1000,
        reproduce_sensitivity=lambda out, seeds, seed, progress: (
            calls.append(("grid", out, seeds, seed)) or "rows"
        ),
        sensitivity_table=lambda rows: pd.DataFrame({"defender_speed": [0.5], "rows": [rows]}),
    )
    monkeypatch.setattr(cli, "load_experiment", lambda name: fake)
    monkeypatch.setattr("priorlab.report.write_report", lambda out: out / "report.md")
    args = ["reproduce", "tag", "--sensitivity", "--sensitivity-seeds", "2", "--out", str(tmp_path)]
    assert main(args) == 0
    assert calls == [("reproduce", tmp_path), ("grid", tmp_path, 2, 1000)]
    calls.clear()
    assert main(["reproduce", "tag", "--sensitivity", "--seed", "3", "--out", str(tmp_path)]) == 0
    assert calls == [("reproduce", tmp_path), ("grid", tmp_path, 4, 1003)]
    assert "defender_speed" in capsys.readouterr().out


def _one_line_error(result, message):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert lines[0].startswith("priorlab: error: ") and message in lines[0], lines[0]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: "", "must name a folder"),
        (lambda d: "/proc/x", "cannot write /proc/x"),
        (lambda d: "/sys/kernel/priorlab-x", "cannot write /sys/kernel/priorlab-x"),
        (
            lambda d: (d / "dangling").symlink_to(d / "nowhere") or d / "dangling",
            "a dangling symbolic link",
        ),
        (lambda d: (d / "loop").symlink_to(d / "loop") or d / "loop" / "out", "symbolic links"),
        (lambda d: (d / "loop").symlink_to(d / "loop") or d / "loop", "symbolic links"),
        (lambda d: d / ("n" * 300), "File name too long"),
        (
            lambda d: (d / "o" / "report.md").mkdir(parents=True) or d / "o",
            "report.md: it is a folder",
        ),
        (
            lambda d: (d / "o" / "mdp" / "summary.json").mkdir(parents=True) or d / "o",
            "summary.json: it is a folder",
        ),
    ],
)
def test_unwritable_outputs_are_refused_before_any_work(tmp_path, make, message):
    """Every path the run writes is checked first; an OS error is one line with exit code 2."""
    out = make(tmp_path)
    result = _run("reproduce", "mdp", "--out", str(out))
    _one_line_error(result, message)
    assert "mdp: starting" not in result.stderr


def _fake_experiment(monkeypatch, reproduce):
    """Make ``priorlab reproduce mdp`` call ``reproduce(out, options, progress)`` instead."""
    import types

    import priorlab.cli as cli

    fake = types.SimpleNamespace(reproduce=reproduce)
    monkeypatch.setattr(cli, "load_experiment", lambda name: fake)


def _refused_in_process(args, capsys, message):
    """``main(args)`` exits with code 2; its last line (after any progress) is the one error."""
    with pytest.raises(SystemExit) as stop:
        main(args)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert "Traceback" not in err and err.count("priorlab: error: ") == 1, err
    assert lines[-1].startswith("priorlab: error: ") and message in lines[-1], lines
    return lines


def test_a_read_only_output_folder_is_refused_before_any_work(tmp_path, monkeypatch, capsys):
    """A folder on a read-only file system: one line naming it, and no experiment starts.

    (The tests may run as root, which writes through a chmod, so the OS error of a read-only
    mount is raised where the probe write meets it.)
    """
    import priorlab.io

    started = []
    _fake_experiment(monkeypatch, lambda out, options, progress: started.append(out))
    out = tmp_path / "out"
    out.mkdir()

    def read_only(*args, dir=None, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), dir)

    monkeypatch.setattr(priorlab.io.tempfile, "mkstemp", read_only)
    args = ["reproduce", "mdp", "--out", str(out)]
    lines = _refused_in_process(args, capsys, f"cannot write {out}: Read-only file system")
    assert len(lines) == 1 and started == []


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0,
    reason="root writes into a folder whatever its mode",
)
def test_a_folder_without_write_permission_is_refused(tmp_path):
    """The same with a real chmod, where the tests do not run as root."""
    out = tmp_path / "out"
    out.mkdir()
    out.chmod(0o555)
    try:
        result = _run("reproduce", "mdp", "--out", str(out))
    finally:
        out.chmod(0o755)
    _one_line_error(result, f"cannot write {out}")
    assert "mdp: starting" not in result.stderr


def test_a_disk_that_fills_up_mid_run(tmp_path, monkeypatch, capsys):
    """The disk fills while a result is written: one line, the old file kept, no temporary left."""
    from priorlab.io import atomic_write

    out = tmp_path / "out"
    (out / "mdp").mkdir(parents=True)
    summary = out / "mdp" / "summary.json"
    summary.write_text('{"from": "the last complete run"}')

    def full_disk(f):
        f.write('{"from": "this run, cut sh')
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    _fake_experiment(monkeypatch, lambda out, options, progress: atomic_write(summary, full_disk))
    _refused_in_process(
        ["reproduce", "mdp", "--out", str(out)],
        capsys,
        f"cannot write {out}: No space left on device",
    )
    assert summary.read_text() == '{"from": "the last complete run"}'
    assert sorted(p.name for p in (out / "mdp").iterdir()) == ["summary.json"]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: d, "is a folder, not a file"),
        (lambda d: (d / "loop").symlink_to(d / "loop") or d / "loop", "symbolic links"),
        (
            lambda d: (d / "dangling").symlink_to(d / "nowhere") or d / "dangling",
            "dangling symbolic link",
        ),
        (lambda d: d / "missing.txt", "no such file"),
    ],
)
def test_map_paths_that_are_not_files_say_what_they_are(tmp_path, make, message):
    """A map that is a folder, a loop or a dangling link is not reported as 'does not exist'."""
    result = _run(
        "reproduce", "gridworld", "--map", str(make(tmp_path)), "--out", str(tmp_path / "out")
    )
    _one_line_error(result, message)


def test_a_fifo_map_is_refused_without_blocking(tmp_path):
    """A FIFO given as a map is refused at once (reading it would wait forever)."""
    import os

    fifo = tmp_path / "map.fifo"
    os.mkfifo(fifo)
    result = _run("reproduce", "gridworld", "--map", str(fifo), "--out", str(tmp_path / "o"))
    _one_line_error(result, "not a regular file")


def test_deleted_working_folder(tmp_path):
    """Run from a folder that was deleted: one line saying so.

    ``-P`` keeps the deleted folder off ``sys.path``, as it is for the ``priorlab`` command
    (whose ``sys.path[0]`` is its own folder): with it there, Python 3.13 fails inside numpy's
    import before any of priorlab runs.
    """
    gone = tmp_path / "gone"
    gone.mkdir()
    script = (
        "import os, sys; os.chdir(sys.argv[1]); os.rmdir(sys.argv[1]); "
        "from priorlab.cli import main; sys.exit(main(['reproduce', 'mdp']))"
    )
    result = subprocess.run(
        [sys.executable, "-P", "-c", script, str(gone)], capture_output=True, text=True
    )
    _one_line_error(result, "the current folder no longer exists; cd elsewhere or give --out as")
    out = tmp_path / "out"  # with every path absolute the run goes on (from /)
    gone.mkdir()
    script = script.replace("'mdp'", f"'mdp', '--runs', '1', '--out', {str(out)!r}")
    result = subprocess.run(
        [sys.executable, "-P", "-c", script, str(gone)], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    assert (out / "mdp" / "summary.json").is_file() and (out / "report.md").is_file()


def test_a_second_run_on_the_same_folder_is_refused_at_once(tmp_path):
    """While a run holds --out, another is refused naming its process; stale temporaries go.

    The temporaries a killed run left are removed when the next run starts, in every
    experiment's folder (here mdp's, by a divergence run).
    """
    import os

    from priorlab.io import folder_lock

    out = tmp_path / "out"
    out.mkdir()
    with folder_lock(out):
        result = _run("reproduce", "mdp", "--out", str(out))
    _one_line_error(result, f"in use by another priorlab run (process {os.getpid()})")
    assert not (out / "mdp" / "summary.json").exists()
    (out / "mdp").mkdir(exist_ok=True)
    stale = out / "mdp" / ".summary.json.priorlab-x1y2z3w4.tmp"
    stale.write_text("{")
    result = _run("reproduce", "divergence", "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert not stale.exists()
