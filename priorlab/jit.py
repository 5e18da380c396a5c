"""The one compile helper: a library function made fast with numba, not rewritten.

A formula of the paper is written once, as a plain Python function in the module of its
concept (the Q-learning target in :mod:`priorlab.learners.tabular`, p_ECM in
:mod:`priorlab.ecm.base`, ...). A compiled loop does not spell it out again: it calls the
compiled twin that :func:`compiled` makes from that same function, so the readable and the
fast form share their source and their arithmetic, and a test of the function on a
hand-computed case can run on both forms.

Every compiled function of priorlab is made by :func:`njit` (or :func:`compiled`, which uses
it), which caches the machine code on disk so that a second run does not compile again:

* in ``NUMBA_CACHE_DIR`` if it is set; else in the user's cache folder
  (``$XDG_CACHE_HOME/priorlab/numba``, by default ``~/.cache/priorlab/numba``); else, if that
  cannot be written (a read-only home on a shared hub), in ``/tmp/priorlab-numba-UID``; never
  in the package's own folder, which may be a read-only, shared install;
* if no folder can be written, nothing is cached: priorlab says so in one line on standard
  error and compiles afresh in each process (slower, not wrong);
* a cache file that cannot be read (corrupted by a full disk or a killed process) is
  discarded and the function compiled again, instead of failing in every later run;
* the cache lives in a sub-folder named after a digest of priorlab's own source files (their
  names, sizes and modification times): numba checks only the file of the function it
  compiles, so a kernel that calls a compiled twin of a library function would otherwise keep
  its old machine code after that library function was edited.
"""

from __future__ import annotations

import functools
import hashlib
import os
import sys
import tempfile
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba

__all__ = ["compiled", "njit", "cache_folder", "cache_dir", "source_digest"]


def _writable(folder: Path) -> bool:
    """Whether files can be made in ``folder`` (created if missing)."""
    from priorlab.io import probe_write

    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe_write(folder)
    except OSError:
        return False
    return True


def cache_folder(environ: dict[str, str] | None = None) -> Path | None:
    """The folder compiled code is cached in, chosen as the module docstring says.

    Args:
        environ: The environment to read (default: ``os.environ``).

    Returns:
        The first writable candidate, or ``None`` if none is (then nothing is cached).
    """
    env = os.environ if environ is None else environ
    if env.get("NUMBA_CACHE_DIR"):
        candidates = [Path(env["NUMBA_CACHE_DIR"])]
    else:
        base = env.get("XDG_CACHE_HOME") or str(Path(env.get("HOME", "~")).expanduser() / ".cache")
        uid = os.getuid() if hasattr(os, "getuid") else "user"
        candidates = [
            Path(base) / "priorlab" / "numba",
            Path(tempfile.gettempdir()) / f"priorlab-numba-{uid}",
        ]
    for folder in candidates:
        if folder.is_absolute() and _writable(folder):
            return folder
    return None


def source_digest() -> str:
    """A short digest of priorlab's source files: names, sizes and modification times."""
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        info = path.stat()
        digest.update(f"{path.relative_to(root)}:{info.st_size}:{info.st_mtime_ns};".encode())
    return digest.hexdigest()[:16]


def _cache_dir() -> Path | None:
    """:func:`cache_folder` with the sub-folder of this source (made if it can be)."""
    folder = cache_folder()
    if folder is None:
        return None
    sub = folder / f"src-{source_digest()}"
    return sub if _writable(sub) else None


@functools.cache
def cache_dir() -> Path | None:
    """Where compiled code is cached in this process (``None``: not cached), decided once.

    Nothing happens when :mod:`priorlab.jit` is imported: the folder is chosen (as the module
    docstring says), numba is pointed at it (``numba.config.CACHE_DIR``, the setting behind
    the documented ``NUMBA_CACHE_DIR``) and, when no folder can be written, the one line is
    printed, all at the first :func:`njit`, that is when the first compiled function is made.

    Returns:
        The cache folder of this source, or ``None``.
    """
    folder = _cache_dir()
    if folder is None:
        print(
            "priorlab: no writable folder for numba's cache (NUMBA_CACHE_DIR, ~/.cache, the "
            "temp folder); compiled code is not cached and compiles afresh in each process",
            file=sys.stderr,
        )
    else:
        numba.config.CACHE_DIR = str(folder)
    return folder


