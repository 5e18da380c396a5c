"""Tests of priorlab.jit: the compile helper and the cache policy of every compiled function."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from priorlab.jit import cache_folder, compiled, source_digest


def _add(x, y):
    return x + y


def _twice_add(x, y):
    return 2.0 * _add(x, y)


def test_compiled_is_the_same_function_compiled():
    """A twin gives the function's own results; helpers are swapped for their twins."""
    add = compiled(_add)
    twice = compiled(_twice_add, _add=add)
    assert add(1.5, 2.25) == _add(1.5, 2.25) == 3.75
    assert twice(1.5, 2.25) == _twice_add(1.5, 2.25) == 7.5
    assert twice.py_func.__qualname__.startswith("_twice_add_with_")


def test_a_twin_is_made_once_and_named_by_its_helpers():
    """The same function with the same helpers is one twin; other helpers, another name."""
    add = compiled(_add)
    assert compiled(_add) is add
    assert compiled(_twice_add, _add=add) is compiled(_twice_add, _add=add)
    other = compiled(_twice_add, _add=compiled(_twice_add, _add=add))
    assert other is not compiled(_twice_add, _add=add)
    assert other.py_func.__qualname__ != compiled(_twice_add, _add=add).py_func.__qualname__


def test_cache_folder_order(tmp_path):
    """NUMBA_CACHE_DIR, else the user's cache folder, else the temp folder, else none."""
    assert cache_folder({"NUMBA_CACHE_DIR": str(tmp_path / "n")}) == tmp_path / "n"
    assert cache_folder({"XDG_CACHE_HOME": str(tmp_path)}) == tmp_path / "priorlab" / "numba"
    assert cache_folder({"HOME": str(tmp_path)}) == tmp_path / ".cache" / "priorlab" / "numba"
    fallback = cache_folder({"XDG_CACHE_HOME": "/proc/priorlab-cannot"})
    assert fallback is not None and fallback.name.startswith("priorlab-numba-")
    assert cache_folder({"NUMBA_CACHE_DIR": "/proc/priorlab-cannot"}) is None


MODULE = textwrap.dedent(
    """
    from priorlab.jit import njit

    @njit
    def triple(x):
        return 3 * x
    """
)

RUN = "import sys; sys.path.insert(0, sys.argv[1]); import probe_mod; print(probe_mod.triple(7))"


def _run(folder: Path, env: dict[str, str]):
    return subprocess.run(
        [sys.executable, "-c", RUN, str(folder)],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=300,
    )


def test_a_corrupt_cache_is_recompiled_not_fatal(tmp_path):
    """Garbage in the index or data file: the next run compiles afresh and rewrites them."""
    (tmp_path / "probe_mod.py").write_text(MODULE)
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    assert _run(tmp_path, env).stdout.strip() == "21"
    files = sorted((tmp_path / "cache").rglob("*.nb[ic]"))
    assert {f.suffix for f in files} == {".nbi", ".nbc"}
    for f in files:
        f.write_bytes(b"\x80\x04garbage, not a pickle")
        result = _run(tmp_path, env)
        assert result.returncode == 0 and result.stdout.strip() == "21", result.stderr
        assert "Traceback" not in result.stderr
    assert _run(tmp_path, env).stdout.strip() == "21"


def test_no_writable_cache_folder_runs_uncached_with_one_line(tmp_path):
    """A read-only home and temp folder: priorlab says so once and still computes."""
    (tmp_path / "probe_mod.py").write_text(MODULE)
    script = "import tempfile; tempfile.tempdir = '/proc/priorlab-cannot'; " + RUN
    env = {**os.environ, "HOME": "/proc/priorlab-home", "XDG_CACHE_HOME": ""}
    env.pop("NUMBA_CACHE_DIR", None)
    result = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "21"
    lines = [line for line in result.stderr.splitlines() if line.startswith("priorlab:")]
    assert len(lines) == 1 and "not cached" in lines[0]


