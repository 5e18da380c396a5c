"""Skill files (priorlab.skills.files): hostile .npz files are refused by name, valid ones load.

Each hostile file is built here, in ``tmp_path``: a zip bomb, a header claiming 10**12 rows,
pickles, wrong dtypes, corrupt headers, bad JSON fields, and paths that are not files. The caps
are checked with near misses (a file exactly at a cap loads, one byte or row over is refused).
"""

import json
import math
import os
import pickle
import threading
import tracemalloc
import zipfile

import numpy as np
import pytest

from priorlab.skills import GoalHoming, load_skill
from priorlab.skills import files as skill_files
from priorlab.skills.files import read_skill_file

GOOD_HEADER = {
    "format": "priorlab-skill",
    "version": 1,
    "class": "GoalHoming",
    "temperature": 1.0,
    "metadata": {"skill": "GoalHoming"},
}
Q = np.array([[0.5, 0.45, 0.45], [-0.25, 0.0, 1.0]])
MISSING = object()


def header_array(**fields):
    """A ``header`` array: GOOD_HEADER with ``fields`` replaced (MISSING drops a field)."""
    header = {k: v for k, v in {**GOOD_HEADER, **fields}.items() if v is not MISSING}
    return np.array(json.dumps(header))


def write_archive(path, members, compression=zipfile.ZIP_STORED):
    """Write a zip of ``members``: name -> raw bytes, or an array written as ``.npy``."""
    with zipfile.ZipFile(path, "w", compression, compresslevel=1) as archive:
        for name, value in members.items():
            with archive.open(name, "w") as f:
                if isinstance(value, bytes):
                    f.write(value)
                else:
                    np.lib.format.write_array(f, value, allow_pickle=True)
    return path


def npy_header(shape, descr="<f8"):
    """The bytes of a version 1.0 ``.npy`` header declaring ``shape`` and ``descr``, no data."""
    import io

    buf = io.BytesIO()
    header = {"descr": descr, "fortran_order": False, "shape": shape}
    np.lib.format.write_array_header_1_0(buf, header)
    return buf.getvalue()


def skill_archive(path, q=Q, header=None):
    """A skill file written by hand (not by save), with ``q`` and ``header`` as given."""
    return write_archive(
        path, {"q.npy": q, "header.npy": header_array() if header is None else header}
    )


def refused(path, *fragments):
    """Load ``path``; assert a ValueError naming the file and holding every fragment."""
    with pytest.raises(ValueError) as excinfo:
        load_skill(path)
    message = str(excinfo.value)
    assert str(path) in message, message
    for fragment in fragments:
        assert fragment in message, message
    return message


# -- valid files ------------------------------------------------------------------------------


def test_save_load_round_trip_is_bit_identical(tmp_path):
    """save -> load_skill gives the same bits of q, the same temperature and metadata."""
    q = np.random.default_rng(7).normal(size=(200, 3)) * 1e3
    gh = GoalHoming(q, temperature=0.123456789, metadata={"map": "#.#\n", "n": 3})
    back = load_skill(gh.save(tmp_path / "gh"))
    assert back.q.tobytes() == gh.q.tobytes() and back.q.dtype == np.float64
    assert back.temperature == gh.temperature
    assert back.metadata == gh.metadata
    with np.load(tmp_path / "gh.npz", allow_pickle=False) as data:
        assert data["q"].tobytes() == back.q.tobytes()  # the same bits as numpy's own reader


