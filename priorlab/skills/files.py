"""Skill files: the ``.npz`` archive of :meth:`GoalHoming.save`, read with caps checked first.

A skill file is a zip archive (as ``np.savez`` writes it) of exactly two ``.npy`` arrays: ``q``,
the Q-table (``S x 3`` real numbers), and ``header``, a JSON text naming the format, the class,
the temperature and the metadata. Pickle is never used, neither to write nor to read.

:func:`read_skill_file` trusts nothing in the file. Before any array is read it checks, in
order: the path (a folder, a FIFO or a dangling link is named as such; a FIFO is never opened),
the file's size against :data:`MAX_SKILL_FILE_BYTES`, the size of the zip directory (from the
archive's end record, before the directory is parsed) against :data:`MAX_SKILL_DIRECTORY_BYTES`,
that the file is a zip archive holding ``q`` and ``header`` only, each member's unpacked size
(from the zip directory) against :data:`MAX_SKILL_UNPACKED_BYTES`, and each member's ``.npy``
header: its dtype, and its shape against :data:`MAX_SKILL_STATES` or
:data:`MAX_SKILL_HEADER_CHARS`. Only then are the arrays' bytes read, as many as the header
declares and never more, so a zip bomb, a directory of a million empty entries or a header
claiming ``10**12`` rows is refused having read little more than the file's last 64 KiB.

``q`` may be of any real floating or integer dtype (``save`` writes float64; an integer table
is exact in float64 up to ``2**53``). A bool table (most likely a mask saved by mistake),
complex numbers (the imaginary part would be dropped), dates, strings (even numeric ones),
structured and object arrays are refused; object arrays are pickles and are never unpickled.
"""

from __future__ import annotations

import json
import math
import os
import stat
import struct
import zipfile
import zlib
from pathlib import Path
from typing import IO, Any, NamedTuple

import numpy as np

from priorlab.checks import check_path
from priorlab.io import atomic_write, input_problem

__all__ = [
    "MAX_SKILL_FILE_BYTES",
    "MAX_SKILL_UNPACKED_BYTES",
    "MAX_SKILL_STATES",
    "MAX_SKILL_HEADER_CHARS",
    "MAX_SKILL_DIRECTORY_BYTES",
    "SKILL_FORMAT",
    "SKILL_FORMAT_VERSION",
    "SkillFileContents",
    "read_skill_file",
    "write_skill_file",
]

_MB = 2**20

#: The largest skill file read (bytes on disk): 64 MB. A goal-homing table of a 100x100 world
#: (80,000 states x 3 actions of float64) is about 2 MB, of the paper's 25x25 world 120 kB.
MAX_SKILL_FILE_BYTES = 64 * _MB

#: The most a skill file may unpack to (bytes, each member and all together, as the zip
#: directory declares them): 64 MB, so that a zip bomb is refused before it is unpacked. The
#: largest table :data:`MAX_SKILL_STATES` allows is 24 MB.
MAX_SKILL_UNPACKED_BYTES = 64 * _MB

#: The most states (rows of ``q``) a skill file may hold: 1,000,000, a 350x350 world. The
#: paper's 25x25 world has 5,000 states (``25 * 25 * 8`` headings), a 100x100 world 80,000.
MAX_SKILL_STATES = 1_000_000

#: The longest JSON header (characters) a skill file may hold: 1,000,000. The header holds the
#: temperature and the metadata, whose largest part is the homing map (10,000 characters for
#: a 100x100 world).
MAX_SKILL_HEADER_CHARS = 1_000_000

#: The most bytes a skill file's zip directory may take: 64 KiB, checked from the archive's end
#: record before the directory is parsed. The directory of the two arrays takes about 110 bytes;
#: a 64 MB file of empty entries lists 700,000, which zipfile parses for seconds into hundreds
#: of MB before their names can be checked.
MAX_SKILL_DIRECTORY_BYTES = 64 * 1024

#: The ``format`` field of a skill file's header.
SKILL_FORMAT = "priorlab-skill"

#: The ``version`` field of a skill file's header, the one this module reads and writes.
SKILL_FORMAT_VERSION = 1

_MEMBERS = ["header.npy", "q.npy"]
_END_RECORD = struct.Struct("<4s4H2LH")  # zip's end of central directory record (22 bytes)
_END_SIGNATURE = b"PK\x05\x06"
_ZIP64_LOCATOR_SIGNATURE = b"PK\x06\x07"
_ZIP64_LOCATOR_BYTES = 20
_NPY_HEADER_BYTES = 10_000  # numpy's own limit on a .npy header's length
_PICKLES_REFUSED = "pickled objects are refused, since loading them could run code"
_WHY = "a goal-homing table of a 100x100 world is about 2 MB"


