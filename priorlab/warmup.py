"""``priorlab warm-up``: compile every kernel once, so that the first lesson does not wait.

priorlab's compiled loops are compiled by numba on their first call and cached on disk
(:mod:`priorlab.jit`); a notebook run on a new machine, or by a new user of a hub, pays that
compilation inside its cells. :func:`warm_up` pays it ahead: it runs every experiment's runner
once at a tiny size with the settings the notebooks use (the same argument types, so the same
compiled forms), which fills the cache. The hub image build (run as each user, or with the
users' ``NUMBA_CACHE_DIR``) and the Colab install cell run it; ``benchmarks/notebooks.py``
measures what it buys (the course guide's table).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

__all__ = ["NOTEBOOK_WARM_UPS", "WARM_UPS", "warm_up"]


def _mdp() -> None:
    from priorlab.experiments.mdp import QLearningConfig, run_controllers

    run_controllers(QLearningConfig(steps=200, every=100), runs=1, seed=0)


def _divergence() -> None:
    from priorlab.experiments import divergence as dv

    config = dv.DivergenceConfig(sweep_steps=200, on_policy_steps=200, runs=1)
    dv.run_baird(np.random.default_rng(0), n_steps=20)
    dv.run_beta_sweep(config, seed=0)


def _gridworld() -> None:
    from priorlab.experiments import gridworld as gw

    gw.run_experiment((gw.paper_world("10x10", runs=1, budget=500),), gw.GridConfig())


def _ablations() -> None:
    from priorlab.experiments import ablations as ab

    worlds = ab.paper_worlds(runs=1, sizes=(("10x10", 1, 500),))
    ab.run_conditions(worlds, config=None)
    ab.rule_comparison(worlds[0])


def _tag() -> None:
    from priorlab.experiments import tag

    config = tag.TagExperimentConfig(
        seeds=1,
        curriculum=tag.paper_curriculum(scale=0.005),
        baseline=tag.tabula_rasa_curriculum(scale=0.005),
        eval_games=2,
    )
    tag.run_experiment(config, seed=0)


#: What :func:`warm_up` runs, in order: ``(name, function)``.
WARM_UPS: tuple[tuple[str, Callable[[], None]], ...] = (
    ("mdp", _mdp),
    ("divergence", _divergence),
    ("gridworld", _gridworld),
    ("ablations", _ablations),
    ("tag", _tag),
)


#: The warm-ups each notebook needs (by its number): what its Colab install cell runs.
NOTEBOOK_WARM_UPS: dict[str, tuple[str, ...]] = {
    "01": ("mdp",),
    "02": ("divergence",),
    "03": ("tag",),
    "04": ("gridworld",),
    "05": ("gridworld", "ablations"),
    "06": ("gridworld", "ablations"),
}


def warm_up(
    names: tuple[str, ...] | list[str] = (), progress: Callable[[str], None] = print
) -> float:
    """Compile the kernels of the experiments ``names`` (default: all) into numba's cache.

    Args:
        names: Names of :data:`WARM_UPS` (``()``: every one).
        progress: Called with one line per experiment.

    Returns:
        The seconds it took.

    Raises:
        ValueError: If a name is not one of :data:`WARM_UPS`.
    """
    known = dict(WARM_UPS)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"unknown warm-up {unknown[0]!r}; choose from {', '.join(known)}")
    start = time.perf_counter()
    for name, run in WARM_UPS:
        if names and name not in names:
            continue
        begin = time.perf_counter()
        run()
        progress(f"warm-up: {name} compiled in {time.perf_counter() - begin:.1f} s")
    return time.perf_counter() - start
