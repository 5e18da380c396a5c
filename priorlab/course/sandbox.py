"""Each submission's kernel in a sandbox: bubblewrap, a private folder, no network, caps.

The grader runs every submission in its own Jupyter kernel; with :data:`BWRAP` (bubblewrap,
``bwrap``: the sandbox Flatpak uses, packaged by Debian, Ubuntu, Fedora and most Linux
distributions) that kernel runs in new namespaces (:func:`Sandbox.kernel_command`):

* it sees the system folders (``/usr``, ``/lib``, a few files of ``/etc``), the Python
  installation and priorlab **read-only**, and nothing else of the machine: not the
  instructor's notebooks, not another submission, not the grader's home (its own home and
  working folder are a private folder the grader made, with the submission copied in);
* no network (a new network namespace with only its own loopback) and its own process tree
  (a new PID namespace: when the kernel is killed, at the time limit or when grading stops,
  every process the submission started goes with it, detached ones included);
* capped memory (``RLIMIT_AS``, :attr:`Sandbox.memory_bytes`) and processes (a ``pids``
  cgroup where the grader may make one, else ``RLIMIT_NPROC``, which Linux enforces for a
  grader that is not root);
* the kernel talks to the grader over Unix sockets in the private folder (Jupyter's ``ipc``
  transport), the only channel out; its standard output and error go to a log file there.

``Sandbox(kind="none")`` runs the kernel as a plain subprocess (the platform has no bwrap, or
the instructor asks for ``--sandbox none``): the grader then says, once, that a submission can
read and change anything the grader's user can.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from priorlab.checks import check_integer

__all__ = [
    "BWRAP",
    "SANDBOXES",
    "DEFAULT_MEMORY_LIMIT",
    "DEFAULT_PROCESS_LIMIT",
    "Sandbox",
    "find_bwrap",
    "choose_sandbox",
    "parse_memory",
]

#: The sandbox program.
BWRAP = "bwrap"
#: What ``--sandbox`` accepts: ``auto`` (bwrap where it works, else none, with a warning).
SANDBOXES = ("auto", "bwrap", "none")
#: Address space a kernel may map (``--memory-limit``): the heaviest notebook (04) peaks at
#: 1.6 GB of address space and 0.3 GB resident (numba, numpy and 8 worker threads), so 4 GiB
#: leaves room to spare while a memory bomb stops at a MemoryError.
DEFAULT_MEMORY_LIMIT = 4 * 1024**3
#: Processes and threads a kernel may run (the notebooks use about 20).
DEFAULT_PROCESS_LIMIT = 256
#: The smallest memory limit accepted (Python, numpy and numba need about 1 GiB of address
#: space to start).
MIN_MEMORY = 1024**3
#: System folders the kernel sees read-only, where they exist.
_SYSTEM = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64")
#: The few files of ``/etc`` a kernel needs (the dynamic linker, the time zone, names of users,
#: fonts for matplotlib), not the rest: a grader run as root would otherwise show a submission
#: files such as ``/etc/shadow`` that root may read.
_ETC = (
    "ld.so.cache", "ld.so.conf", "ld.so.conf.d", "localtime", "timezone", "nsswitch.conf",
    "passwd", "group", "fonts", "alternatives", "mime.types", "os-release", "host.conf",
)  # fmt: skip

_UNITS = {"": 1, "k": 1024, "m": 1024**2, "g": 1024**3, "t": 1024**4}


def parse_memory(text: str) -> int:
    """A memory size such as ``4G``, ``512M`` or ``3000000000`` (bytes).

    Raises:
        ValueError: If it is not a size, or below 1 GiB (a kernel cannot start in less).
    """
    raw = str(text).strip().lower().removesuffix("b").removesuffix("i")
    number, unit = (raw[:-1], raw[-1]) if raw and raw[-1] in _UNITS else (raw, "")
    try:
        value = float(number)
    except ValueError:
        raise ValueError(f"--memory-limit {text!r}: give a size such as 4G or 512M") from None
    if not (value == value and value < 1e18):  # nan or absurd
        raise ValueError(f"--memory-limit {text!r}: give a size such as 4G or 512M")
    size = int(value * _UNITS[unit])
    if size < MIN_MEMORY:
        raise ValueError(
            f"--memory-limit {text!r}: at least 1G (a kernel with numpy and numba needs it)"
        )
    return size


def find_bwrap() -> str | None:
    """The path of bubblewrap if it is installed and can make a sandbox here, else ``None``."""
    path = shutil.which(BWRAP)
    if path is None:
        return None
    import subprocess

    try:
        probe = subprocess.run(
            [path, "--ro-bind", "/", "/", "--unshare-all", "--die-with-parent", "true"],
            capture_output=True,
            timeout=10,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return path if probe.returncode == 0 else None


def _pids_cgroup_root() -> Path | None:
    """A cgroup folder of the ``pids`` controller this process may make sub-groups in."""
    candidates = [Path("/sys/fs/cgroup/pids")]
    try:
        line = Path("/proc/self/cgroup").read_text().splitlines()
        for entry in line:
            hierarchy, controllers, path = entry.split(":", 2)
            if "pids" in controllers.split(","):
                candidates.insert(0, Path("/sys/fs/cgroup/pids") / path.lstrip("/"))
    except (OSError, ValueError):
        pass
    for root in candidates:
        if (root / "pids.max").exists() or (root / "cgroup.procs").exists():
            if os.access(root, os.W_OK):
                return root
    return None


@dataclass(frozen=True)
class Sandbox:
    """How a submission's kernel is run (see the module docstring).

    Attributes:
        kind: ``"bwrap"`` or ``"none"``.
        memory_bytes: The kernel's address-space cap.
        processes: The kernel's cap on processes and threads.
        bwrap: bubblewrap's path (``kind == "bwrap"``).
    """

    kind: str
    memory_bytes: int = DEFAULT_MEMORY_LIMIT
    processes: int = DEFAULT_PROCESS_LIMIT
    bwrap: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("bwrap", "none"):
            raise ValueError(f"sandbox must be 'bwrap' or 'none'; got {self.kind!r}")
        check_integer("memory_bytes", self.memory_bytes, MIN_MEMORY)
        check_integer("processes", self.processes, 16, 100_000)
        if self.kind == "bwrap" and not self.bwrap:
            raise ValueError("a bwrap sandbox needs bubblewrap's path")

    def describe(self) -> str:
        """One line for the grader's first output: what protects the submissions."""
        if self.kind == "none":
            return (
                "warning: no sandbox (--sandbox none or no bubblewrap here): each submission "
                "runs as you, and can read and change any file you can, other submissions "
                "included"
            )
        cap = "pids cgroup" if _pids_cgroup_root() else "RLIMIT_NPROC"
        return (
            f"sandbox: bubblewrap (private folder, read-only system and priorlab, no network, "
            f"memory {self.memory_bytes / 1024**3:g} GiB, {self.processes} processes by {cap})"
        )

    def visible(self) -> list[Path]:
        """What the kernel sees read-only: the Python installation and priorlab's folders."""
        import priorlab

        paths = {Path(sys.prefix), Path(sys.base_prefix), Path(sys.exec_prefix)}
        paths |= {Path(p) for p in sysconfig.get_paths().values()}
        paths |= {Path(p) for p in _python_path()}
        package = Path(priorlab.__file__).resolve().parent
        paths.add(package)
        import priorlab.data as data

        paths.add(Path(data.__file__).resolve().parent)
        return sorted({p.resolve() for p in paths if p.exists()})

    def kernel_command(self, private: Path, command: list[str]) -> list[str]:
        """The command that runs the kernel ``command`` in the sandbox, limits first.

        Args:
            private: The submission's private folder (its home and working folder, and the
                kernel's sockets and connection file), seen at the same path inside.
            command: The kernel's own command (``python -m ipykernel_launcher -f ...``).

        Returns:
            ``python -I -S -c LIMITS ... [bwrap ...] command``: a small Python sets the caps
            (and joins the pids cgroup) and runs the rest in its place.
        """
        limits = {
            "memory": self.memory_bytes,
            "processes": self.processes,
            "cgroup": str(_make_cgroup(private, self.processes) or ""),
        }
        start = [sys.executable, "-I", "-S", "-c", _LIMITS, json.dumps(limits)]
        if self.kind == "none":
            return [*start, *command]
        assert self.bwrap is not None
        # /tmp first: a folder the kernel needs may itself live under /tmp (a clone or a venv
        # there), and a later --tmpfs /tmp would hide its bind
        args = [self.bwrap, "--tmpfs", "/tmp"]
        for folder in _SYSTEM:
            if Path(folder).exists() and not Path(folder).is_symlink():
                args += ["--ro-bind", folder, folder]
            elif Path(folder).is_symlink():
                args += ["--symlink", os.readlink(folder), folder]
        for name in _ETC:
            path = Path("/etc") / name
            if path.exists() or path.is_symlink():
                args += ["--ro-bind-try", str(path), str(path)]
        for path in self.visible():
            args += ["--ro-bind", str(path), str(path)]
        args += [
            "--proc",
            "/proc",
            "--dev",
            "/dev",
            "--bind",
            str(private),
            str(private),
            "--chdir",
            str(private / "work"),
            "--unshare-all",
            "--die-with-parent",
            "--new-session",
            "--cap-drop",
            "ALL",
            "--clearenv",
        ]
        for key, value in self.environment(private).items():
            args += ["--setenv", key, value]
        return [*start, *args, *command]

    def environment(self, private: Path) -> dict[str, str]:
        """The kernel's environment: a private home and caches, one BLAS thread, no user site."""
        home = private / "home"
        env = {
            "HOME": str(home),
            "USER": "student",
            "PATH": os.pathsep.join([str(Path(sys.executable).parent), "/usr/bin", "/bin"]),
            "LANG": "C.UTF-8",
            "TMPDIR": "/tmp" if self.kind == "bwrap" else str(private / "tmp"),
            "XDG_CACHE_HOME": str(home / ".cache"),
            "MPLCONFIGDIR": str(home / ".config" / "matplotlib"),
            "IPYTHONDIR": str(home / ".ipython"),
            "JUPYTER_CONFIG_DIR": str(home / ".jupyter"),
            "JUPYTER_DATA_DIR": str(home / ".local" / "share" / "jupyter"),
            "JUPYTER_RUNTIME_DIR": str(private / "runtime"),
            "NUMBA_CACHE_DIR": str(home / ".cache" / "numba"),
            "PYTHONNOUSERSITE": "1",
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
        }
        if _python_path():  # an install whose packages sit on PYTHONPATH (seen read-only)
            env["PYTHONPATH"] = os.pathsep.join(_python_path())
        return env

    def prepare(self, private: Path, submission: Path) -> Path:
        """Make the private folder and copy the submission and the warm caches in.

        The numba cache of priorlab's current sources and matplotlib's font list are copied
        from the grader's own, so that a kernel does not compile every kernel again (the
        copies are the kernel's own: nothing it writes reaches the grader or another
        submission).

        Args:
            private: The folder to make (must not exist).
            submission: The notebook to copy in.

        Returns:
            The copy's path (in ``private/work``).
        """
        for sub in ("home/.cache/numba", "home/.config/matplotlib", "work", "runtime", "tmp"):
            (private / sub).mkdir(parents=True, exist_ok=True)
        from priorlab.jit import cache_dir

        cached = cache_dir()
        if cached is not None and cached.is_dir():
            shutil.copytree(cached, private / "home/.cache/numba" / cached.name, dirs_exist_ok=True)
        try:
            import matplotlib

            for found in Path(matplotlib.get_cachedir()).glob("fontlist-*.json"):
                shutil.copy2(found, private / "home/.config/matplotlib" / found.name)
        except Exception:  # no font list yet: the kernel builds its own
            pass
        target = private / "work" / submission.name
        shutil.copyfile(submission, target)
        return target

    def release(self, private: Path) -> None:
        """Remove the private folder and the pids cgroup of a finished kernel."""
        cgroup = _cgroup_of(private)
        if cgroup is not None:
            try:
                cgroup.rmdir()
            except OSError:
                pass
        shutil.rmtree(private, ignore_errors=True)


