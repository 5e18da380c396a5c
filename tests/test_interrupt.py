"""A stop signal ends ``priorlab reproduce`` with one line, its exit code, and only complete files.

Ctrl-C (SIGINT), SIGTERM and SIGHUP are sent at several moments of a real run: while the
experiment module is imported, during the work, and (when the machine is fast) after the work
has finished and Python is shutting down. Whatever the moment, the process must exit with
128 + the signal's number (or 0 if the work had finished), print no traceback, and leave every
file complete with no temporary behind.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from priorlab.cli import Interrupted, stop_signals_raise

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


def _interrupt(command, sig, delay, env=None):
    """Start ``command``, wait for its first progress line, send ``sig`` after ``delay`` s."""
    proc = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    # Wait until the work has started (imports can be slow on a loaded machine).
    first = proc.stderr.readline()
    assert ": starting" in first, first
    time.sleep(delay)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=300)
    return proc.returncode, first + err


def _check_outcome(code, err, sig):
    assert code in (0, 128 + sig), f"exit code {code} after {sig.name}:\n{err}"
    assert "Traceback" not in err, err
    if code != 0:
        last = err.strip().splitlines()[-1]
        assert last == (
            f"priorlab: interrupted by {sig.name}; files already written are complete"
        ), err


@pytest.mark.parametrize(
    "moments",
    [
        # (signal, seconds after the first progress line)
        [(signal.SIGINT, 0.0), (signal.SIGINT, 0.5), (signal.SIGINT, 2.0)],
        [(signal.SIGTERM, 1.0), (signal.SIGHUP, 1.0)],
    ],
    ids=["sigint", "sigterm-sighup"],
)
def test_stop_signal_leaves_only_complete_files(tmp_path, moments):
    """Each stop signal at each moment: its exit code, one line, every file complete."""
    out = tmp_path / "out"
    command = [sys.executable, "-m", "priorlab", "reproduce", "mdp", "--out", str(out)]
    # A first complete run, so that the interrupted ones overwrite existing files.
    subprocess.run([*command, "--runs", "1"], check=True, capture_output=True)
    codes = []
    for sig, delay in moments:
        code, err = _interrupt([*command, "--runs", "3"], sig, delay)
        _check_outcome(code, err, sig)
        _assert_complete(out)
        codes.append(code)
    assert any(code != 0 for code in codes), "no signal arrived before the work had finished"


def test_sigint_while_worker_threads_run(tmp_path):
    """Ctrl-C while numba compiles or loads the grid world's kernels, or its worker threads run.

    numba's cache is a new, empty folder, so the kernels are compiled and cached during the
    run: the signal lands inside numba's own code (a signal there once surfaced as numba's
    ``SystemError`` instead of an interruption).
    """
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "priorlab",
        "reproduce",
        "gridworld",
        "--runs",
        "6",
        "--out",
        str(out),
    ]
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"))
    for delay in (0.5, 1.0, 3.0):
        code, err = _interrupt(command, signal.SIGINT, delay, env)
        _check_outcome(code, err, signal.SIGINT)
        _assert_complete(out)


def test_a_signal_wrapped_by_c_code_is_still_an_interruption(capsys, monkeypatch):
    """A ``SystemError`` caused by our interruption ends like it (130); any other propagates."""
    import priorlab.cli as cli

    def wrapped(args, parser):
        try:
            raise Interrupted(signal.SIGINT)
        except Interrupted as exc:
            raise SystemError("returned a result with an exception set") from exc

    def broken(args, parser):
        raise SystemError("a real bug")

    monkeypatch.setattr(cli, "_reproduce", wrapped)
    assert cli.main(["reproduce", "mdp"]) == 130
    assert capsys.readouterr().err.strip().endswith("files already written are complete")
    monkeypatch.setattr(cli, "_reproduce", broken)
    with pytest.raises(SystemError, match="a real bug"):
        cli.main(["reproduce", "mdp"])


def test_stop_signals_raise_in_process():
    """The handler raises once, ignores a second signal, and is removed after the block."""
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Interrupted) as info, stop_signals_raise():
        signal.raise_signal(signal.SIGTERM)
    assert info.value.signum == signal.SIGTERM
    assert isinstance(info.value, KeyboardInterrupt)
    assert signal.getsignal(signal.SIGTERM) is before
    with stop_signals_raise():
        with pytest.raises(Interrupted):
            signal.raise_signal(signal.SIGHUP)
        signal.raise_signal(signal.SIGHUP)  # the second one is ignored: clean-up goes on


@pytest.mark.parametrize(
    "sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name
)
def test_a_signal_while_python_shuts_down_after_the_work(sig):
    """A stop signal after the command has returned, while Python shuts down, changes nothing.

    Python puts the default action back for handled signals during its shutdown; the command
    leaves its stop signals ignored instead, so a finished run keeps its exit code (here the
    bare command's 2) rather than dying of the signal (-2).
    """
    script = f"""
import os, signal, sys, time
from priorlab.cli import main

class Late:  # deleted while Python shuts down, after main() has returned
    def __del__(self):
        os.kill(os.getpid(), {int(sig)})
        time.sleep(0.1)
        sys.stderr.write("survived\\n")

late = Late()
sys.argv = ["priorlab"]
sys.exit(main())
"""
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().endswith("survived"), result.stderr


# -- the race of issue 20, provoked rather than waited for ---------------------------------------

#: Fresh numba compiles in the main thread, a SIGINT at a random moment of each (the compile
#: takes about 0.2 s): most signals land inside numba's or llvmlite's Python code. Before
#: priorlab.stopping deferred them, about one process in two of 40 compiles died of a
#: segmentation fault, and others printed "Exception ignored ... ctypes callback".
_COMPILE_RACE = """
import os, random, signal, sys, threading, time, traceback
import numpy as np
import numba
from priorlab.stopping import Interrupted, stop_signals_raise

SOURCE = '''
def kernel_{i}(x, y):
    s = 0.0
    for k in range(x.shape[0]):
        s += x[k] * y + {i}
    out = np.empty(3)
    out[0] = s
    return out
'''
rnd = random.Random(int(sys.argv[1]))
interrupted = deferred = raised_inside = 0
for i in range(int(sys.argv[2])):
    space = {"np": np, "__name__": "__main__"}
    exec(SOURCE.format(i=i), space)
    fn = numba.njit(space[f"kernel_{i}"])
    delay = rnd.uniform(0.0, 0.25)
    timer = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    try:
        with stop_signals_raise() as stop:
            timer.start()
            fn(np.ones(3), 2.0)
            time.sleep(max(0.0, delay - (time.monotonic() - start)) + 0.05)
    except Interrupted as exc:
        interrupted += 1
        where = traceback.extract_tb(exc.__traceback__)[-1].filename
        raised_inside += "/numba/" in where or "/llvmlite/" in where
    finally:
        timer.cancel()
        timer.join()
    deferred += stop.deferred > 0
print(interrupted, deferred, raised_inside)
"""

#: A pool at its widest (8 threads on 2 cores) running compiled (nogil) runs of random lengths,
#: and a burst of three SIGINTs at a random moment of each map (at the start of the pool,
#: mid-run, as the last runs finish), under priorlab's handler and under Python's own (which
#: raises each time, as in a notebook's kernel). When the map has ended, every run it started
#: must have finished. The pool of concurrent.futures, shut down with wait=True in a finally,
#: fails this: a second Ctrl-C cuts its Thread.join short, which in Python 3.11 marks the
#: still-running thread as stopped.
_POOL_RACE = """
import contextlib, os, random, signal, sys, threading, time
import numba
from priorlab.stopping import stop_signals_raise
from priorlab.threads import map_in_threads

@numba.njit(nogil=True)
def spin(n):
    s = 0.0
    for i in range(n):
        s += (i % 7) * 0.5
    return s

spin(10)
started, finished = [], []
def run(n):
    started.append(n)
    spin(n)
    finished.append(n)

def burst():
    for _ in range(3):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.03)

