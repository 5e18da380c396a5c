"""priorlab as a wheel: what a non-editable install (Colab, a JupyterHub image) gets.

The wheel is built from this clone and installed by pip into a new virtual environment outside
it (``pip --python VENV install --no-deps``, so no registry is asked); that environment's own
``priorlab`` command and Python then run from another folder. The dependencies (numpy, numba,
...) come from the test's own environment through ``PYTHONPATH``: a path entry processes no
``.pth`` file, so the clone's editable install stays out of sight and nothing can be read from
the clone.
"""

import ast
import json
import os
import subprocess
import sys
import sysconfig
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_listed_packages_are_the_package_folders():
    """pyproject.toml lists every package (discovery cannot see priorlab.data), and no other."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(config["tool"]["setuptools"]["packages"])
    folders = {
        ".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "priorlab").rglob("__init__.py")
    }
    assert listed == folders | {"priorlab.data"}


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel, built from the clone, and a new venv outside it with the wheel installed."""
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(out), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (wheel,) = out.glob("priorlab-*.whl")
    venv = tmp_path_factory.mktemp("venv")
    subprocess.run(
        [sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, capture_output=True
    )
    python = venv / "bin" / "python"
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps"]
        + ["--no-index", str(wheel)],
        check=True,
        capture_output=True,
    )
    return wheel, venv


