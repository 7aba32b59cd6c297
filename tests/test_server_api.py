"""The HTTP API over the real default database: shapes, retrieval, composition, designs, errors."""

from __future__ import annotations

import gzip
import json
import math

import numpy as np
import pytest
from fastapi.testclient import TestClient

from dualmotion.database import LIMBS
from dualmotion.io import parse_bvh
from dualmotion.server import create_app
from dualmotion.server.rest_pose import rest_window
from dualmotion.sketch import Camera

GLOBAL_CAMERA = Camera.look_at(eye=[0, 6, 7], target=[0, 0, 1.5], up=[0, 1, 0], fov_deg=50, width=1280, height=800)
# The local stage looks at the body from its front-left, a little above (body frame: faces +Z).
LOCAL_CAMERA = Camera.look_at(eye=[1.2, 0.6, 2.0], target=[0, 0.3, 0], up=[0, 1, 0], fov_deg=50, width=1280, height=800)


def camera_json(camera: Camera) -> dict:
    return {"view_projection": [float(v) for v in camera.elements()], "width": 1280, "height": 800}


def stroke_of_window(db, w: int) -> list:
    """A window's own centre-of-mass path on the ground, as the global camera shows it."""
    ground = db.global_trajectories()[w]
    points = np.column_stack([ground[:, 0], np.zeros(len(ground)), ground[:, 1]])
    return GLOBAL_CAMERA.project(points)[0].tolist()


def local_stroke_of_window(db, limb: str, w: int) -> list:
    return LOCAL_CAMERA.project(db.limb_trajectories(limb)[w])[0].tolist()


def test_info_describes_the_default_database(client, db):
    info = client.get("/api/info").json()
    assert info == {"clips": len(db.clips), "windows": db.n_windows, "frames": int(db.com.shape[0]),
                    "fps": db.fps, "window_length": db.window_length, "skeletons": len(db.skeletons),
                    "limbs": ["head", "left_hand", "right_hand", "left_foot", "right_foot"]}
    assert info["windows"] > 1000 and info["window_length"] == 100


