"""Designs named from what they hold until the person names them, so two past designs can be told apart."""

from __future__ import annotations

import json
import sqlite3

from dualmotion.server.designs import APPLICATION_ID, DesignStore

CAMERA = {"view_projection": [1.34, 0, 0, 0, 0, 1.72, -0.6, -0.6, 0, -1.29, -0.8, -0.8, 0, 0, 9.8, 10],
          "width": 1280, "height": 800}


def window_state(body: str, **limbs: str) -> dict:
    entry = {"stroke": [[600, 500], [700, 450]], "camera": CAMERA, "matches": []}
    return {"global": {"window": body, "placement": {"translation": [0, 0, 0], "yaw": 0}, **entry},
            "limbs": {limb: {"window": w, **entry} for limb, w in limbs.items()}}


def sequence_state(clips: list[str], **limbs: str) -> dict:
    entry = {"stroke": [[600, 500], [700, 450]], "camera": CAMERA, "matches": []}
    segments = [{"clip": c, "start": 0, "stop": 30, "placement": {"translation": [0, 0, 0], "yaw": 0}} for c in clips]
    return {"sequence": {"segments": segments, "segment": None, **entry,
                         "limbs": {limb: {"pieces": [{"window": w, "at": 0}], **entry} for limb, w in limbs.items()}}}


def step(client, design: dict, state: dict) -> dict:
    response = client.post(f"/api/designs/{design['id']}/steps", json={"base_revision": design["revision"],
                                                                      "label": "stroke", "state": state})
    assert response.status_code == 200, response.text
    return response.json()


def test_a_design_is_named_from_its_content_at_every_step_undo_and_redo(client, db):
    descriptions = {c.id: c.description for c in db.clips}
    assert (descriptions["05_01"], descriptions["09_03"], descriptions["14_02"]) == ("walk", "run", "boxing")
    d = client.post("/api/designs", json={}).json()
    assert d["name"] == "New design"
    d = step(client, d, window_state("05_01@0"))
    assert d["name"] == "walk"
    d = step(client, d, window_state("05_01@0", left_hand="14_02@10", head="05_01@20"))
    assert d["name"] == "walk + head: walk + left hand: boxing"  # limbs in the order of LIMBS
    d = step(client, d, sequence_state(["05_01", "05_01", "09_03"], left_hand="14_02@10"))
    assert d["name"] == "walk, run + left hand: boxing"  # a repeat said once
    assert client.get("/api/designs").json()[0]["name"] == d["name"]
    assert client.post(f"/api/designs/{d['id']}/undo").json()["name"] == "walk + head: walk + left hand: boxing"
    assert client.post(f"/api/designs/{d['id']}/redo").json()["name"] == "walk, run + left hand: boxing"


def test_a_renamed_design_keeps_its_name_and_a_named_one_is_never_renamed(client):
    d = step(client, client.post("/api/designs", json={}).json(), window_state("05_01@0"))
    renamed = client.put(f"/api/designs/{d['id']}/name", json={"name": "  my first walk "})
    assert renamed.status_code == 200 and renamed.json()["name"] == "my first walk"
    assert renamed.json()["revision"] == d["revision"]  # not an undo step
    d = step(client, renamed.json(), window_state("09_03@0"))
    assert d["name"] == "my first walk"
    assert client.post(f"/api/designs/{d['id']}/undo").json()["name"] == "my first walk"
    given = step(client, client.post("/api/designs", json={"name": "boxing study"}).json(), window_state("14_02@0"))
    assert given["name"] == "boxing study"
    for bad in ({"name": "   "}, {"name": "x" * 201}, {}, {"name": 3}):
        response = client.put(f"/api/designs/{d['id']}/name", json=bad)
        assert response.status_code == 422, bad
    assert client.put("/api/designs/999999/name", json={"name": "x"}).status_code == 404


def test_a_store_of_schema_2_keeps_its_designs_and_names_the_pages_ones_from_now_on(tmp_path):
    path = tmp_path / "designs.sqlite"
    old = sqlite3.connect(path)
    old.executescript(f"""
        CREATE TABLE designs (id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, created TEXT NOT NULL,
            updated TEXT NOT NULL, revision INTEGER NOT NULL, cursor INTEGER NOT NULL, camera_state TEXT NOT NULL,
            touched INTEGER NOT NULL);
        CREATE TABLE steps (design INTEGER NOT NULL REFERENCES designs(id) ON DELETE CASCADE,
            position INTEGER NOT NULL, label TEXT NOT NULL, created TEXT NOT NULL, state TEXT NOT NULL,
            PRIMARY KEY (design, position));
        CREATE TABLE reference_motions (design INTEGER PRIMARY KEY REFERENCES designs(id) ON DELETE CASCADE,
            filename TEXT NOT NULL, data BLOB NOT NULL, stored TEXT NOT NULL);
        PRAGMA application_id = {APPLICATION_ID};
        PRAGMA user_version = 2;""")
    for name in ("Sketch Dec 22, 12:39 AM", "long walk"):
        old.execute("INSERT INTO designs (name, created, updated, revision, cursor, camera_state, touched) "
                    "VALUES (?, 't', 't', 0, 0, '{}', 1)", (name,))
        old.execute("INSERT INTO steps VALUES (last_insert_rowid(), 0, 'new design', 't', '{}')")
    old.commit()
    old.close()
    store = DesignStore.open(path)
    named = lambda state: f"content {json.dumps(state)}"  # noqa: E731
    first, second = (store.add_step(i, 0, "stroke", '{"n": 1}', named) for i in (1, 2))
    assert (first["name"], second["name"]) == ('content {"n": 1}', "long walk")
    assert sqlite3.connect(path).execute("PRAGMA user_version").fetchone()[0] == 3
    store.close()
