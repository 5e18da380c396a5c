"""Tests of priorlab.stopping: stop signals raise in the main thread, never inside numba."""

import signal
import threading
import time
import types

import pytest

from priorlab.stopping import (
    RETRY_SECONDS,
    Interrupted,
    interruption_of,
    stop_signals_raise,
)


def _busy_in(module: str, seconds: float, log: list[str]):
    """A function whose code counts as module ``module`` (its globals' ``__name__``)."""

    def body():
        end = time.monotonic() + seconds
        signal.raise_signal(signal.SIGINT)  # arrives while this frame runs
        while time.monotonic() < end:
            pass
        log.append("finished")

    space = {**body.__globals__, "__name__": module}
    return types.FunctionType(body.__code__, space, "body", None, body.__closure__)


def test_a_signal_inside_numba_is_raised_once_the_main_thread_is_out():
    """In numba's (or llvmlite's) Python code the signal waits; it is raised right after."""
    for module in ("numba.core.fake", "llvmlite.binding.fake"):
        log: list[str] = []
        with pytest.raises(Interrupted), stop_signals_raise() as stop:
            _busy_in(module, 0.3, log)()
            log.append("after")  # raised here, or at the end of the block at the latest
        assert log[0] == "finished", module
        assert stop.deferred >= 1 and stop.signum == signal.SIGINT


def test_a_signal_in_other_code_is_raised_at_once():
    """Anywhere else the signal raises where it lands (the loop is cut short)."""
    log: list[str] = []
    with pytest.raises(Interrupted), stop_signals_raise() as stop:
        _busy_in("priorlab.fake", 5.0, log)()
    assert log == [] and stop.deferred == 0


def test_a_deferred_signal_is_raised_within_a_few_retries():
    """The re-delivery runs every RETRY_SECONDS: the wait after leaving numba is short."""
    log: list[str] = []
    start = time.monotonic()
    with pytest.raises(Interrupted), stop_signals_raise():
        _busy_in("numba.fake", 0.2, log)()
        while True:  # plain Python: the re-delivered signal lands here
            pass
    assert log == ["finished"]
    assert time.monotonic() - start < 0.2 + 50 * RETRY_SECONDS


def test_the_redelivery_thread_ends_with_the_block():
    """No helper thread is left after the block, interrupted or not."""
    with pytest.raises(Interrupted), stop_signals_raise():
        _busy_in("numba.fake", 0.1, [])()
    names = [t.name for t in threading.enumerate()]
    assert "priorlab-stop-redelivery" not in names


def test_interruption_of_finds_the_signal_in_causes_and_contexts():
    """A SystemError caused by our Interrupted is that interruption; a plain error is not."""
    try:
        try:
            raise Interrupted(signal.SIGTERM)
        except Interrupted as exc:
            raise SystemError("returned a result with an exception set") from exc
    except SystemError as wrapped:
        found = interruption_of(wrapped)
    assert isinstance(found, Interrupted) and found.signum == signal.SIGTERM
    assert interruption_of(ValueError("no")) is None
