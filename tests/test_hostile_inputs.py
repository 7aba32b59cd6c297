"""Hand-written hostile requests: each gets a readable 4xx (or a real answer), never a 500.

Broken JSON, the raw ``NaN``/``Infinity`` tokens Python's json emits, wrong
shapes, strokes of 0, 1, 10,000 and 100,000 points, cameras that cannot
project, unknown windows and limbs, oversized and bomb uploads, and many
threads editing one design at the same revision.
"""

from __future__ import annotations

import gzip
import json
import threading

import numpy as np
import pytest

from dualmotion.server.limits import JSON_LIMIT, UPLOAD_LIMIT
from dualmotion.server.models import MAX_STROKE_POINTS
from dualmotion.sketch import Camera

CAMERA = Camera.look_at(eye=[0, 6, 7], target=[0, 0, 1.5], up=[0, 1, 0], fov_deg=50, width=1280, height=800)
CAMERA_JSON = {"view_projection": CAMERA.elements(), "width": 1280, "height": 800}


@pytest.fixture(scope="module")
def stroke(db) -> list[list[float]]:
    """A real window's centre-of-mass path as the camera shows it."""
    ground = db.global_trajectories()[db.n_windows // 3]
    return CAMERA.project(np.column_stack([ground[:, 0], np.zeros(len(ground)), ground[:, 1]]))[0].tolist()


def assert_readable(response, *statuses: int) -> str:
    """The response has one of ``statuses`` and, when an error, a one-string detail."""
    assert response.status_code in statuses, (response.status_code, response.text[:300])
    if response.status_code >= 400:
        detail = response.json()["detail"]
        assert isinstance(detail, str) and detail, response.text[:300]
        return detail
    return ""


def post_raw(client, path: str, body: bytes | str):
    return client.post(path, content=body, headers={"content-type": "application/json"})


@pytest.mark.parametrize("body", [
    b"", b"{", b"}", b"null", b"[]", b"42", b'"text"', b"{'single': 'quotes'}", b'{"points": [[1, 2]]',
    b"\xff\xfe\x00{", b"\x00" * 100, "{\"points\": [[1, 2]], \"camera\": \u2028 }".encode(),
    b"[" * 100_000 + b"]" * 100_000,  # nesting deep enough to exhaust a recursive parser
    b'{"k": ' + b"9" * 5000 + b"}",   # longer than Python's int() will read
    b'{"points": [[1e400, 0]]}',      # json reads 1e400 as infinity
])
@pytest.mark.parametrize("path", ["/api/query/global", "/api/query/local", "/api/compose", "/api/designs"])
def test_invalid_json_is_a_readable_4xx(client, path, body):
    if path == "/api/designs" and body == b"":
        pytest.skip("the new-design body is optional")
    assert_readable(post_raw(client, path, body), 400, 422)


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_raw_nan_and_infinity_tokens_are_refused_everywhere(client, db, token, stroke):
    window = db.window_ids[0]
    bodies = {
        "/api/query/global": f'{{"points": [[{token}, 1], [2, 3]], "camera": {json.dumps(CAMERA_JSON)}}}',
        "/api/query/local": f'{{"limb": "head", "points": [[1, 2], [3, 4]], "camera": '
                            f'{{"view_projection": [{token}{", 0" * 15}], "width": 800, "height": 600}}}}',
        "/api/compose": f'{{"global": {{"window": "{window}", "placement": {{"translation": [0, 0, 0], "yaw": {token}}}}}}}',
        "/api/query/one-stage-limb": f'{{"limb": "head", "points": {json.dumps(stroke)}, "camera": {json.dumps(CAMERA_JSON)},'
                                     f' "placement": {{"translation": [{token}, 0, 0], "yaw": 0}}}}',
    }
    for path, body in bodies.items():
        assert "finite" in assert_readable(post_raw(client, path, body), 422).lower(), path
    design = client.post("/api/designs", json={}).json()
    put = client.put(f"/api/designs/{design['id']}/camera", content=f'{{"base_revision": 0, "camera_state": {{"zoom": {token}}}}}',
                     headers={"content-type": "application/json"})
    assert_readable(put, 422)
    step = post_raw(client, f"/api/designs/{design['id']}/steps",
                    f'{{"base_revision": 0, "state": {{"global": {{"window": "{window}", "placement": {{}}, '
                    f'"stroke": [[0, {token}]], "camera": {json.dumps(CAMERA_JSON)}}}}}}}')
    assert_readable(step, 422)
    assert client.get(f"/api/designs/{design['id']}").json()["revision"] == 0  # nothing stored
    assert_readable(client.get(f"/api/windows/{window}/motion", params={"x": token.lower()}), 422)


@pytest.mark.parametrize("body", [
    {"points": [[1, 2]]},                                             # no camera
    {"points": [1, 2, 3], "camera": CAMERA_JSON},                     # flat list
    {"points": [[1, 2, 3]], "camera": CAMERA_JSON},                   # 3-D points
    {"points": [["1", "2"]], "camera": CAMERA_JSON, "k": "five"},
    {"points": {"x": 1}, "camera": CAMERA_JSON},
    {"points": [[1, 2]], "camera": {**CAMERA_JSON, "view_projection": [1.0] * 15}},
    {"points": [[1, 2]], "camera": {**CAMERA_JSON, "width": 0}},
    {"points": [[1, 2]], "camera": {**CAMERA_JSON, "height": -800}},
    {"points": [[1, 2]], "camera": {**CAMERA_JSON, "width": 10**12}},
    {"points": [[1, 2]], "camera": CAMERA_JSON, "k": 0},
    {"points": [[1, 2]], "camera": CAMERA_JSON, "k": 10**6},
    {"points": [[1, 2]], "camera": CAMERA_JSON, "space": "sky"},
    {"points": [[1, 2]], "camera": CAMERA_JSON, "partial": "maybe"},
    {"points": [[1, 2]], "camera": CAMERA_JSON, "unexpected": True},
    {"points": [[1e7, 2]], "camera": CAMERA_JSON},
])
def test_wrong_shapes_are_422(client, body):
    assert_readable(client.post("/api/query/global", json=body), 422)


@pytest.mark.parametrize("points", [0, 1, 2, MAX_STROKE_POINTS, MAX_STROKE_POINTS + 1, 100_000])
@pytest.mark.parametrize("partial", [False, True])
def test_strokes_of_any_length_get_an_answer_or_a_readable_refusal(client, stroke, points, partial):
    # Long strokes repeat the real path; a one-point stroke is a tap.
    line = (stroke * (points // len(stroke) + 1))[:points]
    for path, extra in (("/api/query/global", {}), ("/api/query/global", {"space": "ground"}),
                        ("/api/query/local", {"limb": "left_hand"})):
        response = client.post(path, json={"points": line, "camera": CAMERA_JSON, "partial": partial, **extra})
        if points == 0 or points > MAX_STROKE_POINTS:
            assert "points" in assert_readable(response, 422)
        else:
            assert_readable(response, 200, 422)
            if response.status_code == 200:
                assert 1 <= len(response.json()["matches"]) <= 5


SINGULAR = {
    "zeros": [0.0] * 16,
    "rank one": [1.0] * 16,
    "no depth": [1.0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1],
    "tiny": [1e-300, 0, 0, 0, 0, 1e-300, 0, 0, 0, 0, 1e-300, 0, 0, 0, 0, 1e-300],
    "huge and flat": [1e9, 1e9, 1e9, 1e9] * 4,
}


@pytest.mark.parametrize("name", SINGULAR)
def test_singular_cameras_are_refused_by_every_query(client, stroke, name):
    camera = {"view_projection": SINGULAR[name], "width": 1280, "height": 800}
    for path, extra in (("/api/query/global", {}), ("/api/query/global", {"space": "ground"}),
                        ("/api/query/local", {"limb": "head"}),
                        ("/api/query/one-stage-limb", {"limb": "head", "placement": {"translation": [0, 0, 0], "yaw": 0}})):
        detail = assert_readable(client.post(path, json={"points": stroke, "camera": camera, **extra}), 422)
        assert "camera" in detail.lower() or "singular" in detail.lower(), detail


def test_a_camera_looking_away_from_everything_is_refused_or_answered(client, stroke):
    away = Camera.look_at(eye=[0, 1, 0], target=[0, 50, 0], up=[0, 0, 1], fov_deg=10, width=1280, height=800)
    camera = {"view_projection": away.elements(), "width": 1280, "height": 800}
    for space in ("screen", "ground"):
        assert_readable(client.post("/api/query/global", json={"points": stroke, "camera": camera, "space": space}),
                        200, 422)


def test_a_stroke_drawn_ten_kilometres_away_is_refused_not_a_500(client):
    # The camera panned 10 km along x, looking down at the ground as usual. Found by schemathesis:
    # matches placed there broke the API's own Placement bound and answered 500.
    far = Camera.look_at(eye=[10_005, 6, 7], target=[10_005, 0, 1.5], up=[0, 1, 0], fov_deg=50, width=1280, height=800)
    camera = {"view_projection": far.elements(), "width": 1280, "height": 800}
    for space in ("screen", "ground"):
        response = client.post("/api/query/global",
                               json={"points": [[640, 400], [700, 380], [760, 350]], "camera": camera, "space": space})
        assert_readable(response, 422)


@pytest.mark.parametrize("window", ["nope@0", "02_01@999999", "02_01@-1", "@", "02_01@0x10", "a" * 200, "02_01@1e3"])
def test_unknown_windows_are_404_everywhere(client, db, window):
    known = db.window_ids[0]
    assert window not in db.window_ids
    assert window in assert_readable(client.get(f"/api/windows/{window}/motion"), 404)
    assert_readable(client.post("/api/compose", json={"global": {"window": window}}), 404)
    assert_readable(client.post("/api/export", json={"global": {"window": known}, "limbs": {"head": window}}), 404)
    design = client.post("/api/designs", json={}).json()
    state = {"global": {"window": window, "placement": {}, "stroke": [], "camera": CAMERA_JSON}}
    assert_readable(client.post(f"/api/designs/{design['id']}/steps", json={"base_revision": 0, "state": state}), 404)


@pytest.mark.parametrize("limb", ["tail", "Head", "left hand", "", "left_leg", "__proto__"])
def test_unknown_limbs_are_422_everywhere(client, db, stroke, limb):
    window = db.window_ids[0]
    assert_readable(client.post("/api/query/local", json={"limb": limb, "points": stroke, "camera": CAMERA_JSON}), 422)
    assert_readable(client.post("/api/compose", json={"global": {"window": window}, "limbs": {limb: window}}), 422)
    design = client.post("/api/designs", json={}).json()
    state = {"limb": limb}
    assert_readable(client.post(f"/api/designs/{design['id']}/steps", json={"base_revision": 0, "state": state}), 422)


@pytest.mark.parametrize("design", ["0", "-1", str(2**63), "abc", "1.5", "1e3", "%00"])
def test_malformed_design_ids_are_refused(client, design):
    assert_readable(client.get(f"/api/designs/{design}"), 404, 422)
    assert_readable(client.post(f"/api/designs/{design}/undo"), 404, 422)


def test_bodies_declared_too_large_are_refused_before_they_are_sent(client):
    # The server answers from the Content-Length alone; the client never sends the promised bytes.
    response = client.post("/api/reference", content=b"", headers={
        "content-type": "multipart/form-data; boundary=x", "content-length": str(UPLOAD_LIMIT * 4)})
    assert "16 MB" in assert_readable(response, 413)
    response = client.post("/api/designs", content=b"{}", headers={"content-type": "application/json",
                                                                    "content-length": str(JSON_LIMIT + 1)})
    assert "4 MB" in assert_readable(response, 413)


def test_a_gzip_bomb_upload_is_refused(client):
    # 200 gzip members of 1 MB of spaces each: 200 kB on the wire, 200 MB inflated.
    bomb = gzip.compress(b"HIERARCHY\n", mtime=0) + gzip.compress(b" " * (1 << 20), mtime=0) * 200
    assert len(bomb) < 1 << 20
    assert "MB" in assert_readable(client.post("/api/reference", files={"file": ("bomb.bvh.gz", bomb)}), 413, 422)


def test_a_small_gzip_of_an_enormous_valid_bvh_is_refused(client, mocap):
    # Real frames repeated compress 200-fold: refused when inflated past the
    # upload limit, rather than parsed for many seconds and gigabytes.
    head, _, body = gzip.decompress((mocap / "cmu-bvh/02_01.bvh.gz").read_bytes()).decode().partition("\r\nMOTION\r\n")
    frame = body.split("\r\n")[2]
    frames = 2 * UPLOAD_LIMIT // len(frame)
    text = f"{head}\nMOTION\nFrames: {frames}\nFrame Time: 0.008333\n" + f"{frame}\n" * frames
    packed = gzip.compress(text.encode(), compresslevel=1, mtime=0)
    assert len(packed) < UPLOAD_LIMIT // 4
    assert "MB" in assert_readable(client.post("/api/reference", files={"file": ("long.bvh.gz", packed)}), 413, 422)


@pytest.mark.parametrize("content", [
    b"", b"HIERARCHY", b"\x1f\x8b\x08\x00garbage", b"\xff" * 1000, b"MOTION\nFrames: 99999999999\n",
])
def test_broken_reference_uploads_are_readable_422(client, content):
    assert_readable(client.post("/api/reference", files={"file": ("broken.bvh", content)}), 422)


def test_concurrent_edits_of_one_revision_let_exactly_one_win_per_revision(client, db):
    design = client.post("/api/designs", json={"name": "race"}).json()["id"]
    window = db.window_ids[0]
    threads, rounds = 8, 12
    results: list[list[tuple[int, int]]] = [[] for _ in range(rounds)]
    barrier = threading.Barrier(threads)

    def edit(writer: int) -> None:
        for r in range(rounds):
            barrier.wait()  # everyone reads the same revision, then everyone writes
            state = {"global": {"window": window, "placement": {"translation": [writer, 0, r], "yaw": 0},
                                "stroke": [[writer, r]], "camera": CAMERA_JSON}}
            response = client.post(f"/api/designs/{design}/steps", json={"base_revision": r, "label": f"{writer}",
                                                                         "state": state})
            results[r].append((writer, response.status_code))
            barrier.wait()

    workers = [threading.Thread(target=edit, args=(w,)) for w in range(threads)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(120)
    winners = []
    for r, outcomes in enumerate(results):
        statuses = sorted(status for _, status in outcomes)
        assert statuses == [200] + [409] * (threads - 1), (r, statuses)
        winners.append(next(writer for writer, status in outcomes if status == 200))
    final = client.get(f"/api/designs/{design}").json()
    assert final["revision"] == rounds
    # The history holds exactly the winners' states, newest first when undoing.
    for r in reversed(range(rounds)):
        assert final["state"]["global"]["stroke"] == [[winners[r], r]]
        final = client.post(f"/api/designs/{design}/undo").json()
    assert final["state"]["global"] is None and not final["can_undo"]
