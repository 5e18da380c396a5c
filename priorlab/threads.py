"""Worker threads for independent runs: :class:`WorkerPool` and :func:`map_in_threads`.

Compiled runs release the GIL (numba's ``nogil``), so threads run them in parallel on every
core. The rule that matters: no work started by a pool is still running when the pool's block
(or :func:`map_in_threads`) has been left, whatever way it is left (the results are in, the
work raised, or the main thread was interrupted: Ctrl-C raises ``KeyboardInterrupt`` or
:class:`priorlab.stopping.Interrupted` there while it waits). On every way out the work not yet
started is cancelled and the running work is waited for, and that wait is not cut short by a
further interruption (it is kept and raised after); an interrupted run therefore stops within
one run's time.

The wait is on the futures, never ``Thread.join`` (issue 20): in Python 3.11 a ``join`` cut
short by Ctrl-C marks a thread that is still running as stopped, so Python's shutdown stopped
waiting for it and finalized the interpreter while it was still inside a compiled run, which
``concurrent.futures``' own ``shutdown(wait=True)`` in a ``finally`` did when the signal came
as the last runs finished.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from concurrent.futures import Future, ThreadPoolExecutor, wait
from typing import TypeVar

from priorlab.checks import check_integer
from priorlab.stopping import deferred

__all__ = ["WorkerPool", "map_in_threads", "MAX_WORKERS"]

_T = TypeVar("_T")
_R = TypeVar("_R")

#: The most threads :func:`map_in_threads` starts (more than cores buys nothing for runs that
#: each keep one core busy).
MAX_WORKERS = 64

_POOLS = itertools.count()


class WorkerPool:
    """A pool of worker threads whose threads have all ended when its ``with`` block ends.

    ``with WorkerPool(workers) as pool: future = pool.submit(fn, x)``. On leaving the block,
    however it is left, the work not yet started is cancelled and the running work is waited
    for (see the module docstring); a ``KeyboardInterrupt`` that arrives during that wait is
    raised after it, unless another exception is already on its way out.

    Args:
        workers: Number of threads, 1 to :data:`MAX_WORKERS`.

    Raises:
        ValueError: If ``workers`` is not an integer in ``1..MAX_WORKERS``.
    """

    def __init__(self, workers: int) -> None:
        workers = check_integer("workers", workers, 1, MAX_WORKERS + 1)
        prefix = f"priorlab-worker-{next(_POOLS)}-"
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix=prefix)
        self._futures: list[Future] = []

    def submit(self, fn: Callable[..., _R], *args: object) -> Future:
        """Run ``fn(*args)`` in a worker thread.

        Returns:
            Its future.
        """
        future = self._pool.submit(fn, *args)
        self._futures.append(future)
        return future

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, kind: type[BaseException] | None, *_: object) -> None:
        try:
            self.join()
        except KeyboardInterrupt:
            if kind is None:
                raise  # else the exception already on its way out is the one to report

    def join(self) -> None:
        """Cancel the work not yet started and wait until the running work has finished.

        The wait is on the work's futures, never ``Thread.join``: in Python 3.11 an interrupted
        ``join`` marks a thread that is still running as stopped (it releases the thread's own
        lock, see ``Thread._wait_for_tstate_lock``), and Python's shutdown then no longer waits
        for it. It is a :func:`priorlab.stopping.deferred` block, so a stop signal meanwhile is
        raised after it; under Python's own handler a ``KeyboardInterrupt`` that lands in the
        wait is kept and raised once the work has finished. The idle threads then end at once
        (they are told to), and Python's shutdown waits for them as for any thread.

        Raises:
            KeyboardInterrupt: One that arrived during the wait.
        """
        postponed: list[KeyboardInterrupt] = []
        with deferred():
            for future in self._futures:
                future.cancel()
            self._pool.shutdown(wait=False, cancel_futures=True)
            running = [f for f in self._futures if not f.cancelled()]
            while running:
                try:
                    wait(running)
                    running = [f for f in running if not f.done()]
                except KeyboardInterrupt as exc:
                    postponed.append(exc)
        if postponed:
            raise postponed[0]


def map_in_threads(
    fn: Callable[[_T], _R],
    items: Iterable[_T],
    workers: int,
    on_result: Callable[[int, _R], None] | None = None,
) -> list[_R]:
    """``[fn(x) for x in items]`` computed by ``workers`` threads, in the order of ``items``.

    Every worker thread has ended when this returns or raises (:class:`WorkerPool`).

    Args:
        fn: The work of one item (runs in a worker thread; it must not write files).
        items: The inputs.
        workers: Number of threads, 1 to :data:`MAX_WORKERS`.
        on_result: Called in the calling thread as ``on_result(i, result)`` when result ``i``
            is in, in order (for progress lines).

    Returns:
        The results.

    Raises:
        ValueError: If ``workers`` is not an integer in ``1..MAX_WORKERS``.
    """
    with WorkerPool(workers) as pool:
        futures = [pool.submit(fn, x) for x in items]
        results = []
        for i, future in enumerate(futures):
            results.append(future.result())
            if on_result is not None:
                on_result(i, results[-1])
        return results
