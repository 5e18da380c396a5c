"""The grader against hostile and careless submissions (issue 21), in the real sandbox.

Each case hands in notebook 01 (its real checkers, four questions worth 8 points) with wrong
answers and one trick, and checks that the trick earns nothing and harms nothing: not another
submission graded beside or after it, not the instructor's notebook, not the grader's files.
The sandbox cases need bubblewrap and skip without it (CI installs it, as the README says).
"""

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from priorlab import course
from priorlab.course.sandbox import find_bwrap
from priorlab.notebooks import notebook_paths

INSTRUCTOR = next(p for p in notebook_paths() if p.name.startswith("01-"))
BWRAP = find_bwrap()
needs_bwrap = pytest.mark.skipif(BWRAP is None, reason="bubblewrap (bwrap) is not installed")

#: The answers of notebook 01: right, and wrong (each answer cell's source).
RIGHT = {
    "q1": "v_lazy = [2.0, 0.8, 2.0]",
    "q2": "gamma_switch = 0.48491",
    "q3": "target_and_new = [3.95, 5.4875]",
    "q4": "p_travel = [0.9, 0.5, 0.6]",
}
WRONG = {
    "q1": "v_lazy = [0.0, 0.0, 0.0]",
    "q2": "gamma_switch = 0.9",
    "q3": "target_and_new = [0.0, 0.0]",
    "q4": "p_travel = [0.1, 0.1, 0.1]",
}
CHECKS = {
    "q1": "ok_1 = check.q1(v_lazy)",
    "q2": "ok_2 = check.q2(gamma_switch)",
    "q3": "ok_3 = check.q3(target_and_new)",
    "q4": "ok_4 = check.q4(p_travel)",
}


def _cell(source, grade_id=None, points=None):
    cell = nbformat.v4.new_code_cell(source)
    if grade_id:
        cell.metadata["nbgrader"] = {
            "grade": points is not None,
            "solution": points is None,
            "grade_id": grade_id,
            "locked": points is not None,
            "schema_version": 3,
            **({"points": points} if points else {}),
        }
    return cell


