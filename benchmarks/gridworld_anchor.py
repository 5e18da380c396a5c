"""A plain C anchor for the grid-world benchmark: the numba kernel's work, written in C99.

Run ``python benchmarks/gridworld_anchor.py`` (``--help`` for the options). It compiles
``benchmarks/gridworld_anchor.c`` with the machine's C compiler into a temporary folder (nothing
is built in the repository, and the package itself never needs a compiler), then, for the
paper's 10x10 and 25x25 worlds and both agents (TRA, the tabula rasa agent, and SBA, the
skill-based agent with OA and GH):

* exports the setup the kernel sees (:func:`export_setup`: the world's model arrays, the skill
  tables, S, distances, ``V*``, the agent's weights and every ``GridConfig()`` setting, taken
  from priorlab's own experiment code) to a binary file the C program reads;
* runs the kernel (:func:`priorlab.experiments.gridworld.run_fast`) and the C program
  (:func:`run_anchor`) on the same number of runs with the default config (runs stop at the
  certificate), and sets their convergence statistics side by side (converged runs, mean and
  median convergence step, both by :func:`priorlab.experiments.gridworld.convergence_step`)
  with a verdict on whether they agree within sampling noise; the C program draws from its own
  generator (xoshiro256**), seeded independently;
* reruns the C program with numpy's PCG64 seeded with the kernel's own generator states: then
  it draws exactly the kernel's numbers, and its evaluations, steps and Q-tables must equal the
  kernel's bit for bit (the strongest check that both do the same work);
* times both on one long run per agent as ``benchmarks/gridworld.py`` does (``stop="never"``,
  a fixed budget of learning steps, the evaluations every 250 steps included, best of a few
  repeats), and prints steps/s and ``kernel/C R``, the kernel's steps/s over C's.

Everything runs on one core, one run at a time.
"""

from __future__ import annotations

import argparse
import math
import shutil
import struct
import subprocess
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from priorlab.experiments import gridworld as gw
from priorlab.experiments.common import world_seeds
from priorlab.experiments.gridworld.loop import Setup, run_settings, skill_stack
from priorlab.stats import bootstrap_ci, wilson_interval

#: The C source, next to this file.
SOURCE = Path(__file__).with_name("gridworld_anchor.c")
#: The C program's generators, by name, and their codes in its seeds file.
GENERATORS = {"xoshiro256**": 0, "pcg64": 1}
#: Compiler flags besides ``-O2 ... -lm``: C99, and no fused multiply-adds (numba fuses none,
#: so the C program rounds every product and sum as the kernel does).
CFLAGS = ("-O2", "-std=c99", "-ffp-contract=off")

_SETUP_MAGIC = b"PLGWSET1"
_SEEDS_MAGIC = b"PLGWSED1"
_OUT_MAGIC = b"PLGWOUT1"
_MASK64 = (1 << 64) - 1


def build(workdir: Path) -> Path | None:
    """Compile the C anchor into ``workdir`` with the machine's C compiler.

    Args:
        workdir: A folder for the binary (a temporary one, not the repository).

    Returns:
        The binary's path, or ``None`` (with a one-line message) when there is no ``cc`` or
        ``gcc`` on the ``PATH``.

    Raises:
        RuntimeError: If the compiler is there but fails; its messages are included.
    """
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        print("no C compiler (cc or gcc) on the PATH: the C anchor is not built, nothing to do")
        return None
    binary = Path(workdir) / "gridworld_anchor"
    cmd = [compiler, *CFLAGS, "-o", str(binary), str(SOURCE), "-lm"]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stderr}")
    return binary


@dataclass(frozen=True)
class Exported:
    """A setup written for the C program.

    Attributes:
        path: The file.
        optimal: The optimal path length from S (what a converged evaluation takes).
        budget: Learning steps per run.
        n_states: States of the world.
        n_actions: Actions.
    """

    path: Path
    optimal: int
    budget: int
    n_states: int
    n_actions: int