def test_hand_written_archives_of_other_real_dtypes_load(tmp_path):
    """An integer, float32 or Fortran-ordered table and a version 2.0 .npy header all load."""
    for name, q in {
        "int": np.array([[1, 2, 3]], dtype=np.int64),
        "uint": np.array([[1, 2, 3]], dtype=np.uint8),
        "f32": Q.astype(np.float32),
        "fortran": np.asfortranarray(Q),
        "big-endian": Q.astype(">f8"),
    }.items():
        back = load_skill(skill_archive(tmp_path / f"{name}.npz", q))
        np.testing.assert_array_equal(back.q, q.astype(float))
    path = tmp_path / "v2.npz"
    with zipfile.ZipFile(path, "w") as archive:
        for name, value in {"q.npy": Q, "header.npy": header_array()}.items():
            with archive.open(name, "w") as f:
                np.lib.format.write_array(f, value, version=(2, 0))
    np.testing.assert_array_equal(load_skill(path).q, Q)


# -- caps, checked before any data is read ---------------------------------------------------


def test_a_zip_bomb_is_refused_unpacked(tmp_path):
    """A 150 kB archive that unpacks to 67 MB is refused from its zip directory, unread."""
    bomb = tmp_path / "bomb.npz"
    with zipfile.ZipFile(bomb, "w", zipfile.ZIP_DEFLATED) as archive:
        with archive.open("q.npy", "w") as f:
            f.write(npy_header((2_800_000, 3)))
            for _ in range(64):
                f.write(bytes(2**20))
        with archive.open("header.npy", "w") as f:
            np.lib.format.write_array(f, header_array())
    assert bomb.stat().st_size < 200_000
    tracemalloc.start()
    try:
        refused(bomb, "q.npy unpacks to", "64 MB cap", "100x100 world", "zip bomb")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 4 * 2**20


def test_a_header_claiming_a_trillion_rows_is_refused_unread(tmp_path):
    """A .npy header claiming shape (10**12, 3), no data: refused by its shape, no MemoryError."""
    path = write_archive(
        tmp_path / "huge.npz",
        {"q.npy": npy_header((10**12, 3)), "header.npy": header_array()},
    )
    tracemalloc.start()
    try:
        refused(path, "1000000000000 states", "cap of 1,000,000 states", "25x25 world")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 2**20


def test_file_size_cap_near_miss(tmp_path, monkeypatch):
    """A file exactly at MAX_SKILL_FILE_BYTES loads; with the cap one byte lower it is refused."""
    path = GoalHoming(Q).save(tmp_path / "gh.npz")
    size = path.stat().st_size
    monkeypatch.setattr(skill_files, "MAX_SKILL_FILE_BYTES", size)
    load_skill(path)
    monkeypatch.setattr(skill_files, "MAX_SKILL_FILE_BYTES", size - 1)
    refused(path, f"is {size} bytes", "cap on skill files", "100x100 world")


def test_unpacked_cap_near_miss_per_member_and_in_all(tmp_path, monkeypatch):
    """Members summing exactly to the cap load; one byte over, or one member over, is refused."""
    path = GoalHoming(Q).save(tmp_path / "gh.npz")
    with zipfile.ZipFile(path) as archive:
        sizes = {info.filename: info.file_size for info in archive.infolist()}
    total = sum(sizes.values())
    monkeypatch.setattr(skill_files, "MAX_SKILL_UNPACKED_BYTES", total)
    load_skill(path)
    monkeypatch.setattr(skill_files, "MAX_SKILL_UNPACKED_BYTES", total - 1)
    refused(path, f"its arrays unpack to {total} bytes", "zip bomb")
    biggest = max(sizes, key=sizes.get)
    monkeypatch.setattr(skill_files, "MAX_SKILL_UNPACKED_BYTES", sizes[biggest] - 1)
    refused(path, f"{biggest} unpacks to {sizes[biggest]} bytes")


def test_states_cap_near_miss(tmp_path, monkeypatch):
    """A table of exactly MAX_SKILL_STATES rows loads; one row more is refused, and not saved."""
    monkeypatch.setattr(skill_files, "MAX_SKILL_STATES", 4)
    load_skill(GoalHoming(np.zeros((4, 3))).save(tmp_path / "four.npz"))
    refused(skill_archive(tmp_path / "five.npz", np.zeros((5, 3))), "5 states", "cap of 4")
    with pytest.raises(ValueError, match="cannot save"):
        GoalHoming(np.zeros((5, 3))).save(tmp_path / "five-saved.npz")
    assert not (tmp_path / "five-saved.npz").exists()


