"""The ``priorlab`` command: ``priorlab reproduce`` reruns the paper's experiments headless.

Errors in what the user asked for (an unknown option, a bad map, an output folder that is a
file) print one line ``priorlab: error: ...`` and exit with code 2.

A stop signal (Ctrl-C = SIGINT, SIGTERM, SIGHUP) at any moment of the work -- while an
experiment module is imported, while numba compiles, while worker threads run, while a file is
written -- prints one line and exits with 128 + the signal's number (130 for Ctrl-C). Every
output file is written under a temporary name and renamed when complete (:mod:`priorlab.io`),
and the temporary file of a write that the signal cut short is removed, so only complete files
are left. The signal handling is :mod:`priorlab.stopping` (never raised inside numba's compiler,
which an exception raised half-way corrupts).
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from priorlab.experiments import EXPERIMENTS, PAPER_EXPERIMENTS, load_experiment
from priorlab.experiments.common import ReproduceOptions, StderrProgress
from priorlab.stopping import (
    Interrupted,
    StopRequest,
    current_stop,
    interruption_of,
    stop_signals_raise,
)

__all__ = ["main", "build_parser", "Interrupted", "stop_signals_raise"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        """Print ``priorlab: error: message`` (one line) and exit with code 2."""
        self.exit(2, f"priorlab: error: {message} (see 'priorlab --help')\n")


def build_parser() -> argparse.ArgumentParser:
    """The command-line parser, with every option explained in ``--help``."""
    parser = _Parser(
        prog="priorlab",
        description=(
            "Reproduce and teach Dixon, Malak & Khosla, 'Incorporating Prior Knowledge and "
            "Previously Learned Information into Reinforcement Learning Agents'."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    _add_reproduce(sub)
    _add_run_notebooks(sub)
    _add_warm_up(sub)
    from priorlab.course.command import add_parser as add_course_parser

    add_course_parser(sub, _Parser)
    return parser


def _add_reproduce(sub: Any) -> None:
    """``priorlab reproduce`` and its options common to every experiment."""
    rep = sub.add_parser(
        "reproduce",
        help="rerun the paper's experiments and write CSVs, figures, summaries and report.md",
        description=(
            "Rerun the paper's experiments headless. Each experiment writes OUT/NAME/ "
            "(a tidy CSV, PNG figures and summary.json); OUT/report.md sets every summary "
            "beside the paper's numbers. With no EXPERIMENT, the paper's five run in order."
        ),
    )
    rep.set_defaults(subparser=rep)
    rep.add_argument(
        "experiments",
        nargs="*",
        metavar="EXPERIMENT",
        help=(
            f"which experiments to run, any of: {', '.join(EXPERIMENTS)} (default: the "
            f"paper's, {', '.join(PAPER_EXPERIMENTS)}; mapfamily runs only when named)"
        ),
    )
    rep.add_argument(
        "--out",
        type=_out_dir,
        default=Path("results"),
        metavar="DIR",
        help="output folder (default: results/, created if missing)",
    )
    rep.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="N",
        help="base seed; every run draws its own stream from it (default: 0)",
    )
    rep.add_argument(
        "--runs",
        type=int,
        default=None,
        metavar="N",
        help="independent runs (seeds) per condition (default: the paper's numbers)",
    )
    _add_experiment_options(rep)


def _add_experiment_options(rep: argparse.ArgumentParser) -> None:
    """The options of ``priorlab reproduce`` that apply to one experiment, and --scheduler."""
    rep.add_argument(
        "--maps",
        type=int,
        default=None,
        metavar="N",
        help="mapfamily only: random maps per size (default: 30)",
    )
    rep.add_argument(
        "--sizes",
        default=None,
        metavar="LIST",
        help="mapfamily only: the sizes to study, comma-separated, each N (N x N) or WxH, "
        "e.g. 10,25,50 (default: 10,25, the paper's); other sizes get a free-cell fraction "
        "and a budget interpolated from the paper's two",
    )
    rep.add_argument(
        "--map",
        type=Path,
        default=None,
        metavar="FILE",
        dest="map_file",
        help="gridworld only: run on this map instead of the paper's two worlds",
    )
    rep.add_argument(
        "--homing-map",
        type=Path,
        default=None,
        metavar="FILE",
        dest="homing_map_file",
        help="gridworld only: the homing world for --map (default: --map with its interior "
        "obstacles cleared)",
    )
    rep.add_argument(
        "--sensitivity",
        action="store_true",
        help="tag only: also run the sensitivity grid of the multiplexor's settings into "
        "DIR/tag_sensitivity/ (about 10 s per point with 4 seeds)",
    )
    rep.add_argument(
        "--sensitivity-seeds",
        type=int,
        default=None,
        metavar="N",
        help="tag --sensitivity only: seeds per point of the grid (default: the experiment's "
        "SENSITIVITY_SEEDS, 4)",
    )
    rep.add_argument(
        "--supplement",
        type=Path,
        default=None,
        metavar="FILE",
        help="tag only: also run the longer runs the report cites beside the default run (20 "
        "seeds, the tuning seeds, three other curricula; several times the default run) and "
        "write them, with the command and date, to FILE (the shipped one: "
        "data/tag-supplement.json)",
    )
    rep.add_argument(
        "--scheduler",
        default=None,
        metavar="WHERE",
        help="run the independent runs as tasks of a Dask cluster (pip install "
        "'priorlab[cluster]'): local (one worker process per core), local:N, or a running "
        "scheduler's address, tcp://host:8786; the same numbers as without it",
    )


def _add_run_notebooks(sub: Any) -> None:
    """``priorlab run-notebooks``."""
    nb = sub.add_parser(
        "run-notebooks",
        help="re-execute notebooks in place so their stored outputs match the current code",
        description="Execute every notebook (or those given) top to bottom and save outputs.",
    )
    nb.set_defaults(subparser=nb)
    nb.add_argument("paths", nargs="*", type=Path, metavar="NOTEBOOK", help="default: notebooks/")
    nb.add_argument(
        "--timeout", type=int, default=600, metavar="S", help="per-cell timeout (default: 600)"
    )


def _add_warm_up(sub: Any) -> None:
    """``priorlab warm-up``."""
    warm = sub.add_parser(
        "warm-up",
        help="compile every kernel once into numba's cache, so that the first notebook run "
        "does not wait (run it after installing; the hub image build and the Colab cell do)",
        description="Run every experiment once at a tiny size, which compiles its kernels "
        "into numba's cache (NUMBA_CACHE_DIR, or ~/.cache/priorlab/numba).",
    )
    warm.set_defaults(subparser=warm)
    warm.add_argument(
        "names",
        nargs="*",
        metavar="EXPERIMENT",
        help="which kernels: any of mdp, divergence, gridworld, ablations, tag (default: all)",
    )


def _course(args: argparse.Namespace) -> int:
    from priorlab.course.command import run

    return run(args)


def _out_dir(text: str) -> Path:
    """``--out``: a folder path, not the empty string."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a folder; got ''")
    return Path(text)