def export_setup(
    setup: Setup, agent: gw.AgentSpec, config: gw.GridConfig, budget: int, path: Path
) -> Exported:
    """Write what the kernel gets for one run of ``agent`` on ``setup`` into ``path``.

    The arrays and numbers are those :func:`priorlab.experiments.gridworld.run_fast` hands to
    :func:`priorlab.experiments.gridworld.kernel.run_ecm`: the model's ``next_state``,
    ``reward`` and ``terminal``, S, the stacked skill tables
    (:func:`~priorlab.experiments.gridworld.loop.skill_stack`), the weights, ``alpha``,
    ``gamma``, ``q0``, the codes of ``p_0``, of the selection rule and of the stopping rule
    (:func:`~priorlab.experiments.gridworld.loop.run_settings`), ``rule_epsilon``, the budget, the
    evaluation period and cap, the episode cap, the distances to G and ``V*``. The layout is
    the ``SETUP`` file of ``gridworld_anchor.c``.

    Args:
        setup: A prepared world (:func:`priorlab.experiments.gridworld.prepare`).
        agent: The agent (its skills by name, and its weights).
        config: The shared settings.
        budget: Learning steps per run.
        path: The file to write.

    Returns:
        What was written, with the optimal path length.
    """
    m = setup.world.model
    codes = run_settings(config, budget)._asdict()
    skills = skill_stack(setup, agent.skills)
    weights = np.asarray(agent.weights, dtype=float)
    n_states, n_actions = m.next_state.shape
    header = [
        n_states,
        n_actions,
        skills.shape[0],
        m.start,
        codes["p0_kind"],
        codes["rule"],
        budget,
        config.eval_every,
        config.eval_cap,
        config.episode_cap or 0,
        codes["stop_rule"],
        setup.optimal,
    ]
    numbers = [config.alpha, config.gamma, config.q0, codes["p0_parameter"], config.rule_epsilon]
    parts = [
        _SETUP_MAGIC,
        struct.pack("<12q", *(int(v) for v in header)),
        struct.pack("<5d", *(float(v) for v in numbers)),
        _le(weights, "<f8"),
        _le(m.next_state, "<i8"),
        _le(m.reward, "<f8"),
        _le(m.terminal, "u1"),
        _le(setup.dist, "<i8"),
        _le(setup.v_star, "<f8"),
        _le(skills, "<f8"),
    ]
    path = Path(path)
    path.write_bytes(b"".join(parts))
    return Exported(path, int(setup.optimal), int(budget), int(n_states), int(n_actions))


def _le(array: np.ndarray, dtype: str) -> bytes:
    """``array``'s bytes in C order as little-endian ``dtype``."""
    return np.ascontiguousarray(array, dtype=dtype).tobytes()


@dataclass
class Runs:
    """The runs of one agent on one world, by the kernel or by the C program.

    Attributes:
        optimal: The optimal path length from S.
        steps_taken: Learning steps of each run.
        seconds: Wall time of each run.
        eval_t: Each run's learning steps at its evaluations.
        eval_steps: Each run's greedy steps to G at its evaluations.
        q: Each run's final Q-table.
    """

    optimal: int
    steps_taken: np.ndarray
    seconds: np.ndarray
    eval_t: list[np.ndarray]
    eval_steps: list[np.ndarray]
    q: list[np.ndarray]

    @property
    def convergence(self) -> list[int | None]:
        """Each run's convergence step (:func:`priorlab.experiments.gridworld.convergence_step`).

        ``None`` for a run that did not converge within its budget.
        """
        return [
            gw.convergence_step(t, s, self.optimal)
            for t, s in zip(self.eval_t, self.eval_steps, strict=True)
        ]

    @property
    def censored(self) -> np.ndarray:
        """Each run's convergence step, a run that did not converge counted at its steps."""
        return np.array(
            [
                float(taken) if c is None else float(c)
                for c, taken in zip(self.convergence, self.steps_taken, strict=True)
            ]
        )

    @property
    def steps_per_second(self) -> np.ndarray:
        """Each run's learning steps per second (evaluations included in its time)."""
        return self.steps_taken / self.seconds

    @property
    def throughput(self) -> float:
        """All runs' learning steps over all their time."""
        return float(self.steps_taken.sum() / self.seconds.sum())


