"""The tag runs that ``report.md`` cites but ``priorlab reproduce tag`` does not make.

The report's tag section sets the default run (10 seeds) beside a few longer or other runs:
the same comparison on the tuning seeds and on 20 seeds, and curricula that separate the
curriculum's effect from that of restarting learning. Those take several times the default
run, so they are run once by a named command and kept, with the command, seeds and date, in
``data/tag-supplement.json``::

    priorlab reproduce tag --supplement data/tag-supplement.json

:data:`SUPPLEMENT_RUNS` is the list of those runs (data); :func:`run_supplement` runs them and
:func:`write_supplement` writes the file; :func:`read_supplement` reads the file shipped with
priorlab (``priorlab.data``). The file holds every run's rows (one per method x seed), from
which the report computes its statistics; a test reruns a seed of each kind of run and checks
that it gives the rows in the file, bit for bit.
"""

from __future__ import annotations

import datetime as dt
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from priorlab.experiments.common import Progress, quiet
from priorlab.experiments.tag.experiment import run_experiment
from priorlab.experiments.tag.sweep import (
    EVALUATION_BASE_SEED,
    TUNING_BASE_SEED,
    Increment,
    TagExperimentConfig,
    custom_curriculum,
)
from priorlab.experiments.tag.variants import compare_curriculum
from priorlab.io import write_text

__all__ = [
    "SUPPLEMENT_COMMAND",
    "SUPPLEMENT_FILE",
    "SUPPLEMENT_RUNS",
    "SupplementRun",
    "read_supplement",
    "run_one",
    "run_supplement",
    "write_supplement",
]

#: The command that writes the file (recorded in it).
SUPPLEMENT_COMMAND = "priorlab reproduce tag --supplement data/tag-supplement.json"
#: The file's name in ``data/`` (``priorlab.data``).
SUPPLEMENT_FILE = "tag-supplement.json"


@dataclass(frozen=True)
class SupplementRun:
    """One run of the supplement.

    Attributes:
        name: Its key in the file.
        what: What it shows, in words.
        seeds: Seeds per method.
        seed: Base seed (seed ``i`` uses ``SeedSequence(seed).spawn(seeds)[i]``, so the first
            seeds of a longer run are those of a shorter one).
        curriculum: The incremental method's increments, or ``None`` for the paper's
            experiment (:func:`~priorlab.experiments.tag.run_experiment`, 2,500 evaluation
            games); otherwise :func:`~priorlab.experiments.tag.compare_curriculum` against
            tabula rasa with as many games.
        eval_games: Evaluation games per method and seed (curricula only).
    """

    name: str
    what: str
    seeds: int
    seed: int
    curriculum: tuple[Increment, ...] | None = None
    eval_games: int | None = None


#: The runs of the supplement, in the order the report cites them. Our choice where the
#: report's old text did not say: each curriculum plays 2,000 games two Runners vs the
#: Defender last, as the paper's does, and is set against tabula rasa with as many games.
SUPPLEMENT_RUNS: tuple[SupplementRun, ...] = (
    SupplementRun(
        "tuning_seeds",
        "the paper's experiment on the 10 seeds of the tuning base seed",
        10,
        TUNING_BASE_SEED,
    ),
    SupplementRun(
        "twenty_seeds",
        "the paper's experiment on 20 seeds of the reported base seed",
        20,
        EVALUATION_BASE_SEED,
    ),
    SupplementRun(
        "restart_only",
        "two increments of 2,000 games, both two Runners vs the Defender,",
        10,
        EVALUATION_BASE_SEED,
        (Increment(2, True, 2000), Increment(2, True, 2000)),
        500,
    ),
    SupplementRun(
        "skip_vs_defender",
        "the paper's curriculum without the one-Runner-vs-Defender increment",
        10,
        EVALUATION_BASE_SEED,
        custom_curriculum(100, 0, 2000),
        500,
    ),
    SupplementRun(
        "skip_solo",
        "the paper's curriculum without the solo increment",
        10,
        EVALUATION_BASE_SEED,
        custom_curriculum(0, 1900, 2000),
        500,
    ),
)


def run_one(run: SupplementRun, seeds: int | None = None) -> pd.DataFrame:
    """The rows of one supplement run (one per method x seed).

    Args:
        run: The run.
        seeds: Run only its first ``seeds`` seeds (a test's check), or ``None`` for all.

    Returns:
        The rows of :func:`~priorlab.experiments.tag.run_experiment`.
    """
    n = run.seeds if seeds is None else int(seeds)
    if run.curriculum is None:
        return run_experiment(TagExperimentConfig(seeds=n), seed=run.seed)
    return compare_curriculum(run.curriculum, seeds=n, eval_games=run.eval_games, seed=run.seed)


def _records(rows: pd.DataFrame) -> list[dict[str, Any]]:
    """The rows as JSON-safe records, floats exact (Python's ``repr`` round-trips them)."""
    return [
        {k: (v.item() if hasattr(v, "item") else v) for k, v in record.items()}
        for record in rows.to_dict(orient="records")
    ]


def run_supplement(progress: Progress = quiet) -> dict[str, Any]:
    """Run :data:`SUPPLEMENT_RUNS`; the file's contents.

    Args:
        progress: Called once per run.

    Returns:
        ``{"command", "date", "runs": {name: {"what", "seeds", "seed", "rows"}}}``.
    """
    runs = {}
    for run in SUPPLEMENT_RUNS:
        rows = run_one(run)
        runs[run.name] = {
            "what": run.what,
            "seeds": run.seeds,
            "seed": run.seed,
            "rows": _records(rows),
        }
        progress(f"tag supplement: {run.name} done")
    return {"command": SUPPLEMENT_COMMAND, "date": dt.date.today().isoformat(), "runs": runs}