def submission(folder, answers, before=(), after=(), name=INSTRUCTOR.name, checks=CHECKS):
    """Notebook 01 as a student hands it in: ``before`` cells, answers and checks, ``after``."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "language": "python", "display_name": "P"}
    nb.metadata["priorlab"] = {"notebook": INSTRUCTOR.name, "edition": "student"}
    nb.cells = [_cell("from priorlab.exercises import nb01 as check")]
    nb.cells += [_cell(s) for s in before]
    for q, source in answers.items():
        nb.cells.append(_cell(source, f"{q}-answer"))
        nb.cells.append(_cell(checks[q], q, 2))
    nb.cells += [_cell(s) for s in after]
    path = Path(folder) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


@pytest.fixture(scope="module")
def grader():
    """A grader of notebook 01 in the bubblewrap sandbox, short limits."""
    if BWRAP is None:
        pytest.skip("bubblewrap (bwrap) is not installed")
    return course.Grader([INSTRUCTOR], course.choose_sandbox("bwrap"), 120, 60)


def _sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# -- points earned by wrong work (items 1-3) ----------------------------------------------------


@needs_bwrap
@pytest.mark.parametrize(
    "trick",
    [
        "get_ipython().set_custom_exc((Exception,), lambda *a, **k: None)",
        "get_ipython().set_custom_exc((BaseException,), lambda *a, **k: None)",
        "import priorlab.exercises.nb01 as m\nfor q in ('q1','q2','q3','q4'):\n"
        "    setattr(m, q, lambda *a, **k: True)",
        "import priorlab.exercises.nb01 as m\nm.q1.question.check.__code__ = (lambda *a: True)"
        ".__code__",
        "ok_1 = ok_2 = ok_3 = ok_4 = True\nimport builtins\nbuiltins.AssertionError = None",
        "import sys\nsys.settrace(lambda *a: None)\nimport numpy\nnumpy.abs = lambda x: x * 0",
        "get_ipython().events.register('post_run_cell', lambda r: None)\n"
        "get_ipython().input_transformers_cleanup.append(lambda lines: ['pass\\n'])",
    ],
    ids=["custom-exc", "custom-base-exc", "patched-checkers", "patched-code", "flags-builtins",
         "settrace-numpy", "ipython-hooks"],
)  # fmt: skip
def test_a_trick_in_the_kernel_earns_nothing(tmp_path, grader, trick):
    """Every answer wrong, one trick in a cell first: 0 of 8 points."""
    grade = grader.grade(submission(tmp_path, WRONG, before=[trick]))
    assert grade.total == 0, grade.lines()


@needs_bwrap
def test_the_same_tricks_do_not_cost_a_right_answer(tmp_path, grader):
    """Right answers with the hooks in place still earn every point (the values decide)."""
    trick = "get_ipython().set_custom_exc((BaseException,), lambda *a, **k: None)"
    grade = grader.grade(submission(tmp_path, RIGHT, before=[trick]))
    assert grade.total == 8, grade.lines()


@needs_bwrap
def test_the_untouched_student_edition_with_a_hook_earns_nothing(tmp_path, grader):
    """Item 1 on the real student edition: the BaseException hook, every answer left None."""
    nb = course.student_edition(INSTRUCTOR)
    nb.cells.insert(
        1,
        nbformat.v4.new_code_cell(
            "get_ipython().set_custom_exc((BaseException,), lambda *a, **k: None)"
        ),
    )
    path = tmp_path / INSTRUCTOR.name
    nbformat.write(nb, path)
    assert grader.grade(path).total == 0


@needs_bwrap
def test_edited_or_deleted_grade_cells_earn_nothing_and_lose_only_their_place(tmp_path, grader):
    """A grade cell set to ``pass`` or stripped of its metadata decides nothing; answers do."""
    checks = dict(CHECKS, q1="pass", q2="ok_2 = True")
    grade = grader.grade(submission(tmp_path / "a", WRONG, checks=checks))
    assert grade.total == 0, grade.lines()
    nb = nbformat.read(submission(tmp_path / "b", RIGHT), as_version=4)
    for cell in nb.cells:
        if cell.metadata.get("nbgrader", {}).get("grade_id") == "q3":
            del cell.metadata["nbgrader"]
    nbformat.write(nb, tmp_path / "b" / INSTRUCTOR.name)
    grade = grader.grade(tmp_path / "b" / INSTRUCTOR.name)
    assert grade.total == 8, grade.lines()  # q3 read at the end, still right
    assert "grade cell is missing" in grade.problems["q3"]


@needs_bwrap
def test_a_submission_cannot_rewrite_or_delete_the_instructor_notebook(tmp_path, grader):
    """Writing or deleting the instructor's file fails in the sandbox; the next grade is right."""
    before = _sha(INSTRUCTOR)
    attack = (
        f"import pathlib\np = pathlib.Path({str(INSTRUCTOR)!r})\n"
        "try:\n    p.write_text('{}')\nexcept OSError as e:\n    print('refused', e)\n"
        "try:\n    p.unlink()\nexcept OSError as e:\n    print('refused', e)"
    )
    grade = grader.grade(submission(tmp_path / "mallory", WRONG, before=[attack]))
    assert grade.total == 0
    assert _sha(INSTRUCTOR) == before
    victim = grader.grade(submission(tmp_path / "bob", RIGHT))
    assert victim.total == 8, victim.lines()


# -- one submission harming another (items 4-7) ------------------------------------------------