def _discard_unreadable_cache(dispatcher: Any) -> None:
    """Make ``dispatcher`` treat a cache file it cannot read as absent (and overwrite it).

    numba has no public hook for this: a cache file that cannot be unpickled raises in every
    later process. So this wraps the dispatcher's own ``_cache.load_overload`` and flushes
    ``_cache._cache_file``, both private to numba; ``tests/test_jit.py`` pins the numba
    version this was checked on (``constraints.txt``) and checks both still exist, so a numba
    upgrade that moves them fails a test instead of silently dropping the guard.
    """
    cache = getattr(dispatcher, "_cache", None)
    load = getattr(cache, "load_overload", None)
    if load is None:
        return

    def load_overload(sig: Any, target_context: Any) -> Any:
        try:
            return load(sig, target_context)
        except Exception:  # an unpicklable, truncated or foreign index or data file
            cache_file = getattr(cache, "_cache_file", None)
            if cache_file is not None:
                try:
                    cache_file.flush()  # an empty index: the next save writes fresh files
                except OSError:
                    pass
            return None

    cache.load_overload = load_overload


def njit(func: Callable | None = None, **options: Any) -> Any:
    """``numba.njit`` with priorlab's cache policy (see the module docstring).

    Use it as ``@njit`` or ``@njit(nogil=True, ...)``. ``cache`` defaults to on (and is off
    when no cache folder can be written).

    Args:
        func: The function, when used as ``@njit`` without arguments.
        **options: numba's options.

    Returns:
        The compiled dispatcher, or a decorator that makes one.
    """
    folder = cache_dir()
    options["cache"] = bool(options.get("cache", True)) and folder is not None

    def decorate(f: Callable) -> Any:
        dispatcher = numba.njit(**options)(f)
        if options["cache"]:
            _discard_unreadable_cache(dispatcher)
        return dispatcher

    return decorate if func is None else decorate(func)


#: Every twin made so far: a library function with the same helpers is compiled once per
#: process, however many kernels call it.
_TWINS: dict[tuple[Any, ...], Any] = {}


def compiled(func: Callable, **helpers: Callable) -> Callable:
    """Compile a library function, its global helper functions swapped for compiled ones.

    Compiled code cannot call a plain Python function, so a function that calls a helper (say
    ``greedy_distribution``) is compiled as a copy of its code whose global name points at the
    helper's compiled twin: the same source, the same arithmetic. The copy's qualified name
    carries a digest of its helpers' names, so that its on-disk compilation cache is not
    mistaken for that of a copy made with other helpers. The same function with the same
    helpers gives the same twin (made once), so kernels share what they compile.

    Args:
        func: The library function (numba-compatible: arrays and scalars in, out).
        **helpers: Global name -> compiled function to call instead.

    Returns:
        The compiled function (:func:`njit` with ``nogil=True``).
    """
    key = (func, *sorted((name, id(helper)) for name, helper in helpers.items()))
    if key in _TWINS:
        return _TWINS[key]
    if helpers:
        name = func.__name__
        described = ";".join(
            f"{n}={getattr(h, 'py_func', h).__module__}.{getattr(h, 'py_func', h).__qualname__}"
            for n, h in sorted(helpers.items())
        )
        tag = hashlib.sha256(described.encode()).hexdigest()[:10]
        globals_ = {**func.__globals__, **helpers}
        func = types.FunctionType(
            func.__code__, globals_, name, func.__defaults__, func.__closure__
        )
        func.__qualname__ = f"{name}_with_{tag}"
    twin = _TWINS[key] = njit(nogil=True)(func)
    return twin
