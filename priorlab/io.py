"""Safe output: atomic files, JSON that always serialises, one run per output folder.

* Every file is written to a temporary name beside it (``.NAME.priorlab-XXXXXXXX.tmp``), then
  renamed, so an interrupted ``priorlab reproduce`` never leaves a half-written CSV, JSON or PNG
  that a notebook would read as complete: a file either has its old content or its new one. Its
  mode follows the umask, as any file the user makes (``0644`` under the usual ``022``).
* :func:`write_json` writes numpy scalars and arrays as plain numbers and lists.
* :func:`folder_lock` lets one run at a time write into a folder: a second run refuses at once,
  naming the process that holds it, instead of mixing its files with the first one's.
* :func:`remove_stale_temporaries` removes the temporary files of a run that was killed
  (SIGKILL, a power cut) before it could clean up: those names only, in the folders priorlab
  writes, so no file of the user's or another program's is touched.
"""

from __future__ import annotations

import json
import os
import re
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

import numpy as np

__all__ = [
    "atomic_write",
    "write_text",
    "write_json",
    "write_csv",
    "write_figure",
    "ensure_dir",
    "folder_lock",
    "remove_stale_temporaries",
    "LOCK_NAME",
    "check_outputs",
    "check_output_file",
    "check_output_folder",
    "input_problem",
    "cannot_write",
    "leave_a_deleted_folder",
]

#: The lock file :func:`folder_lock` keeps in an output folder (it holds the owner's process id).
LOCK_NAME = ".priorlab.lock"

#: The name of a temporary file of :func:`atomic_write`: ``.NAME.priorlab-`` and
#: ``tempfile.mkstemp``'s 8 random characters, ``.tmp``.
_TEMPORARY = re.compile(r"^\..+\.priorlab-[a-z0-9_]{8}\.tmp$")


def probe_write(folder: Path) -> None:
    """Make and remove a file in ``folder``: whether files can be written there, known at once.

    Args:
        folder: An existing folder.

    Raises:
        OSError: If a file cannot be made there (read-only, no permission, a full disk).
    """
    fd, probe = tempfile.mkstemp(prefix=".priorlab-probe.", dir=folder)
    os.close(fd)
    os.unlink(probe)


def _umask() -> int:
    """The process's umask, read without changing it where the system allows."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def ensure_dir(path: Path) -> Path:
    """Create ``path`` (and parents) as a folder.

    Raises:
        ValueError: If ``path`` or a parent exists and is not a folder.
    """
    path = Path(path)
    for parent in [path, *path.parents]:
        if parent.exists() and not parent.is_dir():
            raise ValueError(f"output folder {path} cannot be made: {parent} is a file")
    path.mkdir(parents=True, exist_ok=True)
    return path


def atomic_write(path: Path, write: Callable[[IO[Any]], None], binary: bool = False) -> Path:
    """Write a file atomically: ``write(f)`` into a temporary file, then rename it to ``path``.

    Args:
        path: Destination.
        write: Function that writes the content to the open file object it is given.
        binary: Open the temporary file in binary mode.

    Returns:
        ``path``.
    """
    path = Path(path)
    ensure_dir(path.parent)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.priorlab-", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a result file follows the umask
        with os.fdopen(
            fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})
        ) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path: Path, text: str) -> Path:
    """Write text atomically."""
    return atomic_write(path, lambda f: f.write(text))


def _plain(value: Any) -> Any:
    """A numpy scalar or array, or a path, as the plain value JSON can hold."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


def write_json(path: Path, data: Any) -> Path:
    """Write JSON atomically (indented, keys in the order given, trailing newline).

    numpy scalars and arrays are written as plain numbers and lists, paths as strings. The
    text is made before the file is opened, so a value that cannot be written leaves the old
    file as it was.
    """
    return write_text(path, json.dumps(data, indent=2, default=_plain) + "\n")


def write_csv(path: Path, frame: Any) -> Path:
    """Write a pandas DataFrame as CSV atomically (without the index)."""
    return atomic_write(path, lambda f: frame.to_csv(f, index=False, lineterminator="\n"))


