"""The library's layers: every import points down (or sideways), never up, and no cycle.

Every module's imports are read with ``ast``, those inside functions included (an import
hidden in a function is still an arrow a reader must follow). The order, bottom to top:

0. ``checks``, ``sampling``, ``io``, ``paper``, ``stats``, ``jit``, ``stopping``, ``threads``,
   ``memo``, ``mdp``, ``prose``, ``cluster`` (and the package helper ``_lazy``): arrays, files,
   numbers, sentences, signals, threads, memos and clusters, knowing nothing of agents;
1. ``envs``; 2. ``learners``; 3. ``skills``; 4. ``ecm``; 5. ``agent``; 6. ``experiments``;
7. the faces: ``cli``, ``report``, ``widgets``, ``plotting``, ``exercises``, ``narration``,
   ``course``, ``notebooks``, ``warmup``, ``__main__`` and the package ``priorlab`` itself (its
   ``__init__``).

A module may import its own layer or any layer below; the import graph has no cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "priorlab"

LAYERS: tuple[tuple[str, ...], ...] = (
    (
        "_lazy",
        "checks",
        "sampling",
        "io",
        "paper",
        "stats",
        "jit",
        "stopping",
        "threads",
        "memo",
        "mdp",
        "prose",
        "cluster",
    ),
    ("envs",),
    ("learners",),
    ("skills",),
    ("ecm",),
    ("agent",),
    ("experiments",),
    (
        "cli",
        "report",
        "widgets",
        "plotting",
        "exercises",
        "narration",
        "course",
        "notebooks",
        "warmup",
        "__main__",
        "",
    ),
)

#: The largest a module may grow (lines), so that each stays one readable room.
MAX_LINES = 520


def _modules() -> dict[str, Path]:
    mods = {}
    for path in ROOT.rglob("*.py"):
        parts = ["priorlab", *path.relative_to(ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = path
    return mods


MODULES = _modules()


def _resolve(name: str) -> str:
    while name not in MODULES and "." in name:
        name = name.rsplit(".", 1)[0]
    return name


def imports_of(module: str) -> set[str]:
    """The priorlab modules that ``module`` imports, anywhere in its code."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {_resolve(a.name) for a in node.names if a.name.split(".")[0] == "priorlab"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source.split(".")[0] != "priorlab":
                continue
            for alias in node.names:
                full = f"{source}.{alias.name}"
                found.add(full if full in MODULES else _resolve(source))
    found.discard(module)
    return found


def layer_of(module: str) -> int:
    """The layer of a priorlab module (by its first name below ``priorlab``)."""
    top = module.split(".")[1] if "." in module else ""
    for rank, names in enumerate(LAYERS):
        if top in names:
            return rank
    raise AssertionError(f"{module} is in no layer; add it to LAYERS in {__file__}")


GRAPH = {m: imports_of(m) for m in sorted(MODULES)}


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module: str) -> None:
    """No module imports a layer above its own."""
    up = sorted(t for t in GRAPH[module] if layer_of(t) > layer_of(module))
    assert not up, f"{module} (layer {layer_of(module)}) imports a higher layer: {up}"


def test_no_import_cycle() -> None:
    """The import graph is acyclic (a package re-exporting its submodules aside)."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in sorted(GRAPH[m]):
            if t.startswith(m + "."):
                continue  # a package importing its own submodules to re-export them
            if state.get(t) == 1:
                cycle = stack[stack.index(t) :] + [t]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in GRAPH:
        if m not in state:
            visit(m)


@pytest.mark.parametrize(
    "kernel",
    sorted(m for m in MODULES if m.startswith("priorlab.experiments.") and m.endswith(".kernel")),
)
def test_kernel_imports_no_experiment(kernel: str) -> None:
    """An experiment's compiled loop imports nothing of its own experiment package."""
    package = kernel.rsplit(".", 1)[0]
    bad = sorted(t for t in GRAPH[kernel] if t == package or t.startswith(package + "."))
    assert not bad, f"{kernel} is the compiled loop only; it imports {bad}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_is_a_small_room(module: str) -> None:
    """No module is longer than :data:`MAX_LINES`."""
    lines = len(MODULES[module].read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{module} has {lines} lines (at most {MAX_LINES})"


def test_in_function_imports_are_seen(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An import inside a function body counts, as one at the top does."""
    path = tmp_path / "probe.py"
    path.write_text("def f():\n    from priorlab.experiments import tag\n    return tag\n")
    monkeypatch.setitem(MODULES, "priorlab.probe", path)
    assert imports_of("priorlab.probe") == {"priorlab.experiments.tag"}
