"""A design is made in a mode, and its first state (before any step, after undoing them all) keeps it."""

from __future__ import annotations

from dualmotion.sketch import Camera

CAMERA = Camera.look_at(eye=[0, 6, 7], target=[0, 0, 1.5], up=[0, 1, 0], fov_deg=50, width=1280, height=800)


def path_step(db, revision: int) -> dict:
    camera = {"view_projection": [float(v) for v in CAMERA.elements()], "width": 1280, "height": 800}
    body = {"window": db.window_ids[0], "placement": {"translation": [0, 0, 0], "yaw": 0},
            "stroke": [[600, 500], [700, 450]], "camera": camera, "matches": []}
    return {"base_revision": revision, "label": "Path stroke", "state": {"mode": "one-stage", "global": body}}


def test_a_design_is_created_in_the_mode_asked_for_and_undoes_back_to_it(client, db):
    assert client.post("/api/designs", json={}).json()["state"]["mode"] == "two-stage"
    created = client.post("/api/designs?mode=one-stage", json={"name": "baseline"})
    assert created.status_code == 201 and created.json()["state"]["mode"] == "one-stage"
    d = created.json()
    stepped = client.post(f"/api/designs/{d['id']}/steps", json=path_step(db, d["revision"]))
    assert stepped.status_code == 200, stepped.text
    undone = client.post(f"/api/designs/{d['id']}/undo").json()
    assert undone["state"]["global"] is None and undone["state"]["mode"] == "one-stage"


def test_an_unknown_mode_is_refused(client):
    refused = client.post("/api/designs?mode=three-stage")
    assert refused.status_code == 422 and "mode" in refused.text
