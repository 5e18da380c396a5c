"""nbgrader out of the box: ``priorlab course nbgrader DIR`` lays out a real nbgrader course.

The instructor notebooks are already in nbgrader's cell format; what a course needs beside
them is its layout and a configuration that fits these notebooks (:data:`CONFIG`):

* ``DIR/source/NN-name/NN-name.ipynb``: one assignment per notebook, named after the file;
* ``DIR/nbgrader_config.py``: the cell timeout these notebooks need, the ``# YOUR CODE HERE``
  stub (nbgrader's own ``raise NotImplementedError()`` would stop Run All at the first
  exercise of the release), the course's name, and a first preprocessor that leaves the
  cells tagged ``solution-only`` out of the release
  (:class:`~priorlab.course.solution_only.DropSolutionOnly`).

Then nbgrader's own ``generate_assignment``, ``autograde``, ``generate_feedback`` and ``export``
work as they come. Under nbgrader the student's kernel decides (its hidden tests), so variants,
the sandbox and the grader-side verdict are ``priorlab course grade``'s, not nbgrader's; the
checkers know when nbgrader runs them (``NBGRADER_EXECUTION``): ``nbgrader validate`` fails a
notebook with a wrong or missing answer, and a prediction is decided at once.
"""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from pathlib import Path

from priorlab.course.editions import STUB

__all__ = ["CELL_TIMEOUT", "CONFIG", "write_course"]

#: Seconds nbgrader gives one cell. The slowest cell of the six notebooks takes 21.7 s on a
#: loaded 2-core machine with an empty numba cache (``python benchmarks/cells.py --load 1
#: --cold``); nbgrader's default of 30 s lost three of 06's cells to timeouts on such a machine.
CELL_TIMEOUT = 240

#: The ``nbgrader_config.py`` of the course.
CONFIG = f'''"""The nbgrader configuration of the priorlab course (priorlab course nbgrader)."""

c = get_config()  # noqa: F821 (nbgrader defines it)

c.CourseDirectory.course_id = "priorlab"
# One cell may run {CELL_TIMEOUT} s: the slowest cell of the six notebooks takes 22 s on a loaded
# 2-core machine (nbgrader's default, 30 s, is too short there).
c.Execute.timeout = {CELL_TIMEOUT}
# The stub the student edition gets: a comment, so that Run All goes through and every check
# cell prints its hint (nbgrader's own stub raises NotImplementedError and stops Run All).
c.ClearSolutions.code_stub = {{"python": {STUB!r}}}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
# Text that answers a question (cells tagged "solution-only") stays out of the release.
from nbgrader.converters import GenerateAssignment  # noqa: E402
from priorlab.course.solution_only import DropSolutionOnly  # noqa: E402

c.GenerateAssignment.preprocessors = [
    DropSolutionOnly,
    *GenerateAssignment.class_traits()["preprocessors"].default(),
]
'''


def write_course(out_dir: Path, instructors: Sequence[Path], force: bool = False) -> list[Path]:
    """Write the nbgrader course of :data:`CONFIG` and the notebooks (see the module docstring).

    Args:
        out_dir: The course folder (created if missing).
        instructors: The instructor notebooks.
        force: Overwrite files already there.

    Returns:
        The files written.

    Raises:
        ValueError: If a file is already there (without ``force``), or ``out_dir`` cannot be
            written.
    """
    from priorlab.io import check_output_file, check_output_folder, ensure_dir, write_text

    out_dir = check_output_folder(Path(out_dir), "nbgrader")
    targets = [out_dir / "nbgrader_config.py"] + [
        out_dir / "source" / Path(p).stem / Path(p).name for p in instructors
    ]
    for target in targets:
        if target.exists() and not force:
            raise ValueError(f"{target} exists; pass --force to overwrite")
    written = []
    for target in targets:
        ensure_dir(target.parent)
        check_output_file(target, "nbgrader")
    written.append(write_text(targets[0], CONFIG))
    for path, target in zip(instructors, targets[1:], strict=True):
        shutil.copyfile(path, target)
        written.append(target)
    return written