def test_window_motion_has_display_shapes_and_applies_the_placement(client, db):
    w = db.window_ids[len(db.window_ids) // 2]
    plain = client.get(f"/api/windows/{w}/motion").json()
    frames, joints = plain["frames"], len(plain["names"])
    assert frames == db.window_length and plain["fps"] == db.fps
    assert len(plain["parents"]) == joints and plain["parents"][0] == -1
    assert np.array(plain["positions"]).shape == (frames, joints, 3)
    assert np.array(plain["com"]).shape == (frames, 3) and len(plain["heading"]) == frames
    assert set(plain["limbs"]) == set(LIMBS)
    assert all(np.array(path).shape == (frames, 3) for path in plain["limbs"].values())
    # The window is normalised: its centre of mass starts above the origin, feet on the floor.
    com = np.array(plain["com"])
    assert np.allclose(com[0, [0, 2]], 0, atol=1e-4)
    assert np.array(plain["positions"])[..., 1].min() == pytest.approx(0, abs=0.05)

    placed = client.get(f"/api/windows/{w}/motion", params={"x": 2.0, "z": -1.0, "yaw": math.pi / 2}).json()
    turn = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # +90 deg about +Y: +Z toward +X
    expected = np.array(plain["positions"]) @ turn.T + [2.0, 0.0, -1.0]
    assert np.allclose(placed["positions"], expected, atol=1e-4)
    assert np.allclose(np.unwrap(placed["heading"]), np.unwrap(plain["heading"]) + math.pi / 2, atol=1e-4)
    # Body-frame paths do not depend on where the body is placed.
    assert np.allclose(placed["limbs"]["left_hand"], plain["limbs"]["left_hand"], atol=1e-4)


def test_window_motion_shows_what_retrieval_searches(client, db):
    """The page draws the very paths the queries match: the database's own limb paths, COM and heading."""
    w = 1234
    shown = client.get(f"/api/windows/{db.window_ids[w]}/motion", params={"x": 3.0, "z": 1.0, "yaw": 1.0}).json()
    for limb in LIMBS:
        assert np.allclose(shown["limbs"][limb], db.limb_trajectories(limb)[w], atol=2e-4)
    turn = np.angle(np.exp(1j * (np.array(shown["heading"]) - 1.0 - db.heading[db.window_rows()[w]])))
    assert np.abs(turn).max() < 2e-4
    x, z = db.global_trajectories()[w].T
    placed = np.column_stack([x * math.cos(1) + z * math.sin(1), -x * math.sin(1) + z * math.cos(1)]) + [3.0, 1.0]
    assert np.allclose(np.array(shown["com"])[:, [0, 2]], placed, atol=2e-4)


@pytest.mark.parametrize("space", ["screen", "ground"])
def test_global_query_finds_a_window_from_its_own_path(client, db, space):
    w = db.n_windows // 3
    body = {"points": stroke_of_window(db, w), "camera": camera_json(GLOBAL_CAMERA), "space": space}
    result = client.post("/api/query/global", json=body).json()
    matches = result["matches"]
    assert len(matches) == 5 and result["elapsed_ms"] > 0
    assert matches[0]["window"] == db.window_ids[w] and matches[0]["distance"] == pytest.approx(0, abs=1.0)
    assert [m["distance"] for m in matches] == sorted(m["distance"] for m in matches)
    assert all(len(m["polyline"]) >= 2 and set(m["placement"]) == {"translation", "yaw"} for m in matches)


def test_partial_global_query_matches_a_prefix(client, db):
    w = db.n_windows // 3
    stroke = stroke_of_window(db, w)
    body = {"points": stroke[:30], "camera": camera_json(GLOBAL_CAMERA), "partial": True}
    matches = client.post("/api/query/global", json=body).json()["matches"]
    assert len(matches) == 5
    # The full window's first 30 frames fit exactly; best prefixes are never worse than zero.
    assert matches[0]["distance"] == pytest.approx(0, abs=1.0)


def test_local_query_finds_a_limb_window_from_its_own_path(client, db):
    w = db.n_windows // 4
    body = {"limb": "left_hand", "points": local_stroke_of_window(db, "left_hand", w),
            "camera": camera_json(LOCAL_CAMERA)}
    matches = client.post("/api/query/local", json=body).json()["matches"]
    assert len(matches) == 5 and matches[0]["window"] == db.window_ids[w]
    assert all(len(m["polyline"]) >= 2 for m in matches)


def test_one_stage_limb_query_returns_five_matches(client, db):
    body = {"limb": "right_hand", "points": stroke_of_window(db, 10), "camera": camera_json(GLOBAL_CAMERA),
            "placement": {"translation": [0.5, 0, 0.5], "yaw": 0.3}}
    result = client.post("/api/query/one-stage-limb", json=body)
    assert result.status_code == 200 and len(result.json()["matches"]) == 5


def choice(db) -> dict:
    return {"global": {"window": db.window_ids[50], "placement": {"translation": [1.0, 0.0, -2.0], "yaw": 0.7}},
            "limbs": {"left_hand": db.window_ids[900], "head": db.window_ids[1500]}}


def test_compose_and_export_agree_joint_for_joint(client, db):
    shown = client.post("/api/compose", json=choice(db)).json()
    assert shown["frames"] == db.window_length
    exported = client.post("/api/export", json=choice(db))
    assert exported.status_code == 200 and exported.headers["content-type"].startswith("text/plain")
    disposition = exported.headers["content-disposition"]
    assert disposition.startswith("attachment;") and disposition.endswith('.bvh"')
    motion = parse_bvh(exported.text, "export.bvh")
    assert list(motion.skeleton.names) == shown["names"]
    positions = motion.global_positions()
    scale = np.ptp(np.array(shown["positions"])[..., 1]) / np.ptp(positions[..., 1])  # file units -> metres
    assert np.allclose(positions * scale, shown["positions"], atol=1e-3)
    # The body is the placed window, the limbs come from elsewhere (as grafted: the balance after it moves the
    # pelvis and the legs, test_balance.py).
    shown = client.post("/api/compose", json={**choice(db), "balance": False}).json()
    body = client.get(f"/api/windows/{db.window_ids[50]}/motion", params={"x": 1.0, "z": -2.0, "yaw": 0.7}).json()
    profile = db.profile_of(50)
    legs = [profile.root, profile.left_ankle, profile.right_ankle]
    assert np.allclose(np.array(shown["positions"])[:, legs], np.array(body["positions"])[:, legs], atol=1e-4)
    hand = profile.left_hand
    assert not np.allclose(np.array(shown["positions"])[:, hand], np.array(body["positions"])[:, hand], atol=1e-2)


def new_design(client, name="walk") -> dict:
    response = client.post("/api/designs", json={"name": name})
    assert response.status_code == 201
    return response.json()


def state_with_global(db, window: int, zoom: float = 1.0) -> dict:
    camera = camera_json(GLOBAL_CAMERA)
    stroke = stroke_of_window(db, window)
    return {"mode": "two-stage", "stage": "global", "limb": "left_hand",
            "global": {"window": db.window_ids[window], "placement": {"translation": [0, 0, 0], "yaw": 0},
                       "stroke": stroke, "camera": camera, "matches": []},
            "limbs": {}, "camera_state": {"zoom": zoom}}


def test_design_steps_undo_redo_camera_and_conflict(client, db):
    d = new_design(client)
    assert d["revision"] == 0 and d["state"]["global"] is None and not d["can_undo"]
    assert client.get(f"/api/designs/{d['id']}/motion").status_code == 404

    first = state_with_global(db, 5)
    d = client.post(f"/api/designs/{d['id']}/steps", json={"base_revision": 0, "label": "stroke", "state": first}).json()
    assert d["revision"] == 1 and d["can_undo"] and d["state"] == first
    second = state_with_global(db, 6)
    second["limbs"]["left_hand"] = {"window": db.window_ids[700], "stroke": local_stroke_of_window(db, "left_hand", 700),
                                    "camera": camera_json(LOCAL_CAMERA), "matches": []}
    d = client.post(f"/api/designs/{d['id']}/steps", json={"base_revision": 1, "label": "hand", "state": second}).json()
    assert d["state"]["limbs"]["left_hand"]["window"] == db.window_ids[700]

    stale = client.post(f"/api/designs/{d['id']}/steps", json={"base_revision": 1, "label": "x", "state": first})
    assert stale.status_code == 409 and "revision 2" in stale.json()["detail"]

    d = client.put(f"/api/designs/{d['id']}/camera", json={"base_revision": 2, "camera_state": {"zoom": 4}}).json()
    assert d["revision"] == 3 and d["state"]["camera_state"] == {"zoom": 4}
    d = client.post(f"/api/designs/{d['id']}/undo").json()
    assert d["state"]["global"]["window"] == db.window_ids[5] and d["state"]["limbs"] == {}
    assert d["state"]["camera_state"] == {"zoom": 4} and d["can_redo"]
    d = client.post(f"/api/designs/{d['id']}/redo").json()
    assert d["state"]["limbs"]["left_hand"]["window"] == db.window_ids[700] and not d["can_redo"]
    assert client.post(f"/api/designs/{d['id']}/redo").status_code == 409

    motion = client.get(f"/api/designs/{d['id']}/motion").json()
    composed = client.post("/api/compose", json={"global": {"window": db.window_ids[6]},
                                                  "limbs": {"left_hand": db.window_ids[700]}}).json()
    assert motion == composed
    bvh = client.get(f"/api/designs/{d['id']}/export.bvh")
    assert bvh.headers["content-disposition"] == 'attachment; filename="walk.bvh"'
    assert parse_bvh(bvh.text).n_frames == db.window_length

    listed = client.get("/api/designs").json()
    assert listed[0] == {k: d[k] for k in ("id", "name", "created", "updated", "revision")}


def test_garbage_states_are_not_stored(client, db):
    d = new_design(client)
    good = state_with_global(db, 5)
    unknown = {**good, "global": {**good["global"], "window": "nope@0"}}
    bad_mode = {**good, "mode": "three-stage"}
    extra = {**good, "secret": 1}
    nan_camera = {**good, "camera_state": {"zoom": float("nan")}}
    for state, status, says in [(unknown, 404, "nope@0"), (bad_mode, 422, "state.mode"),
                                (extra, 422, "state.secret"), (nan_camera, 422, "camera_state")]:
        body = json.dumps({"base_revision": 0, "label": "x", "state": state})
        response = client.post(f"/api/designs/{d['id']}/steps", content=body,
                               headers={"content-type": "application/json"})
        assert response.status_code == status and says in response.json()["detail"]
    assert client.get(f"/api/designs/{d['id']}").json() == d


def test_designs_persist_across_a_new_app_on_the_same_file(db, tmp_path):
    path = tmp_path / "designs.sqlite"
    with TestClient(create_app(db, path)) as first:
        d = new_design(first, "keep me")
        d = first.post(f"/api/designs/{d['id']}/steps",
                       json={"base_revision": 0, "label": "stroke", "state": state_with_global(db, 9)}).json()
    with TestClient(create_app(db, path)) as second:
        assert second.get(f"/api/designs/{d['id']}").json() == d
        assert second.get("/api/designs").json()[0]["name"] == "keep me"


def test_reference_upload_of_a_real_bvh(client, db, mocap):
    data = (mocap / "cmu-bvh" / "02_01.bvh.gz").read_bytes()
    shown = client.post("/api/reference", files={"file": ("02_01.bvh.gz", data)}).json()
    plain = client.post("/api/reference", files={"file": ("02_01.bvh", gzip.decompress(data))}).json()
    assert shown == plain
    assert shown["fps"] == db.fps and len(shown["names"]) == 31
    # 343 frames at 120 fps last 2.85 s: 86 frames at 30 fps.
    assert shown["frames"] == 86 and np.array(shown["positions"]).shape == (86, 31, 3)
    height = np.array(shown["positions"])[0, :, 1]
    assert 1.4 < np.ptp(height) < 2.1  # a person, in metres


def test_reference_upload_errors_are_readable(client):
    bad = b"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 zero\n"
    response = client.post("/api/reference", files={"file": ("bad.bvh", bad)})
    assert response.status_code == 422 and response.json()["detail"].startswith("bad.bvh:4:")
    wrong = client.post("/api/reference", files={"file": ("notes.txt", b"hello")})
    assert wrong.status_code == 422 and ".bvh" in wrong.json()["detail"]
    # A client path never reaches the disk: only the base name is used, in messages.
    sneaky = client.post("/api/reference", files={"file": ("../../etc/passwd.bvh", b"x")})
    assert sneaky.status_code == 422 and "/etc" not in sneaky.json()["detail"]


def test_the_rest_pose_is_one_upright_still_frame_of_the_database_at_the_origin(client, db):
    rest = client.get("/api/rest-pose").json()
    assert rest["frames"] == 1 and len(rest["names"]) == len(rest["parents"]) == 31
    positions = np.array(rest["positions"][0])
    assert np.allclose(rest["com"][0][::2], 0, atol=1e-4)  # above the origin
    assert abs(positions[:, 1].min()) < 0.05 and 1.4 < np.ptp(positions[:, 1]) < 2.1  # standing on the floor
    # The database's own pose: a window's first frame as the window endpoint shows it.
    w = rest_window(db)
    assert rest["positions"][0] == client.get(f"/api/windows/{db.window_ids[w]}/motion").json()["positions"][0]
    head = db.limb_trajectories("head")[:, 0, 1]
    assert head[w] >= np.quantile(head, 0.9)


def bvh_upload(mocap, name: str = "02_01.bvh.gz") -> dict:
    return {"file": (name, (mocap / "cmu-bvh" / name).read_bytes())}


def test_a_design_keeps_its_reference_until_replaced_or_deleted(client, mocap):
    d = new_design(client)
    url = f"/api/designs/{d['id']}/reference"
    assert client.get(url).status_code == 404 and "no reference" in client.get(url).json()["detail"]
    shown = client.put(url, files=bvh_upload(mocap)).json()
    assert shown == client.post("/api/reference", files=bvh_upload(mocap)).json()
    assert client.get(url).json() == shown and shown["frames"] == 86
    # Not an edit of the design: its revision (the page's base for the next step) stays.
    assert client.get(f"/api/designs/{d['id']}").json() == {**d, "has_reference": True}
    other = client.put(url, files=bvh_upload(mocap, "01_01.bvh.gz")).json()
    assert other["frames"] != shown["frames"] and client.get(url).json() == other
    assert client.delete(url).status_code == 204 and client.get(url).status_code == 404
    assert not client.get(f"/api/designs/{d['id']}").json()["has_reference"]
    assert client.delete(url).status_code == 204  # deleting nothing is no error


def test_a_refused_reference_leaves_the_kept_one(client, mocap):
    d = new_design(client)
    url = f"/api/designs/{d['id']}/reference"
    kept = client.put(url, files=bvh_upload(mocap)).json()
    bad = client.put(url, files={"file": ("bad.bvh", b"HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 zero\n")})
    assert bad.status_code == 422 and bad.json()["detail"].startswith("bad.bvh:4:")
    assert client.put(url, files={"file": ("notes.txt", b"hello")}).status_code == 422
    huge = client.put(url, files={"file": ("big.bvh", b"0" * (17 * 1024 * 1024))})
    assert huge.status_code == 413 and "16 MB" in huge.json()["detail"]
    assert client.get(url).json() == kept


def test_references_of_unknown_designs_are_404(client, mocap):
    for response in [client.put("/api/designs/999999/reference", files=bvh_upload(mocap)),
                     client.get("/api/designs/999999/reference"), client.delete("/api/designs/999999/reference")]:
        assert response.status_code == 404 and response.json()["detail"] == "no design 999999"


def test_a_reference_survives_a_new_app_on_the_same_file(db, tmp_path, mocap):
    path = tmp_path / "designs.sqlite"
    with TestClient(create_app(db, path)) as first:
        d = new_design(first)
        shown = first.put(f"/api/designs/{d['id']}/reference", files=bvh_upload(mocap)).json()
    with TestClient(create_app(db, path)) as second:
        assert second.get(f"/api/designs/{d['id']}/reference").json() == shown


def test_too_large_bodies_get_413(client):
    huge = client.post("/api/reference", files={"file": ("big.bvh", b"0" * (17 * 1024 * 1024))})
    assert huge.status_code == 413 and "16 MB" in huge.json()["detail"]
    big_json = client.post("/api/designs", content=b'{"name": "' + b"x" * (5 * 1024 * 1024) + b'"}',
                           headers={"content-type": "application/json"})
    assert big_json.status_code == 413

    def chunks():  # no Content-Length: counted as it arrives
        for _ in range(30):
            yield b" " * (256 * 1024)

    streamed = client.post("/api/designs", content=chunks(), headers={"content-type": "application/json"})
    assert streamed.status_code == 413


CAMERA = camera_json(GLOBAL_CAMERA)


@pytest.mark.parametrize(("path", "body", "status", "says"), [
    ("/api/query/global", {"points": [[1, float("nan")]], "camera": CAMERA}, 422, "points.0.1"),
    ("/api/query/global", {"points": [], "camera": CAMERA}, 422, "points"),
    ("/api/query/global", {"points": [[1, 2]] * 10_001, "camera": CAMERA}, 422, "points"),
    ("/api/query/global", {"points": [[1, 2], [3, 4]], "camera": {**CAMERA, "view_projection": [0.0] * 16}},
     422, "singular"),
    ("/api/query/global", {"points": [[1, 2], [3, 4]], "camera": CAMERA, "space": "sky"}, 422, "space"),
    ("/api/query/local", {"limb": "tail", "points": [[1, 2], [3, 4]], "camera": CAMERA}, 422, "limb"),
    ("/api/compose", {"global": {"window": "nope@0"}}, 404, "nope@0"),
    ("/api/compose", {"global": {"window": "02_01@0", "placement": {"translation": [0, 1, 0], "yaw": 0}}},
     422, "ground"),
])
def test_bad_requests_get_readable_details(client, path, body, status, says):
    # json.dumps writes NaN as the bare NaN that Python's (and so the server's) JSON reader accepts.
    response = client.post(path, content=json.dumps(body), headers={"content-type": "application/json"})
    assert response.status_code == status
    assert isinstance(response.json()["detail"], str) and says in response.json()["detail"]


def test_unknown_ids_get_404(client):
    assert "nope@0" in client.get("/api/windows/nope@0/motion").json()["detail"]
    assert client.get("/api/designs/999999").status_code == 404
    assert client.post("/api/designs/999999/undo").status_code == 404


def test_openapi_schema_lists_the_api(client):
    paths = client.get("/openapi.json").json()["paths"]
    assert {"/api/info", "/api/query/global", "/api/designs/{design_id}/steps", "/api/reference"} <= set(paths)