def settle(seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            time.sleep(0.02)
        except KeyboardInterrupt:  # the rest of a burst
            pass

rnd = random.Random(int(sys.argv[1]))
interrupted = 0
for i in range(int(sys.argv[2])):
    started.clear(); finished.clear()
    sizes = [rnd.randrange(1, 8_000_000) for _ in range(16)]
    timer = threading.Timer(rnd.uniform(0.0, 0.25), burst)
    handler = stop_signals_raise() if i % 2 else contextlib.nullcontext()
    after = None
    try:
        with handler:
            timer.start()
            map_in_threads(run, sizes, 8)
            time.sleep(0.35)  # a late burst lands here, outside the pool
    except KeyboardInterrupt:
        interrupted += 1
        after = (len(started), len(finished))
    settle(0.15)
    if after is not None and after[0] != after[1]:
        print(f"map {i}: {after[0] - after[1]} runs still running", file=sys.stderr)
        sys.exit(1)
print(interrupted)
"""


def _loaded(script, *args, timeout=300):
    """Run ``script`` in a new Python beside a CPU-heavy process; its result."""
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        return subprocess.run(
            [sys.executable, "-c", script, *map(str, args)],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    finally:
        hog.kill()
        hog.wait()


def test_signals_inside_numba_compiles_never_corrupt_it():
    """40 compiles, a SIGINT in each: every one interrupts, none inside numba, no harm done."""
    result = _loaded(_COMPILE_RACE, 0, 40)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Exception ignored" not in result.stderr, result.stderr[-3000:]
    interrupted, deferred, raised_inside = map(int, result.stdout.split())
    assert interrupted == 40
    assert raised_inside == 0
    # Quiet, about 40 of 40 land inside numba; under the full suite's load 9 did once. The old
    # handler crashed with a handful.
    assert deferred >= 3, "the race was not provoked: too few signals landed inside numba"


def test_no_compiled_run_outlives_an_interrupted_pool():
    """24 maps of 8 threads, a burst of SIGINTs in each: no run is left running after a map."""
    result = _loaded(_POOL_RACE, 1, 24)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr, result.stderr[-3000:]
    assert int(result.stdout) >= 10, "the race was not provoked: too few maps were interrupted"
