"""``priorlab course``: the class's commands (the editions, grading), every door checked first.

Every argument and every output path is checked before any notebook runs; a problem is one line
``priorlab: error: ...`` and exit code 2. Grading prints one line on standard error saying what
protects the submissions (:meth:`~priorlab.course.sandbox.Sandbox.describe`), then each grade as
it is ready; a stop signal kills every kernel at once, writes the grades finished so far and
exits with 128 + the signal's number (the CLI's handler, :mod:`priorlab.stopping`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from priorlab.stopping import Interrupted

__all__ = ["add_parser", "run"]


def add_parser(sub: Any, parser_class: type) -> None:
    """Add ``course`` and its actions to the ``priorlab`` command's sub-parsers."""
    from priorlab.course.grading import DEFAULT_CELL_TIME_LIMIT, DEFAULT_TIME_LIMIT, MAX_JOBS
    from priorlab.course.sandbox import DEFAULT_MEMORY_LIMIT, SANDBOXES

    course = sub.add_parser(
        "course",
        help="the class: student and solution editions of the notebooks, and grading",
        description=(
            "Teach a class from the notebooks (see notebooks/README.md). The notebooks in "
            "notebooks/ are the instructor edition; 'student' and 'solutions' write the other "
            "two editions, 'grade' grades completed student notebooks."
        ),
    )
    course.set_defaults(subparser=course)
    csub = course.add_subparsers(dest="course_command", metavar="ACTION", parser_class=parser_class)
    for name, what in (
        (
            "student",
            "the student edition: solutions replaced by stubs, no hidden tests, no outputs",
        ),
        ("solutions", "the completed edition (it grades to full marks)"),
    ):
        edition = csub.add_parser(name, help=f"write {what}", description=f"Write {what}.")
        edition.set_defaults(subparser=edition)
        edition.add_argument("out_dir", type=Path, metavar="DIR", help="folder to write")
        edition.add_argument(
            "--force",
            action="store_true",
            help="overwrite notebooks already in DIR (refused by default: a student's work "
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
    grade = csub.add_parser(
        "grade",
        help="grade completed notebooks: points per question and total",
        description=(
            "Run each completed notebook in a fresh kernel in its own sandbox and decide every "
            "question here, from the values of its answer variables (never from what the "
            "notebook prints or raises). A notebook that fails or stops midway keeps the "
            "points of the questions answered before."
        ),
    )
    grade.set_defaults(subparser=grade)
    grade.add_argument("paths", nargs="+", type=Path, metavar="NOTEBOOK", help="submissions")
    grade.add_argument(
        "--csv", type=Path, default=None, metavar="FILE", help="also write the grades as CSV"
    )
    grade.add_argument(
        "--time-limit",
        type=float,
        default=DEFAULT_TIME_LIMIT,
        metavar="S",
        help=f"seconds each whole notebook may run (default: {DEFAULT_TIME_LIMIT:g})",
    )
    grade.add_argument(
        "--cell-time-limit",
        type=float,
        default=DEFAULT_CELL_TIME_LIMIT,
        metavar="S",
        help=f"seconds one cell may run (default: {DEFAULT_CELL_TIME_LIMIT:g}); a cell past "
        "it is interrupted and the run goes on",
    )
    grade.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help=f"notebooks graded at once, 1 to {MAX_JOBS} (default: 1)",
    )
    grade.add_argument(
        "--sandbox",
        default="auto",
        choices=SANDBOXES,
        help="where each kernel runs: bwrap (bubblewrap: private folder, no network, capped), "
        "none (a plain process, with a warning), auto (bwrap where it works; default)",
    )
    grade.add_argument(
        "--memory-limit",
        default=f"{DEFAULT_MEMORY_LIMIT // 1024**3}G",
        metavar="SIZE",
        help="address space each kernel may use, e.g. 4G (default) or 6G",
    )


def _editions(args: argparse.Namespace, instructors: list[Path]) -> int:
    from priorlab.course.editions import write_edition

    for path in write_edition(
        args.course_command,
        args.out_dir,
        instructors,
        install=getattr(args, "install", None),
        force=args.force,
    ):
        print(path)
    return 0


def _grade(args: argparse.Namespace, instructors: list[Path]) -> int:
    from priorlab.course.grading import MAX_JOBS, Grader, check_seconds, grade_notebooks
    from priorlab.course.sandbox import choose_sandbox, parse_memory
    from priorlab.io import check_output_file, write_text

    parser = args.subparser
    try:
        time_limit = check_seconds("--time-limit", args.time_limit)
        cell_limit = check_seconds("--cell-time-limit", args.cell_time_limit)
        if not 1 <= args.jobs <= MAX_JOBS:
            raise ValueError(f"--jobs must lie in 1..{MAX_JOBS}; got {args.jobs}")
        memory = parse_memory(args.memory_limit)
        if args.csv is not None:
            check_output_file(args.csv, "--csv")
        for path in args.paths:
            if not path.exists():
                raise ValueError(f"{path}: no such file")
        sandbox = choose_sandbox(args.sandbox, memory)
        grader = Grader(instructors, sandbox, time_limit, cell_limit)
    except ValueError as exc:
        parser.error(str(exc))
    print(f"priorlab: {sandbox.describe()}", file=sys.stderr, flush=True)

    def show(result: Any) -> None:
        if isinstance(result, ValueError):
            print(f"{result} (not graded)", flush=True)
        else:
            print("\n".join(result.lines()), flush=True)

    try:
        results = grade_notebooks(grader, args.paths, args.jobs, on_grade=show)
    except Interrupted:
        if args.csv is not None:
            done = [grader.finished[i] for i in sorted(grader.finished)]
            _write_csv(args.csv, done, write_text)
        raise
    if args.csv is not None:
        _write_csv(args.csv, results, write_text)
    return 1 if any(isinstance(r, ValueError) for r in results) else 0


def _write_csv(path: Path, results: list[Any], write_text: Any) -> None:
    from priorlab.course.grading import grades_csv

    write_text(path, grades_csv([r for r in results if not isinstance(r, ValueError)]))


def run(args: argparse.Namespace) -> int:
    """Run ``priorlab course ACTION`` (see the module docstring).

    Returns:
        The exit code: 0; 1 when some submission could not be graded; 2 for bad input.
    """
    from priorlab.io import cannot_write
    from priorlab.notebooks import notebook_paths

    parser = args.subparser
    if args.course_command is None:
        parser.print_help()
        return 2
    instructors = notebook_paths()
    if not instructors:
        parser.error(
            "the instructor notebooks are not in this install (they are not shipped, since they "
            "hold the solutions); run 'priorlab course' from a clone of the repository"
        )
    try:
        if args.course_command in ("student", "solutions"):
            return _editions(args, instructors)
        return _grade(args, instructors)
    except ValueError as exc:
        parser.error(str(exc))
    except OSError as exc:  # a full disk, a folder made read-only meanwhile
        parser.error(cannot_write(getattr(exc, "filename", "") or "output", exc))
