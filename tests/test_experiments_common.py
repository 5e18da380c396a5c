"""Tests of priorlab.experiments.common: the options of ``priorlab reproduce`` and seed streams."""

import numpy as np
import pytest

from priorlab.checks import MAX_RUNS, check_seed
from priorlab.experiments.common import ReproduceOptions, world_seeds
from priorlab.sampling import spawn_generators


@pytest.mark.parametrize("seed", [0, 7, np.int64(7), np.uint8(7), np.int32(0)])
def test_any_integer_seed_is_a_python_int(seed):
    """np.int64 and friends are accepted and stored as int (so JSON can write them)."""
    options = ReproduceOptions(seed=seed, runs=np.int64(2))
    assert type(options.seed) is int and options.seed == int(seed)
    assert type(options.runs) is int and options.runs == 2


@pytest.mark.parametrize("seed", [1.5, 3.0, "3", None, True, np.bool_(False), -1, [0]])
def test_a_seed_that_is_not_an_integer_is_refused(seed):
    """Floats, strings, None and bools are refused at the door, naming the value."""
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        ReproduceOptions(seed=seed)
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        spawn_generators(seed, 2)


@pytest.mark.parametrize("runs", [0, MAX_RUNS + 1, 10**9])
def test_runs_are_capped(runs):
    """--runs outside 1..MAX_RUNS is refused with the cap and why."""
    with pytest.raises(ValueError, match=rf"runs must lie in 1\.\.{MAX_RUNS} \(each run"):
        ReproduceOptions(runs=runs)
    assert ReproduceOptions(runs=MAX_RUNS).runs == MAX_RUNS


@pytest.mark.parametrize("seeds", [0, MAX_RUNS + 1, 10**9, 2.5, True])
def test_sensitivity_seeds_are_capped(seeds):
    """tag --sensitivity-seeds outside 1..MAX_RUNS (or not an integer) is refused with the cap.

    (10**9 was accepted: it grew until a MemoryError after the tag run.)
    """
    with pytest.raises(ValueError, match="sensitivity_seeds must"):
        ReproduceOptions(sensitivity_seeds=seeds)
    assert ReproduceOptions(sensitivity_seeds=np.int64(MAX_RUNS)).sensitivity_seeds == MAX_RUNS
    assert ReproduceOptions().sensitivity_seeds is None


def test_map_file_must_be_a_path():
    """A map that is not a path is refused; a string becomes a Path."""
    assert ReproduceOptions(map_file="m.txt").map_file.name == "m.txt"
    with pytest.raises(ValueError, match="map_file must be a path"):
        ReproduceOptions(map_file=3)


def test_seed_streams_are_the_documented_ones():
    """spawn_generators and world_seeds are SeedSequence(seed).spawn and ([seed, i]).spawn(2)."""
    a = spawn_generators(5, 2)[1].random()
    b = np.random.default_rng(np.random.SeedSequence(5).spawn(2)[1]).random()
    assert a == b
    gh, runs = world_seeds(np.int64(5), 1)
    expected = np.random.SeedSequence([5, 1]).spawn(2)
    assert gh.entropy == expected[0].entropy and gh.spawn_key == expected[0].spawn_key
    assert runs.spawn_key == expected[1].spawn_key
    assert check_seed(np.int16(4)) == 4
