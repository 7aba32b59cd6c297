"""A damaged motion database (``dualmotion serve --db FILE``) is refused with DatabaseError, never a crash.

Every example edits one value of the real default database's JSON header
(an array's dtype, shape or offset, a clip's frame count, a skeleton's
parent, the frame rate...) or its preamble, then opens the file and reads
what the server reads at start-up and per request. Either that works or
it raises :class:`~dualmotion.errors.DatabaseError`; no IndexError,
ValueError or TypeError gets out.
"""

from __future__ import annotations

import json
import shutil
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from dualmotion.database import LIMBS, Database
from dualmotion.database.database import DEFAULT_PATH
from dualmotion.database.storage import ALIGN, PREAMBLE
from dualmotion.errors import DatabaseError

REPLACEMENTS = [-1, 0, 1, 3, 2**31, 10**15, -(10**15), 0.5, 1e308, "x", "", None, True, [], {}, [1], [-1, 3],
                "<f8", "|O", "<U8", "|V16", ">f4", "<c16", "<i8", "|b1"]
# Header fields whose damage matters most: the array layout, the clips' rows, the skeletons' trees.
VITAL = ("arrays", "data_bytes", "fps", "window_length", "stride", "limbs", "frames", "frame_offset",
         "rotation_offset", "translation_offset", "skeleton", "moving_joints", "parents", "profile")


def leaves(node, path=()) -> list[tuple]:
    """Paths (keys and indices) to every value in a JSON tree, containers included."""
    found = [path]
    if isinstance(node, dict):
        for key, value in node.items():
            found += leaves(value, (*path, key))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            found += leaves(value, (*path, k))
    return found


def edited(header: dict, path: tuple, value, delete: bool) -> dict:
    header = json.loads(json.dumps(header))
    parent = header
    for key in path[:-1]:
        parent = parent[key]
    if delete and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return header


@pytest.fixture(scope="module")
def original(tmp_path_factory) -> tuple[Path, bytes, dict]:
    """A copy of the default database, its leading bytes up to the data, and its header."""
    path = tmp_path_factory.mktemp("db") / "damaged.dmdb"
    shutil.copyfile(DEFAULT_PATH, path)
    with open(path, "rb") as stream:
        _, _, length = PREAMBLE.unpack(stream.read(PREAMBLE.size))
        header = json.loads(stream.read(length))
    start = -(-(PREAMBLE.size + length) // ALIGN) * ALIGN
    return path, path.read_bytes()[:start], header


@pytest.fixture(scope="module")
def paths(original) -> tuple[list[tuple], list[tuple]]:
    every = [p for p in leaves(original[2]) if p]
    return every, [p for p in every if any(key in VITAL for key in p)]


def read_everything(path: Path) -> None:
    """What the server does with a database: open it, list windows, search, show a window."""
    db = Database.open(path)
    assert len(db.window_ids) == db.n_windows
    db.global_trajectories()
    for limb in LIMBS:
        db.limb_trajectories(limb)
    for w in {0, db.n_windows - 1} if db.n_windows else ():
        motion = db.window_motion(w)
        assert np.isfinite(motion.rotations).all()
        db.profile_of(w)


@contextmanager
def restored(path: Path, head: bytes):
    """Put the file's real leading bytes back after the block."""
    try:
        yield
    finally:
        with open(path, "r+b") as stream:
            stream.write(head)


@settings(max_examples=150, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_a_damaged_header_is_refused_or_read(original, paths, data):
    path, head, header = original
    every, vital = paths
    where = data.draw(st.sampled_from(vital) | st.sampled_from(every), label="where")
    value = data.draw(st.sampled_from(REPLACEMENTS) | st.integers(-100, 100), label="value")
    text = json.dumps(edited(header, where, value, data.draw(st.booleans(), label="delete")), separators=(",", ":"))
    assume(PREAMBLE.size + len(text) <= len(head))  # the arrays stay where they are
    with restored(path, head):
        with open(path, "r+b") as stream:
            stream.write(PREAMBLE.pack(head[:8], 1, len(text)) + text.encode())
        try:
            read_everything(path)
        except DatabaseError as error:
            assert str(path) in str(error)


@pytest.mark.parametrize("version, length", [(2, None), (0, None), (1, 0), (1, 10), (1, 2**63), (1, "+1")])
def test_a_damaged_preamble_is_refused(original, version, length):
    path, head, _ = original
    real = PREAMBLE.unpack(head[:PREAMBLE.size])[2]
    length = real if length is None else real + 1 if length == "+1" else length
    with restored(path, head), pytest.raises(DatabaseError):
        with open(path, "r+b") as stream:
            stream.write(PREAMBLE.pack(head[:8], version, length))
        read_everything(path)


@pytest.mark.parametrize("keep", [0, 7, PREAMBLE.size, 5000, -1, 1 << 20])
def test_a_truncated_database_is_refused(original, tmp_path, keep):
    short = tmp_path / "short.dmdb"
    with open(original[0], "rb") as stream:
        short.write_bytes(stream.read(keep if keep >= 0 else DEFAULT_PATH.stat().st_size - 1))
    with pytest.raises(DatabaseError, match="short.dmdb"):
        Database.open(short)
