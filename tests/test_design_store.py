"""The SQLite design store: undo history, revisions, durability, corrupt files."""

from __future__ import annotations

import json
import sqlite3
import threading

import pytest

from dualmotion.errors import DesignError
from dualmotion.server import designs
from dualmotion.server.designs import DesignStore, NoSuchStep, StaleRevision, UnknownDesign, default_path


def state(n: int, camera: dict | None = None) -> str:
    return json.dumps({"mode": "two-stage", "n": n, "camera_state": camera or {}})


@pytest.fixture
def store(tmp_path):
    s = DesignStore.open(tmp_path / "designs.sqlite")
    yield s
    s.close()


def test_new_design_has_one_step_and_nothing_to_undo(store):
    d = store.create("walk", state(0))
    assert (d["name"], d["revision"], d["can_undo"], d["can_redo"]) == ("walk", 0, False, False)
    assert d["state"]["n"] == 0
    assert store.get(d["id"]) == d
    with pytest.raises(NoSuchStep, match="nothing to undo"):
        store.undo(d["id"])
    with pytest.raises(NoSuchStep, match="nothing to redo"):
        store.redo(d["id"])


def test_steps_undo_redo_and_a_new_step_drops_the_redo_branch(store):
    d = store.create("walk", state(0))
    for n in (1, 2, 3):
        d = store.add_step(d["id"], d["revision"], f"step {n}", state(n))
    assert d["state"]["n"] == 3 and d["revision"] == 3 and d["can_undo"] and not d["can_redo"]
    d = store.undo(d["id"])
    d = store.undo(d["id"])
    assert d["state"]["n"] == 1 and d["can_redo"]
    d = store.redo(d["id"])
    assert d["state"]["n"] == 2
    d = store.add_step(d["id"], d["revision"], "branch", state(20))
    assert d["state"]["n"] == 20 and not d["can_redo"]
    assert store.undo(d["id"])["state"]["n"] == 2
    assert store.undo(d["id"])["state"]["n"] == 1
    assert [store.redo(d["id"])["state"]["n"] for _ in range(2)] == [2, 20]
    with pytest.raises(NoSuchStep):
        store.redo(d["id"])


def test_a_stale_revision_is_refused_and_names_the_current_one(store):
    d = store.create("walk", state(0))
    store.add_step(d["id"], 0, "mine", state(1))
    with pytest.raises(StaleRevision, match="at revision 1, not 0") as caught:
        store.add_step(d["id"], 0, "theirs", state(2))
    assert caught.value.current_revision == 1
    with pytest.raises(StaleRevision):
        store.set_camera(d["id"], 0, json.dumps({"zoom": 2}))
    assert store.get(d["id"])["state"]["n"] == 1


def test_camera_is_saved_without_an_undo_step_and_survives_undo(store):
    d = store.create("walk", state(0))
    d = store.add_step(d["id"], d["revision"], "stroke", state(1, {"zoom": 1}))
    d = store.set_camera(d["id"], d["revision"], json.dumps({"zoom": 3}))
    assert d["state"] == {"mode": "two-stage", "n": 1, "camera_state": {"zoom": 3}} and d["revision"] == 2
    d = store.undo(d["id"])
    assert d["state"]["n"] == 0 and d["state"]["camera_state"] == {"zoom": 3} and not d["can_undo"]


def test_unknown_design(store):
    with pytest.raises(UnknownDesign, match="no design 7"):
        store.get(7)
    with pytest.raises(UnknownDesign):
        store.add_step(7, 0, "x", state(1))
    with pytest.raises(UnknownDesign):
        store.undo(7)


def test_list_is_most_recently_edited_first(store):
    a = store.create("a", state(0))
    b = store.create("b", state(0))
    assert [d["name"] for d in store.list()] == ["b", "a"]
    store.add_step(a["id"], 0, "edit", state(1))
    listed = store.list()
    assert [d["name"] for d in listed] == ["a", "b"]
    assert set(listed[0]) == {"id", "name", "created", "updated", "revision"}


