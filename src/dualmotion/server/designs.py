"""Designs that are never lost: an embedded SQLite store with undo history.

One row per design (name, times, revision, undo cursor, current camera, and
whether the person named it or its content does),
one row per undo step holding a snapshot of the design's state as JSON, and
at most one reference motion per design (the uploaded file's bytes, shown
beside the character; not part of the undo history).
Every edit is one ``BEGIN IMMEDIATE ... COMMIT`` transaction that returns
only after SQLite has committed it, so whatever the server acknowledged
survives a crash. Edits name the revision they were based on; an edit of a
stale revision is refused (:class:`StaleRevision`) instead of overwriting
someone else's work.

>>> store = DesignStore.open(tmp_path / "designs.sqlite")       # doctest: +SKIP
>>> d = store.create("walk", '{"mode": "two-stage"}')            # doctest: +SKIP
>>> d = store.add_step(d["id"], d["revision"], "stroke", state)  # doctest: +SKIP
>>> store.undo(d["id"])["can_redo"]                              # doctest: +SKIP
True
"""

from __future__ import annotations

import json
import logging
import os
import sqlite3
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from dualmotion.errors import DesignError

log = logging.getLogger("dualmotion.server")

# What names a design from its state (server/design_names.py); None: its name stays.
Namer = Callable[[dict], str] | None

# 'DMDS' in the SQLite header tells our file from any other SQLite file.
APPLICATION_ID = 0x444D4453
# 2: the reference motions table. 3: designs.named (the person named it: no name from its content).
SCHEMA_VERSION = 3
# How long to wait for another writer (a second server on the same file) before giving up.
BUSY_SECONDS = 5.0

SCHEMA = """
CREATE TABLE IF NOT EXISTS designs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    name TEXT NOT NULL,
    created TEXT NOT NULL,
    updated TEXT NOT NULL,
    revision INTEGER NOT NULL,
    cursor INTEGER NOT NULL,
    camera_state TEXT NOT NULL,
    -- Increases with every edit of any design: orders the list when clocks tie.
    touched INTEGER NOT NULL,
    -- 1 once the person names the design; until then every step names it from its content.
    named INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE IF NOT EXISTS steps (
    design INTEGER NOT NULL REFERENCES designs(id) ON DELETE CASCADE,
    position INTEGER NOT NULL,
    label TEXT NOT NULL,
    created TEXT NOT NULL,
    state TEXT NOT NULL,
    PRIMARY KEY (design, position)
);
CREATE TABLE IF NOT EXISTS reference_motions (
    design INTEGER PRIMARY KEY REFERENCES designs(id) ON DELETE CASCADE,
    filename TEXT NOT NULL,
    data BLOB NOT NULL,
    stored TEXT NOT NULL
);
"""

TOUCHED = "(SELECT coalesce(max(touched), 0) + 1 FROM designs)"
# A design created without a name has this one until its first step names it.
UNNAMED = "New design"


class UnknownDesign(DesignError):
    """No design has this id."""


class StaleRevision(DesignError):
    """An edit was based on an older revision than the design's current one."""

    def __init__(self, design: int, base: int, current: int):
        self.current_revision = current
        super().__init__(f"design {design} is at revision {current}, not {base}: "
                         f"it was changed elsewhere; reload it and edit again")


class NoSuchStep(DesignError):
    """Undo at the first step or redo at the last."""


def default_path() -> Path:
    """``$DUALMOTION_DATA/designs.sqlite``, else ``~/.local/share/dualmotion/designs.sqlite``."""
    folder = os.environ.get("DUALMOTION_DATA") or Path.home() / ".local" / "share" / "dualmotion"
    return Path(folder) / "designs.sqlite"


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _connect(path: Path) -> sqlite3.Connection:
    """Open ``path`` as our store, creating it if empty; sqlite3.DatabaseError if it is not one."""
    connection = sqlite3.connect(path, timeout=BUSY_SECONDS, isolation_level=None, check_same_thread=False)
    try:
        if connection.execute("PRAGMA quick_check").fetchone()[0] != "ok":
            raise sqlite3.DatabaseError("integrity check failed")
        tables = connection.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
        app_id = connection.execute("PRAGMA application_id").fetchone()[0]
        if tables and app_id != APPLICATION_ID:
            raise sqlite3.DatabaseError("it is an SQLite file of another program")
        if connection.execute("PRAGMA journal_mode=WAL").fetchone()[0] != "wal":
            raise sqlite3.DatabaseError("cannot use write-ahead logging")
        # FULL: each commit reaches the disk before we answer, so an
        # acknowledged edit survives a power cut too, not just a crash.
        connection.execute("PRAGMA synchronous=FULL")
        connection.execute("PRAGMA foreign_keys=ON")
        connection.executescript(SCHEMA)
        _add_named(connection)
        connection.execute(f"PRAGMA application_id={APPLICATION_ID}")
        connection.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
    except sqlite3.DatabaseError:
        connection.close()
        raise
    return connection


