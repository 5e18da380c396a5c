"""``priorlab course``: the class's commands, every door checked first.

::

    priorlab course student OUT [--roster FILE --secret-file FILE] [--source DIR] [--install REQ]
                                [--force]
    priorlab course solutions OUT [--roster FILE --secret-file FILE] [--source DIR] [--force]
    priorlab course grade SUBMITTED... [--roster FILE --secret-file FILE] [--source DIR]
                          [--csv FILE [--csv-format priorlab|canvas]] [--feedback DIR]
                          [--graded DIR] [--due ISO-DATETIME]
                          [--predictions recorded|made] [--time-limit S] [--cell-time-limit S]
                          [--jobs N] [--sandbox auto|bwrap|none] [--memory-limit SIZE]
                          [--config FILE]
    priorlab course nbgrader DIR [--source DIR] [--force]

Every argument and every output path is checked before any notebook runs; a problem is one line
``priorlab: error: ...`` and exit code 2. Grading prints one line on standard error saying what
protects the submissions (:meth:`~priorlab.course.sandbox.Sandbox.describe`), then each grade
as it is ready, and a line for each file it skips (with why); the exit code is 1 when some file
was skipped. A stop signal kills every kernel at once, writes the grades finished so far and
exits with 128 + the signal's number (:mod:`priorlab.stopping`). ``--config FILE`` reads the
same options from a TOML file (``predictions = "made"``, ``due = "2027-01-15T23:59+01:00"``);
the command line overrides it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from priorlab.stopping import Interrupted

__all__ = ["add_parser", "run", "instructor_notebooks"]

#: The options ``--config`` may set, and their types.
_CONFIG = {
    "roster": Path,
    "secret_file": Path,
    "source": Path,
    "csv": Path,
    "csv_format": str,
    "feedback": Path,
    "graded": Path,
    "due": str,
    "predictions": str,
    "time_limit": float,
    "cell_time_limit": float,
    "jobs": int,
    "sandbox": str,
    "memory_limit": str,
}


def _common(parser: Any, roster: bool = True) -> None:
    parser.add_argument(
        "--source",
        type=Path,
        default=None,
        metavar="DIR",
        help="the instructor notebooks' folder (default: notebooks/ of the clone priorlab "
        "runs from, or of the current folder); needed with a plain install",
    )
    if roster:
        parser.add_argument(
            "--roster",
            type=Path,
            default=None,
            metavar="FILE",
            help="a CSV with a column 'id': one edition (or grade) per student, each with "
            "their own numbers",
        )
        parser.add_argument(
            "--secret-file",
            type=Path,
            default=None,
            metavar="FILE",
            help="the instructor's secret the variants are drawn from (with --roster; never "
            "written into an edition)",
        )


def add_parser(sub: Any, parser_class: type) -> None:
    """Add ``course`` and its actions to the ``priorlab`` command's sub-parsers."""
    course = sub.add_parser(
        "course",
        help="the class: student and solution editions of the notebooks, and grading",
        description=(
            "Teach a class from the notebooks (see notebooks/README.md). The notebooks in "
            "notebooks/ are the instructor edition; 'student' and 'solutions' write the other "
            "two editions, 'grade' grades completed student notebooks, 'nbgrader' lays out a "
            "course for nbgrader."
        ),
    )
    course.set_defaults(subparser=course)
    csub = course.add_subparsers(dest="course_command", metavar="ACTION", parser_class=parser_class)
    _add_editions(csub)
    _add_grade(csub)
    _add_nbgrader(csub)


def _add_editions(csub: Any) -> None:
    """``course student`` and ``course solutions``."""
    for name, what in (
        (
            "student",
            "the student edition: solutions replaced by stubs, no hidden tests, no outputs",
        ),
        ("solutions", "the completed edition (it grades to full marks)"),
    ):
        edition = csub.add_parser(name, help=f"write {what}", description=f"Write {what}.")
        edition.set_defaults(subparser=edition)
        edition.add_argument("out_dir", type=Path, metavar="OUT", help="folder to write")
        _common(edition)
        edition.add_argument(
            "--force",
            action="store_true",
            help="overwrite notebooks already in OUT (refused by default: a student's work "
            "may be in them)",
        )
        if name == "student":
            edition.add_argument(
                "--install",
                default=None,
                metavar="REQUIREMENT",
                help="add a first cell that pip-installs this one requirement (for Colab), "
                "e.g. 'priorlab @ git+https://github.com/OWNER/priorlab'",
            )