def test_a_reference_is_kept_replaced_and_deleted_with_its_design(store):
    d = store.create("walk", state(0))
    assert store.reference(d["id"]) is None
    store.set_reference(d["id"], "a.bvh", b"\x1f\x8b first")
    store.set_reference(d["id"], "b.bvh", b"second")
    assert store.reference(d["id"]) == ("b.bvh", b"second")
    assert store.get(d["id"]) == {**d, "has_reference": True}  # not an undo step, no new revision
    store.delete_reference(d["id"])
    assert store.reference(d["id"]) is None and not store.get(d["id"])["has_reference"]
    for call in (lambda: store.set_reference(99, "a.bvh", b"x"), lambda: store.reference(99),
                 lambda: store.delete_reference(99)):
        with pytest.raises(UnknownDesign, match="no design 99"):
            call()


def test_everything_survives_reopening_and_the_file_is_in_wal_mode(tmp_path):
    path = tmp_path / "sub" / "designs.sqlite"
    first = DesignStore.open(path)
    d = first.create("walk", state(0))
    d = first.add_step(d["id"], 0, "one", state(1))
    d = first.add_step(d["id"], 1, "two", state(2))
    d = first.undo(d["id"])
    first.set_reference(d["id"], "walk.bvh", b"HIERARCHY")
    # No close: what a crash leaves behind must be enough.
    second = DesignStore.open(path)
    assert second.get(d["id"]) == {**d, "has_reference": True}
    assert second.redo(d["id"])["state"]["n"] == 2
    assert second.reference(d["id"]) == ("walk.bvh", b"HIERARCHY")
    with sqlite3.connect(path) as raw:
        assert raw.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    first.close()
    second.close()


def test_concurrent_edits_of_one_revision_let_exactly_one_win(store):
    d = store.create("walk", state(0))
    outcomes = []

    def edit(n):
        try:
            store.add_step(d["id"], 0, f"edit {n}", state(n))
            outcomes.append("saved")
        except StaleRevision:
            outcomes.append("stale")

    threads = [threading.Thread(target=edit, args=(n,)) for n in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(outcomes) == ["saved"] + ["stale"] * 7
    assert store.get(d["id"])["revision"] == 1


@pytest.mark.parametrize("content", [b"this is not a database\n" * 100, b"SQLite format 3\x00" + b"\xff" * 5000])
def test_a_corrupt_file_is_moved_aside_and_a_fresh_store_starts(tmp_path, caplog, content):
    path = tmp_path / "designs.sqlite"
    path.write_bytes(content)
    store = DesignStore.open(path)
    assert store.list() == []
    store.create("fresh", state(0))
    aside = list(tmp_path.glob("designs.sqlite.corrupt-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == content
    assert "kept as" in caplog.text and str(aside[0]) in caplog.text
    store.close()


def test_another_programs_sqlite_file_is_kept_aside_not_written(tmp_path):
    path = tmp_path / "designs.sqlite"
    with sqlite3.connect(path) as other:
        other.execute("CREATE TABLE invoices (n INTEGER)")
        other.execute("INSERT INTO invoices VALUES (42)")
    other.close()
    DesignStore.open(path).close()
    (aside,) = tmp_path.glob("designs.sqlite.corrupt-*")
    with sqlite3.connect(aside) as kept:
        assert kept.execute("SELECT n FROM invoices").fetchall() == [(42,)]
    kept.close()


def test_a_file_locked_by_another_program_is_left_alone(tmp_path, monkeypatch):
    path = tmp_path / "designs.sqlite"
    DesignStore.open(path).close()
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("PRAGMA locking_mode=EXCLUSIVE")
    holder.execute("BEGIN EXCLUSIVE")
    monkeypatch.setattr(designs, "BUSY_SECONDS", 0.1)
    with pytest.raises(DesignError, match="locked by another program"):
        DesignStore.open(path)
    holder.close()
    assert list(tmp_path.glob("*.corrupt-*")) == []
    DesignStore.open(path).close()


def test_default_path_follows_dualmotion_data(tmp_path, monkeypatch):
    monkeypatch.setenv("DUALMOTION_DATA", str(tmp_path))
    assert default_path() == tmp_path / "designs.sqlite"
    monkeypatch.delenv("DUALMOTION_DATA")
    monkeypatch.setenv("HOME", str(tmp_path))
    assert default_path() == tmp_path / ".local" / "share" / "dualmotion" / "designs.sqlite"
