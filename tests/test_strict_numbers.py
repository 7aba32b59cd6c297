"""Numbers in requests are strict: ``true``, ``false`` or ``"1"`` where a number belongs is a 422, not 1.0.

Pydantic's lax mode would read ``"width": true`` as a one-pixel canvas and
``"yaw": "0.5"`` as a turn; the models refuse both, while a JSON integer is
still a number where a float belongs (JavaScript writes 0.0 as 0).
"""

from __future__ import annotations

import pytest

from dualmotion.sketch import Camera

CAMERA = Camera.look_at(eye=[0, 6, 7], target=[0, 0, 1.5], up=[0, 1, 0], fov_deg=50, width=1280, height=800)
NOT_NUMBERS = [True, False, "1", "800"]


@pytest.fixture
def stroke() -> list[list[float]]:
    """The README's stroke (a walk forward and to the right, in canvas pixels), off the integers."""
    return [[500.5, 600.25], [640.0, 500.5], [800.75, 420.0]]


def global_query(stroke) -> dict:
    return {"points": stroke, "camera": {"view_projection": CAMERA.elements(), "width": 1280, "height": 800}}


def assert_refused(response, field: str) -> None:
    assert response.status_code == 422, (response.status_code, response.text[:300])
    assert field in response.json()["detail"], response.text[:300]


@pytest.mark.parametrize("value", NOT_NUMBERS)
def test_query_camera_width_must_be_a_number(client, stroke, value):
    body = global_query(stroke)
    body["camera"]["width"] = value
    assert_refused(client.post("/api/query/global", json=body), "width")


@pytest.mark.parametrize("value", NOT_NUMBERS)
def test_query_points_and_k_must_be_numbers(client, stroke, value):
    body = global_query(stroke)
    body["points"] = [[value, stroke[0][1]]] + stroke[1:]
    assert_refused(client.post("/api/query/global", json=body), "points")
    assert_refused(client.post("/api/query/global", json={**global_query(stroke), "k": value}), "k")


@pytest.mark.parametrize("value", ["true", 1, 0])
def test_partial_must_be_a_boolean(client, stroke, value):
    assert_refused(client.post("/api/query/global", json={**global_query(stroke), "partial": value}), "partial")


@pytest.mark.parametrize("value", NOT_NUMBERS)
def test_placement_yaw_and_translation_must_be_numbers(client, db, value):
    window = db.window_ids[0]
    yaw = {"global": {"window": window, "placement": {"translation": [0, 0, 0], "yaw": value}}}
    assert_refused(client.post("/api/compose", json=yaw), "yaw")
    moved = {"global": {"window": window, "placement": {"translation": [value, 0, 0], "yaw": 0}}}
    assert_refused(client.post("/api/compose", json=moved), "translation")


@pytest.mark.parametrize("value", NOT_NUMBERS)
def test_design_revision_must_be_a_number(client, value):
    design = client.post("/api/designs", json={}).json()
    put = client.put(f"/api/designs/{design['id']}/camera", json={"base_revision": value, "camera_state": {}})
    assert_refused(put, "base_revision")


def test_integers_are_numbers_where_a_float_belongs(client, db, stroke):
    """``"yaw": 0`` and integer pixels are what a browser sends: accepted, and the same as floats."""
    window = db.window_ids[0]
    as_ints = client.post("/api/compose", json={"global": {"window": window,
                                                           "placement": {"translation": [1, 0, 2], "yaw": 0}}})
    as_floats = client.post("/api/compose", json={"global": {"window": window,
                                                             "placement": {"translation": [1.0, 0.0, 2.0], "yaw": 0.0}}})
    assert as_ints.status_code == 200, as_ints.text[:300]
    assert as_ints.json() == as_floats.json()
    body = global_query([[round(x), round(y)] for x, y in stroke])
    found = client.post("/api/query/global", json=body)
    assert found.status_code == 200, found.text[:300]
    assert len(found.json()["matches"]) == 5
