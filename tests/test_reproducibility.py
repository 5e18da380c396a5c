"""Same seed, same numbers: every ``priorlab reproduce`` experiment, run twice, agrees exactly."""

import json

import pytest

from priorlab.experiments import EXPERIMENTS, load_experiment
from priorlab.experiments.common import ReproduceOptions


@pytest.mark.parametrize("name", list(EXPERIMENTS))
def test_two_runs_same_summary(tmp_path, name):
    """Two small runs with one seed write identical summary.json files."""
    options = ReproduceOptions(seed=11, runs=1, maps=2)
    module = load_experiment(name)
    module.reproduce(tmp_path / "a", options)
    module.reproduce(tmp_path / "b", options)
    a = json.loads((tmp_path / "a" / name / "summary.json").read_text())
    b = json.loads((tmp_path / "b" / name / "summary.json").read_text())
    assert a == b
    for csv in (tmp_path / "a" / name).glob("*.csv"):
        assert csv.read_bytes() == (tmp_path / "b" / name / csv.name).read_bytes(), csv.name
