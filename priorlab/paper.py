"""The paper's own reported numbers, read from ``data/paper.json`` (written down once)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

__all__ = ["data_dir", "paper_facts", "format_fact"]


def data_dir() -> Path:
    """The repository's ``data/`` folder (beside the package; install with ``pip install -e``).

    Raises:
        FileNotFoundError: If the folder is not there (the package was installed without it).
    """
    path = Path(__file__).resolve().parent.parent / "data"
    if not path.is_dir():
        raise FileNotFoundError(
            f"priorlab's data folder is missing at {path}; install from a clone with "
            "'pip install -e .'"
        )
    return path


@cache
def _load() -> dict[str, Any]:
    with open(data_dir() / "paper.json", encoding="utf-8") as f:
        return json.load(f)


def paper_facts(section: str | None = None) -> dict[str, Any]:
    """The paper's reported numbers.

    Args:
        section: ``"mdp"``, ``"tag"`` or ``"gridworld"`` for one experiment's numbers, or
            ``None`` for the whole file.

    Returns:
        A fresh copy of the numbers (safe to modify).

    Raises:
        ValueError: If ``section`` is unknown.
    """
    facts = _load()
    if section is None:
        return json.loads(json.dumps(facts))
    if section not in facts or not isinstance(facts[section], dict):
        known = sorted(k for k, v in facts.items() if isinstance(v, dict))
        raise ValueError(f"unknown section {section!r}; expected one of {known}")
    return json.loads(json.dumps(facts[section]))


def format_fact(fact: dict[str, Any]) -> str:
    """Render ``{"value": 2500, "relation": "<"}`` as ``"< 2,500"`` (``"="`` is left out)."""
    value = fact["value"]
    text = f"{value:,}" if isinstance(value, int) else f"{value:g}"
    relation = fact.get("relation", "=")
    return text if relation == "=" else f"{relation} {text}"
