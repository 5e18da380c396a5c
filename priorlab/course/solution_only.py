"""nbgrader's preprocessor that leaves the solution-only cells out of a release.

``priorlab course nbgrader`` puts it first in ``GenerateAssignment.preprocessors``, so that
nbgrader's own release is the student edition of :func:`priorlab.course.editions.student_edition`
in this respect too: no cell tagged :data:`~priorlab.course.editions.SOLUTION_ONLY`.
"""

from __future__ import annotations

from typing import Any

from nbconvert.preprocessors import Preprocessor
from traitlets import Bool

from priorlab.course.editions import drop_solution_only


class DropSolutionOnly(Preprocessor):
    """Remove the cells tagged ``solution-only`` (text that answers a question).

    Enabled by default (nbconvert's preprocessors are off unless enabled).
    """

    enabled = Bool(True).tag(config=True)

    def preprocess(self, nb: Any, resources: dict) -> tuple[Any, dict]:
        """Remove the tagged cells.

        Args:
            nb: The notebook.
            resources: nbconvert's resources (passed through).

        Returns:
            The notebook without them, and the resources.
        """
        return drop_solution_only(nb), resources
