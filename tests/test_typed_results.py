"""No measured result is a string literal in ``priorlab/`` (issue 23 D).

A sentence that states a run's number must be filled from that run (or from a results file a
named command writes, like ``data/tag-supplement.json``). This test reads every string literal
of the package with ``ast`` (docstrings excepted: they document) and fails on a number that
looks measured: a decimal with two or more decimals, or a count "k of n". The few such numbers
that are settings, not results, are listed with why.
"""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "priorlab"

#: A measured-looking number: ``0.107``, ``1.52``, ``18 of 20``.
MEASURED = re.compile(r"(?<![\w.])\d+\.\d{2,}|\b\d+ of \d+\b")

#: Numbers in string literals that are settings: ``{number: why}``.
SETTINGS = {
    "0.001": "a checker's stated precision (nb01, nb02)",
    "0.99": "the discount of Baird's counterexample, drawn on its figure",
    "0.01": "the step of the beta sweep near its threshold",
    "0.05": "a candidate step size of the tag game's tuning",
}


def _docstrings(tree: ast.AST) -> set[int]:
    """The ids of the string constants that are docstrings.

    Those of modules, classes and functions, and attribute docstrings (a string statement
    right after an assignment).
    """
    out = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if not isinstance(body, list):
            continue
        for i, stmt in enumerate(body):
            is_string = (
                isinstance(stmt, ast.Expr)
                and isinstance(stmt.value, ast.Constant)
                and isinstance(stmt.value.value, str)
            )
            if is_string and (i == 0 or isinstance(body[i - 1], ast.Assign | ast.AnnAssign)):
                out.add(id(stmt.value))
    return out


def _measured_literals() -> list[str]:
    found = []
    for path in sorted(ROOT.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        docs = _docstrings(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                if id(node) in docs:
                    continue
                for token in MEASURED.findall(node.value):
                    if token not in SETTINGS:
                        found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {token}")
    return found


def test_no_measured_result_is_a_string_literal():
    """Every measured-looking number in a string literal is a listed setting."""
    assert _measured_literals() == []


def test_the_scan_finds_a_typed_in_result(tmp_path, monkeypatch):
    """A report line with a typed-in P(score) is found (the scan can fail)."""
    fake = tmp_path / "priorlab"
    fake.mkdir()
    (fake / "report.py").write_text(
        '"""Doc 0.505."""\n\nTEXT = "gave 0.333 vs 0.505, better in 18 of 20"\n'
    )
    monkeypatch.setitem(globals(), "ROOT", fake)
    assert _measured_literals() == [
        "report.py:3: 0.333",
        "report.py:3: 0.505",
        "report.py:3: 18 of 20",
    ]
