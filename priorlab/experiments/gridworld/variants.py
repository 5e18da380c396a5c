"""Variants of the skill-based agent on one prepared world (notebook 04's table and widget).

An SBA variant keeps the world, goal homing's learned Q-table and every setting, and changes
what the ECM mixes (Sec. 4.2.1): the weights ``w_0, w_OA, w_GH``, goal homing's temperature
(Sec. 4.2.2; its table is recomputed, GH is not retrained), or a skill switched off.
:func:`run_variant` runs one, called ``SBA*``; :func:`variants_table` runs several and
tabulates their convergence. The widget of :mod:`priorlab.widgets.gridworld` reruns a variant
on every slider move.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from priorlab.experiments.gridworld.analysis import convergence_table
from priorlab.experiments.gridworld.experiment import results_frame
from priorlab.experiments.gridworld.loop import Setup, run_fast
from priorlab.experiments.gridworld.sweep import AgentSpec, GridConfig
from priorlab.sampling import spawn_generators
from priorlab.stats import censored_steps


def run_variant(
    setup: Setup,
    weights: tuple[float, float, float],
    temperature: float = 1.0,
    use_oa: bool = True,
    use_gh: bool = True,
    runs: int = 10,
    budget: int = 100_000,
    seed: int = 0,
    config: GridConfig | None = None,
) -> pd.DataFrame:
    """Run an SBA variant on a prepared world: chosen weights, GH temperature, skills on or off.

    Args:
        setup: A world prepared by :func:`~priorlab.experiments.gridworld.experiment.prepare`.
        weights: ``(w_0, w_OA, w_GH)``; the weight of a skill switched off is dropped.
        temperature: GH temperature (the table is recomputed, GH is not retrained).
        use_oa: Mix obstacle avoidance in.
        use_gh: Mix goal homing in.
        runs: Number of runs.
        budget: Learning steps per run.
        seed: Base seed (run ``r`` uses the ``r``-th spawned stream).
        config: Shared settings (default ``GridConfig()``).

    Returns:
        Tidy results as :func:`~priorlab.experiments.gridworld.experiment.run_experiment`
        (world ``"variant"``, agent ``"SBA*"``).

    Raises:
        ValueError: If the remaining weights are all zero or negative.
    """
    config = GridConfig() if config is None else config
    skills = tuple(n for n, on in (("OA", use_oa), ("GH", use_gh)) if on)
    w = (weights[0],) + tuple(weights[1 + i] for i, on in enumerate((use_oa, use_gh)) if on)
    agent = AgentSpec("SBA*", skills, tuple(float(x) for x in w))
    gh = setup.skills["GH"]
    tables = dict(setup.tables)
    tables["GH"] = np.ascontiguousarray(gh.with_temperature(temperature).table())
    variant = replace(setup, tables=tables)
    frames = []
    for r, rng in enumerate(spawn_generators(seed, runs)):
        run = run_fast(variant, agent, config, rng, budget)
        frames.append(results_frame("variant", agent.name, r, run, setup.optimal, budget))
    return pd.concat(frames, ignore_index=True)


def variants_table(
    setup: Setup,
    variants: dict[str, dict[str, Any]],
    runs: int = 10,
    budget: int = 100_000,
    seed: int = 0,
    config: GridConfig | None = None,
) -> pd.DataFrame:
    """Run several SBA variants (:func:`run_variant`) and tabulate their convergence.

    Args:
        setup: A prepared world.
        variants: Name -> keyword arguments of :func:`run_variant` (``weights`` defaults to
            ``(1, 1, 1)``).
        runs: Runs per variant.
        budget: Learning steps per run.
        seed: Base seed.
        config: Shared settings of every variant's runs, as the notebook's experiment's
            (default ``GridConfig()``); a variant's own ``config`` keyword overrides it.

    Returns:
        One row per variant: ``runs``, ``converged``, ``median (converged)``, ``mean
        (converged)``, ``censored mean`` (a run that did not converge counted at its budget)
        and ``seconds`` (wall time of the variant's runs).
    """
    rows = {}
    for name, kw in variants.items():
        kw = dict(kw)
        weights = kw.pop("weights", (1.0, 1.0, 1.0))
        kw.setdefault("config", config)
        start = time.perf_counter()
        v = run_variant(setup, weights, runs=runs, budget=budget, seed=seed, **kw)
        seconds = time.perf_counter() - start
        c = convergence_table(v)
        rows[name] = {
            "runs": len(c),
            "converged": int(c["converged"].sum()),
            "median (converged)": c["convergence_step"].median(),
            "mean (converged)": c["convergence_step"].mean(),
            "censored mean": censored_steps(c).mean(),
            "seconds": seconds,
        }
    return pd.DataFrame(rows).T