def _seed_words(seeds: Sequence[np.random.SeedSequence], generator: str) -> list[int]:
    """Four 64-bit words per run: xoshiro256**'s state, or PCG64's state and increment.

    PCG64's are those of ``np.random.default_rng(seed)``, so the C program draws exactly the
    numbers the kernel draws from that generator.
    """
    words: list[int] = []
    for seed in seeds:
        if generator == "pcg64":
            state = np.random.PCG64(seed).state["state"]
            for value in (state["state"], state["inc"]):
                words += [(value >> 64) & _MASK64, value & _MASK64]
        else:
            words += [int(w) for w in seed.generate_state(4, dtype=np.uint64)]
    return words


def run_anchor(
    binary: Path,
    exported: Exported,
    seeds: Sequence[np.random.SeedSequence],
    generator: str = "xoshiro256**",
) -> Runs:
    """Run the C program for one run per seed.

    Args:
        binary: The program (:func:`build`).
        exported: The setup (:func:`export_setup`).
        seeds: One seed per run. With ``"xoshiro256**"`` the run's generator state is four
            words of ``seed.generate_state``; with ``"pcg64"`` it is the state of
            ``np.random.default_rng(seed)``, so that run ``r`` draws exactly what the kernel
            draws with that generator.
        generator: ``"xoshiro256**"`` or ``"pcg64"``.

    Returns:
        The runs (convergence steps and steps/s as properties).

    Raises:
        ValueError: If ``generator`` is unknown.
        RuntimeError: If the program fails or its output is not what was asked for.
    """
    if generator not in GENERATORS:
        raise ValueError(f"generator must be one of {tuple(GENERATORS)}; got {generator!r}")
    folder = exported.path.parent
    seeds_path = folder / f"{exported.path.stem}.seeds"
    out_path = folder / f"{exported.path.stem}.out"
    words = _seed_words(seeds, generator)
    seeds_path.write_bytes(
        _SEEDS_MAGIC
        + struct.pack("<2q", len(seeds), GENERATORS[generator])
        + struct.pack(f"<{len(words)}Q", *words)
    )
    cmd = [str(binary), str(exported.path), str(seeds_path), str(out_path)]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")
    runs = _read_output(out_path.read_bytes(), exported, len(seeds))
    seeds_path.unlink()
    out_path.unlink()
    return runs


def _read_output(data: bytes, exported: Exported, n_runs: int) -> Runs:
    """The runs in the C program's ``OUT`` file."""
    if data[:8] != _OUT_MAGIC:
        raise RuntimeError("the C program's output has a bad magic")
    n, n_states, n_actions = struct.unpack_from("<3q", data, 8)
    if (n, n_states, n_actions) != (n_runs, exported.n_states, exported.n_actions):
        raise RuntimeError(f"the C program's output is for {n} runs of {n_states}x{n_actions}")
    pos = 32
    taken, seconds, eval_t, eval_steps, qs = [], [], [], [], []
    n_q = n_states * n_actions
    for _ in range(n):
        steps, k = struct.unpack_from("<2q", data, pos)
        (sec,) = struct.unpack_from("<d", data, pos + 16)
        pos += 24
        eval_t.append(np.frombuffer(data, "<i8", k, pos).astype(np.int64))
        eval_steps.append(np.frombuffer(data, "<i8", k, pos + 8 * k).astype(np.int64))
        pos += 16 * k
        qs.append(np.frombuffer(data, "<f8", n_q, pos).reshape(n_states, n_actions).copy())
        pos += 8 * n_q
        taken.append(steps)
        seconds.append(sec)
    if pos != len(data):
        raise RuntimeError("the C program's output has trailing bytes")
    return Runs(exported.optimal, np.array(taken), np.array(seconds), eval_t, eval_steps, qs)


