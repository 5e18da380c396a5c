"""The paper's experiments, each a module that ``priorlab reproduce NAME`` runs headless.

Each experiment module provides:

* ``reproduce(out_dir, options, progress) -> dict``: run it, write ``out_dir/NAME/`` (CSV,
  PNG figures, ``summary.json``, all atomically) and return the summary;
* ``report_section(summary, paper) -> str``: a Markdown section of ``report.md`` setting the
  summary beside the paper's numbers (``paper`` is :func:`priorlab.paper.paper_facts`).

Running and analysis are apart: runners return tidy DataFrames, summaries and figures are
computed from those DataFrames.
"""

from __future__ import annotations

import importlib
from types import ModuleType

#: Experiment name -> module, in the order ``priorlab reproduce`` runs them (the paper's order,
#: which is also the notebooks' order: 01 mdp, 02 divergence, 03 tag, 04 gridworld, 05-06
#: ablations).
EXPERIMENTS: dict[str, str] = {
    "mdp": "priorlab.experiments.mdp",
    "divergence": "priorlab.experiments.divergence",
    "tag": "priorlab.experiments.tag",
    "gridworld": "priorlab.experiments.gridworld",
    "ablations": "priorlab.experiments.ablations",
}


def load_experiment(name: str) -> ModuleType:
    """Import the module of experiment ``name``.

    Raises:
        ValueError: If there is no such experiment.
    """
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}; expected one of {list(EXPERIMENTS)}")
    return importlib.import_module(EXPERIMENTS[name])