def _add_grade(csub: Any) -> None:
    """``course grade`` and its options."""
    grade = csub.add_parser(
        "grade",
        help="grade handed-in notebooks: points per question, a gradebook, feedback",
        description=(
            "Run each handed-in notebook in a fresh kernel in its own sandbox and decide every "
            "question here, from the values of its answer variables (never from what the "
            "notebook prints or raises). SUBMITTED is a folder of student folders "
            "(SUBMITTED/<id>/<notebook>.ipynb or SUBMITTED/<id>/<assignment>/<notebook>.ipynb, "
            "as nbgrader collects them) or notebook files."
        ),
    )
    grade.set_defaults(subparser=grade)
    grade.add_argument("paths", nargs="+", type=Path, metavar="SUBMITTED", help="what to grade")
    _common(grade)
    _add_grade_options(grade)


def _add_grade_options(grade: Any) -> None:
    """What ``course grade`` writes: the gradebook, feedback, graded copies; lateness, scoring."""
    from priorlab.exercises.predictions import MODES

    grade.add_argument(
        "--csv", type=Path, default=None, metavar="FILE", help="the gradebook: a row per student"
    )
    grade.add_argument(
        "--csv-format",
        default=None,
        choices=("priorlab", "canvas"),
        help="the gradebook's form: priorlab (a column per question; default) or canvas "
        "(Canvas's import form: its student columns from the roster, a column per notebook)",
    )
    grade.add_argument(
        "--feedback",
        type=Path,
        default=None,
        metavar="DIR",
        help="an HTML page per student and notebook: DIR/<id>/<notebook>.html",
    )
    grade.add_argument(
        "--graded",
        type=Path,
        default=None,
        metavar="DIR",
        help="keep the executed notebooks: DIR/<id>/<notebook>.ipynb",
    )
    grade.add_argument(
        "--due",
        default=None,
        metavar="ISO-DATETIME",
        help="the deadline: the gradebook's 'late' column compares nbgrader's timestamp.txt "
        "with it (without a time zone: UTC)",
    )
    grade.add_argument(
        "--predictions",
        default=None,
        choices=MODES,
        help="how a 'predict, then run' question scores: right or wrong as recorded before "
        "its experiment (recorded, the default), or for being made",
    )
    _add_grade_run_options(grade)


def _add_grade_run_options(grade: Any) -> None:
    """How ``course grade`` runs each notebook: time limits, jobs, the sandbox, a config file."""
    from priorlab.course.grading import DEFAULT_CELL_TIME_LIMIT, DEFAULT_TIME_LIMIT, MAX_JOBS
    from priorlab.course.sandbox import DEFAULT_MEMORY_LIMIT, SANDBOXES

    grade.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="S",
        help=f"seconds each whole notebook may run (default: {DEFAULT_TIME_LIMIT:g})",
    )
    grade.add_argument(
        "--cell-time-limit",
        type=float,
        default=None,
        metavar="S",
        help=f"seconds one cell may run (default: {DEFAULT_CELL_TIME_LIMIT:g}); a cell past "
        "it is interrupted and the run goes on",
    )
    grade.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help=f"notebooks graded at once, 1 to {MAX_JOBS} (default: 1)",
    )
    grade.add_argument(
        "--sandbox",
        default=None,
        choices=SANDBOXES,
        help="where each kernel runs: bwrap (bubblewrap: private folder, no network, capped), "
        "none (a plain process, with a warning), auto (bwrap where it works; default)",
    )
    grade.add_argument(
        "--memory-limit",
        default=None,
        metavar="SIZE",
        help=f"address space each kernel may use (default: {DEFAULT_MEMORY_LIMIT // 1024**3}G)",
    )
    grade.add_argument(
        "--config",
        type=Path,
        default=None,
        metavar="FILE",
        help="a TOML file with any of these options (names as here, with _ for -)",
    )