def _python_path() -> list[str]:
    """The grader's ``PYTHONPATH`` entries that exist (absolute)."""
    entries = os.environ.get("PYTHONPATH", "").split(os.pathsep)
    return [str(Path(e).resolve()) for e in entries if e and Path(e).is_dir()]


def _cgroup_of(private: Path) -> Path | None:
    root = _pids_cgroup_root()
    if root is None:
        return None
    group = root / f"priorlab-{private.name}"
    return group if group.exists() else None


def _make_cgroup(private: Path, processes: int) -> Path | None:
    """A pids cgroup capped at ``processes`` for this kernel, or ``None`` where none can be."""
    root = _pids_cgroup_root()
    if root is None:
        return None
    group = root / f"priorlab-{private.name}"
    try:
        group.mkdir(exist_ok=True)
        (group / "pids.max").write_text(str(processes))
    except OSError:
        return None
    return group


#: Run first in the kernel's process: the caps, then the rest of the command in its place.
_LIMITS = """
import json, os, resource, sys
limits = json.loads(sys.argv[1])
memory, processes = limits["memory"], limits["processes"]
resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
resource.setrlimit(resource.RLIMIT_NPROC, (processes, processes))
resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
if limits["cgroup"]:
    try:
        with open(os.path.join(limits["cgroup"], "cgroup.procs"), "w") as f:
            f.write(str(os.getpid()))
    except OSError:
        pass
os.execv(sys.argv[2], sys.argv[2:])
"""


def choose_sandbox(
    choice: str,
    memory_bytes: int = DEFAULT_MEMORY_LIMIT,
    processes: int = DEFAULT_PROCESS_LIMIT,
) -> Sandbox:
    """The sandbox ``--sandbox choice`` asks for.

    Args:
        choice: One of :data:`SANDBOXES`.
        memory_bytes: The memory cap.
        processes: The process cap.

    Returns:
        The sandbox.

    Raises:
        ValueError: For an unknown choice, or ``"bwrap"`` where bubblewrap is missing or
            cannot make a sandbox (say why and what to do).
    """
    if choice not in SANDBOXES:
        raise ValueError(f"--sandbox must be one of {', '.join(SANDBOXES)}; got {choice!r}")
    if choice == "none":
        return Sandbox("none", memory_bytes, processes)
    path = find_bwrap()
    if path is None:
        if choice == "bwrap":
            raise ValueError(
                "--sandbox bwrap: bubblewrap is not installed or cannot make a sandbox here "
                "(install the 'bubblewrap' package; in a container, allow user namespaces), "
                "or pass --sandbox none"
            )
        return Sandbox("none", memory_bytes, processes)
    return Sandbox("bwrap", memory_bytes, processes, path)
