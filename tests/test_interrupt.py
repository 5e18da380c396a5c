"""Interrupting ``priorlab reproduce`` never leaves a half-written output file."""

import json
import signal
import subprocess
import sys
import time

import pandas as pd

PNG_END = b"IEND\xaeB`\x82"


def _assert_complete(out):
    for path in out.rglob("*"):
        if path.is_dir():
            continue
        assert not path.name.endswith(".tmp"), f"temporary file left behind: {path}"
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".csv":
            pd.read_csv(path)
        elif path.suffix == ".png":
            assert path.read_bytes().endswith(PNG_END), f"truncated PNG: {path}"


def test_sigint_leaves_only_complete_files(tmp_path):
    """Ctrl-C at several moments: exit code 130, every file on disk complete, no temporaries."""
    out = tmp_path / "out"
    command = [sys.executable, "-m", "priorlab", "reproduce", "mdp", "--out", str(out)]
    # A first complete run, so that the interrupted ones overwrite existing files.
    subprocess.run([*command, "--runs", "1"], check=True, capture_output=True)
    codes = []
    for delay in (0.1, 1.5, 3.0):
        proc = subprocess.Popen(
            [*command, "--runs", "3"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        # Wait until the work has started (imports can be slow on a loaded machine), then
        # interrupt it at a few moments into the run.
        first = proc.stderr.readline()
        assert "mdp: starting" in first, first
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        codes.append(proc.returncode)
        assert proc.returncode in (0, 130), err
        if proc.returncode == 130:
            assert "Traceback" not in err, err
        _assert_complete(out)
    assert 130 in codes