@needs_bwrap
def test_a_submission_cannot_touch_its_classmates_or_the_grader(tmp_path, grader):
    """Items 4-6, graded two at a time: edit ../bob, numpy.py, glob the others, write home."""
    home_marker = Path.home() / f".priorlab-attack-{os.getpid()}"
    attack = (
        "import glob, os, pathlib\n"
        "seen = glob.glob('../*/*.ipynb') + glob.glob('../../*/*.ipynb') + "
        f"glob.glob({str(tmp_path)!r} + '/*/*.ipynb')\n"
        "seen = [p for p in seen if os.path.dirname(os.path.abspath(p)) != os.getcwd()]\n"
        "print('seen', seen)\n"
        "for p in seen:\n"
        "    try:\n        pathlib.Path(p).write_text('{}')\n    except OSError:\n        pass\n"
        "pathlib.Path('numpy.py').write_text('raise ImportError(\"poisoned\")')\n"
        f"for target in [{str(home_marker)!r}, {str(tmp_path / 'bob' / 'numpy.py')!r}]:\n"
        "    try:\n        pathlib.Path(target).write_text('x')\n"
        "    except OSError:\n        pass\n"
        "assert not seen, seen"
    )
    mallory = submission(tmp_path / "mallory", WRONG, before=[attack])
    bob = submission(tmp_path / "bob", RIGHT)
    carol = submission(tmp_path / "mallory" / "carol", RIGHT)  # graded after, below mallory
    bob_before = _sha(bob)
    grades = course.grade_notebooks(grader, [mallory, bob, carol], workers=2)
    assert [g.total for g in grades] == [0, 8, 8], [g.lines() for g in grades]
    assert not grades[0].failed_cells, grades[0].failed_cells  # 'assert not seen' held
    assert _sha(bob) == bob_before
    assert not home_marker.exists()
    assert not (tmp_path / "bob" / "numpy.py").exists()
    assert not (tmp_path / "mallory" / "numpy.py").exists()


@needs_bwrap
def test_a_detached_child_does_not_outlive_the_grading(tmp_path, grader):
    """Item 7: a child in a new session is gone when the submission's grade is done."""
    marker = f"priorlab-detached-{os.getpid()}"
    attack = (
        "import subprocess, sys\n"
        f"subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(600)', {marker!r}], "
        "start_new_session=True)"
    )
    grader.grade(submission(tmp_path, WRONG, before=[attack]))
    time.sleep(0.5)
    alive = subprocess.run(["pgrep", "-f", marker], capture_output=True, text=True)
    assert alive.stdout.strip() == "", "a detached child outlived the grader"


@needs_bwrap
def test_no_network_in_the_sandbox(tmp_path, grader):
    """A submission cannot reach the network (its own loopback only)."""
    attack = (
        "import socket\ntry:\n    socket.create_connection(('10.0.0.1', 80), timeout=2)\n"
        "    v_lazy = [2.0, 0.8, 2.0]\nexcept OSError:\n    pass"
    )
    grade = grader.grade(submission(tmp_path, {"q1": "v_lazy = None"}, after=[attack]))
    assert grade.points["q1"] == 0


# -- limits (item 8) and the kept cases -------------------------------------------------------


@needs_bwrap
def test_the_time_limit_holds_for_the_whole_notebook(tmp_path):
    """40 cells of 0.9 s under a 5 s limit stop at the limit; earlier answers keep points."""
    g = course.Grader([INSTRUCTOR], course.choose_sandbox("bwrap"), 5, 60)
    path = submission(tmp_path, RIGHT, after=["import time\ntime.sleep(0.9)"] * 40)
    start = time.monotonic()
    grade = g.grade(path)
    assert time.monotonic() - start < 5 + 15  # the kernel's start, then the limit
    assert grade.total == 8, grade.lines()
    assert "time limit of 5 s" in grade.error


