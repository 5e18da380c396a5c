"""Shared test fixtures."""

import re
from collections.abc import Callable
from pathlib import Path

import pytest

SOLUTIONS = Path(__file__).resolve().parent.parent / "notebooks" / "solutions"


def load_solutions(number: str) -> dict:
    """Run the Python blocks of ``notebooks/solutions/NN-solutions.md`` and return their names.

    Args:
        number: The notebook's two-digit number, e.g. ``"01"``.

    Returns:
        The namespace the reference solutions define (``answer_1``, ...).
    """
    text = (SOLUTIONS / f"{number}-solutions.md").read_text(encoding="utf-8")
    namespace: dict = {}
    for block in re.findall(r"```python\n(.*?)```", text, flags=re.S):
        exec(block, namespace)  # the solutions file is ours, not user input
    return namespace


@pytest.fixture
def solutions() -> Callable[[str], dict]:
    """The reference solutions of a notebook: ``solutions("01")["answer_1"]``."""
    return load_solutions
