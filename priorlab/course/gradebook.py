"""The gradebook: which files are whose, one row per student, late flags, feedback pages.

:func:`find_submissions` reads what was handed in. A folder given to ``priorlab course grade``
holds one folder per student, named by the student's id, with the notebooks in it
(``SUBMITTED/<id>/<notebook>.ipynb``) or in a folder per assignment, as nbgrader collects
them (``SUBMITTED/<id>/<assignment>/<notebook>.ipynb``, with nbgrader's ``timestamp.txt``
beside). A notebook file given directly is its folder's student's. A file that is not a
notebook (``my-homework.txt``), or a notebook of a student the roster does not list, becomes
its own :class:`Submission` with the problem named, and is not graded.

:func:`gradebook_csv` writes one row per student (the roster's order): ``id``, then ``NN:qK``
(the points of question K of notebook NN), ``total``, ``max``, ``late``, ``NN:seconds`` (how long
each notebook ran) and ``problems``. :func:`feedback_page` renders a graded notebook as an HTML
page (as ``nbgrader generate_feedback`` does): the points and each question's verdict first,
then the notebook as it ran.
"""

from __future__ import annotations

import csv
import html
import io
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from priorlab.course.variants import Roster

__all__ = [
    "CSV_FORMATS",
    "CANVAS_COLUMNS",
    "Submission",
    "find_submissions",
    "parse_due",
    "read_timestamp",
    "gradebook_csv",
    "feedback_page",
]

#: The gradebook's forms: ours (a column per question), and Canvas's import form.
CSV_FORMATS = ("priorlab", "canvas")
#: The student columns of Canvas's gradebook CSV, in its order (its export and import form).
CANVAS_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")

#: Files of nbgrader's collected folders that are not submissions.
_NBGRADER_FILES = {"timestamp.txt", "submission_secret.txt"}


@dataclass(frozen=True)
class Submission:
    """One file handed in, and whose it is.

    Attributes:
        student: The student's id (the folder's name; for a loose file, its name without the
            suffix).
        path: The file.
        timestamp: When it was handed in (nbgrader's ``timestamp.txt``), or ``None``.
        problem: Why it is not graded (``""``: it is graded).
    """

    student: str
    path: Path
    timestamp: datetime | None = None
    problem: str = ""


def read_timestamp(path: Path) -> datetime | None:
    """nbgrader's ``timestamp.txt`` (``2026-12-20 13:45:02.123456 UTC``) as an aware datetime.

    Returns:
        The time, or ``None`` if the file is missing or unreadable.
    """
    try:
        text = Path(path).read_text(encoding="utf-8").strip()[:100]
    except (OSError, UnicodeDecodeError):
        return None
    return _parse_time(text)


def _parse_time(text: str) -> datetime | None:
    text = text.strip()
    for suffix, offset in ((" UTC", "+00:00"), (" GMT", "+00:00"), ("Z", "+00:00")):
        if text.endswith(suffix):
            text = text[: -len(suffix)] + offset
    try:
        found = datetime.fromisoformat(text.replace(" ", "T", 1) if "T" not in text else text)
    except ValueError:
        return None
    return found if found.tzinfo else found.replace(tzinfo=UTC)


def parse_due(text: str) -> datetime:
    """``--due``: an ISO date and time; without a time zone it is UTC.

    Raises:
        ValueError: If it is not an ISO date and time.
    """
    found = _parse_time(str(text))
    if found is None:
        raise ValueError(f"--due {text!r}: give an ISO date and time, e.g. 2027-01-15T23:59+01:00")
    return found


def _student_folder(folder: Path, student: str, roster: Roster | None) -> list[Submission]:
    found: list[Submission] = []
    on_roster = roster is None or student in roster.rows
    for entry in sorted(folder.iterdir()):
        if entry.name.startswith(".") or entry.name in _NBGRADER_FILES:
            continue
        if entry.is_dir():
            stamp = read_timestamp(entry / "timestamp.txt")
            for inner in sorted(entry.iterdir()):
                if inner.name.startswith(".") or inner.name in _NBGRADER_FILES:
                    continue
                found.append(_one(student, inner, stamp, on_roster))
        else:
            found.append(_one(student, entry, read_timestamp(folder / "timestamp.txt"), on_roster))
    return found