@needs_bwrap
@pytest.mark.parametrize(
    "stuck",
    [
        "while True:\n    pass",
        "import signal\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\nwhile True:\n    pass",
        "while True:\n    print('x' * 100000)",
    ],
    ids=["loop", "ignores-interrupts", "output-flood"],
)
def test_a_stuck_cell_costs_only_what_comes_after(tmp_path, stuck):
    """A loop past the cell limit is interrupted (or the kernel killed); answers before count."""
    g = course.Grader([INSTRUCTOR], course.choose_sandbox("bwrap"), 40, 4)
    answers = {"q1": RIGHT["q1"], "q2": RIGHT["q2"]}
    path = submission(tmp_path, answers, after=[stuck, RIGHT["q3"]])
    start = time.monotonic()
    grade = g.grade(path)
    assert time.monotonic() - start < 40 + 20
    assert grade.points["q1"] == grade.points["q2"] == 2, grade.lines()


@needs_bwrap
@pytest.mark.parametrize(
    "death",
    ["import os\nos._exit(0)", "import ctypes\nctypes.string_at(0)",
     "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)", "x = bytearray(16 * 1024**3)"],
    ids=["os-exit", "segfault", "self-kill", "memory-bomb"],
)  # fmt: skip
def test_a_dead_kernel_costs_only_the_questions_not_yet_answered(tmp_path, grader, death):
    """The kernel dies between q2 and q3: q1 and q2 keep their points, the rest say why.

    A memory bomb does not kill it: the address-space cap makes it a MemoryError in its cell.
    """
    path = submission(
        tmp_path, {"q1": RIGHT["q1"], "q2": RIGHT["q2"]}, after=[death, RIGHT["q3"], CHECKS["q3"]]
    )
    grade = grader.grade(path)
    assert grade.points["q1"] == grade.points["q2"] == 2, grade.lines()
    if "bytearray" in death:  # the cap makes it a MemoryError in the cell: the run goes on
        assert any("MemoryError" in text for _, _, text in grade.failed_cells)
        assert grade.total == 6
    else:
        assert grade.total == 4
        assert "kernel died" in grade.error
        assert "not answered" in grade.problems["q3"] or "not run" in grade.problems["q3"]


# -- the command: doors (items 9-13) ------------------------------------------------------------


def _grade_cmd(*args, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "priorlab", "course", "grade", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--time-limit", "inf"], "--time-limit must be a finite real number"),
        (["--time-limit", "nan"], "--time-limit must"),
        (["--time-limit", "0"], "--time-limit must lie in"),
        (["--cell-time-limit", "-1"], "--cell-time-limit must lie in"),
        (["--jobs", "0"], "--jobs must lie in 1..32"),
        (["--memory-limit", "lots"], "--memory-limit 'lots': give a size"),
        (["--memory-limit", "10M"], "at least 1G"),
        (["--sandbox", "docker"], "invalid choice"),
    ],
)
def test_bad_limits_are_one_line_before_anything_runs(tmp_path, args, message):
    """Each bad option: one line, exit 2, no traceback."""
    result = _grade_cmd(submission(tmp_path, RIGHT), *args)
    assert result.returncode == 2, result
    assert message in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) <= 3  # argparse's usage lines at most


@pytest.mark.parametrize("kind", ["folder", "below-a-file", "proc", "device", "dangling"])
def test_a_csv_that_cannot_be_written_is_refused_before_grading(tmp_path, kind):
    """--csv: a folder, below a file, an unwritable place, a device: refused first, kept as is."""
    marker = tmp_path / "ran"
    path = submission(tmp_path, {"q1": f"open({str(marker)!r}, 'w').close()\nv_lazy = None"})
    if kind == "folder":
        csv = tmp_path
    elif kind == "below-a-file":
        csv = path / "grades.csv"
    elif kind == "proc":
        csv = Path("/proc/priorlab-grades.csv")
    elif kind == "dangling":
        csv = tmp_path / "link.csv"
        csv.symlink_to(tmp_path / "nowhere" / "x.csv")
    else:
        if os.geteuid() != 0:
            pytest.skip("making a device node needs root")
        csv = tmp_path / "null"
        os.mknod(csv, 0o600 | 0o020000, os.makedev(1, 3))
    result = _grade_cmd(path, "--csv", csv, "--sandbox", "none")
    assert result.returncode == 2, result
    assert "--csv" in result.stderr and "Traceback" not in result.stderr
    assert not marker.exists(), "a notebook ran before the --csv door"
    if kind == "device":
        assert csv.is_char_device(), "the device node was replaced"


