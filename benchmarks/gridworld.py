"""Benchmark the grid-world learning loop: reference form, numba form, plain Gymnasium loop.

Run ``python benchmarks/gridworld.py`` (add ``--full`` to time the whole reproduction as well).
It prints learning steps per second of

* the readable reference runner (:func:`priorlab.experiments.gridworld.run_reference`: a
  Gymnasium env, a QLearner with replay, a Mixture ECM, the skills, evaluations every 250 steps),
* the compiled form of the same algorithm (:func:`~priorlab.experiments.gridworld.run_fast`),
* a plain Python epsilon-greedy Q-learning loop over ``gymnasium.make(...)`` (no replay, no
  ECM, no evaluations: the cheapest loop a student would write),

and the ratios. All three learn on the 10x10 world with the SBA's or the TRA's settings and
run the whole step budget (no early stopping). The reference and fast figures include the
evaluation runs (every 250 learning steps, up to 1,000 greedy steps each), which dominate the
reference loop's time while the policy cannot yet reach G.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import gymnasium
import numpy as np

import priorlab  # noqa: F401  (registers the environments)
from priorlab.experiments import gridworld as gw


def gymnasium_loop(steps: int, seed: int = 0) -> float:
    """Seconds for ``steps`` of plain epsilon-greedy Q-learning over the Gymnasium env."""
    env = gymnasium.make("priorlab/GridWorld-v0", map_name="gridworld-10x10")
    rng = np.random.default_rng(seed)
    q = np.zeros((env.observation_space.n, 3))
    s, _ = env.reset(seed=seed)
    start = time.perf_counter()
    for _ in range(steps):
        a = int(rng.integers(3)) if rng.random() < 0.1 else int(np.argmax(q[s]))
        s2, r, terminated, truncated, _ = env.step(a)
        target = r if terminated else r + 0.9 * q[s2].max()
        q[s, a] += 1.0 * (target - q[s, a])
        s = env.reset()[0] if terminated or truncated else s2
    return time.perf_counter() - start


def main() -> None:
    """Time the three loops and print steps/s and ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference-steps", type=int, default=30_000)
    parser.add_argument("--fast-steps", type=int, default=3_000_000)
    parser.add_argument("--gym-steps", type=int, default=200_000)
    parser.add_argument("--full", action="store_true", help="also time priorlab reproduce")
    args = parser.parse_args()

    config = replace(gw.GridConfig(), stop="never")
    world = gw.map_path("gridworld-10x10").read_text(encoding="utf-8")
    t0 = time.perf_counter()
    setup = gw.prepare(world, None, config, np.random.default_rng(0))
    print(f"setup (GH learned, numba loaded or compiled): {time.perf_counter() - t0:.2f} s")
    rows = []
    for agent in gw.AGENTS:
        t0 = time.perf_counter()
        gw.run_reference(setup, agent, config, np.random.default_rng(1), args.reference_steps)
        ref = args.reference_steps / (time.perf_counter() - t0)
        gw.run_fast(setup, agent, config, np.random.default_rng(1), 1000)  # warm up
        t0 = time.perf_counter()
        gw.run_fast(setup, agent, config, np.random.default_rng(1), args.fast_steps)
        fast = args.fast_steps / (time.perf_counter() - t0)
        rows.append((agent.name, ref, fast))
    gym = args.gym_steps / gymnasium_loop(args.gym_steps)
    print(f"plain Gymnasium Q-learning loop:  {gym:12,.0f} steps/s")
    for name, ref, fast in rows:
        print(
            f"{name}: reference {ref:12,.0f} steps/s | fast {fast:12,.0f} steps/s | "
            f"fast/reference {fast / ref:6.0f}x | fast/gymnasium {fast / gym:6.0f}x"
        )
    if args.full:
        import tempfile
        from pathlib import Path

        from priorlab.experiments.common import ReproduceOptions

        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            summary = gw.reproduce(Path(tmp), ReproduceOptions())
            wall = time.perf_counter() - t0
        print(f"full reproduction (both sizes, all runs, TRA and SBA): {wall:.1f} s wall")
        for key in ("10x10", "25x25"):
            print(f"  {key}: TRA/SBA = {summary[key].get('ratio_mean', float('nan')):.1f}")


if __name__ == "__main__":
    main()
