"""Predictions that cannot be brute-forced: recorded first, told right or wrong with the run.

A "predict, then run" question asks for a guess before the experiment that answers it. Its check
cell, run before that experiment, records the prediction and says nothing of right or wrong; the
verdict appears with the experiment's result (:func:`reveal`, called by the experiment's cell),
on the prediction as it was recorded before the experiment first ran in this kernel. Trying each
option in the check cell therefore tells a student nothing the experiment would not.

The record is this kernel's: a restarted kernel starts a new one. The grader runs each notebook
top to bottom in a fresh kernel, so the value it reads at the check cell is the prediction made
before the experiment ran there; and by the course's setting it either grades it right or wrong
(``"recorded"``) or gives a valid prediction its points for being made (``"made"``;
:data:`MODES`). Under nbgrader's own pipeline (``NBGRADER_EXECUTION`` set, the student's kernel
deciding) the check decides at once, as nbgrader needs.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

__all__ = ["MODES", "PredictionBook", "BOOK", "nbgrader_running"]

#: How the grader scores a prediction: right or wrong, or for being made.
MODES = ("recorded", "made")


@dataclass
class PredictionBook:
    """The predictions this kernel recorded, and the experiments it has run.

    Attributes:
        recorded: ``(checker module, question, variant) -> the prediction``, the last one
            recorded before the experiment ran.
        ran: The questions whose experiment has run.
    """

    recorded: dict[tuple[str, str, Any], Any] = field(default_factory=dict)
    ran: set[tuple[str, str, Any]] = field(default_factory=set)

    def record(self, key: tuple[str, str, Any], value: Any) -> None:
        """Record ``value`` as the prediction of ``key``, unless its experiment has run."""
        if key not in self.ran:
            self.recorded[key] = value

    def mark_ran(self, key: tuple[str, str, Any]) -> None:
        """The experiment of ``key`` has run: later predictions no longer count."""
        self.ran.add(key)


#: This kernel's book (one per Python process: a notebook's session).
BOOK = PredictionBook()


def nbgrader_running() -> bool:
    """Whether nbgrader runs this kernel (``nbgrader validate`` or ``autograde``)."""
    return bool(os.environ.get("NBGRADER_EXECUTION"))