def _one(student: str, path: Path, stamp: datetime | None, on_roster: bool) -> Submission:
    if not on_roster:
        return Submission(student, path, stamp, f"{student!r} is not on the roster")
    if path.is_dir():
        return Submission(student, path, stamp, "a folder where a notebook was expected")
    if path.suffix != ".ipynb":
        return Submission(student, path, stamp, "not a notebook")
    return Submission(student, path, stamp)


def find_submissions(paths: list[Path], roster: Roster | None) -> list[Submission]:
    """What was handed in under ``paths`` (see the module docstring), in order.

    Args:
        paths: Folders of student folders, or notebook files.
        roster: The roster (``None``: every id found is a student).

    Returns:
        One :class:`Submission` per file found.

    Raises:
        ValueError: If a path does not exist.
    """
    found: list[Submission] = []
    for path in paths:
        path = Path(path)
        if not path.exists():
            raise ValueError(f"{path}: no such file or folder")
        if path.is_file():
            student = path.parent.name if roster is not None else (path.parent.name or path.stem)
            on_roster = roster is None or student in roster.rows
            found.append(
                _one(student, path, read_timestamp(path.parent / "timestamp.txt"), on_roster)
            )
            continue
        for entry in sorted(path.iterdir()):
            if entry.name.startswith("."):
                continue
            if entry.is_dir():
                found.extend(_student_folder(entry, entry.name, roster))
            elif entry.suffix == ".ipynb" and roster is None:
                found.append(Submission(entry.stem, entry))
            else:
                found.append(
                    Submission(
                        entry.stem,
                        entry,
                        problem="not in a student's folder (SUBMITTED/<id>/<notebook>.ipynb)",
                    )
                )
    return found


def _late(stamp: datetime | None, due: datetime | None) -> str:
    if due is None:
        return ""
    if stamp is None:
        return "unknown"
    seconds = (stamp - due).total_seconds()
    return f"{seconds / 3600:.1f} h" if seconds > 0 else "no"


