"""The independent units of an experiment on a Dask cluster, or in this process's threads.

An experiment's units (a run, a seed, an ablation condition's run, a map's runs) are
independent: each draws its random stream from the run's :class:`numpy.random.SeedSequence`
by its own key (its index), never from the order in which units finish. So they may run
anywhere. :func:`map_units` runs them in worker threads (:func:`priorlab.threads.map_in_threads`,
the default), or, inside :func:`using_scheduler`, as tasks of a Dask cluster
(``dask.distributed``, the optional extra ``priorlab[cluster]``): a local cluster of worker
processes, or a running scheduler that a university cluster (dask-jobqueue: Slurm, PBS, SGE)
or a cloud (Dask Gateway, dask-kubernetes) provides. The results come back in the order of
the units, so every output file is byte-identical whichever runs them.

A worker lost mid-run costs a retry of its tasks (the scheduler reschedules them; a unit is a
pure function of its inputs, so the retry gives the same result). An interruption cancels the
tasks still queued or running.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, TypeVar

from priorlab.threads import map_in_threads

__all__ = [
    "CONNECT_TIMEOUT",
    "RETRIES",
    "active_client",
    "map_units",
    "parse_scheduler",
    "using_scheduler",
]

_T = TypeVar("_T")
_R = TypeVar("_R")

#: Seconds to reach a scheduler before giving up (the command then says so and exits 2).
CONNECT_TIMEOUT = 5
#: Times a task is rerun after its worker was lost (on top of the scheduler's own
#: ``allowed-failures``), so that a killed worker costs a retry, not the run.
RETRIES = 3
#: The most worker processes ``--scheduler local:N`` starts.
MAX_LOCAL_WORKERS = 64

_CLIENT: ContextVar[Any] = ContextVar("priorlab_dask_client", default=None)


def parse_scheduler(text: str) -> tuple[str, int | None]:
    """Read a ``--scheduler`` value: ``local``, ``local:N`` or a scheduler's address.

    Args:
        text: ``"local"`` (a local cluster of one worker process per core), ``"local:N"`` (of
            ``N`` worker processes), or an address ``tcp://host:port`` (or ``tls://``,
            ``ucx://``, ``inproc://``) of a running scheduler.

    Returns:
        ``("local", N or None)`` or ``(address, None)``.

    Raises:
        ValueError: If it is none of those.
    """
    value = str(text).strip()
    if value == "local":
        return "local", None
    if value.startswith("local:"):
        count = value.split(":", 1)[1]
        if not count.isdigit() or not 1 <= int(count) <= MAX_LOCAL_WORKERS:
            raise ValueError(
                f"--scheduler {text!r}: local:N needs N, the worker processes, in "
                f"1..{MAX_LOCAL_WORKERS}"
            )
        return "local", int(count)
    scheme, sep, rest = value.partition("://")
    if sep and scheme in ("tcp", "tls", "ucx", "inproc") and rest and " " not in rest:
        return value, None
    raise ValueError(
        f"--scheduler {text!r}: give local, local:N or a scheduler's address (tcp://host:8786)"
    )


def _distributed() -> Any:
    """The ``distributed`` module, or a ValueError that names the extra to install."""
    try:
        import distributed
    except ImportError:
        raise ValueError(
            "--scheduler needs Dask's distributed scheduler: pip install 'priorlab[cluster]'"
        ) from None
    return distributed


@contextmanager
def using_scheduler(text: str, progress: Callable[[str], None] | None = None) -> Iterator[Any]:
    """Send :func:`map_units`' units to a Dask cluster while the block runs.

    ``local`` or ``local:N`` starts a ``LocalCluster`` of worker processes (one thread each:
    a unit's compiled loop uses one core) and stops it at the end; an address connects to a
    running scheduler (within :data:`CONNECT_TIMEOUT` seconds) and leaves it running.

    Args:
        text: The ``--scheduler`` value (:func:`parse_scheduler`).
        progress: Called with one line naming the cluster and its dashboard, or ``None``.

    Yields:
        The ``distributed.Client``.

    Raises:
        ValueError: If the value is not valid, the extra is missing, or the scheduler cannot
            be reached.
    """
    address, workers = parse_scheduler(text)
    distributed = _distributed()
    cluster = None
    try:
        if address == "local":
            import os

            n = workers or os.cpu_count() or 1
            cluster = distributed.LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",  # a free port: no clash with another cluster
            )
            client = distributed.Client(cluster, timeout=CONNECT_TIMEOUT * 6)
        else:
            try:
                _probe(address)
                client = distributed.Client(address, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError) as exc:
                raise ValueError(
                    f"--scheduler {address}: cannot reach a Dask scheduler there within "
                    f"{CONNECT_TIMEOUT} s ({type(exc).__name__})"
                ) from None
    except BaseException:
        if cluster is not None:
            cluster.close()
        raise
    token = _CLIENT.set(client)
    try:
        if progress is not None:
            count = len(client.scheduler_info().get("workers", {}))
            link = client.dashboard_link if cluster is None else None
            progress(
                f"dask: {count} workers at {client.scheduler.address}"
                + (f", dashboard {link}" if link else "")
            )
        yield client
    finally:
        _CLIENT.reset(token)
        client.close()
        if cluster is not None:
            cluster.close()


def _probe(address: str) -> None:
    """Fail at once (``OSError``) if nothing listens at a ``tcp://host:port`` address.

    Dask's client keeps retrying a refused connection until its timeout; a refused TCP
    connection is known at once, so the command can say so before importing more.
    """
    import socket

    scheme, _, rest = address.partition("://")
    host, _, port = rest.rpartition(":")
    if scheme != "tcp" or not port.isdigit():
        return
    with socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT):
        pass


def active_client() -> Any:
    """The Dask client of the enclosing :func:`using_scheduler`, or ``None``."""
    return _CLIENT.get()


def map_units(
    fn: Callable[[_T], _R],
    items: Iterable[_T],
    workers: int,
    on_result: Callable[[int, _R], None] | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[_R]:
    """``[fn(x) for x in items]``, in threads or on the active cluster, in the order of ``items``.

    Without a cluster, :func:`priorlab.threads.map_in_threads` with ``workers`` threads. With
    one (:func:`using_scheduler`), each item is a task (``fn`` and the item are sent with
    cloudpickle), retried up to :data:`RETRIES` times if its worker is lost; ``progress``
    gets "k of n tasks done" lines with an estimate of the time left, at most every 10 s; an
    interruption cancels the tasks.

    Args:
        fn: The work of one item (it must not write files).
        items: The inputs.
        workers: Threads, when no cluster is active.
        on_result: Called as ``on_result(i, result)`` in order, as results come in.
        progress: Called with progress lines (cluster only), or ``None``.

    Returns:
        The results.
    """
    client = _CLIENT.get()
    if client is None:
        return map_in_threads(fn, items, workers, on_result)
    items = list(items)
    futures = client.map(fn, items, pure=False, retries=RETRIES)
    try:
        results = _gather_in_order(futures, on_result, progress)
    except BaseException:
        client.cancel(futures)
        raise
    return results


def _gather_in_order(
    futures: list[Any],
    on_result: Callable[[int, Any], None] | None,
    progress: Callable[[str], None] | None,
) -> list[Any]:
    """The futures' results in order; ``on_result`` in order; progress every 10 s at most."""
    start, last = time.perf_counter(), time.perf_counter()
    results = []
    for i, future in enumerate(futures):
        results.append(future.result())
        if on_result is not None:
            on_result(i, results[-1])
        now = time.perf_counter()
        if progress is not None and (now - last >= 10 or i + 1 == len(futures)):
            done = sum(f.done() for f in futures)
            left = (now - start) / max(done, 1) * (len(futures) - done)
            progress(f"dask: {done} of {len(futures)} tasks done, about {left:.0f} s left")
            last = now
    return results