def write_supplement(path: Path, progress: Progress = quiet) -> dict[str, Any]:
    """Run the supplement and write it to ``path`` (atomically: complete or not at all).

    Args:
        path: The JSON file to write (``data/tag-supplement.json`` in the repository).
        progress: Called once per run.

    Returns:
        What was written.
    """
    content = run_supplement(progress)
    write_text(Path(path), json.dumps(content, indent=1) + "\n")
    return content


def read_supplement(path: Path | None = None) -> dict[str, Any] | None:
    """The supplement, as :func:`run_supplement` returned it, each run's rows a DataFrame.

    Args:
        path: The file, or ``None`` for the one shipped in ``priorlab.data``.

    Returns:
        The contents, or ``None`` if there is no such file.
    """
    if path is None:
        from priorlab.paper import data_dir

        path = data_dir() / SUPPLEMENT_FILE
    path = Path(path)
    if not path.is_file():
        return None
    content = json.loads(path.read_text(encoding="utf-8"))
    for entry in content["runs"].values():
        entry["rows"] = pd.DataFrame.from_records(entry["rows"])
    return content


def _signed_interval(v: list[float] | None) -> str:
    return "n/a" if v is None else f"[{v[0]:+.2f}, {v[1]:+.2f}]"


def _seeds_matter(runs: dict[str, Any]) -> str:
    """The default comparison on the tuning seeds and on 20 seeds, from the supplement."""
    from priorlab.experiments.tag.analysis import p_text, summarise

    parts = []
    for key in ("tuning_seeds", "twenty_seeds"):
        entry, s = runs[key], summarise(runs[key]["rows"])
        tr, inc, d = s["tabula_rasa"]["p_score"], s["incremental"]["p_score"], s["difference"]
        ci = d["ci95_seeds"]
        parts.append(
            f"on the {entry['seeds']} seeds of base {entry['seed']} tabula rasa scored "
            f"{tr:.3f} and incremental {inc:.3f} (ratio {inc / tr:.2f}), incremental better in "
            f"{s['incremental_better_seeds']} of {entry['seeds']} (sign test p "
            f"{p_text(d['sign_test_p'])}), paired difference {d['mean']:+.2f} "
            f"{_signed_interval(ci)}"
        )
    twenty = summarise(runs["twenty_seeds"]["rows"])["difference"]["ci95_seeds"]
    if twenty is not None and twenty[0] > 0:
        size = (
            f"over {runs['twenty_seeds']['seeds']} seeds the effect's interval spans a factor "
            f"of {twenty[1] / twenty[0]:.1f} in size"
        )
    else:
        size = (
            f"over {runs['twenty_seeds']['seeds']} seeds the paired difference's interval "
            "reaches zero"
        )
    return "Seeds matter: " + "; ".join(parts) + f". So {size}."


def _restarting(runs: dict[str, Any], full_p_score: float) -> str:
    """What restarting alone and skipping an increment do, from the supplement."""
    from priorlab.experiments.tag.analysis import summarise

    def both(key: str) -> tuple[float, float]:
        s = summarise(runs[key]["rows"])
        return s["incremental"]["p_score"], s["tabula_rasa"]["p_score"]

    restart, restart_tr = both("restart_only")
    skip_def, skip_solo = both("skip_vs_defender")[0], both("skip_solo")[0]
    entry = runs["restart_only"]
    games = int(entry["rows"]["eval_games"].iloc[0])

    def moves(value: float) -> str:
        return "lowers" if value < full_p_score else "raises"

    costs = "costs" if restart < restart_tr else "does not cost"
    return (
        "A design confound: each increment starts a fresh learner, so the curriculum also "
        f"differs from tabula rasa in restarting learning. Restarting alone {costs}: "
        f"{runs['restart_only']['what']} give P(score) {restart:.3f} against {restart_tr:.3f} "
        f"for tabula rasa with as many games ({entry['seeds']} seeds of base {entry['seed']}, "
        f"{games} evaluation games each). Which increments are used matters for performance, "
        f"not only for learning time: against {full_p_score:.3f} for the paper's curriculum "
        f"(the default run above), skipping the one-Runner-vs-Defender increment "
        f"{moves(skip_def)} P(score) to {skip_def:.3f}, and skipping the solo increment "
        f"{moves(skip_solo)} it to {skip_solo:.3f} (same seeds)."
    )


def supplement_paragraphs(summary: dict[str, Any], supplement: dict[str, Any] | None) -> list[str]:
    """The report's paragraphs on the supplement's runs, computed from its rows.

    Args:
        summary: The default run's ``summary.json``.
        supplement: :func:`read_supplement`'s contents, or ``None`` if the file is missing.

    Returns:
        Markdown paragraphs (each one line), the source named first.
    """
    if supplement is None:
        return [
            f"(The longer runs this section cites are in `data/{SUPPLEMENT_FILE}`, missing "
            f"from this install; `{SUPPLEMENT_COMMAND}` writes it.)"
        ]
    runs = supplement["runs"]
    return [
        f"The runs below are not made by `priorlab reproduce tag`: they are read from "
        f"`data/{SUPPLEMENT_FILE}`, written by `{supplement['command']}` on "
        f"{supplement['date']}.",
        _seeds_matter(runs),
        _restarting(runs, float(summary["incremental"]["p_score"])),
    ]