def gradebook_csv(
    results: list[tuple[Submission, Any]],
    course: dict[str, Any],
    roster: Roster | None,
    due: datetime | None = None,
    form: str = "priorlab",
) -> str:
    """The gradebook, one row per student (see the module docstring).

    Args:
        results: ``(submission, grade)`` pairs; the grade is ``None`` for a submission that was
            not graded (its problem says why) or a ``ValueError`` for one refused at reading.
        course: The instructor notebooks as read (:func:`~priorlab.course.reading.read_course`).
        roster: The roster, or ``None`` (rows for the ids found, sorted).
        due: The deadline, or ``None`` (the ``late`` column stays empty).
        form: ``"priorlab"`` (the module docstring's columns) or ``"canvas"``: Canvas's import
            form, the five student columns of :data:`CANVAS_COLUMNS` taken from the roster's
            columns of those names (a roster made from Canvas's own gradebook export, with an
            ``id`` column added), then one column per notebook, ``priorlab NN-name``, with its
            points, after a ``Points Possible`` row.

    Returns:
        The CSV text.

    Raises:
        ValueError: For an unknown ``form``, or ``"canvas"`` without a roster.
    """
    if form not in CSV_FORMATS:
        raise ValueError(f"the gradebook's form must be one of {', '.join(CSV_FORMATS)}")
    if form == "canvas" and roster is None:
        raise ValueError("--csv-format canvas needs --roster (Canvas's columns come from it)")
    notebooks = sorted(course.values(), key=lambda n: n.number)
    questions = [(n, a) for n in notebooks for a in n.asked]
    ids = list(roster.ids) if roster is not None else []
    for sub, _ in results:
        if sub.student not in ids:
            ids.append(sub.student)
    if roster is None:
        ids.sort()
    by_student: dict[str, dict[str, Any]] = {sid: {} for sid in ids}
    problems: dict[str, list[str]] = {sid: [] for sid in ids}
    stamps: dict[str, list[datetime | None]] = {sid: [] for sid in ids}
    for sub, grade in results:
        if grade is None or isinstance(grade, ValueError):
            why = sub.problem or str(grade).split(": ", 1)[-1]
            problems[sub.student].append(f"{sub.path.name}: {why}")
            continue
        number = course[grade.instructor].number
        if number in by_student[sub.student]:
            problems[sub.student].append(f"{sub.path.name}: a second {number} (not counted)")
            continue
        by_student[sub.student][number] = grade
        stamps[sub.student].append(sub.timestamp)
        if grade.error:
            problems[sub.student].append(f"{sub.path.name}: {grade.error}")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    if form == "canvas":
        assert roster is not None
        names = [f"priorlab {Path(n.name).stem}" for n in notebooks]
        writer.writerow([*CANVAS_COLUMNS, *names])
        writer.writerow(
            [
                "Points Possible",
                *([""] * 4),
                *(f"{sum(a.points for a in n.asked):g}" for n in notebooks),
            ]
        )
        for sid in roster.ids:
            row = roster.rows[sid]
            grades = by_student[sid]
            writer.writerow(
                [*(row.get(c, "") for c in CANVAS_COLUMNS),
                 *(f"{grades[n.number].total:g}" if n.number in grades else "" for n in notebooks)]
            )  # fmt: skip
        return buffer.getvalue()
    writer.writerow(
        ["id", *(f"{n.number}:{a.grade_id}" for n, a in questions), "total", "max", "late",
         *(f"{n.number}:seconds" for n in notebooks), "problems"]
    )  # fmt: skip
    full = sum(a.points for _, a in questions)
    for sid in ids:
        grades = by_student[sid]
        points = [
            grades[n.number].points.get(a.grade_id, 0.0) if n.number in grades else 0.0
            for n, a in questions
        ]
        missing = [n.name for n in notebooks if n.number not in grades]
        if missing and (roster is None or sid in roster.rows):
            problems[sid].append("nothing handed in for " + ", ".join(missing))
        known_stamps = [s for s in stamps[sid] if s is not None]
        late = _late(max(known_stamps) if known_stamps else None, due) if grades else ""
        writer.writerow(
            [sid, *(f"{p:g}" for p in points), f"{sum(points):g}", f"{full:g}", late,
             *(f"{grades[n.number].seconds:.1f}" if n.number in grades else "" for n in notebooks),
             "; ".join(problems[sid])]
        )  # fmt: skip
    return buffer.getvalue()


def feedback_page(grade: Any, student: str) -> str:
    """The feedback page of one graded notebook: points and verdicts, then the notebook.

    Args:
        grade: The :class:`~priorlab.course.grading.Grade` (with its executed notebook).
        student: The student's id.

    Returns:
        The HTML page.
    """
    import nbformat
    from nbconvert import HTMLExporter

    rows = []
    for grade_id, worth in grade.max_points.items():
        earned = grade.points.get(grade_id, 0.0)
        verdict = grade.verdicts.get(grade_id) or grade.problems.get(grade_id, "")
        rows.append(
            f"<tr><td>{html.escape(grade_id)}</td><td>{earned:g} / {worth:g}</td>"
            f"<td><pre>{html.escape(verdict)}</pre></td></tr>"
        )
    summary = (
        f"<h1>{html.escape(grade.instructor)}: {grade.total:g} / {grade.max_total:g} points</h1>"
        f"<p>Student {html.escape(student)}. "
        + (f"The run stopped early or failed: {html.escape(grade.error)}. " if grade.error else "")
        + "Each question was decided from the value of its answer when its check cell ran.</p>"
        "<table><tr><th>question</th><th>points</th><th>verdict</th></tr>"
        + "".join(rows)
        + "</table>"
    )
    nb = nbformat.from_dict(grade.executed) if grade.executed is not None else None
    body = ""
    if nb is not None:
        body, _ = HTMLExporter(template_name="lab").from_notebook_node(nb)
    marker = "<body"
    if marker in body:
        head, rest = body.split(marker, 1)
        close = rest.index(">") + 1
        box = f"<div class='priorlab-feedback'>{summary}</div>"
        return f"{head}{marker}{rest[:close]}{box}{rest[close:]}"
    return f"<!DOCTYPE html><html><body>{summary}{body}</body></html>"
