"""A variant per student: the roster, the instructor's secret, and each notebook's seed.

``--roster FILE`` is a CSV with a column ``id`` (a student's id: letters, digits and ``. _ @ -``,
the name of the student's folder); its other columns are kept for the gradebook.
``--secret-file FILE`` holds the instructor's secret (at least 16 bytes, written by
``python -c "import secrets; print(secrets.token_hex(32))" > course.secret``); it is never
written into any edition. A student's notebook seed is a keyed hash of the secret, the id and
the notebook (:func:`notebook_seed`): without the secret, one seed says nothing of another.
The seed goes into the student's edition (:mod:`priorlab.exercises.variants`); the grader
recomputes it from the roster and the folder a submission came from.
"""

from __future__ import annotations

import csv
import hashlib
import hmac
import re
from dataclasses import dataclass
from pathlib import Path

from priorlab.exercises.variants import MAX_SEED

__all__ = [
    "MIN_SECRET_BYTES",
    "MAX_ROSTER",
    "Roster",
    "read_roster",
    "read_secret",
    "notebook_seed",
]

#: The shortest secret accepted.
MIN_SECRET_BYTES = 16
#: The most students a roster may hold.
MAX_ROSTER = 10_000
#: The largest roster or secret file read.
_MAX_FILE = 10 * 1024**2

_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._@-]{0,99}$")


@dataclass(frozen=True)
class Roster:
    """The students of a course, in the roster's order.

    Attributes:
        ids: The students' ids.
        columns: The roster's columns (``id`` first).
        rows: ``id -> {column: value}`` (every column, as read).
    """

    ids: tuple[str, ...]
    columns: tuple[str, ...]
    rows: dict[str, dict[str, str]]


def _read(path: Path, what: str) -> bytes:
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {path}: no such file")
    if path.stat().st_size > _MAX_FILE:
        raise ValueError(f"{what} {path}: over {_MAX_FILE // 1024**2} MB")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise ValueError(f"{what} {path}: {exc.strerror or exc}") from None


def read_roster(path: Path) -> Roster:
    """Read a roster (see the module docstring).

    Raises:
        ValueError: If the file is missing, not a CSV with an ``id`` column, an id is empty,
            not of the safe form or repeated, or there are more than :data:`MAX_ROSTER`.
    """
    try:
        text = _read(path, "--roster").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValueError(f"--roster {path}: not a UTF-8 text file") from None
    reader = csv.DictReader(text.splitlines())
    columns = tuple(c.strip() for c in (reader.fieldnames or ()))
    if "id" not in columns:
        raise ValueError(f"--roster {path}: no column 'id' (the first line names the columns)")
    ids: list[str] = []
    rows: dict[str, dict[str, str]] = {}
    for number, raw in enumerate(reader, start=2):
        row = {k.strip(): (v or "").strip() for k, v in raw.items() if isinstance(k, str)}
        sid = row.get("id", "")
        if not _ID.match(sid):
            raise ValueError(
                f"--roster {path}, line {number}: id {sid!r} is not a folder-safe name "
                "(letters, digits, . _ @ -, at most 100 characters)"
            )
        if sid in rows:
            raise ValueError(f"--roster {path}, line {number}: id {sid!r} appears twice")
        ids.append(sid)
        rows[sid] = row
        if len(ids) > MAX_ROSTER:
            raise ValueError(f"--roster {path}: more than {MAX_ROSTER:,} students")
    if not ids:
        raise ValueError(f"--roster {path}: no students")
    return Roster(tuple(ids), ("id", *(c for c in columns if c != "id")), rows)


def read_secret(path: Path) -> bytes:
    """Read the instructor's secret.

    Raises:
        ValueError: If the file is missing or holds fewer than :data:`MIN_SECRET_BYTES` bytes
            (spaces and the final newline aside).
    """
    secret = _read(path, "--secret-file").strip()
    if len(secret) < MIN_SECRET_BYTES:
        raise ValueError(
            f"--secret-file {path}: at least {MIN_SECRET_BYTES} bytes; make one with "
            'python -c "import secrets; print(secrets.token_hex(32))" > course.secret'
        )
    return secret


def notebook_seed(secret: bytes, student_id: str, notebook: str) -> int:
    """The seed of ``notebook`` (its number, ``"01"``) in the edition of ``student_id``.

    Args:
        secret: The instructor's secret.
        student_id: The student's id.
        notebook: The notebook's number.

    Returns:
        An integer in ``0..MAX_SEED``.
    """
    message = f"priorlab-seed\x00{student_id}\x00{notebook}".encode()
    digest = hmac.new(secret, message, hashlib.sha256).digest()
    return int.from_bytes(digest[:7], "big") & MAX_SEED