def _add_nbgrader(csub: Any) -> None:
    """``course nbgrader``."""
    lay = csub.add_parser(
        "nbgrader",
        help="lay out an nbgrader course: source/<notebook>/ and nbgrader_config.py",
        description=(
            "Write DIR/source/NN-name/NN-name.ipynb (one assignment per notebook) and "
            "DIR/nbgrader_config.py with the settings these notebooks need, so that "
            "nbgrader's own generate_assignment, autograde, generate_feedback and export work."
        ),
    )
    lay.set_defaults(subparser=lay)
    lay.add_argument("out_dir", type=Path, metavar="DIR", help="the course folder to write")
    _common(lay, roster=False)
    lay.add_argument("--force", action="store_true", help="overwrite files already in DIR")


def instructor_notebooks(source: Path | None) -> list[Path]:
    """The instructor notebooks: ``--source``, else the clone's (see the module docstring).

    Raises:
        ValueError: If none are found, saying to pass ``--source``.
    """
    from priorlab.course.editions import notebook_paths

    if source is not None:
        found = sorted(Path(source).glob("[0-9][0-9]-*.ipynb"))
        if not Path(source).is_dir() or not found:
            raise ValueError(
                f"--source {source}: no instructor notebooks (NN-name.ipynb) in that folder"
            )
        return found
    found = notebook_paths() or sorted(Path("notebooks").glob("[0-9][0-9]-*.ipynb"))
    if not found:
        raise ValueError(
            "the instructor notebooks are not in this install (they are not shipped, since "
            "they hold the solutions): pass --source DIR, the notebooks/ folder of a clone"
        )
    return found


def _roster(args: argparse.Namespace) -> tuple[Any, bytes | None]:
    from priorlab.course.variants import read_roster, read_secret

    roster_file, secret_file = getattr(args, "roster", None), getattr(args, "secret_file", None)
    if (roster_file is None) != (secret_file is None):
        raise ValueError("--roster and --secret-file go together: give both, or neither")
    if roster_file is None:
        return None, None
    return read_roster(roster_file), read_secret(secret_file)


def _editions(args: argparse.Namespace, instructors: list[Path]) -> int:
    from priorlab.course.editions import write_edition

    roster, secret = _roster(args)
    for path in write_edition(
        args.course_command,
        args.out_dir,
        instructors,
        install=getattr(args, "install", None),
        force=args.force,
        roster=roster,
        secret=secret,
    ):
        print(path)
    return 0


def _apply_config(args: argparse.Namespace) -> None:
    """Fill the options not given on the command line from ``--config`` (a TOML file)."""
    import tomllib

    from priorlab.course.grading import DEFAULT_CELL_TIME_LIMIT, DEFAULT_TIME_LIMIT
    from priorlab.course.sandbox import DEFAULT_MEMORY_LIMIT

    defaults = {
        "csv_format": "priorlab",
        "predictions": "recorded",
        "time_limit": DEFAULT_TIME_LIMIT,
        "cell_time_limit": DEFAULT_CELL_TIME_LIMIT,
        "jobs": 1,
        "sandbox": "auto",
        "memory_limit": f"{DEFAULT_MEMORY_LIMIT // 1024**3}G",
    }
    settings: dict[str, Any] = {}
    if args.config is not None:
        try:
            settings = tomllib.loads(Path(args.config).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"--config {args.config}: cannot be read ({exc})") from None
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"--config {args.config}: not TOML ({exc})") from None
        for key, value in settings.items():
            name = key.replace("-", "_")
            if name not in _CONFIG:
                raise ValueError(f"--config {args.config}: unknown setting {key!r}")
            kind = _CONFIG[name]
            if kind is float and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            if kind is Path and isinstance(value, str):
                value = Path(value)
            if not isinstance(value, kind) or isinstance(value, bool):
                raise ValueError(f"--config {args.config}: {key} must be a {kind.__name__}")
            if getattr(args, name) is None:
                setattr(args, name, value)
    for name, value in defaults.items():
        if getattr(args, name) is None:
            setattr(args, name, value)


