"""Tests of priorlab.io: atomic writes leave the old file or the new one, never half of one."""

import json
import os
from pathlib import Path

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


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_files_follow_the_umask(tmp_path, mask):
    """A written file has the mode any new file gets (0644 under 022), replacing one too."""
    import os

    old = os.umask(mask)
    try:
        path = tmp_path / "summary.json"
        write_json(path, {"a": 1})
        assert path.stat().st_mode & 0o777 == 0o666 & ~mask
        path.chmod(0o600)
        write_json(path, {"a": 2})
        assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    finally:
        os.umask(old)


def test_json_takes_numpy_values_and_keeps_the_old_file_on_failure(tmp_path):
    """numpy scalars and arrays are written plainly; an unwritable value leaves no file."""
    import numpy as np

    path = tmp_path / "summary.json"
    write_json(
        path,
        {
            "seed": np.int64(3),
            "x": np.float32(0.5),
            "ok": np.bool_(True),
            "v": np.arange(2),
            "p": tmp_path,
        },
    )
    assert json.loads(path.read_text()) == {
        "seed": 3,
        "x": 0.5,
        "ok": True,
        "v": [0, 1],
        "p": str(tmp_path),
    }
    with pytest.raises(TypeError, match="object is not JSON serializable"):
        write_json(path, {"seed": object()})
    assert json.loads(path.read_text())["seed"] == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]


def test_folder_lock_refuses_a_second_holder_naming_the_first(tmp_path):
    """While one process holds the folder, another is refused at once with the holder's pid."""
    import os
    import subprocess
    import sys

    from priorlab.io import LOCK_NAME, folder_lock

    probe = (
        "import sys\nfrom priorlab.io import folder_lock\n"
        "try:\n    with folder_lock(sys.argv[1]):\n        print('got it')\n"
        "except ValueError as exc:\n    print(exc)\n"
    )
    with folder_lock(tmp_path):
        assert (tmp_path / LOCK_NAME).read_text().strip() == str(os.getpid())
        out = subprocess.run(
            [sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True, check=True
        ).stdout
        assert f"in use by another priorlab run (process {os.getpid()})" in out
    out = subprocess.run(
        [sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "got it"


def test_stale_temporaries_are_removed_and_nothing_else(tmp_path):
    """Only names atomic_write makes go, in the folder and the run's own sub-folders.

    A user's hidden ``.NAME.XXXXXXXX.tmp`` files (the audit's ``.report.v2_final.tmp`` and
    ``notes/.draft.2024_v01.tmp``) and priorlab-like names in a folder the run does not write
    are kept.
    """
    from priorlab.io import atomic_write, remove_stale_temporaries

    for name in ("mdp", "notes", "other"):
        (tmp_path / name).mkdir()
    stale = [
        tmp_path / ".report.md.priorlab-k2j4_x9a.tmp",
        tmp_path / "mdp" / ".summary.json.priorlab-abcd1234.tmp",
    ]
    kept = [
        tmp_path / "notes.tmp",
        tmp_path / ".x.tmp",
        tmp_path / ".report.v2_final.tmp",
        tmp_path / ".report.md.k2j4_x9a.tmp",
        tmp_path / "notes" / ".draft.2024_v01.tmp",
        tmp_path / "other" / ".summary.json.priorlab-abcd1234.tmp",
        tmp_path / "mdp" / "summary.json",
        tmp_path / "mdp" / ".summary.json.priorlab-ABCD1234.tmp",
    ]
    for p in stale + kept:
        p.write_text("x")
    assert sorted(remove_stale_temporaries(tmp_path, ["mdp", "missing"])) == sorted(stale)
    assert all(p.exists() for p in kept) and not any(p.exists() for p in stale)

    def leave_temporary(f):  # the name atomic_write gives its temporary is one that is removed
        (left,) = [p for p in (tmp_path / "mdp").iterdir() if p.name.endswith(".tmp")]
        assert remove_stale_temporaries(tmp_path, ["mdp"]) == [left]
        raise KeyboardInterrupt

    kept[-1].unlink()
    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "mdp" / "summary.json", leave_temporary)


def _lock_in_subprocess(folder):
    """folder_lock(folder) in another process: 'got it', or the ValueError's message."""
    import subprocess
    import sys

    probe = (
        "import sys\nfrom priorlab.io import folder_lock\n"
        "try:\n    with folder_lock(sys.argv[1]):\n        print('got it')\n"
        "except ValueError as exc:\n    print(exc)\n"
    )
    return subprocess.run(
        [sys.executable, "-c", probe, str(folder)], capture_output=True, text=True, check=True
    ).stdout.strip()


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links on this system")
def test_a_planted_lock_file_never_overwrites_another_file(tmp_path):
    """A lock file that is a symbolic link (to a file, or dangling) or a hard link is refused.

    (A link planted in a shared output folder made a run replace another file's content by its
    process id.) Nothing is written through it, and no file is made where it points.
    """
    from priorlab.io import LOCK_NAME, folder_lock

    victim = tmp_path / "victim.txt"
    victim.write_text("precious data")
    for name, plant in {
        "link": lambda lock: lock.symlink_to(victim),
        "dangling": lambda lock: lock.symlink_to(tmp_path / "made.txt"),
        "hard": lambda lock: os.link(victim, lock),
    }.items():
        out = tmp_path / name
        out.mkdir()
        plant(out / LOCK_NAME)
        with pytest.raises(ValueError, match="lock file .priorlab.lock is") as excinfo:
            with folder_lock(out):
                pass
        assert str(out) in str(excinfo.value)
        assert victim.read_text() == "precious data" and not (tmp_path / "made.txt").exists()
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.lock")
        (tmp_path / "fifo").mkdir()
        (tmp_path / "fifo" / LOCK_NAME).symlink_to(tmp_path / "fifo.lock")
        assert "symbolic link" in _lock_in_subprocess(tmp_path / "fifo")
        os.unlink(tmp_path / "fifo" / LOCK_NAME)
        os.mkfifo(tmp_path / "fifo" / LOCK_NAME)
        assert "not a regular file" in _lock_in_subprocess(tmp_path / "fifo")
    (tmp_path / "plain").mkdir()
    assert _lock_in_subprocess(tmp_path / "plain") == "got it"  # and again: its own lock file
    assert _lock_in_subprocess(tmp_path / "plain") == "got it"


def test_leave_a_deleted_folder(tmp_path, monkeypatch):
    """From a deleted folder: relative paths are named; with only absolute ones, go to /."""
    from priorlab.io import leave_a_deleted_folder

    assert leave_a_deleted_folder({"--out": Path("rel")}) == ""  # the folder exists: stay
    assert Path.cwd() != Path("/")
    gone = tmp_path / "gone"
    gone.mkdir()
    monkeypatch.chdir(gone)
    gone.rmdir()
    paths = {"--out": Path("rel"), "--map": None, "--homing-map": Path("h.txt")}
    assert leave_a_deleted_folder(paths) == "--out and --homing-map as full paths"
    assert leave_a_deleted_folder({"--out": Path("rel")}) == "--out as a full path"
    assert leave_a_deleted_folder({"--out": tmp_path / "out", "--map": None}) == ""
    assert os.getcwd() == os.sep