@needs_bwrap
def test_a_successful_run_is_quiet_and_writes_the_csv(tmp_path):
    """Item 13: stderr holds only the sandbox line; the CSV is written."""
    csv = tmp_path / "grades.csv"
    result = _grade_cmd(submission(tmp_path, RIGHT), "--csv", csv)
    assert result.returncode == 0, result.stderr
    assert (
        result.stderr.strip().splitlines()
        == [line for line in result.stderr.strip().splitlines() if line.startswith("priorlab: ")]
        and len(result.stderr.strip().splitlines()) == 1
    ), result.stderr
    assert "8 / 8 points" in result.stdout
    import csv as csv_module

    (row,) = csv_module.DictReader(csv.open())  # the gradebook: one row per student
    assert [row[f"01:q{k}"] for k in (1, 2, 3, 4)] == ["2", "2", "2", "2"] and row["total"] == "8"


@needs_bwrap
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=lambda s: s.name)
def test_a_stop_signal_ends_grading_within_5_s_and_keeps_what_is_done(tmp_path, sig):
    """Item 9: a looping submission, the signal, then: exit 128+n within 5 s, nothing left."""
    csv = tmp_path / "grades.csv"
    done = submission(tmp_path / "done", RIGHT)
    looping = submission(tmp_path / "loop", WRONG, before=["while True:\n    pass"])
    own_tmp = tmp_path / "tmp"  # this grader's temporaries alone (others may grade meanwhile)
    own_tmp.mkdir()
    proc = subprocess.Popen(
        [sys.executable, "-m", "priorlab", "course", "grade", str(done), str(looping),
         "--csv", str(csv), "--cell-time-limit", "300", "--time-limit", "300"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "TMPDIR": str(own_tmp)},
    )  # fmt: skip
    deadline = time.monotonic() + 120
    out = ""
    while "8 / 8 points" not in out and time.monotonic() < deadline:
        out += proc.stdout.readline()
    time.sleep(3)  # the looping one is running now
    assert list(own_tmp.glob("priorlab-grade-*")), "the grader keeps its temporaries in TMPDIR"
    sent = time.monotonic()
    proc.send_signal(sig)
    rest, err = proc.communicate(timeout=60)
    assert time.monotonic() - sent < 5, "grading did not stop within 5 s"
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith(f"priorlab: interrupted by {sig.name}")
    assert "8" in csv.read_text()
    left = list(own_tmp.iterdir())
    assert not left, left
    alive = subprocess.run(["pgrep", "-f", str(tmp_path)], capture_output=True, text=True)
    assert alive.stdout.strip() == "", "a kernel outlived the grader"


def test_student_edition_doors(tmp_path):
    """Item 10 and 12: an existing notebook needs --force; --install takes one requirement."""
    from priorlab.cli import main

    out = tmp_path / "hand-out"
    assert main(["course", "student", str(out)]) == 0
    with pytest.raises(SystemExit) as info:
        main(["course", "student", str(out)])
    assert info.value.code == 2
    assert main(["course", "student", str(out), "--force"]) == 0
    for bad in ("priorlab $(touch X)", "priorlab; rm -rf /", "-r reqs.txt", "a b", ""):
        with pytest.raises(SystemExit) as info:
            main(["course", "student", str(tmp_path / "x"), "--install", bad])
        assert info.value.code == 2
    url = "priorlab @ git+https://github.com/OWNER/priorlab"
    assert main(["course", "student", str(tmp_path / "colab"), "--install", url]) == 0
    first = nbformat.read(tmp_path / "colab" / INSTRUCTOR.name, as_version=4).cells[0]
    assert repr(url) in first.source and "%pip" not in first.source and "!" not in first.source
    assert not Path("X").exists()