def _grade(args: argparse.Namespace) -> int:
    from priorlab.course.gradebook import find_submissions, parse_due
    from priorlab.course.grading import MAX_JOBS, Grader, check_seconds, grade_notebooks
    from priorlab.course.sandbox import choose_sandbox, parse_memory
    from priorlab.io import check_output_file, check_output_folder

    parser = args.subparser
    try:
        _apply_config(args)
        time_limit = check_seconds("--time-limit", args.time_limit)
        cell_limit = check_seconds("--cell-time-limit", args.cell_time_limit)
        if not 1 <= args.jobs <= MAX_JOBS:
            raise ValueError(f"--jobs must lie in 1..{MAX_JOBS}; got {args.jobs}")
        memory = parse_memory(args.memory_limit)
        due = parse_due(args.due) if args.due is not None else None
        if args.csv is not None:
            check_output_file(args.csv, "--csv")
        for option in ("feedback", "graded"):
            if getattr(args, option) is not None:
                check_output_folder(getattr(args, option), f"--{option}")
        instructors = instructor_notebooks(args.source)
        roster, secret = _roster(args)
        if args.csv_format == "canvas" and roster is None:
            raise ValueError("--csv-format canvas needs --roster (Canvas's columns come from it)")
        submissions = find_submissions(args.paths, roster)
        sandbox = choose_sandbox(args.sandbox, memory)
        grader = Grader(
            instructors,
            sandbox,
            time_limit,
            cell_limit,
            secret=secret,
            predictions=args.predictions,
        )
    except ValueError as exc:
        parser.error(str(exc))
    print(f"priorlab: {sandbox.describe()}", file=sys.stderr, flush=True)
    todo = [s for s in submissions if not s.problem]
    for skipped in (s for s in submissions if s.problem):
        print(f"{skipped.path}: {skipped.problem} (not graded)", flush=True)

    def show(result: Any) -> None:
        if isinstance(result, ValueError):
            print(f"{result} (not graded)", flush=True)
        else:
            print("\n".join(result.lines()), flush=True)

    try:
        results = grade_notebooks(grader, [(s.path, s.student) for s in todo], args.jobs, show)
    except Interrupted:
        done = [(todo[i], grader.finished[i]) for i in sorted(grader.finished)]
        _outputs(args, grader, submissions, done, roster, due)
        raise
    _outputs(args, grader, submissions, list(zip(todo, results, strict=True)), roster, due)
    refused = any(isinstance(r, ValueError) for r in results)
    return 1 if refused or len(todo) < len(submissions) else 0


def _outputs(
    args: argparse.Namespace,
    grader: Any,
    submissions: list[Any],
    done: list[tuple[Any, Any]],
    roster: Any,
    due: Any,
) -> None:
    """Write the gradebook, the feedback pages and the graded copies of what is done."""
    import nbformat

    from priorlab.course.gradebook import feedback_page, gradebook_csv
    from priorlab.io import write_text

    skipped = [(s, None) for s in submissions if s.problem]
    if args.csv is not None:
        rows = gradebook_csv([*done, *skipped], grader.course, roster, due, args.csv_format)
        write_text(args.csv, rows)
    for sub, grade in done:
        if isinstance(grade, ValueError) or grade.executed is None:
            continue
        if args.graded is not None:
            target = Path(args.graded) / sub.student / grade.instructor
            write_text(target, nbformat.writes(nbformat.from_dict(grade.executed)) + "\n")
        if args.feedback is not None:
            target = Path(args.feedback) / sub.student / Path(grade.instructor).with_suffix(".html")
            write_text(target, feedback_page(grade, sub.student))


def _nbgrader(args: argparse.Namespace) -> int:
    from priorlab.course.nbgrader import write_course

    instructors = instructor_notebooks(args.source)
    for path in write_course(args.out_dir, instructors, force=args.force):
        print(path)
    return 0


def run(args: argparse.Namespace) -> int:
    """Run ``priorlab course ACTION`` (see the module docstring).

    Returns:
        The exit code: 0; 1 when some submission could not be graded; 2 for bad input.
    """
    from priorlab.io import cannot_write

    parser = args.subparser
    if args.course_command is None:
        parser.print_help()
        return 2
    try:
        if args.course_command in ("student", "solutions"):
            return _editions(args, instructor_notebooks(args.source))
        if args.course_command == "nbgrader":
            return _nbgrader(args)
        return _grade(args)
    except ValueError as exc:
        parser.error(str(exc))
    except OSError as exc:  # a full disk, a folder made read-only meanwhile
        parser.error(cannot_write(getattr(exc, "filename", "") or "output", exc))