def write_figure(path: Path, fig: Any, dpi: int = 120) -> Path:
    """Save a matplotlib Figure as PNG atomically, then close it."""
    import matplotlib.pyplot as plt

    try:
        return atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=dpi), binary=True)
    finally:
        plt.close(fig)


@contextmanager
def folder_lock(folder: Path) -> Iterator[Path]:
    """Hold the output folder for this process: one ``priorlab reproduce`` at a time writes there.

    The lock is an advisory ``flock`` on ``folder/.priorlab.lock``, which records the holder's
    process id; the system releases it when the process ends, however it ends, so a killed
    run never leaves the folder locked. On a system without ``fcntl`` (Windows) nothing is
    locked. The lock file is never opened through a symbolic link, nor written while another
    name links to it, so a link planted in a shared folder cannot make a run overwrite
    another file.

    Args:
        folder: The output folder (it must exist).

    Yields:
        The lock file's path.

    Raises:
        ValueError: If another process holds the folder (the message names its process id), or
            the lock file is a symbolic link, not a regular file, or a hard link to another name.
    """
    path = Path(folder) / LOCK_NAME
    try:
        import fcntl
    except ImportError:  # Windows: no advisory locks
        yield path
        return
    flags = os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(path, flags, 0o666 & ~_umask())
    except OSError as exc:
        if not path.is_symlink():
            raise
        raise ValueError(
            f"output folder {folder}: its lock file {LOCK_NAME} is a symbolic link; priorlab "
            "never writes through one (remove it and run again)"
        ) from exc
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode) or info.st_nlink != 1:
            raise ValueError(
                f"output folder {folder}: its lock file {LOCK_NAME} is not a regular file of its "
                "own (a FIFO, a device, or a hard link to another file); remove it and run again"
            )
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
            raise ValueError(
                f"output folder {folder} is in use by another priorlab run (process {holder}); "
                "wait for it to finish or choose another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield path
    finally:
        os.close(fd)  # closing releases the lock


def remove_stale_temporaries(folder: Path, subfolders: Iterable[str] = ()) -> list[Path]:
    """Remove the temporary files that killed runs left in ``folder`` and priorlab's sub-folders.

    Only names :func:`atomic_write` makes (``.NAME.priorlab-XXXXXXXX.tmp``) are removed, and only
    in ``folder`` and ``folder/NAME`` for each name in ``subfolders``: any other file, and any
    other sub-folder, is left alone. Call it while holding :func:`folder_lock`, so that no
    running write loses its file.

    Args:
        folder: The output folder.
        subfolders: The sub-folders priorlab writes (one per experiment).

    Returns:
        The files removed.
    """
    removed = []
    folder = Path(folder)
    candidates = [folder, *(folder / name for name in subfolders)]
    for candidate in candidates:
        if candidate.is_symlink() or not candidate.is_dir():
            continue
        for entry in candidate.iterdir():
            if _TEMPORARY.match(entry.name) and entry.is_file() and not entry.is_symlink():
                entry.unlink(missing_ok=True)
                removed.append(entry)
    return removed


def input_problem(path: Path) -> str | None:
    """Why ``path`` cannot be read as an input file (a map, a skill), or ``None`` if it can.

    Args:
        path: The file named by the user.

    Returns:
        A short reason ("no such file", "is a folder, not a file", "a dangling symbolic
        link", the system's message for a symbolic-link loop, ...), or ``None``.
    """
    try:
        info = path.stat()
    except FileNotFoundError:
        return "no such file" if not path.is_symlink() else "a dangling symbolic link"
    except OSError as exc:
        return exc.strerror or str(exc)  # e.g. a symbolic link loop
    if stat.S_ISDIR(info.st_mode):
        return "is a folder, not a file"
    if not stat.S_ISREG(info.st_mode):
        return "is not a regular file (a FIFO, device or socket)"
    if not os.access(path, os.R_OK):
        return "permission denied"
    return None


def leave_a_deleted_folder(paths: dict[str, Path | None]) -> str:
    """If the current folder was deleted, move to the root folder, unless a path needs it.

    A relative path cannot be found from a deleted folder; with only absolute paths the run
    goes on from ``/`` (libraries such as coverage, which numba imports, ask for the current
    folder and fail in a deleted one).

    Args:
        paths: The command's paths by option name (``None`` for an option not given).

    Returns:
        ``""`` if the run can go on, else what to give instead ("--out as a full path").
    """
    try:
        os.getcwd()
        return ""
    except FileNotFoundError:
        relative = [
            flag for flag, p in paths.items() if p is not None and not Path(p).is_absolute()
        ]
    if relative:
        return " and ".join(relative) + (
            " as full paths" if len(relative) > 1 else " as a full path"
        )
    os.chdir(os.sep)
    return ""


def cannot_write(path: Path | str, exc: OSError) -> str:
    """The one-line message for an OS error of a write: ``cannot write PATH: reason``."""
    return f"cannot write {exc.filename or path}: {exc.strerror or exc}"


def check_outputs(out: Path, folders: list[str]) -> None:
    """Check, before any computation, that every folder and fixed file of the run can be written.

    Makes ``out`` and ``out/NAME`` for each experiment, writes and removes a probe file in each,
    and refuses a folder where ``report.md`` or a ``summary.json`` must go.

    Args:
        out: The output folder.
        folders: The sub-folders the run writes (one per experiment).

    Raises:
        ValueError: Naming the path and the reason (the CLI prints it as one line).
    """
    paths = [out, *(out / name for name in folders)]
    for folder in paths:
        try:
            if folder.is_symlink() and not folder.exists():
                raise ValueError(f"cannot write {folder}: {input_problem(folder)}")
            ensure_dir(folder)
            probe_write(folder)
        except OSError as exc:
            raise ValueError(cannot_write(folder, exc)) from None
    for target in [out / "report.md", *(out / name / "summary.json" for name in folders)]:
        if target.is_dir():
            raise ValueError(f"cannot write {target}: it is a folder")


def check_output_file(path: Path, option: str) -> Path:
    """Check, before any work, that ``path`` can be written as a whole new regular file.

    The file is later written atomically (a temporary name, then a rename); a rename would
    *replace* whatever ``path`` is, so anything but a regular file there is refused: a folder,
    a device, a FIFO or socket, a symbolic link to one of them. Its folder must exist, be a
    folder, and take a new file (a probe file is made and removed).

    Args:
        path: The file to write.
        option: The option that named it, for the message (``"--csv"``).

    Returns:
        ``path``.

    Raises:
        ValueError: ``"--csv PATH: reason"``.
    """
    path = Path(path)
    if not str(path).strip():
        raise ValueError(f"{option}: name a file; got ''")
    try:
        info = path.stat()
    except FileNotFoundError:
        info = None
        if path.is_symlink():
            raise ValueError(f"{option} {path}: a dangling symbolic link") from None
    except OSError as exc:
        raise ValueError(f"{option} {path}: {exc.strerror or exc}") from None
    if info is not None and not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise ValueError(f"{option} {path}: {kind}; name a file to write")
    folder = path.parent
    if not folder.exists():
        raise ValueError(f"{option} {path}: its folder {folder} does not exist")
    if not folder.is_dir():
        raise ValueError(f"{option} {path}: {folder} is a file, not a folder")
    try:
        probe_write(folder)
    except OSError as exc:
        raise ValueError(f"{option} {cannot_write(folder, exc)}") from None
    return path


def check_output_folder(path: Path, option: str) -> Path:
    """Check, before any work, that ``path`` is a folder that can be made or written into.

    Args:
        path: The folder.
        option: The option or argument that named it, for the message.

    Returns:
        ``path``.

    Raises:
        ValueError: ``"OPTION PATH: reason"`` (a file, a dangling link, not writable, below a
            file).
    """
    path = Path(path)
    if not str(path).strip():
        raise ValueError(f"{option}: name a folder; got ''")
    if path.is_symlink() and not path.exists():
        raise ValueError(f"{option} {path}: a dangling symbolic link")
    if path.exists() and not path.is_dir():
        raise ValueError(f"{option} {path}: a file, not a folder")
    existing = path
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ValueError(f"{option} {path}: {existing} is a file, not a folder")
    try:
        probe_write(existing)
    except OSError as exc:
        raise ValueError(f"{option} {cannot_write(existing, exc)}") from None
    return path