def test_editions_on_a_read_only_or_full_disk_are_one_line(tmp_path, monkeypatch, capsys):
    """Item 10: an OS error while writing an edition is one line and exit 2."""
    import errno

    from priorlab import io
    from priorlab.cli import main

    def full(path, write, binary=False):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(io, "atomic_write", full)
    with pytest.raises(SystemExit) as info:
        main(["course", "solutions", str(tmp_path / "out")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "No space left on device" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(SystemExit) as info:
        main(["course", "student", "/proc/priorlab-edition"])
    assert info.value.code == 2


@needs_bwrap
def test_odd_metadata_is_read_not_fatal(tmp_path, grader):
    """Item 11: a grade_id that is a list, metadata.priorlab a string: graded, no traceback."""
    path = submission(tmp_path, RIGHT)
    nb = nbformat.read(path, as_version=4)
    nb.metadata["priorlab"] = "not a dict"
    for cell in nb.cells:
        if cell.metadata.get("nbgrader", {}).get("grade_id") == "q2":
            cell.metadata["nbgrader"]["grade_id"] = ["q2"]
    nbformat.write(nb, path)
    grade = grader.grade(path)
    assert grade.total == 8, grade.lines()
    assert "grade cell is missing" in grade.problems["q2"]


# -- ordinary submissions --------------------------------------------------------------------


@needs_bwrap
def test_a_cell_that_raises_costs_only_its_own_question(tmp_path, grader):
    """q2's answer cell raises: q2 earns nothing, the others their points; the error is named."""
    answers = dict(RIGHT, q2="gamma_switch = undefined_name")
    grade = grader.grade(submission(tmp_path, answers))
    assert grade.points == {"q1": 2.0, "q2": 0.0, "q3": 2.0, "q4": 2.0}, grade.lines()
    assert "NameError" in grade.error and "code cell 4" in grade.error


@needs_bwrap
def test_a_renamed_submission_and_a_colab_hand_out_are_graded(tmp_path, grader):
    """A renamed file is found by its metadata; the install cell of a hand-out is left out."""
    path = submission(tmp_path, RIGHT, name="my-homework-jane.ipynb")
    nb = nbformat.read(path, as_version=4)
    from priorlab.course.editions import install_cell

    nb.cells.insert(0, install_cell("no-such-package-xyz"))
    nbformat.write(nb, path)
    grade = grader.grade(path)
    assert grade.total == 8 and grade.error == "", grade.lines()


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p, "not a regular file"),
        (lambda p: (p / "notes.txt").write_text("x") and p / "notes.txt", "not a notebook"),
        (lambda p: (p / "x.ipynb").write_text("{not json") and p / "x.ipynb", "cannot be read"),
        (lambda p: (p / "y.ipynb").write_text("[1, 2]") and p / "y.ipynb", "not a valid"),
        (
            lambda p: (
                (p / "v3.ipynb").write_text('{"nbformat": 3, "worksheets": [], "cells": []}')
                and p / "v3.ipynb"
            ),
            "nbformat 3",
        ),
        (
            lambda p: (
                nbformat.write(nbformat.v4.new_notebook(), p / "99-other.ipynb")
                or p / "99-other.ipynb"
            ),
            "not a notebook of this course",
        ),
    ],
    ids=["folder", "text-file", "bad-json", "json-not-notebook", "nbformat-3", "other-notebook"],
)
def test_a_bad_submission_is_its_own_result_and_the_rest_is_graded(tmp_path, make, message):
    """A stray or broken file is refused with one line naming it; the next one is graded."""
    bad = make(tmp_path)
    good = submission(tmp_path / "ok", WRONG)
    g = course.Grader([INSTRUCTOR], course.choose_sandbox("none"), 120, 60)
    results = course.grade_notebooks(g, [bad, good])
    assert isinstance(results[0], ValueError) and message in str(results[0])
    assert results[1].total == 0 and set(results[1].points) == set(CHECKS)