def _sizes(text: str | None) -> tuple[str, ...] | None:
    """``--sizes``: the map family's sizes, checked as the study checks them.

    Raises:
        ValueError: If a size is malformed, out of range or given twice.
    """
    if text is None:
        return None
    from priorlab.experiments.mapfamily import FamilyConfig

    sizes = FamilyConfig(sizes=[part.strip() for part in text.split(",")]).sizes
    return sizes


def _reproduce(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from priorlab.io import (
        cannot_write,
        check_outputs,
        folder_lock,
        input_problem,
        leave_a_deleted_folder,
        remove_stale_temporaries,
    )

    names = args.experiments or list(PAPER_EXPERIMENTS)
    unknown = [n for n in names if n not in EXPERIMENTS]
    if unknown:
        parser.error(f"unknown experiment {unknown[0]!r}; choose from {', '.join(EXPERIMENTS)}")
    if (args.map_file or args.homing_map_file) and "gridworld" not in names:
        parser.error("--map and --homing-map apply to the gridworld experiment only")
    if args.maps is not None and "mapfamily" not in names:
        parser.error("--maps applies to the mapfamily experiment only")
    if args.sizes is not None and "mapfamily" not in names:
        parser.error("--sizes applies to the mapfamily experiment only")
    if args.homing_map_file and not args.map_file:
        parser.error("--homing-map needs --map")
    if args.sensitivity and "tag" not in names:
        parser.error("--sensitivity applies to the tag experiment only")
    if args.sensitivity_seeds is not None and not args.sensitivity:
        parser.error("--sensitivity-seeds applies to tag --sensitivity only")
    if args.supplement is not None and "tag" not in names:
        parser.error("--supplement applies to the tag experiment only")
    if args.supplement is not None and args.supplement.suffix != ".json":
        parser.error(f"--supplement {args.supplement}: give a .json file")
    paths = {
        "--out": args.out,
        "--map": args.map_file,
        "--homing-map": args.homing_map_file,
        "--supplement": args.supplement,
    }
    relative = leave_a_deleted_folder(paths)
    if relative:
        parser.error(f"the current folder no longer exists; cd elsewhere or give {relative}")
    for flag in ("--map", "--homing-map"):
        problem = None if paths[flag] is None else input_problem(paths[flag])
        if problem:
            parser.error(f"{flag} {paths[flag]}: {problem}")
    folders = names + (["tag_sensitivity"] if args.sensitivity else [])
    with contextlib.ExitStack() as cluster:
        try:
            options = ReproduceOptions(
                seed=args.seed,
                runs=args.runs,
                map_file=args.map_file,
                homing_map_file=args.homing_map_file,
                maps=args.maps,
                sensitivity_seeds=args.sensitivity_seeds,
                scheduler=args.scheduler,
                sizes=_sizes(args.sizes),
            )
            if args.scheduler is not None:  # reached before anything is written
                from priorlab.cluster import using_scheduler

                cluster.enter_context(using_scheduler(args.scheduler, StderrProgress()))
            check_outputs(args.out, folders)
        except ValueError as exc:
            parser.error(str(exc))
        try:
            with folder_lock(args.out):
                remove_stale_temporaries(args.out, [*EXPERIMENTS, "tag_sensitivity"])
                _run(args, names, options, parser)
        except ValueError as exc:  # the folder held by another run, or bad input found late
            parser.error(str(exc))
        except OSError as exc:  # a disk that fills up, a folder made read-only meanwhile
            parser.error(cannot_write(args.out, exc))
    return 0


def _run(
    args: argparse.Namespace,
    names: list[str],
    options: ReproduceOptions,
    parser: argparse.ArgumentParser,
) -> None:
    """Run the experiments ``names`` into ``args.out``, then write the report."""
    from priorlab.report import write_report

    printer = StderrProgress()

    def progress(message: str) -> None:
        current_stop().check()
        printer(message)

    for name in names:
        progress(f"{name}: starting")
        try:
            load_experiment(name).reproduce(args.out, options, progress)
        except ValueError as exc:
            parser.error(f"{name}: {exc}")
        progress(f"{name}: done, written to {args.out / name}")
        if name == "tag" and args.sensitivity:
            tag = load_experiment(name)
            seeds = options.sensitivity_seeds or tag.SENSITIVITY_SEEDS
            progress(f"tag sensitivity: starting ({seeds} seeds per point)")
            rows = tag.reproduce_sensitivity(
                args.out,
                seeds=seeds,
                seed=tag.SENSITIVITY_BASE_SEED + options.seed,
                progress=progress,
            )
            progress(f"tag sensitivity: done, written to {args.out / 'tag_sensitivity'}")
            print(tag.sensitivity_table(rows).round(3).to_string(index=False))
        if name == "tag" and args.supplement is not None:
            from priorlab.experiments.tag.supplement import write_supplement

            progress("tag supplement: starting")
            write_supplement(args.supplement, progress)
            progress(f"tag supplement: written to {args.supplement}")
    report = write_report(args.out)
    progress(f"report written to {report}")
    current_stop().check()


def _run_notebooks(args: argparse.Namespace) -> int:
    from priorlab.notebooks import execute_notebooks

    try:
        execute_notebooks(args.paths or None, timeout=args.timeout)
    except ValueError as exc:
        args.subparser.error(str(exc))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``priorlab`` console script.

    Args:
        argv: Arguments (default: ``sys.argv[1:]``). Without them (the console command), the
            stop-signal handlers stay installed, disarmed, until the process exits.

    Returns:
        The exit code: 0, 2 for bad input, 128 + the signal's number when stopped by one.
    """
    stop = StopRequest()
    try:
        with stop_signals_raise(restore=argv is not None) as stop:
            parser = build_parser()
            args = parser.parse_args(argv)
            if args.command == "reproduce":
                return _reproduce(args, args.subparser)
            if args.command == "run-notebooks":
                return _run_notebooks(args)
            if args.command == "course":
                return _course(args)
            if args.command == "warm-up":
                from priorlab.warmup import warm_up

                try:
                    seconds = warm_up(
                        args.names, lambda line: print(line, file=sys.stderr, flush=True)
                    )
                except ValueError as exc:
                    args.subparser.error(str(exc))
                print(f"priorlab: warm-up done in {seconds:.1f} s", file=sys.stderr)
                return 0
            parser.print_help()
            return 2
    except BaseException as exc:
        interruption = interruption_of(exc)
        if interruption is None and (stop.signum is None or isinstance(exc, SystemExit)):
            raise
        # After a stop signal any failure is its consequence (a library interrupted mid-way).
        if isinstance(interruption, Interrupted):
            signum = interruption.signum
        else:
            signum = stop.signum if stop.signum is not None else signal.SIGINT
        # Every output is written atomically, so what is on disk is complete.
        print(
            f"priorlab: interrupted by {signal.Signals(signum).name}; "
            "files already written are complete",
            file=sys.stderr,
        )
        return 128 + signum


if __name__ == "__main__":
    sys.exit(main())