def _add_named(connection: sqlite3.Connection) -> None:
    """Give a store of schema 2 the ``named`` column: names the page made (``Sketch <time>``, or
    the default) are content names from now on, any other is the person's. In one transaction, so
    two servers opening the file at once add it once."""
    connection.execute("BEGIN IMMEDIATE")
    try:
        if "named" not in {row[1] for row in connection.execute("PRAGMA table_info(designs)")}:
            connection.execute("ALTER TABLE designs ADD COLUMN named INTEGER NOT NULL DEFAULT 0")
            connection.execute("UPDATE designs SET named = 1 WHERE name NOT LIKE 'Sketch %' AND name != 'Untitled design'")
        connection.execute("COMMIT")
    except BaseException:
        connection.execute("ROLLBACK")
        raise


def _move_aside(path: Path) -> Path:
    """Rename the file (and its -wal/-shm) so a fresh store can start; never delete it."""
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    aside = path.with_name(f"{path.name}.corrupt-{stamp}")
    n = 1
    while aside.exists():
        n += 1
        aside = path.with_name(f"{path.name}.corrupt-{stamp}-{n}")
    path.rename(aside)
    # SQLite finds a database's log by its name, so the log moves with it.
    for suffix in ("-wal", "-shm"):
        companion = path.with_name(path.name + suffix)
        if companion.exists():
            companion.rename(aside.with_name(aside.name + suffix))
    return aside