def _run(venv, cwd, *args, command="python"):
    deps = sysconfig.get_paths()["purelib"]
    env = dict(os.environ, PYTHONPATH=deps, NUMBA_CACHE_DIR=str(cwd / "numba-cache"))
    return subprocess.run(
        [str(venv / "bin" / command), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_wheel_holds_the_data(installed):
    """paper.json and every map are inside the wheel, under priorlab/data/."""
    wheel, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    maps = {f"priorlab/data/maps/{p.name}" for p in (ROOT / "data" / "maps").glob("*.txt")}
    assert "priorlab/data/paper.json" in names and maps <= names


def _notebook_imports():
    lines = set()
    for path in sorted((ROOT / "notebooks").glob("[0-9][0-9]-*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] != "code":
                continue
            source = "".join(cell["source"])
            try:
                tree = ast.parse(source)
            except SyntaxError:
                continue
            for node in tree.body:
                if isinstance(node, ast.Import | ast.ImportFrom):
                    lines.add(ast.unparse(node))
    return sorted(lines)


def test_wheel_runs_reproduce_and_the_notebook_imports(installed, tmp_path):
    """From another folder: the venv's package and ``priorlab`` command run; the imports work."""
    _, venv = installed
    probe = "import priorlab, priorlab.paper as p; print(priorlab.__file__); print(p.data_dir())"
    result = _run(venv, tmp_path, "-c", probe)
    assert result.returncode == 0, result.stderr
    package, data = result.stdout.split()
    assert Path(package).is_relative_to(venv) and Path(data).is_relative_to(venv)
    out = tmp_path / "out"
    args = ("reproduce", "gridworld", "--runs", "1", "--out", str(out))
    result = _run(venv, tmp_path, *args, command="priorlab")
    assert result.returncode == 0, result.stderr
    assert json.loads((out / "gridworld" / "summary.json").read_text())["seed"] == 0
    imports = "\n".join(_notebook_imports())
    result = _run(venv, tmp_path, "-c", imports + "\nimport priorlab; print(priorlab.__file__)")
    assert result.returncode == 0, result.stderr
    assert Path(result.stdout.split()[-1]).is_relative_to(venv)


def test_a_read_only_install_caches_compiled_code_in_the_users_folder(installed, tmp_path):
    """A shared install whose package folder is read-only: the run caches in the user's folder.

    Without ``NUMBA_CACHE_DIR`` numba would cache next to the package's sources (and fail there
    with "no locator available" when they are read-only); priorlab's cache goes to
    ``$XDG_CACHE_HOME/priorlab/numba`` and nothing is added to the package folder. (As root the
    folder's mode does not stop a write, so the file listing before and after is what is checked.)
    """
    _, venv = installed
    (package,) = venv.glob("lib/python*/site-packages/priorlab")

    def files():  # byte-compiled .pyc files are Python's, made by pip at install time
        return sorted(str(p) for p in package.rglob("*") if p.suffix != ".pyc")

    before = files()
    modes = {p: p.stat().st_mode for p in [package, *package.rglob("*")]}
    for path in modes:
        path.chmod(modes[path] & ~0o222)
    env = dict(os.environ, PYTHONPATH=sysconfig.get_paths()["purelib"])
    env.pop("NUMBA_CACHE_DIR", None)
    env.update(XDG_CACHE_HOME=str(tmp_path / "xdg"), HOME=str(tmp_path / "home"))
    try:
        result = subprocess.run(
            [str(venv / "bin" / "priorlab"), "reproduce", "mdp", "--runs", "1"]
            + ["--out", str(tmp_path / "out")],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
    finally:
        for path, mode in modes.items():
            path.chmod(mode)
    assert result.returncode == 0, result.stderr
    assert "not cached" not in result.stderr
    assert files() == before
    assert list((tmp_path / "xdg" / "priorlab" / "numba").rglob("*.nbi"))


def test_course_works_from_the_wheel_with_source(installed, tmp_path):
    """Outside the clone the instructor notebooks are not shipped: --source names them."""
    _, venv = installed
    result = _run(venv, tmp_path, "course", "solutions", "out", command="priorlab")
    assert result.returncode == 2 and "pass --source DIR" in result.stderr, result.stderr
    source = ROOT / "notebooks"
    result = _run(venv, tmp_path, "course", "solutions", "out", "--source", str(source),
                  command="priorlab")  # fmt: skip
    assert result.returncode == 0, result.stderr
    first = tmp_path / "out" / "01-mdp-basics.ipynb"
    result = _run(venv, tmp_path, "course", "grade", str(first), "--source", str(source),
                  "--sandbox", "none", command="priorlab")  # fmt: skip
    assert result.returncode == 0 and "8 / 8 points" in result.stdout, result.stderr


def _student_venv(tmp_path):
    """A new venv whose only packages are the test environment's (a .pth), not priorlab."""
    venv = tmp_path / "student-venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    (site,) = venv.glob("lib/python*/site-packages")
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv


def _student_env(cwd):
    """The environment of a student's session: the machine's pip settings, a cache of its own."""
    return dict(os.environ, NUMBA_CACHE_DIR=str(cwd / "numba"), PYTHONPATH="")


def test_the_documented_hub_line_installs_a_student_image(tmp_path):
    """README's hub line as written, then a student's JupyterLab starts without nbgrader.

    The line runs in a new venv whose dependencies are the test environment's (already
    there, so pip fetches only its build backend, from the machine's own index).
    """
    import re
    import shutil
    import time

    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    line = re.search(r"`(pip install -c priorlab/constraints.txt \./priorlab)`", readme).group(1)
    shutil.copytree(ROOT, tmp_path / "priorlab", ignore=shutil.ignore_patterns(".venv*", ".git"))
    venv = _student_venv(tmp_path)
    env = _student_env(tmp_path)
    result = subprocess.run(
        [str(venv / "bin" / "python"), "-m", *line.split(), "-q"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    probe = "import priorlab, sys; print(priorlab.__file__)"
    out = subprocess.run([str(venv / "bin" / "python"), "-c", probe], cwd=tmp_path, env=env,
                         capture_output=True, text=True)  # fmt: skip
    assert str(venv) in out.stdout, out
    server = subprocess.Popen(
        [str(venv / "bin" / "python"), "-m", "jupyterlab", "--no-browser", "--port=0",
         f"--ServerApp.root_dir={tmp_path}", "--IdentityProvider.token=x", "--allow-root"],
        cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    log = ""
    try:
        deadline = time.monotonic() + 120
        while "is running at" not in log and time.monotonic() < deadline:
            log += server.stdout.readline()
    finally:
        server.terminate()
        server.wait(timeout=30)
    assert "is running at" in log, log[-2000:]
    assert "nbgrader" not in log.lower(), log[-2000:]


def test_the_colab_install_cell_installs_a_local_wheel(installed, tmp_path):
    """The hand-out's first cell, with a wheel on disk for the requirement, installs priorlab."""
    from priorlab.course.editions import install_cell

    wheel, _ = installed
    venv = _student_venv(tmp_path)
    source = install_cell(f"priorlab @ {wheel.as_uri()}").source
    result = subprocess.run([str(venv / "bin" / "python"), "-c", source], cwd=tmp_path,
                            env=_student_env(tmp_path), capture_output=True, text=True,
                            timeout=600)  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    probe = "import priorlab; print(priorlab.__file__)"
    out = subprocess.run([str(venv / "bin" / "python"), "-c", probe], cwd=tmp_path,
                         env=_student_env(tmp_path), capture_output=True, text=True)  # fmt: skip
    assert str(venv) in out.stdout, out
