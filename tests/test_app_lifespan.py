"""One app, several lifespans: each start opens the design store again, each stop closes it.

A test client, a test framework or a server that restarts its app in
process ends one lifespan and begins another on the same app object; the
designs stored during the first must be served during the second.
"""

from __future__ import annotations

from fastapi.testclient import TestClient

from dualmotion.server import create_app


def test_one_app_serves_designs_in_two_lifespans_in_a_row(db, tmp_path):
    app = create_app(db, tmp_path / "designs.sqlite")
    with TestClient(app) as first:
        made = first.post("/api/designs", json={"name": "walk then wave"})
        assert made.status_code == 201, made.text
        design = made.json()
        moved = first.put(f"/api/designs/{design['id']}/camera",
                          json={"base_revision": 0, "camera_state": {"zoom": 2}})
        assert moved.status_code == 200, moved.text
    with TestClient(app) as second:
        listed = second.get("/api/designs")
        assert listed.status_code == 200, listed.text
        assert [(d["id"], d["name"]) for d in listed.json()] == [(design["id"], "walk then wave")]
        again = second.get(f"/api/designs/{design['id']}").json()
        assert again["state"]["camera_state"] == {"zoom": 2}
        assert second.post("/api/designs", json={"name": "second"}).status_code == 201
    with TestClient(app) as third:
        assert [d["name"] for d in third.get("/api/designs").json()] == ["second", "walk then wave"]