def test_header_length_cap_near_miss(tmp_path, monkeypatch):
    """A header exactly at MAX_SKILL_HEADER_CHARS loads; one character over is refused."""
    path = GoalHoming(Q).save(tmp_path / "gh.npz")
    with np.load(path, allow_pickle=False) as data:
        length = len(str(data["header"][()]))
    monkeypatch.setattr(skill_files, "MAX_SKILL_HEADER_CHARS", length)
    load_skill(path)
    monkeypatch.setattr(skill_files, "MAX_SKILL_HEADER_CHARS", length - 1)
    refused(path, f"the header is {length} characters", "cap")
    with pytest.raises(ValueError, match="cannot save"):
        GoalHoming(Q).save(tmp_path / "again.npz")


def test_data_shorter_or_longer_than_the_header_declares(tmp_path):
    """A .npy member with less data than its header declares is truncated; more is refused."""
    short = npy_header((2, 3)) + Q[:1].tobytes()
    path = write_archive(tmp_path / "short.npz", {"q.npy": short, "header.npy": header_array()})
    refused(path, "q.npy is truncated", "declares 48 bytes", "holds 24")
    long = npy_header((2, 3)) + Q.tobytes() + b"\0"
    path = write_archive(tmp_path / "long.npz", {"q.npy": long, "header.npy": header_array()})
    refused(path, "q.npy holds more bytes than its header declares")


# -- what the file holds ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("fields", "expected"),
    [
        ({"temperature": MISSING}, "has no 'temperature'"),
        ({"temperature": None}, "temperature must be a real number"),
        ({"temperature": [1.0]}, "temperature must be a real number"),
        ({"temperature": "1.0"}, "temperature must be a real number"),
        ({"temperature": True}, "temperature must be a real number"),
        ({"temperature": math.nan}, "finite number > 0"),
        ({"temperature": math.inf}, "finite number > 0"),
        ({"temperature": 0}, "finite number > 0"),
        ({"temperature": -1.0}, "finite number > 0"),
        ({"temperature": 1e-320}, "too small for this Q-table"),
        ({"metadata": [1, 2]}, "metadata must be a JSON object; got a list"),
        ({"metadata": "x"}, "metadata must be a JSON object; got a string"),
        ({"format": "other"}, "not a priorlab skill file"),
        ({"version": True}, "unsupported skill"),
        ({"version": 2}, "unsupported skill"),
        ({"class": "ObstacleAvoidance"}, "unsupported skill"),
    ],
    ids=lambda v: repr(v)[:40],
)
def test_bad_header_fields_are_named(tmp_path, fields, expected):
    """Each bad header field gives a ValueError naming the file and the field's problem."""
    refused(skill_archive(tmp_path / "bad.npz", header=header_array(**fields)), expected)


def test_header_that_is_not_a_json_object(tmp_path):
    """A header that is a JSON list, not JSON, nested too deep, or not text is refused by name."""
    for name, header, expected in [
        ("list", np.array("[1, 2]"), "its header is a list, not a JSON object"),
        ("garbled", np.array("{not json"), "its header is not JSON"),
        ("deep", np.array("[" * 100_000 + "]" * 100_000), "its header is not JSON"),
        ("bytes", np.array(b"{}"), "the header must be a JSON text"),
        ("1-d", np.array(["{}"]), "the header must be a JSON text"),
    ]:
        refused(skill_archive(tmp_path / f"{name}.npz", header=header), expected)


