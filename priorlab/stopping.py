"""Stop signals (Ctrl-C = SIGINT, SIGTERM, SIGHUP) that end a run cleanly, never inside numba.

Within :func:`stop_signals_raise`, the first stop signal raises :class:`Interrupted` in the main
thread, so that the work unwinds through its ``finally`` clauses (temporary files removed, worker
threads joined, :func:`priorlab.threads.map_in_threads`) and the command prints one line.

**Never inside numba or llvmlite.** Python runs a signal handler between two bytecodes of
whatever Python code the main thread is in, and that can be numba's compiler, its cache loader,
or llvmlite (numba's binding to LLVM), including the ctypes callbacks through which LLVM calls
back into Python while it compiles. That code owns LLVM's C++ objects through Python bookkeeping
(``_owned`` flags, ``__del__`` methods that dispose them) which is not written to survive an
exception raised half-way: an object left half-built or disposed twice corrupts the heap, and
the damage surfaces later, most often while Python shuts down and frees it (the "Fatal Python
error: PyThreadState_Get ... Python runtime state: finalizing" of issue 20, or a segmentation
fault). Interrupting a fresh ``numba.njit`` compile at random moments shows it at once:
"Exception ignored on calling ctypes callback function: ExecutionEngine._raw_object_cache_notify",
"'PassBuilder' object has no attribute '_as_parameter_'", and about one process in ten crashing
(``tests/test_interrupt.py`` provokes it). So when the signal arrives while any frame of the main
thread's stack belongs to numba or llvmlite (:data:`UNSAFE_MODULES`), the handler only records
it; a helper thread re-delivers it every :data:`RETRY_SECONDS` (``_thread.interrupt_main``), and
it is raised at the first moment the main thread is outside them. A compiled (``nogil``) run
does not run Python at all, so a signal during it is raised when it returns, as before; a
signal during a compile is raised when the compile is done.
"""

from __future__ import annotations

import _thread
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Any

__all__ = [
    "STOP_SIGNALS",
    "UNSAFE_MODULES",
    "RETRY_SECONDS",
    "Interrupted",
    "StopRequest",
    "current_stop",
    "deferred",
    "is_deferred",
    "stop_signals_raise",
    "interruption_of",
]

STOP_SIGNALS: tuple[signal.Signals, ...] = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)
)
"""The signals that stop ``priorlab`` cleanly (those the platform has)."""

#: Top-level packages inside whose Python code a stop exception is never raised (see above).
UNSAFE_MODULES = ("numba", "llvmlite")
#: Seconds between two re-deliveries of a signal deferred out of :data:`UNSAFE_MODULES`.
RETRY_SECONDS = 0.02


class Interrupted(KeyboardInterrupt):
    """A stop signal, raised in the main thread by the handler of :func:`stop_signals_raise`.

    A ``KeyboardInterrupt`` (so code that cleans up on Ctrl-C cleans up on SIGTERM too).

    Attributes:
        signum: The signal's number.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class StopRequest:
    """Whether a stop signal has arrived, and which (see :func:`stop_signals_raise`).

    Attributes:
        signum: The first stop signal's number, or ``None``.
        deferred: How many times the handler found the main thread inside numba or llvmlite
            and kept the signal for later (its re-deliveries included; see the module
            docstring).
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        self.deferred = 0

    def check(self) -> None:
        """Raise :class:`Interrupted` if a stop signal has arrived.

        Called between pieces of work (at each progress line): a signal whose exception some
        library swallowed (numba, interrupted while it compiles, reports it as "ignored")
        still stops the run there.

        Raises:
            Interrupted: If a stop signal has arrived.
        """
        if self.signum is not None:
            raise Interrupted(self.signum)


_STOP = StopRequest()


def current_stop() -> StopRequest:
    """The stop request of the innermost :func:`stop_signals_raise` block (or a blank one)."""
    return _STOP


def _in_unsafe_code(frame: FrameType | None) -> bool:
    """Whether ``frame`` or any frame below it runs code of :data:`UNSAFE_MODULES`."""
    while frame is not None:
        name = frame.f_globals.get("__name__", "")
        if isinstance(name, str) and name.split(".", 1)[0] in UNSAFE_MODULES:
            return True
        frame = frame.f_back
    return False


_DEFERRED = [0]  # depth of deferred() blocks in the main thread


@contextmanager
def deferred() -> Iterator[None]:
    """Within the block, a stop signal waits as it does inside numba (raised right after).

    For code that must not be cut short, such as joining worker threads
    (:meth:`priorlab.threads.WorkerPool.join`): a signal meanwhile is kept and raised once the
    main thread has left the block. Only :func:`stop_signals_raise`'s handler honours it;
    elsewhere (Python's own handler) it changes nothing.
    """
    _DEFERRED[0] += 1
    try:
        yield
    finally:
        _DEFERRED[0] -= 1


