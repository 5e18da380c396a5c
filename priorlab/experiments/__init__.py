"""The paper's experiments, each a package that ``priorlab reproduce NAME`` runs headless.

Every experiment has the same shape (bsuite's: settings, running and analysis apart), in
``priorlab/experiments/NAME/``:

* ``sweep.py`` -- the settings as data: the paper's, ours, the seeds (frozen dataclasses);
* ``experiment.py`` -- world set-up, the readable reference loop and the runners, which return
  tidy DataFrames (one row per run x evaluation point); no figures, no files;
* ``kernel.py`` -- the compiled loop, made from the library's own functions with
  :func:`priorlab.jit.compiled` (where a loop needs one), importing nothing of its package;
* ``analysis.py`` -- DataFrame -> summary, tables and statistics (:mod:`priorlab.stats`), and
  one function per figure of the paper, named after it; it never runs an agent;
* ``reproduce.py`` -- ``reproduce(out_dir, options, progress) -> dict``, which writes
  ``out_dir/NAME/`` (CSV, PNG figures, ``summary.json``, all atomically), and
  ``report_section(summary, paper) -> str``, the experiment's section of ``report.md`` beside
  the paper's numbers (``paper`` is :func:`priorlab.paper.paper_facts`);
* ``__init__.py`` -- re-exports the public names, so ``from priorlab.experiments import
  gridworld as gw`` reaches all of them.

The notebooks' widgets are in :mod:`priorlab.widgets`; :mod:`.common` holds what every
experiment shares (its options, its progress line, seed streams, worker threads).
"""

from __future__ import annotations

import importlib
from types import ModuleType

#: Experiment name -> module, in the order ``priorlab reproduce`` runs them (the paper's order,
#: which is also the notebooks' order: 01 mdp, 02 divergence, 03 tag, 04 gridworld, 05-06
#: ablations), then the studies beyond the paper (``mapfamily``).
EXPERIMENTS: dict[str, str] = {
    "mdp": "priorlab.experiments.mdp",
    "divergence": "priorlab.experiments.divergence",
    "tag": "priorlab.experiments.tag",
    "gridworld": "priorlab.experiments.gridworld",
    "ablations": "priorlab.experiments.ablations",
    "mapfamily": "priorlab.experiments.mapfamily",
}
#: What ``priorlab reproduce`` runs when no experiment is named: the paper's experiments.
#: The map-family study goes beyond the paper (and takes longer), so it runs when named.
PAPER_EXPERIMENTS: tuple[str, ...] = ("mdp", "divergence", "tag", "gridworld", "ablations")


def load_experiment(name: str) -> ModuleType:
    """Import the module of experiment ``name``.

    Raises:
        ValueError: If there is no such experiment.
    """
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}; expected one of {list(EXPERIMENTS)}")
    return importlib.import_module(EXPERIMENTS[name])
