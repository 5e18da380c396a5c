"""``priorlab warm-up``: the kernels compiled into numba's cache ahead of the first lesson."""

import os
import subprocess
import sys

import nbformat
import pytest

from priorlab import course
from priorlab.notebooks import notebook_paths
from priorlab.warmup import NOTEBOOK_WARM_UPS, WARM_UPS, warm_up


def test_a_warm_up_fills_an_empty_cache(tmp_path):
    """A fresh process, an empty NUMBA_CACHE_DIR: the divergence warm-up writes its kernels."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "warm-up", "divergence"],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    assert "warm-up: divergence compiled" in result.stderr
    assert list(tmp_path.rglob("*.nbi")), "no numba index file in the cache"


def test_an_unknown_warm_up_is_refused():
    """A name that is not an experiment's: ValueError, or one line and exit 2 from the CLI."""
    with pytest.raises(ValueError, match="unknown warm-up 'nope'"):
        warm_up(["nope"])
    result = subprocess.run(
        [sys.executable, "-m", "priorlab", "warm-up", "nope"], capture_output=True, text=True
    )
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and "unknown warm-up 'nope'" in lines[-1]


def test_every_notebook_has_warm_ups_that_exist():
    """Each of the six notebooks names its warm-ups, each a known one."""
    known = {name for name, _ in WARM_UPS}
    assert sorted(NOTEBOOK_WARM_UPS) == sorted(p.name[:2] for p in notebook_paths())
    assert all(set(names) <= known and names for names in NOTEBOOK_WARM_UPS.values())


def test_the_colab_cell_warms_up_its_notebooks_kernels(tmp_path):
    """--install's cell runs pip, then priorlab warm-up for that notebook's experiments."""
    path = next(p for p in notebook_paths() if p.name.startswith("04"))
    (written,) = course.write_edition("student", tmp_path, [path], install="priorlab")
    first = nbformat.read(written, as_version=4).cells[0].source
    assert first.index('"pip", "install"') < first.index('"priorlab", "warm-up", \'gridworld\'')
