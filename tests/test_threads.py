"""Tests of priorlab.threads: results in order, and no worker thread outlives its call."""

import os
import signal
import threading
import time

import pytest

from priorlab.threads import MAX_WORKERS, WorkerPool, map_in_threads


def _workers_alive() -> list[str]:
    """Worker threads still alive a moment after the call (idle ones end at once)."""
    for thread in threading.enumerate():
        if thread.name.startswith("priorlab-worker-"):
            thread.join(timeout=2.0)
    return [t.name for t in threading.enumerate() if t.name.startswith("priorlab-worker-")]


def test_results_come_in_the_order_of_the_items():
    """Out-of-order finishing threads, in-order results and progress calls."""
    seen = []

    def slow_first(x):
        time.sleep(0.05 if x == 0 else 0.0)
        return x * x

    assert map_in_threads(slow_first, range(6), 3, lambda i, r: seen.append((i, r))) == [
        0,
        1,
        4,
        9,
        16,
        25,
    ]
    assert seen == [(i, i * i) for i in range(6)]
    assert _workers_alive() == []


def test_an_error_cancels_the_queue_and_joins_the_running():
    """fn raising: the error propagates, queued items never start, every thread has ended."""
    started = []

    def work(x):
        started.append(x)
        if x == 0:
            raise RuntimeError("run 0 failed")
        time.sleep(0.2)
        return x

    with pytest.raises(RuntimeError, match="run 0 failed"):
        map_in_threads(work, range(20), 2)
    assert _workers_alive() == []
    assert len(started) < 20


def test_an_interruption_while_waiting_joins_the_running_runs():
    """Ctrl-C in the main thread: the running run finishes, nothing else starts, no thread left."""
    finished = []

    def work(x):
        time.sleep(0.3)
        finished.append(x)
        return x

    threading.Timer(0.1, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        map_in_threads(work, range(10), 2)
    assert _workers_alive() == []
    assert sorted(finished) == [0, 1]  # the two running ones were waited for, no more


def test_a_second_interruption_does_not_cut_the_join_short():
    """An interruption during the join is kept: the threads are joined first."""
    finished = []

    def work(x):
        time.sleep(0.4)
        finished.append(x)

    for delay in (0.1, 0.2, 0.3):
        threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        map_in_threads(work, range(4), 2)
    assert _workers_alive() == []
    assert sorted(finished) == [0, 1]  # all three interruptions landed before the join ended


def test_a_pool_block_joins_on_any_exit():
    """WorkerPool: leaving the block by an exception waits for the submitted work."""
    done = []
    with pytest.raises(ValueError, match="stop"), WorkerPool(2) as pool:
        pool.submit(lambda: (time.sleep(0.2), done.append(1)))
        raise ValueError("stop")
    assert done == [1] and _workers_alive() == []


@pytest.mark.parametrize("workers", [0, MAX_WORKERS + 1, 1.5, True, None, "2"])
def test_bad_worker_counts_are_refused(workers):
    """A worker count outside 1..MAX_WORKERS, or not an integer, is a ValueError."""
    with pytest.raises(ValueError, match="workers must be an integer"):
        map_in_threads(abs, [1], workers)