class SkillFileContents(NamedTuple):
    """What a skill file holds, its format checked; the skill's own class checks the values.

    Attributes:
        q: The Q-table, shape ``(S, 3)``, a real floating or integer dtype.
        temperature: The header's ``temperature``, as the JSON gave it (not yet checked).
        metadata: The header's ``metadata`` (an empty dict if it had none).
    """

    q: np.ndarray
    temperature: Any
    metadata: dict[str, Any]


def _megabytes(n: int) -> str:
    return f"{n / _MB:g} MB"


def _json_kind(value: Any) -> str:
    kinds = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}
    if value is None:
        return "null"
    return kinds.get(type(value), "a number")


def _open_regular_file(path: Path) -> IO[bytes]:
    """Open ``path`` for reading if it is a readable regular file within the size cap."""
    problem = input_problem(path)
    if problem is not None:
        raise ValueError(f"skill file {path} cannot be read: {problem}")
    # O_NONBLOCK: should a FIFO replace the file after the check above, opening it does not
    # block (for a regular file the flag changes nothing); fstat then refuses it.
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise ValueError(f"skill file {path} cannot be read: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise ValueError(f"skill file {path} cannot be read: it is not a regular file")
        if info.st_size > MAX_SKILL_FILE_BYTES:
            raise ValueError(
                f"skill file {path} is {info.st_size} bytes, larger than the "
                f"{_megabytes(MAX_SKILL_FILE_BYTES)} cap on skill files ({_WHY})"
            )
        if hasattr(os, "O_NONBLOCK"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def _check_shape(where: str, shape: tuple[int, ...], dtype: np.dtype) -> None:
    if dtype.hasobject:
        raise ValueError(f"{where} holds Python objects (dtype {dtype}): {_PICKLES_REFUSED}")
    if any(n < 0 for n in shape):
        raise ValueError(f"{where} has a corrupt .npy header: negative shape {shape}")


def _check_q(where: str, shape: tuple[int, ...], dtype: np.dtype) -> None:
    _check_shape(where, shape, dtype)
    if dtype.kind not in "fiu":
        raise ValueError(
            f"{where}: q must hold real numbers (a floating or integer dtype; save writes "
            f"float64); got dtype {dtype}"
        )
    if len(shape) != 2 or shape[1] != 3 or shape[0] < 1:
        raise ValueError(f"{where}: q must have shape (S, 3) with S >= 1; got {shape}")
    if shape[0] > MAX_SKILL_STATES:
        raise ValueError(
            f"{where}: q has {shape[0]} states, more than the cap of {MAX_SKILL_STATES:,} "
            "states on a skill file (the paper's 25x25 world has 5,000, a 100x100 world 80,000)"
        )


def _check_header(where: str, shape: tuple[int, ...], dtype: np.dtype) -> None:
    _check_shape(where, shape, dtype)
    if dtype.kind != "U" or shape != () or dtype.itemsize == 0:
        raise ValueError(
            f"{where}: the header must be a JSON text (a 0-d unicode array, as save writes it); "
            f"got dtype {dtype}, shape {shape}"
        )
    if dtype.itemsize // 4 > MAX_SKILL_HEADER_CHARS:
        raise ValueError(
            f"{where}: the header is {dtype.itemsize // 4} characters, more than the cap of "
            f"{MAX_SKILL_HEADER_CHARS:,} on a skill header (it holds the temperature and the "
            "metadata; a 100x100 homing map is 10,000 characters)"
        )


def _read_npy(path: Path, archive: zipfile.ZipFile, name: str, check: Any) -> np.ndarray:
    """Read one ``.npy`` member: its header first, checked by ``check``, then its data."""
    where = f"{path}: {name}"
    read_header = {
        (1, 0): np.lib.format.read_array_header_1_0,
        (2, 0): np.lib.format.read_array_header_2_0,
    }
    with archive.open(name) as stream:
        try:
            version = np.lib.format.read_magic(stream)
        except ValueError as exc:
            raise ValueError(f"{where} is not a .npy array ({exc})") from None
        if version not in read_header:
            raise ValueError(f"{where} has .npy format version {version}; 1.0 and 2.0 are read")
        try:
            shape, fortran_order, dtype = read_header[version](
                stream, max_header_size=_NPY_HEADER_BYTES
            )
        except (ValueError, SyntaxError, TypeError, RecursionError) as exc:
            raise ValueError(f"{where} has a corrupt .npy header: {exc}") from None
        check(where, shape, dtype)
        count = math.prod(shape)
        nbytes = count * dtype.itemsize
        data = stream.read(nbytes)
        if len(data) < nbytes:
            raise ValueError(
                f"{where} is truncated: its header declares {nbytes} bytes of data, "
                f"it holds {len(data)}"
            )
        if stream.read(1):
            raise ValueError(f"{where} holds more bytes than its header declares")
    flat = np.frombuffer(data, dtype=dtype, count=count)
    return flat.reshape(shape, order="F" if fortran_order else "C").copy()


def _parse_header(path: Path, header: np.ndarray) -> dict[str, Any]:
    try:
        parsed = json.loads(str(header[()]))
    except (ValueError, RecursionError) as exc:
        raise ValueError(
            f"{path} is not a priorlab skill file: its header is not JSON ({exc})"
        ) from None
    if not isinstance(parsed, dict):
        raise ValueError(
            f"{path} is not a priorlab skill file: its header is {_json_kind(parsed)}, "
            "not a JSON object"
        )
    if parsed.get("format") != SKILL_FORMAT:
        raise ValueError(f"{path} is not a priorlab skill file (no '{SKILL_FORMAT}' header)")
    version, cls = parsed.get("version"), parsed.get("class")
    if isinstance(version, bool) or version != SKILL_FORMAT_VERSION or cls != "GoalHoming":
        raise ValueError(
            f"{path}: unsupported skill {cls!r} version {version!r}; "
            f"expected GoalHoming version {SKILL_FORMAT_VERSION}"
        )
    if "temperature" not in parsed:
        raise ValueError(f"{path}: the skill header has no 'temperature'")
    metadata = parsed.get("metadata")
    if metadata is not None and not isinstance(metadata, dict):
        raise ValueError(
            f"{path}: the skill header's metadata must be a JSON object; got {_json_kind(metadata)}"
        )
    return parsed


def _refuse_unpacked(path: Path, what: str, size: int) -> None:
    raise ValueError(
        f"{path}: {what} to {size} bytes, more than the {_megabytes(MAX_SKILL_UNPACKED_BYTES)} "
        f"cap on a skill file's unpacked contents ({_WHY}); not unpacked (a zip bomb?)"
    )


def _directory_extent(f: IO[bytes]) -> tuple[int, bool] | None:
    """The size of a zip archive's directory and whether it has zip64 records, before parsing.

    zipfile parses the whole directory as soon as it opens an archive, and reads its size from
    the archive's end record: the last 22 bytes or, after an archive comment, the last record
    signature in the final 64 KiB plus 22 bytes. This looks where zipfile looks. A zip64 end
    record (20 bytes of locator before the end record) overrides those sizes in zipfile; it is
    reported rather than read, as a skill file never needs one (it is far below 4 GB and
    65,535 entries).

    Returns:
        ``(directory bytes, has a zip64 locator)``, or ``None`` if there is no end record (the
        file is no zip archive, and :class:`zipfile.ZipFile` says so).
    """
    size = f.seek(0, os.SEEK_END)
    tail_start = max(size - _END_RECORD.size - (1 << 16), 0)
    f.seek(tail_start)
    tail = f.read()
    at = len(tail) - _END_RECORD.size
    if at < 0:
        return None
    if not (tail[at:].startswith(_END_SIGNATURE) and tail.endswith(b"\0\0")):
        at = tail.rfind(_END_SIGNATURE)
        if at < 0 or at + _END_RECORD.size > len(tail):
            return None
    directory_bytes = _END_RECORD.unpack_from(tail, at)[5]
    locator = tail_start + at - _ZIP64_LOCATOR_BYTES
    zip64 = False
    if locator >= 0:
        f.seek(locator)
        zip64 = f.read(4) == _ZIP64_LOCATOR_SIGNATURE
    return directory_bytes, zip64


def _read_archive(path: Path, f: IO[bytes]) -> tuple[np.ndarray, np.ndarray]:
    extent = _directory_extent(f)
    if extent is not None and extent[1]:
        raise ValueError(
            f"{path} is not a priorlab skill file: it has zip64 records, which an archive of two "
            "small arrays never needs"
        )
    if extent is not None and extent[0] > MAX_SKILL_DIRECTORY_BYTES:
        raise ValueError(
            f"{path} is not a priorlab skill file: its zip directory takes {extent[0]:,} bytes, "
            f"more than the cap of {MAX_SKILL_DIRECTORY_BYTES:,} on a skill file's directory "
            "(the two arrays 'q' and 'header' take about 110 bytes of it); not parsed"
        )
    f.seek(0)
    try:
        archive = zipfile.ZipFile(f)
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        raise ValueError(
            f"{path} is not a priorlab skill file: it is not a zip archive (an .npz skill file "
            f"is one), or it is truncated ({exc})"
        ) from None
    with archive:
        names = sorted(info.filename for info in archive.infolist())
        if names != _MEMBERS:
            found = [n.removesuffix(".npy") for n in names[:10]] + ["..."] * (len(names) > 10)
            raise ValueError(
                f"{path} is not a priorlab skill file: expected exactly the arrays 'q' and "
                f"'header', found {found}"
            )
        for info in archive.infolist():
            if info.file_size > MAX_SKILL_UNPACKED_BYTES:
                _refuse_unpacked(path, f"{info.filename} unpacks", info.file_size)
        total = sum(info.file_size for info in archive.infolist())
        if total > MAX_SKILL_UNPACKED_BYTES:
            _refuse_unpacked(path, "its arrays unpack", total)
        try:
            q = _read_npy(path, archive, "q.npy", _check_q)
            header = _read_npy(path, archive, "header.npy", _check_header)
        except (zipfile.BadZipFile, zlib.error, OSError, EOFError, RuntimeError) as exc:
            # RuntimeError: an encrypted member; NotImplementedError (a RuntimeError): an
            # unknown compression method.
            raise ValueError(f"{path} is corrupt or truncated: {exc}") from None
    return q, header


def read_skill_file(path: str | Path) -> SkillFileContents:
    """Read a skill file, checking its path, caps and format before any array is read.

    Never unpickles (object arrays are refused unread) and never opens a FIFO.

    Args:
        path: The ``.npz`` file.

    Returns:
        The Q-table, the header's temperature (unchecked: the skill's class checks it) and the
        metadata.

    Raises:
        ValueError: If ``path`` is not a path (``None``, a number, bytes) or is empty;
            naming the file and the problem: not a readable regular file, over a cap
            (size, unpacked size, states, header length), not a zip archive, a single
            ``.npy``, a pickle, corrupt or truncated, a ``q`` that is not a real ``(S, 3)``
            table, a header that is not a priorlab skill header, or a read the system refuses
            (a file of ``/proc`` cannot seek from its end).
    """
    path = check_path(path, "a skill file (.npz)")
    try:
        return _read_skill_file(path)
    except OSError as exc:
        raise ValueError(
            f"skill file {path} cannot be read: {exc.strerror or exc} (the system refused to "
            "seek in or read it; a skill file is an .npz archive on disk)"
        ) from None


def _read_skill_file(path: Path) -> SkillFileContents:
    """:func:`read_skill_file` on a checked path; an ``OSError`` is the caller's to word."""
    with _open_regular_file(path) as f:
        start = f.read(8)
        if start.startswith(b"\x93NUMPY"):
            raise ValueError(
                f"{path} is not a priorlab skill file: it is a single .npy array (renamed "
                "to .npz?), not an .npz archive of the arrays 'q' and 'header'"
            )
        if len(start) > 1 and start[0] == 0x80 and 2 <= start[1] <= 5:
            raise ValueError(
                f"{path} is not a priorlab skill file: it is a Python pickle; {_PICKLES_REFUSED}"
            )
        f.seek(0)
        q, header = _read_archive(path, f)
    parsed = _parse_header(path, header)
    metadata = parsed.get("metadata")
    return SkillFileContents(q, parsed["temperature"], {} if metadata is None else metadata)


def write_skill_file(
    path: str | Path,
    q: np.ndarray,
    temperature: float,
    metadata: dict[str, Any],
    class_name: str = "GoalHoming",
) -> Path:
    """Write a skill file: the Q-table and a JSON header (format, class, temperature, metadata).

    Args:
        path: Destination (``.npz`` is appended if missing); written atomically.
        q: The Q-table, shape ``(S, 3)``.
        temperature: The skill's temperature.
        metadata: What made the table; JSON-serialisable.
        class_name: The skill's class, recorded in the header.

    Returns:
        The path written.

    Raises:
        ValueError: If the metadata is not JSON-serialisable, or the file would exceed a cap
            of :func:`read_skill_file` (so could not be loaded back).
    """
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    header = {
        "format": SKILL_FORMAT,
        "version": SKILL_FORMAT_VERSION,
        "class": class_name,
        "temperature": temperature,
        "metadata": metadata,
    }
    try:
        text = json.dumps(header)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"cannot save the skill to {path}: metadata is not JSON ({exc})") from None
    q = np.asarray(q)
    if q.shape[0] > MAX_SKILL_STATES or len(text) > MAX_SKILL_HEADER_CHARS:
        raise ValueError(
            f"cannot save the skill to {path}: {q.shape[0]} states and a {len(text)}-character "
            f"header exceed the caps ({MAX_SKILL_STATES:,} states, {MAX_SKILL_HEADER_CHARS:,} "
            "characters) under which a skill file loads"
        )
    arrays = {"q": q, "header": np.array(text)}
    return atomic_write(path, lambda f: np.savez(f, **arrays), binary=True)
