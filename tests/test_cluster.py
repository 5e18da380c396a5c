"""Runs on a Dask cluster: the same numbers as threads, a lost worker retried, doors checked.

The cluster is a ``LocalCluster`` of worker processes (as ``--scheduler local:N`` starts), so
the tasks really cross a process boundary (cloudpickle) as they would to a remote cluster.
"""

import hashlib
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from priorlab import cluster

pytest.importorskip("distributed")


def _reproduce(tmp_path, name, *args):
    out = tmp_path / name
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "reproduce", *args, "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return out, result.stderr


def _hashes(out):
    """sha256 of every CSV and summary.json under ``out`` (the report and figures aside)."""
    return {
        str(p.relative_to(out)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(out.rglob("*"))
        if p.suffix == ".csv" or p.name == "summary.json"
    }


@pytest.mark.parametrize(
    "experiment", [("mapfamily", "--maps", "4", "--runs", "2"), ("gridworld", "--runs", "2")]
)
def test_threads_one_worker_and_two_give_the_same_files(tmp_path, experiment):
    """summary.json and the CSVs are byte-identical: threads, local:1, local:2."""
    threads, _ = _reproduce(tmp_path, "threads", *experiment)
    one, _ = _reproduce(tmp_path, "one", *experiment, "--scheduler", "local:1")
    two, log = _reproduce(tmp_path, "two", *experiment, "--scheduler", "local:2")
    assert "dask: 2 workers at tcp://" in log
    assert _hashes(threads) and _hashes(threads) == _hashes(one) == _hashes(two)


def test_a_worker_killed_mid_run_costs_a_retry_not_the_result():
    """Kill a worker process while it runs a task: the rows are those of the threads' run."""
    from priorlab.experiments import gridworld as gw

    worlds = (gw.paper_world("25x25", runs=4, budget=300_000),)
    expected, _ = gw.run_experiment(worlds, gw.GridConfig(), agents=gw.AGENTS[:1], seed=3)
    killed = []
    with cluster.using_scheduler("local:2") as client:

        def kill_one_busy_worker():
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and not killed:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    pids = client.run(os.getpid, workers=busy[:1])
                    for pid in pids.values():
                        os.kill(pid, signal.SIGKILL)
                        killed.append(pid)
                time.sleep(0.05)

        killer = threading.Thread(target=kill_one_busy_worker, daemon=True)
        killer.start()
        got, _ = gw.run_experiment(worlds, gw.GridConfig(), agents=gw.AGENTS[:1], seed=3)
        killer.join()
    assert killed, "no worker was busy to be killed"
    assert got.equals(expected)


def test_an_unreachable_scheduler_is_one_line_and_exit_2_within_10_s(tmp_path):
    """Nothing listens there: the command says so in one line, exit code 2, in under 10 s."""
    start = time.monotonic()
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "reproduce", "mdp", "--scheduler",
         "tcp://127.0.0.1:9", "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    elapsed = time.monotonic() - start
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and elapsed < 10, (elapsed, result.stderr)
    assert "cannot reach a Dask scheduler" in lines[-1] and len(lines) <= 2
    assert not (tmp_path / "o" / "mdp").exists()


@pytest.mark.parametrize(
    ("text", "parsed"),
    [
        ("local", ("local", None)),
        ("local:3", ("local", 3)),
        ("tcp://10.0.0.5:8786", ("tcp://10.0.0.5:8786", None)),
        ("tls://sched.example.org:8786", ("tls://sched.example.org:8786", None)),
    ],
)
def test_scheduler_values_are_read(text, parsed):
    """local, local:N and addresses."""
    assert cluster.parse_scheduler(text) == parsed


@pytest.mark.parametrize(
    "bad", ["", "local:", "local:0", "local:x", "local:65", "10.0.0.5:8786", "http://x:1", "tcp://"]
)
def test_bad_scheduler_values_are_refused(bad):
    """Anything else: a ValueError naming the three forms."""
    with pytest.raises(ValueError, match="--scheduler"):
        cluster.parse_scheduler(bad)


def test_the_maps_cap_rises_with_a_scheduler():
    """--maps 5000 is refused in threads and accepted with a cluster (up to 10,000)."""
    from priorlab.experiments.common import MAX_MAPS_CLUSTER, ReproduceOptions

    with pytest.raises(ValueError, match="maps"):
        ReproduceOptions(maps=5000)
    assert ReproduceOptions(maps=5000, scheduler="local").maps == 5000
    with pytest.raises(ValueError, match="maps"):
        ReproduceOptions(maps=MAX_MAPS_CLUSTER + 1, scheduler="local")


def test_without_a_cluster_map_units_is_the_threads():
    """No scheduler: the results of map_in_threads, in order."""
    assert cluster.active_client() is None
    assert cluster.map_units(lambda x: x * x, range(5), 2) == [0, 1, 4, 9, 16]


def test_ctrl_c_cancels_the_tasks_and_leaves_no_temporary(tmp_path):
    """SIGINT while the cluster runs tasks: exit 130, one line, no temporary, no worker left."""
    import psutil

    out = tmp_path / "out"
    command = [sys.executable, "-m", "priorlab", "reproduce", "gridworld", "--runs", "6",
               "--scheduler", "local:2", "--out", str(out)]  # fmt: skip
    proc = subprocess.Popen(command, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    lines = []
    for line in proc.stderr:
        lines.append(line)
        if "runs, up to" in line:  # the first world's tasks are on the cluster
            break
    children = psutil.Process(proc.pid).children(recursive=True)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    text = "".join(lines) + err
    assert proc.returncode == 130, text
    assert "Traceback" not in text, text
    last = text.strip().splitlines()[-1]
    assert last == "priorlab: interrupted by SIGINT; files already written are complete", text
    for path in out.rglob("*"):
        assert not path.name.endswith(".tmp"), path
    _, alive = psutil.wait_procs(children, timeout=30)
    assert not alive, f"worker processes left running: {alive}"