@pytest.mark.parametrize(
    "q",
    [
        Q.astype(complex) + 1j,
        np.zeros((2, 3), dtype="datetime64[s]"),
        np.zeros((2, 3), dtype="timedelta64[s]"),
        np.array([["0.5", "1", "2"]]),
        np.array([[b"0.5", b"1", b"2"]]),
        np.ones((2, 3), dtype=bool),
        np.zeros((2, 3), dtype=[("a", "<f8")]),
    ],
    ids=lambda q: str(q.dtype),
)
def test_q_of_a_dtype_that_is_not_real_numbers_is_refused(tmp_path, q):
    """Complex, dates, (numeric) strings, bool and structured tables are refused, not converted."""
    message = refused(skill_archive(tmp_path / "q.npz", q), "q.npy", "q must hold real numbers")
    assert "pickle" not in message


def test_q_shape_and_values_are_checked_naming_the_file(tmp_path):
    """A wrong shape, a NaN or an infinite Q-value: refused with the file named."""
    refused(skill_archive(tmp_path / "shape.npz", np.zeros((2, 4))), "shape (S, 3)")
    refused(skill_archive(tmp_path / "empty.npz", np.zeros((0, 3))), "shape (S, 3)")
    refused(skill_archive(tmp_path / "nan.npz", np.full((2, 3), np.nan)), "q must be finite")
    big = np.array([[np.finfo(np.longdouble).max, 0, 0]], dtype=np.longdouble)
    if np.finfo(np.longdouble).max > np.finfo(float).max:
        refused(skill_archive(tmp_path / "long.npz", big), "q must be finite")


def test_pickled_payloads_are_refused_and_never_unpickled(tmp_path):
    """An object array (a pickle) or a raw pickle file is refused; its code never runs."""
    marker = tmp_path / "pwned"

    class Boom:
        def __reduce__(self):
            return (os.mkdir, (str(marker),))

    q = np.array([[Boom(), 0, 0]], dtype=object)
    refused(skill_archive(tmp_path / "evil.npz", q), "q.npy holds Python objects", "refused")
    head = np.array([{"boom": Boom()}], dtype=object)
    refused(skill_archive(tmp_path / "evil-head.npz", header=head), "header.npy", "refused")
    raw = tmp_path / "raw.npz"
    raw.write_bytes(pickle.dumps(Boom()))
    refused(raw, "it is a Python pickle", "pickled objects are refused")
    assert not marker.exists()