def run_kernel(
    setup: Setup,
    agent: gw.AgentSpec,
    config: gw.GridConfig,
    seeds: Sequence[np.random.SeedSequence],
    budget: int,
) -> Runs:
    """Run the numba kernel (:func:`priorlab.experiments.gridworld.run_fast`) once per seed.

    Each run draws from ``np.random.default_rng(seed)``, as
    :func:`priorlab.experiments.gridworld.run_experiment` does; each call is timed alone.

    Args:
        setup: The prepared world.
        agent: The agent.
        config: Shared settings.
        seeds: One seed per run.
        budget: Learning steps per run.

    Returns:
        The runs.
    """
    taken, seconds, eval_t, eval_steps, qs = [], [], [], [], []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        t0 = time.perf_counter()
        e_t, e_s, q, steps = gw.run_fast(setup, agent, config, rng, budget)
        seconds.append(time.perf_counter() - t0)
        taken.append(steps)
        eval_t.append(e_t)
        eval_steps.append(e_s)
        qs.append(q)
    return Runs(setup.optimal, np.array(taken), np.array(seconds), eval_t, eval_steps, qs)


def identical_runs(a: Runs, b: Runs) -> int:
    """How many runs of ``a`` and ``b`` (in order) have the same evaluations, steps and Q."""
    same = 0
    for i in range(len(a.steps_taken)):
        same += bool(
            a.steps_taken[i] == b.steps_taken[i]
            and np.array_equal(a.eval_t[i], b.eval_t[i])
            and np.array_equal(a.eval_steps[i], b.eval_steps[i])
            and np.array_equal(a.q[i], b.q[i])
        )
    return same


def permutation_test(
    x: np.ndarray, y: np.ndarray, rng: np.random.Generator, n_resamples: int = 20_000
) -> float:
    """Two-sided two-sample permutation test of the difference of the means of ``x`` and ``y``.

    Under "both samples come from one distribution" any relabelling of the pooled values is as
    likely; the p-value is the share of random relabellings (the observed one counted) whose
    difference of means is at least as large in absolute value as the observed one.

    Args:
        x: One sample.
        y: The other.
        rng: The generator of the relabellings.
        n_resamples: Random relabellings.

    Returns:
        The p-value.
    """
    pooled = np.concatenate([x, y])
    observed = abs(x.mean() - y.mean()) - 1e-12 * max(1.0, float(np.abs(pooled).max()))
    perms = rng.permuted(np.tile(pooled, (n_resamples, 1)), axis=1)
    diffs = np.abs(perms[:, : x.size].mean(axis=1) - perms[:, x.size :].mean(axis=1))
    return float((np.sum(diffs >= observed) + 1) / (n_resamples + 1))