def is_deferred() -> bool:
    """Whether the main thread is inside a :func:`deferred` block."""
    return _DEFERRED[0] > 0


class _Redelivery:
    """A helper thread that re-delivers a deferred signal to the main thread until it lands."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self.stopped = threading.Event()
        self.thread: threading.Thread | None = None

    def start(self, signum: int) -> None:
        self.signum = signum
        if self.thread is None:
            self.thread = threading.Thread(
                target=self._run, name="priorlab-stop-redelivery", daemon=True
            )
            self.thread.start()

    def _run(self) -> None:
        while not self.stopped.wait(RETRY_SECONDS):
            if self.signum is not None:
                _thread.interrupt_main(self.signum)

    def stop(self) -> None:
        self.stopped.set()
        if self.thread is not None and self.thread is not threading.current_thread():
            self.thread.join()


@contextmanager
def stop_signals_raise(restore: bool = True) -> Iterator[StopRequest]:
    """Within the block, the first stop signal raises :class:`Interrupted` in the main thread.

    Never inside numba or llvmlite: a signal that arrives there is raised at the first moment
    the main thread is outside them (see the module docstring), at the latest when the block
    ends. Later signals are ignored (the
    first one's clean-up is already under way), and so is any signal after the block has ended:
    a Ctrl-C that arrives while Python shuts down after the work is complete cannot turn a
    finished run into a traceback. The signal is also recorded in the :class:`StopRequest` the
    block yields, for when a library swallows the exception. Outside the main thread (where
    Python cannot set handlers) the handlers stay as they are.

    Args:
        restore: Put the previous handlers back when the block ends (``False`` for the console
            command, whose process ends right after: the stop signals are then ignored, so
            that no window is left open while Python shuts down).

    Yields:
        The block's stop request.
    """
    global _STOP
    stop = _STOP = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return
    armed = [True]
    redelivery = _Redelivery()

    def handler(signum: int, frame: FrameType | None) -> None:
        if not armed[0]:
            return
        stop.signum = signum if stop.signum is None else stop.signum
        if _DEFERRED[0] > 0 or _in_unsafe_code(frame):
            stop.deferred += 1
            redelivery.start(stop.signum)  # raised once the main thread is out of numba
            return
        armed[0] = False
        redelivery.signum = None
        raise Interrupted(stop.signum)

    def unraisable(info: Any) -> None:
        # Our Interrupted, raised inside a C callback, cannot propagate there; Python would
        # print it as "Exception ignored". It is recorded in ``stop`` instead and stops the run
        # at the next progress line. (With the deferral above it is not raised there at all.)
        if not isinstance(info.exc_value, Interrupted):
            previous_hook(info)

    previous = {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}
    previous_hook, sys.unraisablehook = sys.unraisablehook, unraisable
    try:
        yield stop
        if armed[0] and stop.signum is not None:  # kept out of numba, and the block ended first
            armed[0] = False
            raise Interrupted(stop.signum)
    finally:
        armed[0] = False
        redelivery.stop()
        if restore:
            for sig, old in previous.items():
                signal.signal(sig, old)
            sys.unraisablehook = previous_hook
        else:
            # The process ends next. While Python shuts down it puts the default action back
            # for every signal that has a Python handler, and a signal after that would kill
            # a finished run (exit -2, not 0); an ignored signal it leaves ignored. (Blocking
            # is not enough: threads of numpy's BLAS would still take the signal.)
            for sig in STOP_SIGNALS:
                signal.signal(sig, signal.SIG_IGN)


def interruption_of(exc: BaseException) -> KeyboardInterrupt | None:
    """The stop signal behind ``exc``: itself, or one in its chain of causes and contexts.

    A signal that arrives while C code calls back into Python surfaces as that code's own
    error, a ``SystemError`` "returned a result with an exception set" whose cause is our
    :class:`Interrupted`.

    Args:
        exc: The exception that ended the work.

    Returns:
        The ``KeyboardInterrupt`` (or :class:`Interrupted`), or ``None`` if there is none.
    """
    seen: set[int] = set()
    pending: list[BaseException | None] = [exc]
    while pending:
        current = pending.pop()
        if current is None or id(current) in seen:
            continue
        seen.add(id(current))
        if isinstance(current, KeyboardInterrupt):
            return current
        pending += [current.__cause__, current.__context__]
    return None
