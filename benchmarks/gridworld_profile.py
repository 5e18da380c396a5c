"""Where the compiled grid-world loop spends its time: a first profile for issue 26.

Run ``python benchmarks/gridworld_profile.py`` (pin it for steadier numbers: ``taskset -c 0``).
numba's machine code cannot be profiled by ``cProfile``, so this times the same compiled loop
(:func:`priorlab.experiments.gridworld.kernel.run_ecm` with the paper's Mixture) with its parts
switched off one at a time, in one process, and the costs of two building blocks alone:

* each world and agent, one run of ``--steps`` learning steps (``stop="never"``), with the
  evaluations every 250 steps and with a single one: the share of the evaluations;
* one ``Generator.random()`` draw in compiled code, and one row view ``q[s]``, each timed in a
  loop of their own.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from priorlab.ecm import Mixture
from priorlab.experiments import gridworld as gw
from priorlab.experiments.gridworld import kernel
from priorlab.experiments.gridworld.loop import run_settings, skill_stack
from priorlab.jit import njit


@njit(nogil=True, cache=False)
def _draws(gen: np.random.Generator, n: int) -> float:
    acc = 0.0
    for _ in range(n):
        acc += gen.random()
    return acc


@njit(nogil=True, cache=False)
def _rows(q: np.ndarray, n: int) -> float:
    acc = 0.0
    for i in range(n):
        row = q[i % q.shape[0]]
        acc += row[0]
    return acc


def _best_rate(run, make_args, steps: int, repeats: int = 3) -> float:
    """Steps per second of the best of ``repeats`` runs (after one untimed run)."""
    run(*make_args())
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        run(*make_args())
        best = min(best, time.perf_counter() - start)
    return steps / best


def main() -> None:
    """Print the loop's speed with and without evaluations, and two building blocks' costs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1_000_000)
    args = parser.parse_args()
    base = replace(gw.GridConfig(), stop="never")
    run = kernel.kernel_for(Mixture)
    for size in ("10x10", "25x25"):
        world = gw.map_path(f"gridworld-{size}").read_text(encoding="utf-8")
        setup = gw.prepare(world, None, base, np.random.default_rng(0))
        m = setup.world.model
        for agent in gw.AGENTS:
            cells = []
            for label, every in (("evaluations every 250", 250), ("one evaluation", args.steps)):
                config = replace(base, eval_every=every)
                ecm = Mixture(agent.weights, rule=config.rule, epsilon=config.rule_epsilon)

                def make_args(config=config, ecm=ecm, agent=agent, setup=setup, m=m):
                    return (
                        np.random.default_rng(1), m.next_state, m.reward, m.terminal, m.start,
                        setup.dist, setup.v_star, skill_stack(setup, agent.skills),
                        np.zeros(m.next_state.shape), run_settings(config, args.steps),
                        *ecm.kernel_arrays(m.next_state.shape[1]),
                    )  # fmt: skip

                rate = _best_rate(run, make_args, args.steps)
                cells.append(f"{label} {rate / 1e6:.2f} M steps/s ({1e9 / rate:.0f} ns/step)")
            print(f"{size} {agent.name}: " + " | ".join(cells))
    n = 20_000_000
    gen, q = np.random.default_rng(0), np.zeros((800, 3))
    for name, func, arg in (("Generator.random()", _draws, gen), ("row view q[s]", _rows, q)):
        func(arg, 10)
        start = time.perf_counter()
        func(arg, n)
        print(
            f"{name}: {(time.perf_counter() - start) / n * 1e9:.2f} ns each (in a loop of its own)"
        )


if __name__ == "__main__":
    main()