def test_the_cache_is_not_written_into_the_package(tmp_path):
    """Without NUMBA_CACHE_DIR the cache goes to the user's cache folder, not the package's."""
    (tmp_path / "probe_mod.py").write_text(MODULE)
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "xdg")}
    env.pop("NUMBA_CACHE_DIR", None)
    result = subprocess.run(
        [sys.executable, "-c", RUN, str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert result.stdout.strip() == "21", result.stderr
    folder = tmp_path / "xdg" / "priorlab" / "numba"
    assert [p.name for p in folder.iterdir()] == [f"src-{source_digest()}"]
    assert list(folder.rglob("probe_mod.triple*.nbi"))
    assert not list(tmp_path.glob("__pycache__/*.nbi"))


@pytest.mark.parametrize("value", [np.float64(2.0), 2])
def test_compiled_accepts_numpy_and_python_scalars(value):
    """The twin is an ordinary numba dispatcher."""
    assert compiled(_add)(value, 1.0) == 3.0


def test_the_source_digest_changes_with_any_source_file(tmp_path, monkeypatch):
    """Editing any priorlab file moves the cache to a new folder (numba checks only its own)."""
    import priorlab.jit as jit

    root = tmp_path / "priorlab"
    root.mkdir()
    (root / "jit.py").write_text("x")
    (root / "learners.py").write_text("def f(): return 1\n")
    monkeypatch.setattr(jit, "__file__", str(root / "jit.py"))
    before = jit.source_digest()
    (root / "learners.py").write_text("def f(): return 22\n")  # another size: mtimes may tie
    assert jit.source_digest() != before


#: numpy functions whose float64 result may differ in the last bit from the C library's on some
#: CPUs (numpy's own SIMD code, SVML on AVX-512) or that add in an order of their own.
_NUMPY_MATH = {
    "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "power", "float_power", "sqrt",
    "cbrt", "sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "hypot", "sinh",
    "cosh", "tanh", "dot", "matmul", "sum", "mean", "prod",
}  # fmt: skip


def test_every_compiled_twin_uses_the_c_librarys_math_not_numpys():
    """No function that runs in both forms computes with numpy's math or ``**`` (issue 27).

    A twin made by :func:`priorlab.jit.compiled` runs as plain Python in the readable loops
    and compiled in the kernels. Compiled, ``np.exp`` or ``x ** y`` is the C library's scalar
    function; in plain Python on numpy values it is numpy's ufunc, which on a CPU with AVX-512
    rounds differently: the two forms would then differ on such machines only. ``math.*`` is the
    C library's in both forms. Every kernel is imported, so every twin is made and read here.
    """
    import dis
    import importlib

    from priorlab import jit

    for name in ("mdp", "divergence", "gridworld", "tag"):
        importlib.import_module(f"priorlab.experiments.{name}.kernel")
    from priorlab.ecm import AdaptiveMixture, Mixture
    from priorlab.ecm.rivals import PolicyReuse, ProductMixture, RollIn
    from priorlab.ecm.state_weights import StateMixture
    from priorlab.experiments.gridworld.kernel import kernel_for

    for ecm in (Mixture, AdaptiveMixture, PolicyReuse, RollIn, ProductMixture, StateMixture):
        kernel_for(ecm)  # the loop with this ECM's hooks: every hook's twin is made
    assert len(jit._TWINS) >= 20  # every kernel's formulas
    found = []
    for twin in jit._TWINS.values():
        func = twin.py_func
        code = list(dis.get_instructions(func))
        for before, here in zip([None, *code], code, strict=False):
            if here.opname == "BINARY_OP" and here.argrepr in ("**", "**=", "@", "@="):
                found.append(f"{func.__qualname__}: {here.argrepr}")
            elif here.opname in ("LOAD_METHOD", "LOAD_ATTR") and here.argval in _NUMPY_MATH:
                if before is None or before.argval != "math":  # np.exp, or an array's .sum()
                    found.append(f"{func.__qualname__}: {before and before.argval}.{here.argval}")
    assert not found, found


def test_importing_jit_has_no_side_effects(tmp_path):
    """Importing priorlab.jit prints nothing and leaves numba's cache folder as it was."""
    script = (
        "import numba, sys; before = numba.config.CACHE_DIR; import priorlab.jit as j; "
        "assert numba.config.CACHE_DIR == before, numba.config.CACHE_DIR; "
        "assert j.cache_dir.cache_info().currsize == 0; "
        "f = j.njit(cache=False)(lambda x: x + 1); print(f(1)); "
        "assert numba.config.CACHE_DIR == str(j.cache_dir())"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": "", "XDG_CACHE_HOME": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR")
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=300
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "2" and "priorlab:" not in result.stderr


def test_the_private_numba_hooks_of_the_cache_guard_are_there():
    """numba's private ``_cache.load_overload`` and ``_cache._cache_file`` still exist.

    :func:`priorlab.jit._discard_unreadable_cache` wraps them (numba has no public way to treat
    an unreadable cache file as absent). They were checked on the numba pinned in
    constraints.txt; a numba without them fails here, not silently in a student's kernel.
    """
    import numba

    pinned = next(
        line.split("==")[1].strip()
        for line in (Path(__file__).parents[1] / "constraints.txt").read_text().splitlines()
        if line.startswith("numba==")
    )
    assert numba.__version__ == pinned
    dispatcher = numba.njit(cache=True)(lambda x: x)
    cache = dispatcher._cache
    assert callable(cache.load_overload) and callable(cache._cache_file.flush)