def test_not_an_archive_gets_its_own_message(tmp_path):
    """A text file, an empty file, a renamed .npy, a cut archive: each named for what it is."""
    text = tmp_path / "text.npz"
    text.write_text("hello, not a skill", encoding="utf-8")
    assert "pickle" not in refused(text, "not a zip archive")
    empty = tmp_path / "empty.npz"
    empty.write_bytes(b"")
    refused(empty, "not a zip archive")
    single = tmp_path / "single.npz"
    np.save(single.with_suffix(".npy"), Q)
    single.with_suffix(".npy").rename(single)
    refused(single, "a single .npy array")
    whole = GoalHoming(Q).save(tmp_path / "whole.npz").read_bytes()
    cut = tmp_path / "cut.npz"
    cut.write_bytes(whole[: len(whole) // 2])
    refused(cut, "not a zip archive", "truncated")


def test_corrupt_and_negative_npy_headers_are_not_called_pickles(tmp_path):
    """A garbled .npy header, a bad magic string, a negative shape: each says so, not 'pickle'."""
    cases = {
        "garbled": (b"\x93NUMPY\x01\x00\x10\x00{'descr': 'x'}  \n", "corrupt .npy header"),
        "magic": (b"hello world, this is text", "q.npy is not a .npy array"),
        "negative": (npy_header((-5, 3)), "negative shape (-5, 3)"),
        "version": (b"\x93NUMPY\x03\x00" + npy_header((2, 3))[8:], "format version (3, 0)"),
    }
    for name, (payload, expected) in cases.items():
        path = write_archive(
            tmp_path / f"{name}.npz", {"q.npy": payload, "header.npy": header_array()}
        )
        assert "pickle" not in refused(path, expected)


def test_corrupt_compressed_data_is_a_value_error(tmp_path):
    """A flipped byte inside a deflated member gives a ValueError naming the file."""
    path = write_archive(
        tmp_path / "gh.npz",
        {"q.npy": np.zeros((500, 3)) + Q[0], "header.npy": header_array()},
        zipfile.ZIP_DEFLATED,
    )
    data = bytearray(path.read_bytes())
    data[200] ^= 0xFF
    path.write_bytes(bytes(data))
    refused(path, "is corrupt or truncated")


def test_wrong_or_extra_members_are_refused(tmp_path):
    """An archive without q and header, or with more arrays, is not a priorlab skill file."""
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    refused(other, "not a priorlab skill file", "found ['x']")
    extra = write_archive(
        tmp_path / "extra.npz", {"q.npy": Q, "header.npy": header_array(), "x.npy": Q}
    )
    refused(extra, "expected exactly the arrays 'q' and 'header'")


def archive_with_fillers(path, fillers, comment=b""):
    """A skill archive (q, header) plus ``fillers`` empty entries named ``f00000``, ``f00001``..."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as archive:
        for name, value in {"q.npy": Q, "header.npy": header_array()}.items():
            with archive.open(name, "w") as f:
                np.lib.format.write_array(f, value)
        for i in range(fillers):
            archive.writestr(f"f{i:05d}", b"")
        archive.comment = comment
    return path


def test_a_directory_too_large_to_parse_is_refused_before_zipfile_opens_it(tmp_path, monkeypatch):
    """A directory of thousands of tiny entries is refused from the end record, unparsed.

    (A 64 MB file of tiny entries lists about 700,000, which zipfile would parse for seconds into
    hundreds of MB before the member names could be checked.)
    """
    many = archive_with_fillers(tmp_path / "many.npz", 3_000)

    def never(*args, **kwargs):
        raise AssertionError("zipfile opened an archive whose directory is over the cap")

    monkeypatch.setattr(zipfile, "ZipFile", never)
    refused(many, "not a priorlab skill file", "zip directory takes", "65,536")


def test_directory_cap_near_miss(tmp_path):
    """A directory at the cap is parsed (and its extra entries named); one entry more is not."""
    extent = skill_files._directory_extent
    cap = skill_files.MAX_SKILL_DIRECTORY_BYTES
    with open(archive_with_fillers(tmp_path / "base.npz", 0), "rb") as f:
        base = extent(f)[0]
    per_entry = 46 + len("f00000")  # a stored entry's directory record, name, no extra field
    under = (cap - base) // per_entry
    at_cap = archive_with_fillers(tmp_path / "at_cap.npz", under)
    over = archive_with_fillers(tmp_path / "over.npz", under + 1)
    with open(at_cap, "rb") as f:
        assert extent(f) == (base + under * per_entry, False)
    with open(over, "rb") as f:
        assert extent(f)[0] > cap >= base + under * per_entry
    assert "zip directory" not in refused(at_cap, "expected exactly the arrays 'q' and 'header'")
    refused(over, "zip directory takes")


def test_an_archive_comment_is_looked_past_as_zipfile_does(tmp_path):
    """With a comment after it, the end record is found as zipfile finds it; the file loads."""
    commented = tmp_path / "commented.npz"
    archive_with_fillers(commented, 0, comment=b"a comment " * 100)
    with open(commented, "rb") as f:
        assert f.seek(0, os.SEEK_END) - skill_files._directory_extent(f)[0] > 1000
    np.testing.assert_array_equal(read_skill_file(commented).q, Q)
    big = archive_with_fillers(tmp_path / "big.npz", 3_000, comment=b"c" * 60_000)
    refused(big, "zip directory takes")


def test_zip64_records_are_refused(tmp_path):
    """A zip64 locator (whose record would override the end record's sizes) is refused."""
    plain = archive_with_fillers(tmp_path / "plain.npz", 0).read_bytes()
    end = plain.rindex(b"PK\x05\x06")
    locator = b"PK\x06\x07" + bytes(16)
    forged = tmp_path / "zip64.npz"
    forged.write_bytes(plain[:end] + locator + plain[end:])
    refused(forged, "zip64 records")


def test_no_end_record_is_not_a_zip_archive(tmp_path):
    """Files without an end record (tiny, or zip-like without one) reach zipfile's own message."""
    for name, data in {"tiny.npz": b"PK", "cut.npz": b"PK\x03\x04" + bytes(100)}.items():
        path = tmp_path / name
        path.write_bytes(data)
        with open(path, "rb") as f:
            assert skill_files._directory_extent(f) is None
        refused(path, "not a zip archive")


# -- paths ------------------------------------------------------------------------------------


def test_paths_that_are_not_files_say_what_they_are(tmp_path):
    """Missing, a folder, a dangling link, a link loop: each named, none 'does not exist'."""
    refused(tmp_path / "missing.npz", "no such file")
    folder = tmp_path / "folder.npz"
    folder.mkdir()
    refused(folder, "is a folder")
    if not hasattr(os, "symlink"):
        return
    dangling = tmp_path / "dangling.npz"
    dangling.symlink_to(tmp_path / "nowhere.npz")
    refused(dangling, "a dangling symbolic link")
    loop = tmp_path / "loop.npz"
    loop.symlink_to(loop)
    assert "does not exist" not in refused(loop, "cannot be read")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_is_refused_without_blocking(tmp_path, monkeypatch):
    """A FIFO is refused at once, even if it slips past the path check (it is never read)."""
    fifo = tmp_path / "skill.npz"
    os.mkfifo(fifo)
    errors = []

    def load():
        with pytest.raises(ValueError) as excinfo:
            load_skill(fifo)
        errors.append(str(excinfo.value))
        monkeypatch.setattr(skill_files, "input_problem", lambda path: None)
        with pytest.raises(ValueError) as excinfo:
            read_skill_file(fifo)
        errors.append(str(excinfo.value))

    worker = threading.Thread(target=load, daemon=True)
    worker.start()
    worker.join(timeout=10)
    if worker.is_alive():
        with open(fifo, "wb"):  # unblock the reader, then fail
            pass
        pytest.fail("reading a FIFO blocked")
    assert len(errors) == 2
    assert "not a regular file" in errors[0] and "not a regular file" in errors[1]


@pytest.mark.parametrize("path", [None, 3, b"skill.npz", 2.5])
def test_a_path_that_is_not_a_path_is_refused(path):
    """P23: ``load_skill(None / 3 / b'...')`` is a ValueError naming ``path``, not a TypeError."""
    with pytest.raises(ValueError, match=r"path must be a (text )?path"):
        load_skill(path)


def test_an_empty_path_is_called_empty_not_a_folder():
    """P24: ``load_skill('')`` says the path is empty (``Path('')`` would be the folder '.')."""
    with pytest.raises(ValueError, match="path is empty"):
        load_skill("")
    with pytest.raises(ValueError, match="NUL character"):
        load_skill("skill\0.npz")


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux's /proc")
def test_a_file_the_system_cannot_seek_in_is_a_value_error():
    """P23: a ``/proc`` file (regular, size 0, no seek from its end) gives no raw OSError."""
    refused("/proc/self/status", "cannot be read", "Invalid argument")


def test_a_path_like_object_is_accepted(tmp_path):
    """P23 near miss: a ``str`` and an ``os.PathLike`` both load the same skill."""
    path = GoalHoming(Q).save(tmp_path / "skill.npz")
    np.testing.assert_array_equal(load_skill(str(path)).q, load_skill(path).q)
