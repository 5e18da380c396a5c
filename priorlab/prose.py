"""Computed prose: sentences about a run, filled from that run's numbers.

A notebook's conclusion or a report's paragraph that states a number, a comparison ("faster",
"smaller"), a count or a verdict is a template filled from the results, so that it stays true
when a student changes a setting. :class:`Prose` builds one such paragraph: every number goes
in through :meth:`Prose.num`, every comparison through :meth:`Prose.compare` and every verdict
through :meth:`Prose.verdict`, and each is recorded as a *claim* beside the text. In a notebook,
:meth:`Prose.show` displays the Markdown with its claims in the output's metadata
(``metadata["priorlab"]["claims"]``), where a test that reruns the notebook under other
settings checks each claim against the numbers it was made from.

Example::

    text = Prose()
    text.add(
        f"The skill-based agent needs {text.num(sba, '{:,.0f}')} steps, "
        f"{text.compare(sba, tra, 'more than', 'fewer than', 'as many as')} the tabula rasa "
        f"agent's {text.num(tra, '{:,.0f}')}."
    )
    text.show()
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

#: The key of the claims in a displayed output's metadata.
METADATA_KEY = "priorlab"


@dataclass(frozen=True)
class Claim:
    """One thing a sentence says about the run.

    Attributes:
        kind: ``"number"`` (a value printed), ``"compare"`` (``left`` against ``right``) or
            ``"verdict"`` (a yes/no statement).
        words: The words the text printed for it (the formatted number, the comparison's word
            or the verdict's sentence).
        left: The value (``"number"``), the left side (``"compare"``), or ``1.0``/``0.0`` for
            a verdict's truth.
        right: The right side of a comparison (``nan`` otherwise).
        relation: For a comparison: ``">"``, ``"<"`` or ``"=="`` (which of its words was
            printed); ``""`` otherwise.
        what: What the claim is about (a label tests look claims up by), or ``""``.
    """

    kind: str
    words: str
    left: float
    right: float = math.nan
    relation: str = ""
    what: str = ""

    def holds(self, tolerance: float = 0.0) -> bool:
        """Whether a comparison's relation holds for its two values (other kinds: ``True``).

        Args:
            tolerance: Values closer than this (relative to the larger) count as equal.

        Returns:
            Whether the printed word is the one the values call for.
        """
        if self.kind != "compare":
            return True
        return relation_of(self.left, self.right, tolerance) == self.relation


def relation_of(left: float, right: float, tolerance: float = 0.0) -> str:
    """``">"``, ``"<"`` or ``"=="``: how ``left`` compares with ``right``.

    Args:
        left: A number.
        right: A number.
        tolerance: Values closer than this fraction of the larger magnitude count as equal.

    Returns:
        The relation.

    Raises:
        ValueError: If a value is not a finite number, or ``tolerance`` is negative.
    """
    a, b = _finite(left, "left"), _finite(right, "right")
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance!r}")
    if abs(a - b) <= tolerance * max(abs(a), abs(b)):
        return "=="
    return ">" if a > b else "<"


def _finite(value: Any, name: str) -> float:
    if isinstance(value, str | bytes | bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


@dataclass
class Prose:
    """A paragraph of Markdown built from a run's numbers, with the claims it makes.

    Attributes:
        parts: The text added so far, in order.
        claims: What the text says, in order (see :class:`Claim`).
    """

    parts: list[str] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)

    def add(self, text: str) -> Prose:
        """Append ``text`` (built with the methods below) to the paragraph.

        Args:
            text: Markdown.

        Returns:
            This paragraph, so that calls chain.
        """
        self.parts.append(str(text))
        return self

    def num(self, value: Any, fmt: str = "{:,.0f}", what: str = "") -> str:
        """``value`` formatted with ``fmt``, recorded as a number the text states.

        Args:
            value: A finite number of the run.
            fmt: A ``str.format`` template with one field (``"{:,.0f}"``, ``"{:.2f}x"``).
            what: A label for the claim.

        Returns:
            The formatted number.

        Raises:
            ValueError: If ``value`` is not a finite number.
        """
        number = _finite(value, what or "value")
        words = fmt.format(int(value) if isinstance(value, numbers.Integral) else number)
        self.claims.append(Claim("number", words, number, what=what))
        return words

    def compare(
        self,
        left: Any,
        right: Any,
        more: str,
        less: str,
        same: str,
        what: str = "",
        tolerance: float = 0.0,
    ) -> str:
        """The word for how ``left`` compares with ``right``, recorded as a claim.

        Args:
            left: A finite number of the run.
            right: A finite number of the run.
            more: The words if ``left > right`` (``"faster than"``, ``"more than"``).
            less: The words if ``left < right``.
            same: The words if they are equal (within ``tolerance``).
            what: A label for the claim.
            tolerance: Values closer than this fraction of the larger count as equal.

        Returns:
            ``more``, ``less`` or ``same``.
        """
        relation = relation_of(left, right, tolerance)
        words = {">": more, "<": less, "==": same}[relation]
        self.claims.append(Claim("compare", words, float(left), float(right), relation, what=what))
        return words

    def verdict(self, truth: Any, yes: str, no: str, what: str = "") -> str:
        """``yes`` if ``truth`` else ``no``, recorded as a claim.

        Args:
            truth: Whether the statement holds in the run (a bool or a numpy bool).
            yes: The words when it holds.
            no: The words when it does not.
            what: A label for the claim.

        Returns:
            The words printed.

        Raises:
            ValueError: If ``truth`` is not a boolean.
        """
        if not isinstance(truth, bool | np.bool_):
            raise ValueError(f"truth must be a boolean, got {truth!r}")
        flag = bool(truth)
        words = yes if flag else no
        self.claims.append(Claim("verdict", words, float(flag), what=what))
        return words

    @property
    def markdown(self) -> str:
        """The paragraph's Markdown: the parts joined."""
        return "".join(self.parts)

    def metadata(self) -> dict[str, Any]:
        """The output metadata that carries the claims (see the module docstring).

        Returns:
            ``{"priorlab": {"claims": [...]}}``, each claim a dict of :class:`Claim`'s fields.
        """
        claims = [{k: _json_number(v) for k, v in asdict(c).items()} for c in self.claims]
        return {METADATA_KEY: {"claims": claims}}

    def show(self) -> None:
        """Display the paragraph as Markdown in a notebook, its claims in the metadata."""
        from IPython.display import Markdown, display

        display(Markdown(self.markdown), metadata=self.metadata())


def _json_number(value: Any) -> Any:
    """A JSON-safe value: ``nan`` as ``None``."""
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def claims_from_metadata(metadata: dict[str, Any]) -> list[Claim]:
    """The claims a displayed output carries (the inverse of :meth:`Prose.metadata`).

    Args:
        metadata: An output's ``metadata``.

    Returns:
        Its claims; ``[]`` if it carries none.
    """
    raw = metadata.get(METADATA_KEY, {}).get("claims", [])
    out = []
    for item in raw:
        fields = {k: (math.nan if v is None else v) for k, v in item.items()}
        out.append(Claim(**fields))
    return out
