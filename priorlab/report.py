"""``report.md``: each experiment's summary set beside the paper's numbers."""

from __future__ import annotations

import json
from pathlib import Path

from priorlab.experiments import EXPERIMENTS, load_experiment
from priorlab.io import write_text
from priorlab.paper import paper_facts

__all__ = ["MAX_SUMMARY_BYTES", "build_report", "write_report"]

#: The largest ``summary.json`` the report reads: 1 MB. priorlab's own are a few kB; a larger
#: one was not written by priorlab, and is noted in the report and skipped, not read whole.
MAX_SUMMARY_BYTES = 2**20


def build_report(out_dir: Path) -> str:
    """Assemble the report from every ``out_dir/NAME/summary.json`` present.

    Args:
        out_dir: The folder ``priorlab reproduce`` writes to.

    Returns:
        The Markdown text.
    """
    out_dir = Path(out_dir)
    paper = paper_facts()
    parts = [
        "# priorlab reproduction report",
        "",
        f"Our numbers beside the paper's: {paper['citation']}",
        "",
        "Each section was written by `priorlab reproduce NAME`; rerun it to refresh the section.",
        "",
    ]
    found = False
    for name in EXPERIMENTS:
        summary_path = out_dir / name / "summary.json"
        if not summary_path.is_file():
            continue
        found = True
        try:
            summary = json.loads(_read_capped(summary_path))
            if not isinstance(summary, dict):
                raise ValueError(f"expected a JSON object, got a {type(summary).__name__}")
            section = load_experiment(name).report_section(summary, paper)
        except (
            OSError,
            RecursionError,
            ArithmeticError,
            LookupError,
            TypeError,
            ValueError,
            AttributeError,
        ) as exc:
            # A summary.json left by an older priorlab, or not written by priorlab at all,
            # lacks what this version reads: the report says so and goes on.
            section = (
                f"## {name}\n\n`{summary_path}` could not be read by this version of priorlab "
                f"({type(exc).__name__}: {_short(exc)}); rerun `priorlab reproduce {name}`.\n"
            )
        parts.append(section.rstrip() + "\n")
    if not found:
        parts.append("No experiment has been run into this folder yet.\n")
    return "\n".join(parts)


def _read_capped(path: Path) -> str:
    """The text of ``path``, read only if it is within :data:`MAX_SUMMARY_BYTES`."""
    with open(path, "rb") as f:
        data = f.read(MAX_SUMMARY_BYTES + 1)
    if len(data) > MAX_SUMMARY_BYTES:
        raise ValueError(
            f"it is larger than the {MAX_SUMMARY_BYTES:,} bytes a priorlab summary may take "
            "(ours take a few kB)"
        )
    return data.decode("utf-8")


def _short(exc: BaseException, limit: int = 200) -> str:
    """The first ``limit`` characters of an exception's message, on one line."""
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def write_report(out_dir: Path) -> Path:
    """Write ``out_dir/report.md`` atomically and return its path."""
    return write_text(Path(out_dir) / "report.md", build_report(out_dir))
