"""Worker threads for independent runs: :class:`WorkerPool` and :func:`map_in_threads`.

Compiled runs release the GIL (numba's ``nogil``), so threads run them in parallel on every
core. The rule that matters: no work started by a pool is still running when the pool's block
(or :func:`map_in_threads`) has been left, whatever way it is left: the results are in, the
work raised, or the main thread was interrupted (Ctrl-C raises ``KeyboardInterrupt``, or
:class:`priorlab.stopping.Interrupted`, there while it waits). On every way out the work not
yet started is cancelled and the running work is waited for; an interrupted run therefore
stops within one run's time.

How the wait is kept whole (issue 20):

* it waits for the work itself (a count of running items that each item keeps), never with
  ``Thread.join``: in Python 3.11 a ``join`` cut short by Ctrl-C marks a thread that is still
  running as stopped (``Thread._wait_for_tstate_lock`` releases its lock), so Python's shutdown
  no longer waited for it and finalized the interpreter under a compiled run; that is what
  ``concurrent.futures``' own ``shutdown(wait=True)`` in a ``finally`` did;
* work that has not started when the wait begins never starts, even if a worker thread has
  already taken it off the queue;
* a further stop signal cannot cut the wait short: under :func:`priorlab.stopping.
  stop_signals_raise` it is ignored or deferred; under Python's own SIGINT handler (a
  notebook's kernel) the pool's block lets the first Ctrl-C raise as usual and drops the
  ones that follow it until the block has been left.
"""

from __future__ import annotations

import itertools
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import CancelledError, Future, ThreadPoolExecutor
from contextlib import contextmanager
from typing import Any, TypeVar

from priorlab.checks import check_integer
from priorlab.stopping import deferred, is_deferred

__all__ = ["WorkerPool", "map_in_threads", "MAX_WORKERS"]

_T = TypeVar("_T")
_R = TypeVar("_R")

#: The most threads a pool starts (more than cores buys nothing for runs that each keep one
#: core busy).
MAX_WORKERS = 64

_POOLS = itertools.count()


@contextmanager
def _one_interruption() -> Iterator[None]:
    """Under Python's own SIGINT handler, in the main thread: only the first Ctrl-C raises.

    And not while the pool waits for its work (a :func:`~priorlab.stopping.deferred` block):
    a first Ctrl-C then is raised when the block ends (unless another exception is on its way
    out). Later ones are dropped until the block has been left.
    """
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    state = {"raised": False, "pending": False}

    def handler(signum: int, frame: Any) -> None:
        if state["raised"] or state["pending"]:
            return
        if is_deferred():
            state["pending"] = True
            return
        state["raised"] = True
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    failed = False
    try:
        yield
    except BaseException:
        failed = True
        raise
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        if state["pending"] and not failed:
            raise KeyboardInterrupt


class WorkerPool:
    """A pool of worker threads none of whose work is running once its ``with`` block ends.

    ``with WorkerPool(workers) as pool: future = pool.submit(fn, x)``. On leaving the block,
    however it is left, the work not yet started is cancelled and the running work is waited
    for (see the module docstring).

    Args:
        workers: Number of threads, 1 to :data:`MAX_WORKERS`.
        on_abort: Called (in the calling thread) when the block is left by an exception,
            before the wait: a way to make the running work end sooner (the grader kills its
            kernels). ``None`` for nothing.

    Raises:
        ValueError: If ``workers`` is not an integer in ``1..MAX_WORKERS``.
    """

    def __init__(self, workers: int, on_abort: Callable[[], None] | None = None) -> None:
        workers = check_integer("workers", workers, 1, MAX_WORKERS + 1)
        self._pool = ThreadPoolExecutor(
            max_workers=workers, thread_name_prefix=f"priorlab-worker-{next(_POOLS)}-"
        )
        self._futures: list[Future] = []
        self._state = threading.Condition()
        self._running = 0
        self._closed = False
        self._signals = _one_interruption()
        self._on_abort = on_abort

    def _track(self, fn: Callable[..., _R], args: tuple[Any, ...]) -> _R:
        with self._state:
            if self._closed:  # taken off the queue after the wait began: never started
                raise CancelledError
            self._running += 1
        try:
            return fn(*args)
        finally:
            with self._state:
                self._running -= 1
                self._state.notify_all()

    def submit(self, fn: Callable[..., _R], *args: Any) -> Future:
        """Run ``fn(*args)`` in a worker thread.

        Returns:
            Its future.
        """
        future = self._pool.submit(self._track, fn, args)
        self._futures.append(future)
        return future

    def __enter__(self) -> WorkerPool:
        self._signals.__enter__()
        return self

    def __exit__(self, kind: type[BaseException] | None, *rest: Any) -> None:
        try:
            if kind is not None and self._on_abort is not None:
                with deferred():
                    self._on_abort()
            self.join()
        finally:
            self._signals.__exit__(kind, *rest)

    def join(self) -> None:
        """Cancel the work not yet started and wait until no work is running.

        A :func:`priorlab.stopping.deferred` block: a stop signal meanwhile is raised after it.
        """
        with deferred():
            with self._state:
                self._closed = True
            for future in self._futures:
                future.cancel()
            self._pool.shutdown(wait=False, cancel_futures=True)
            with self._state:
                while self._running:
                    self._state.wait()


def map_in_threads(
    fn: Callable[[_T], _R],
    items: Iterable[_T],
    workers: int,
    on_result: Callable[[int, _R], None] | None = None,
    on_abort: Callable[[], None] | None = None,
) -> list[_R]:
    """``[fn(x) for x in items]`` computed by ``workers`` threads, in the order of ``items``.

    None of the work is running when this returns or raises (:class:`WorkerPool`).

    Args:
        fn: The work of one item (runs in a worker thread; it must not write files).
        items: The inputs.
        workers: Number of threads, 1 to :data:`MAX_WORKERS`.
        on_result: Called in the calling thread as ``on_result(i, result)`` when result ``i``
            is in, in order (for progress lines).
        on_abort: As :class:`WorkerPool`'s.

    Returns:
        The results.

    Raises:
        ValueError: If ``workers`` is not an integer in ``1..MAX_WORKERS``.
    """
    with WorkerPool(workers, on_abort) as pool:
        futures = [pool.submit(fn, x) for x in items]
        results = []
        for i, future in enumerate(futures):
            results.append(future.result())
            if on_result is not None:
                on_result(i, results[-1])
        return results