class DesignStore:
    """The designs in one SQLite file; safe to use from several threads."""

    def __init__(self, connection: sqlite3.Connection, path: Path):
        self._db = connection
        self._lock = threading.Lock()
        self.path = path

    @classmethod
    def open(cls, path: str | Path) -> DesignStore:
        """Open (or create) the store at ``path``.

        A file that is not a readable store is moved aside as
        ``<name>.corrupt-<time>`` and a fresh store is created; the log says so.
        """
        path = Path(path)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise DesignError(f"cannot create the designs folder {path.parent}: {error.strerror}") from None
        try:
            return cls(_connect(path), path)
        except sqlite3.DatabaseError as error:
            if not path.exists():
                raise DesignError(f"cannot create the designs database {path}: {error}") from None
            if getattr(error, "sqlite_errorname", "") in ("SQLITE_BUSY", "SQLITE_LOCKED"):
                # Busy is not broken: a healthy file in use elsewhere must never be moved aside.
                raise DesignError(f"the designs database {path} is locked by another program: {error}") from None
            reason = error
        try:
            aside = _move_aside(path)
        except OSError as error:
            raise DesignError(f"the designs database {path} is unreadable ({reason}) "
                              f"and cannot be moved aside: {error.strerror}") from None
        log.error("designs database %s is unreadable (%s): kept as %s, starting a fresh one",
                  path, reason, aside)
        try:
            return cls(_connect(path), path)
        except sqlite3.DatabaseError as error:
            raise DesignError(f"cannot create the designs database {path}: {error}") from None

    def close(self) -> None:
        self._db.close()

    def list(self) -> list[dict[str, Any]]:
        """Every design, most recently edited first."""
        with self._lock:
            rows = self._db.execute(
                "SELECT id, name, created, updated, revision FROM designs ORDER BY touched DESC"
            ).fetchall()
        return [dict(zip(("id", "name", "created", "updated", "revision"), row)) for row in rows]

    def create(self, name: str, state: str) -> dict[str, Any]:
        """A new design whose first step is ``state`` (JSON text), called ``name`` (the person's), or
        without one (``""``) named from its content by each step (:data:`UNNAMED` until the first)."""
        now = _now()
        camera = json.dumps(json.loads(state).get("camera_state", {}))
        with self._edit():
            cursor = self._db.execute(
                "INSERT INTO designs (name, created, updated, revision, cursor, camera_state, touched, named) "
                f"VALUES (?, ?, ?, 0, 0, ?, {TOUCHED}, ?)", (name or UNNAMED, now, now, camera, int(bool(name))))
            design = cursor.lastrowid
            self._db.execute("INSERT INTO steps VALUES (?, 0, 'new design', ?, ?)", (design, now, state))
            return self._read(design)

    def get(self, design: int) -> dict[str, Any]:
        with self._lock:
            return self._read(design)

    def add_step(self, design: int, base_revision: int, label: str, state: str,
                 name_of: Namer = None) -> dict[str, Any]:
        """Record ``state`` as a new undo step after the current one; the redo branch is dropped.
        A design the person has not named is named ``name_of(state)`` (as a dict), if given."""
        camera = json.dumps(json.loads(state).get("camera_state", {}))
        with self._edit():
            _, position = self._current(design, base_revision)
            self._db.execute("DELETE FROM steps WHERE design = ? AND position > ?", (design, position))
            self._db.execute("INSERT INTO steps VALUES (?, ?, ?, ?, ?)",
                             (design, position + 1, label, _now(), state))
            self._bump(design, cursor=position + 1, camera_state=camera)
            self._name(design, name_of)
            return self._read(design)

    def rename(self, design: int, name: str) -> dict[str, Any]:
        """Call the design ``name`` from now on (not an undo step); steps no longer name it."""
        with self._edit():
            self._current(design)
            self._db.execute(f"UPDATE designs SET name = ?, named = 1, updated = ?, touched = {TOUCHED} WHERE id = ?",
                             (name, _now(), design))
            return self._read(design)

    def set_camera(self, design: int, base_revision: int, camera_state: str) -> dict[str, Any]:
        """Save the page's view at once; it is not an undo step, and undo keeps it."""
        with self._edit():
            _, position = self._current(design, base_revision)
            self._bump(design, cursor=position, camera_state=camera_state)
            return self._read(design)

    def set_reference(self, design: int, filename: str, data: bytes) -> None:
        """Keep ``data`` (an uploaded motion file) as the design's reference, replacing any earlier one."""
        with self._edit():
            self._current(design)
            self._db.execute("INSERT OR REPLACE INTO reference_motions VALUES (?, ?, ?, ?)",
                             (design, filename, data, _now()))

    def reference(self, design: int) -> tuple[str, bytes] | None:
        """The design's reference file as ``(filename, data)``, or None if it has none."""
        with self._lock:
            self._current(design)
            row = self._db.execute("SELECT filename, data FROM reference_motions WHERE design = ?",
                                   (design,)).fetchone()
        return None if row is None else (row[0], bytes(row[1]))

    def delete_reference(self, design: int) -> None:
        """Forget the design's reference (nothing happens if it has none)."""
        with self._edit():
            self._current(design)
            self._db.execute("DELETE FROM reference_motions WHERE design = ?", (design,))

    def undo(self, design: int, name_of: Namer = None) -> dict[str, Any]:
        """Go back one step (``name_of`` as for :meth:`add_step`)."""
        return self._move(design, -1, name_of)

    def redo(self, design: int, name_of: Namer = None) -> dict[str, Any]:
        return self._move(design, +1, name_of)

    def _move(self, design: int, step: int, name_of: Namer) -> dict[str, Any]:
        with self._edit():
            revision, position = self._current(design)
            last = self._db.execute("SELECT max(position) FROM steps WHERE design = ?", (design,)).fetchone()[0]
            if not 0 <= position + step <= last:
                raise NoSuchStep(f"design {design} has nothing to {'undo' if step < 0 else 'redo'}")
            self._bump(design, cursor=position + step)
            self._name(design, name_of)
            return self._read(design)

    def _name(self, design: int, name_of: Namer) -> None:
        """Name the design from its current state, unless the person named it."""
        if name_of is None:
            return
        named, state = self._db.execute(
            "SELECT d.named, s.state FROM designs d JOIN steps s ON s.design = d.id AND s.position = d.cursor "
            "WHERE d.id = ?", (design,)).fetchone()
        if not named:
            self._db.execute("UPDATE designs SET name = ? WHERE id = ?", (name_of(json.loads(state)), design))

    @contextmanager
    def _edit(self) -> Iterator[None]:
        """One write transaction: committed before the caller can answer, rolled back on error."""
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield
                self._db.execute("COMMIT")
            except BaseException:
                # Also after a failed COMMIT (disk full): the next edit must start clean.
                if self._db.in_transaction:
                    self._db.execute("ROLLBACK")
                raise

    def _current(self, design: int, base_revision: int | None = None) -> tuple[int, int]:
        row = self._db.execute("SELECT revision, cursor FROM designs WHERE id = ?", (design,)).fetchone()
        if row is None:
            raise UnknownDesign(f"no design {design}")
        if base_revision is not None and base_revision != row[0]:
            raise StaleRevision(design, base_revision, row[0])
        return row

    def _bump(self, design: int, cursor: int, camera_state: str | None = None) -> None:
        self._db.execute(
            "UPDATE designs SET revision = revision + 1, cursor = ?, updated = ?, "
            f"camera_state = coalesce(?, camera_state), touched = {TOUCHED} WHERE id = ?",
            (cursor, _now(), camera_state, design))

    def _read(self, design: int) -> dict[str, Any]:
        row = self._db.execute(
            "SELECT d.id, d.name, d.created, d.updated, d.revision, d.camera_state, s.state, "
            "d.cursor > 0, d.cursor < (SELECT max(position) FROM steps WHERE design = d.id), "
            "EXISTS (SELECT 1 FROM reference_motions WHERE design = d.id) "
            "FROM designs d JOIN steps s ON s.design = d.id AND s.position = d.cursor WHERE d.id = ?",
            (design,)).fetchone()
        if row is None:
            raise UnknownDesign(f"no design {design}")
        state = json.loads(row[6])
        state["camera_state"] = json.loads(row[5])
        return {"id": row[0], "name": row[1], "created": row[2], "updated": row[3], "revision": row[4],
                "state": state, "can_undo": bool(row[7]), "can_redo": bool(row[8]), "has_reference": bool(row[9])}