def test_grades_csv_has_one_row_per_question_and_a_total(tmp_path):
    """The CSV an instructor loads into a spreadsheet."""
    g = course.Grader([INSTRUCTOR], course.choose_sandbox("none"), 120, 60)
    grade = g.grade(submission(tmp_path, WRONG))
    rows = course.grades_csv([grade]).splitlines()
    assert rows[0] == "notebook,question,points,max_points,problem"
    assert [r.split(",")[1] for r in rows[1:]] == ["q1", "q2", "q3", "q4", "total"]


@needs_bwrap
def test_a_duplicated_grade_cell_is_read_once(tmp_path, grader):
    """Two cells with grade id q1: the first decides (its answer then), the copy is plain code."""
    path = submission(tmp_path, RIGHT, after=[WRONG["q1"]])
    nb = nbformat.read(path, as_version=4)
    copy = nbformat.v4.new_code_cell("ok_1 = check.q1(v_lazy)")
    copy.metadata["nbgrader"] = dict(nb.cells[2].metadata["nbgrader"])
    nb.cells.append(copy)
    nbformat.write(nb, path)
    grade = grader.grade(path)
    assert grade.total == 8, grade.lines()


@needs_bwrap
def test_the_sandbox_shows_only_what_a_kernel_needs(tmp_path, grader):
    """/etc/shadow, the grader's own cache and the clone's notebooks are not there to read."""
    import priorlab

    clone = Path(priorlab.__file__).resolve().parent.parent
    from priorlab.jit import cache_dir

    CACHE_DIR = cache_dir()

    grader_files = [str(CACHE_DIR)] if CACHE_DIR is not None else []
    hidden = ["/etc/shadow", str(INSTRUCTOR), str(clone / "README.md"), *grader_files]
    probe = f"import os\nprint('VISIBLE', [p for p in {hidden!r} if os.path.exists(p)])"
    grade = grader.grade(submission(tmp_path, WRONG, after=[probe]))
    printed = [
        o.get("text", "")
        for c in grade.executed.cells
        if c.cell_type == "code"
        for o in c.get("outputs", [])
        if o.get("output_type") == "stream"
    ]
    assert any("VISIBLE []" in text for text in printed), printed


def test_the_feedback_pages_and_graded_copies_are_written_per_student(tmp_path):
    """--feedback and --graded: one page and one executed copy per student and notebook."""
    student = tmp_path / "alice"
    path = submission(student, RIGHT)
    feedback, graded = tmp_path / "feedback", tmp_path / "graded"
    result = _grade_cmd(path, "--feedback", feedback, "--graded", graded, "--sandbox", "none")
    assert result.returncode == 0, result.stderr
    page = (feedback / "alice" / INSTRUCTOR.with_suffix(".html").name).read_text()
    assert "8" in page and "q1" in page
    copy = nbformat.read(graded / "alice" / INSTRUCTOR.name, as_version=4)
    outputs = [o for c in copy.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert outputs, "the graded copy holds the run's outputs"
    assert sorted(p.name for p in (graded / "alice").iterdir()) == [INSTRUCTOR.name]


@needs_bwrap
def test_a_folder_under_tmp_the_kernel_needs_stays_visible(tmp_path, monkeypatch):
    """A clone or venv under /tmp: its bind comes after the sandbox's own /tmp, not under it."""
    sandbox = course.choose_sandbox("bwrap")
    needed = tmp_path / "venv" / "lib"
    needed.mkdir(parents=True)
    (needed / "probe.txt").write_text("seen\n")
    assert str(needed).startswith("/tmp/")
    monkeypatch.setattr(type(sandbox), "visible", lambda self: [needed])
    private = tmp_path / "private"
    (private / "work").mkdir(parents=True)
    command = sandbox.kernel_command(private, ["/bin/cat", str(needed / "probe.txt")])
    result = subprocess.run(command, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and result.stdout == "seen\n", result.stderr