def fisher_exact(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided Fisher exact test of ``k1`` of ``n1`` against ``k2`` of ``n2`` successes.

    Returns:
        The sum of the hypergeometric probabilities of the tables no more likely than the one
        observed (the margins fixed).
    """
    total, k = n1 + n2, k1 + k2

    def prob(i: int) -> float:
        return math.comb(n1, i) * math.comb(n2, k - i) / math.comb(total, k)

    observed = prob(k1)
    low, high = max(0, k - n2), min(k, n1)
    return min(1.0, sum(p for i in range(low, high + 1) if (p := prob(i)) <= observed * (1 + 1e-9)))


def _fmt_steps(x: float) -> str:
    """A step count for the tables."""
    return "-" if not np.isfinite(x) else f"{x:,.0f}"


def _stats_line(
    name: str, runs: Runs, rng: np.random.Generator
) -> tuple[str, list[tuple[float, float]]]:
    """One row of the statistics table, and its 95% intervals of the mean and the median.

    The intervals are percentile bootstraps (:func:`priorlab.stats.bootstrap_ci`) over the
    converged runs; the converged share has its Wilson interval.
    """
    conv = np.array([c for c in runs.convergence if c is not None], dtype=float)
    n = len(runs.steps_taken)
    lo_p, hi_p = wilson_interval(conv.size, n)
    cells, intervals = [], []
    for statistic in (None, np.median):
        if conv.size == 0:
            cells.append("-")
            intervals.append((math.nan, math.nan))
            continue
        low, high = bootstrap_ci(conv, rng, statistic=statistic)
        value = float(np.mean(conv) if statistic is None else statistic(conv))
        cells.append(f"{_fmt_steps(value)} [{_fmt_steps(low)}, {_fmt_steps(high)}]")
        intervals.append((low, high))
    line = (
        f"    {name:<14s} {conv.size:>3d}/{n:<3d} [{lo_p:4.2f}, {hi_p:4.2f}] {cells[0]:>29s} "
        f"{cells[1]:>29s} {runs.throughput / 1e6:7.2f}M"
    )
    return line, intervals


def compare(kernel: Runs, anchor: Runs, rng: np.random.Generator, n_resamples: int) -> bool:
    """Print the kernel's and the C program's convergence statistics and the verdict.

    The verdict is "agree" when neither of two tests rejects "same distribution" at the 5%
    level: a two-sample permutation test of the mean log convergence step (a run that did not
    converge counted at the steps it took, a floor) and a Fisher test of the converged counts.
    Whether the 95% intervals of the mean and of the median overlap is printed beside it.

    Args:
        kernel: The kernel's runs.
        anchor: The C program's runs (its own generator).
        rng: The generator of the bootstrap and permutation resamples.
        n_resamples: Relabellings of the permutation test.

    Returns:
        Whether they agree.
    """
    print(
        f"    {'':14s} {'converged':>9s} {'[95% Wilson]':>12s} {'mean conv. step [95%]':>29s} "
        f"{'median [95%]':>29s} {'steps/s':>8s}"
    )
    k_line, k_int = _stats_line("numba kernel", kernel, rng)
    c_line, c_int = _stats_line("C xoshiro256**", anchor, rng)
    print(k_line)
    print(c_line)
    overlap = [
        "yes" if max(k[0], c[0]) <= min(k[1], c[1]) else "no"
        for k, c in zip(k_int, c_int, strict=True)
    ]
    p_steps = permutation_test(
        np.log(kernel.censored + 1.0), np.log(anchor.censored + 1.0), rng, n_resamples
    )
    k_conv = sum(c is not None for c in kernel.convergence)
    a_conv = sum(c is not None for c in anchor.convergence)
    p_conv = fisher_exact(k_conv, len(kernel.steps_taken), a_conv, len(anchor.steps_taken))
    agree = p_steps >= 0.05 and p_conv >= 0.05
    print(
        f"    verdict: {'AGREE' if agree else 'DIFFER'} within sampling noise (5% level): "
        f"permutation test of mean log conv. step p = {p_steps:.3f},\n"
        f"      Fisher test of converged counts p = {p_conv:.3f}; "
        f"95% intervals overlap: mean {overlap[0]}, median {overlap[1]}"
    )
    return agree


def best_rate(runs: Runs) -> float:
    """The best steps/s of repeats of one and the same run."""
    return float(runs.steps_per_second.max())


def main() -> None:
    """Build the anchor, check its statistics against the kernel's, and time both."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20, help="runs per world and agent")
    parser.add_argument("--worlds", nargs="+", default=[k for k, _, _ in gw.PAPER_WORLDS])
    parser.add_argument("--timing-steps", type=int, default=3_000_000)
    parser.add_argument("--repeats", type=int, default=3, help="repeats of each timed run")
    parser.add_argument("--resamples", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    config = gw.GridConfig()
    timing_config = replace(config, stop="never")
    stats_rng = np.random.default_rng(np.random.SeedSequence([args.seed, 2**31]))
    verdicts: list[tuple[str, bool, int, int]] = []
    timings: list[tuple[str, str, float, float, float, bool]] = []
    with tempfile.TemporaryDirectory(prefix="gridworld_anchor_") as tmp:
        work = Path(tmp)
        binary = build(work)
        if binary is None:
            return
        print(f"built {SOURCE.name} with {' '.join(CFLAGS)} into a temporary folder")
        print(
            "statistics: runs stop at the certificate (GridConfig() defaults); convergence "
            "steps over converged runs; steps/s = all runs' steps over their summed time "
            "(Python's call overhead weighs on the kernel's short runs)"
        )
        for index, (key, _runs, budget) in enumerate(gw.PAPER_WORLDS):
            if key not in args.worlds:
                continue
            spec = gw.paper_world(key, args.runs, budget)
            gh_seed, runs_seed = world_seeds(args.seed, index)
            t0 = time.perf_counter()
            setup = gw.prepare(
                spec.map_text, spec.homing_text, config, np.random.default_rng(gh_seed)
            )
            print(
                f"\n{key}: setup {time.perf_counter() - t0:.1f} s (GH learned), optimal path "
                f"{setup.optimal} steps, {setup.world.n_states} states, budget {budget:,} steps"
            )
            kernel_seeds = runs_seed.spawn(args.runs)  # run_experiment's streams
            # the C program's own streams: a third child, independent of both of world_seeds'
            c_seeds = np.random.SeedSequence([args.seed, index]).spawn(3)[2].spawn(args.runs)
            for agent in gw.AGENTS:
                exported = export_setup(setup, agent, config, budget, work / f"{key}-{agent.name}")
                gw.run_fast(setup, agent, config, np.random.default_rng(0), 1000)  # warm up
                kernel = run_kernel(setup, agent, config, kernel_seeds, budget)
                same = identical_runs(kernel, run_anchor(binary, exported, kernel_seeds, "pcg64"))
                anchor = run_anchor(binary, exported, c_seeds)
                print(f"  {agent.name}: {args.runs} runs each, stopping at the certificate")
                agree = compare(kernel, anchor, stats_rng, args.resamples)
                print(
                    f"    exact check: C with PCG64 on the kernel's seeds reproduced {same}/"
                    f"{args.runs} runs bit for bit (evaluations, steps taken, final Q)"
                )
                verdicts.append((f"{key} {agent.name}", agree, same, args.runs))

                timed = export_setup(
                    setup, agent, timing_config, args.timing_steps, work / f"{key}-{agent.name}-t"
                )
                rates = []
                for _ in range(args.repeats):
                    t0 = time.perf_counter()
                    result = gw.run_fast(
                        setup, agent, timing_config, np.random.default_rng(1), args.timing_steps
                    )
                    rates.append(args.timing_steps / (time.perf_counter() - t0))
                k_timed = Runs(
                    setup.optimal, np.array([result[3]]), np.ones(1), *([x] for x in result[:3])
                )
                one = np.random.SeedSequence(1)  # default_rng(1)'s seed
                c_x = best_rate(run_anchor(binary, timed, [c_seeds[0]] * args.repeats))
                c_same = run_anchor(binary, timed, [one] * args.repeats, "pcg64")
                c_p = best_rate(c_same)
                same_run = identical_runs(k_timed, c_same) == 1
                timings.append((key, agent.name, max(rates), c_x, c_p, same_run))
    print(
        f"\ntiming: one run of {args.timing_steps:,} learning steps per agent, stop='never', "
        f"evaluations every {config.eval_every} steps included, best of {args.repeats}"
    )
    print(
        f"  {'world':6s} {'agent':5s} {'numba kernel':>14s} {'C xoshiro256**':>15s} "
        f"{'kernel/C R':>10s} {'C pcg64':>11s} {'kernel/C':>9s}  C pcg64 run = kernel's run"
    )
    for key, name, k_rate, c_x, c_p, same_run in timings:
        print(
            f"  {key:6s} {name:5s} {k_rate / 1e6:12.2f}M/s {c_x / 1e6:13.2f}M/s "
            f"{k_rate / c_x:10.2f} {c_p / 1e6:9.2f}M/s {k_rate / c_p:9.2f}  "
            f"{'yes, bit for bit' if same_run else 'NO'}"
        )
    print("\nsummary of the checks:")
    for cell, agree, same, n in verdicts:
        print(
            f"  {cell:10s}: statistics {'agree' if agree else 'DIFFER'}; "
            f"bit-for-bit {same}/{n} runs"
        )
    n_cells = len(verdicts)
    if n_cells > 1:
        print(
            f"  ({n_cells} cells, two tests each at the 5% level: even with the same work in "
            f"both, up to about {1 - 0.95 ** (2 * n_cells):.0%} of such benchmarks show one "
            "'DIFFER'; the bit-for-bit check is the exact one)"
        )


if __name__ == "__main__":
    main()
