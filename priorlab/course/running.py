"""Running one submission's notebook: a kernel in its sandbox, with limits that hold.

:func:`run_notebook` runs the notebook :func:`~priorlab.course.reading.execution_notebook`
made, in a kernel started inside the submission's :class:`~priorlab.course.sandbox.Sandbox`,
and returns what the cells produced. The limits:

* ``time_limit`` for the whole notebook: a watchdog kills the kernel (its whole sandbox) at the
  deadline, whatever the cells do;
* ``cell_time_limit`` per cell: a cell past it is interrupted and the run goes on with the
  next cell (an interrupt the kernel ignores is followed by the notebook's deadline);
* output: at most :data:`MAX_OUTPUT_BYTES` of output per notebook; past it the kernel is
  killed (an output flood cannot fill the grader's memory);
* a stop: :meth:`Run.kill` ends the kernel at once (``priorlab course grade`` interrupted).

The kernel's own standard output and error go to a log file in the private folder, so the
grader's stderr stays quiet; nbclient's and jupyter_client's own logging is silenced too.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from priorlab.course.sandbox import Sandbox

__all__ = ["MAX_OUTPUT_BYTES", "STARTUP_SECONDS", "RunResult", "Run"]

#: The most output (text and data of every output, in bytes) a notebook may produce.
MAX_OUTPUT_BYTES = 50 * 1024**2
#: Seconds a kernel may take to start in its sandbox.
STARTUP_SECONDS = 120

_QUIET = logging.getLogger("priorlab.course.kernel")
_QUIET.addHandler(logging.NullHandler())
_QUIET.propagate = False
_QUIET.setLevel(logging.CRITICAL)


@dataclass
class RunResult:
    """What a run of a notebook produced.

    Attributes:
        notebook: The notebook with the outputs its cells produced.
        stopped: Why the run ended before the last cell (``""`` if it did not): the time
            limit, a dead kernel, too much output, or the grader stopping.
        seconds: How long it ran.
        log: The kernel's log file (its standard output and error).
        cells_run: How many code cells ran.
    """

    notebook: Any
    stopped: str = ""
    seconds: float = 0.0
    log: Path | None = None
    cells_run: int = 0


def _client_class() -> type:
    from nbclient import NotebookClient

    class _Client(NotebookClient):
        """nbclient with an output cap."""

        def __init__(self, *args: Any, on_flood: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self._output_bytes = 0
            self._on_flood = on_flood

        def output(self, outs, msg, display_id, cell_index):  # noqa: D102 (nbclient's)
            content = msg.get("content", {})
            self._output_bytes += len(str(content.get("text", ""))) + len(
                str(content.get("data", ""))
            )
            if self._output_bytes > MAX_OUTPUT_BYTES:
                self._on_flood()
                return None
            return super().output(outs, msg, display_id, cell_index)

    return _Client


def _kernel_manager(sandbox: Sandbox, private: Path) -> Any:
    from jupyter_client import AsyncKernelManager

    class _SandboxedKernelManager(AsyncKernelManager):
        """A kernel started inside the sandbox; interrupts travel as messages."""

        def format_kernel_cmd(self, extra_arguments=None):  # noqa: D102 (jupyter_client's)
            return sandbox.kernel_command(private, super().format_kernel_cmd(extra_arguments))

        @property
        def kernel_spec(self):  # noqa: D102 (jupyter_client's)
            spec = super().kernel_spec
            if spec is not None:
                spec.interrupt_mode = "message"  # a signal would stop at the sandbox's edge
            return spec

    km = _SandboxedKernelManager(
        kernel_name="python3",
        transport="ipc",
        ip=str(private / "runtime" / "kernel"),
        connection_file=str(private / "runtime" / "kernel.json"),
    )
    km.log = _QUIET
    return km


@dataclass(eq=False)
class Run:
    """One notebook's run, which another thread may stop (:meth:`kill`).

    Attributes:
        sandbox: Where the kernel runs.
        private: The submission's private folder (prepared by :meth:`Sandbox.prepare`).
        work: The folder the notebook runs in (its copy is there).
    """

    sandbox: Sandbox
    private: Path
    work: Path
    _km: Any = field(default=None, repr=False)
    _why: str = ""
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def kill(self, why: str) -> None:
        """End the kernel and every process of its sandbox now, saying why."""
        with self._lock:
            if not self._why:
                self._why = why
            km = self._km
        provisioner = getattr(km, "provisioner", None)
        pgid = getattr(provisioner, "pgid", None)
        process = getattr(provisioner, "process", None)
        try:
            if pgid:
                os.killpg(pgid, signal.SIGKILL)
            elif process is not None:
                process.kill()
        except (OSError, ProcessLookupError):
            pass

    def execute(self, nb: Any, time_limit: float, cell_time_limit: float) -> RunResult:
        """Run ``nb`` in a new kernel (see the module docstring).

        Args:
            nb: The notebook (its outputs are filled in).
            time_limit: Seconds for the whole notebook.
            cell_time_limit: Seconds for one cell.

        Returns:
            The result.
        """
        from nbclient.exceptions import CellTimeoutError, DeadKernelError

        start = time.monotonic()
        log = self.private / "kernel.log"
        km = _kernel_manager(self.sandbox, self.private)
        client = _client_class()(
            nb,
            km=km,
            on_flood=lambda: self.kill(f"over {MAX_OUTPUT_BYTES // 1024**2} MB of output"),
            kernel_name="python3",
            allow_errors=True,
            interrupt_on_timeout=True,
            error_on_timeout={
                "ename": "CellTimeoutError",
                "evalue": f"the cell ran past the cell time limit of {cell_time_limit:g} s",
                "traceback": [],
            },
            timeout_func=lambda cell: max(
                1, int(min(cell_time_limit, time_limit - (time.monotonic() - start)) + 0.999)
            ),
            startup_timeout=STARTUP_SECONDS,
            iopub_timeout=10,
            record_timing=False,
            resources={"metadata": {"path": str(self.work)}},
        )
        client.log = _QUIET
        with self._lock:
            self._km = km
            stopped = self._why
        watchdog = threading.Timer(time_limit, self.kill, (f"the time limit of {time_limit:g} s",))
        watchdog.daemon = True
        result = RunResult(nb, log=log)
        if stopped:
            result.stopped = stopped
            return result
        with open(log, "ab") as kernel_log:
            watchdog.start()
            try:
                client.execute(
                    stdout=kernel_log,
                    stderr=kernel_log,
                    env=self.sandbox.environment(self.private) | {"PATH": os.environ["PATH"]}
                    if self.sandbox.kind == "none"
                    else {"PATH": os.environ.get("PATH", "/usr/bin:/bin")},
                    cwd=str(self.work),
                )
            except (CellTimeoutError, DeadKernelError, RuntimeError, TimeoutError) as exc:
                result.stopped = self._why or _describe_stop(exc)
            except Exception as exc:  # nbclient's other failures: a kernel that cannot start
                result.stopped = self._why or f"the kernel failed ({type(exc).__name__})"
            finally:
                watchdog.cancel()
                self.kill("finished")
                process = getattr(getattr(km, "provisioner", None), "process", None)
                if process is not None:
                    try:
                        process.wait(timeout=10)  # reaped: no zombie left per submission
                    except Exception:  # a kernel that will not die is reported by the OS
                        pass
                try:
                    from jupyter_core.utils import run_sync

                    run_sync(km.cleanup_resources)()
                except Exception:  # the kernel is gone; its files go with the folder
                    pass
        if self._why and self._why != "finished" and not result.stopped:
            result.stopped = self._why
        result.seconds = time.monotonic() - start
        result.cells_run = sum(
            1 for c in nb.cells if c.cell_type == "code" and c.get("execution_count") is not None
        )
        return result


def _describe_stop(exc: BaseException) -> str:
    from nbclient.exceptions import DeadKernelError

    if isinstance(exc, DeadKernelError):
        return "the kernel died (out of memory, or the code ended Python)"
    return f"the run stopped ({type(exc).__name__})"
