"""Cameras: three.js's matrices, projection to canvas pixels, rays to the ground, orbits, bad cameras."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dualmotion.errors import CameraError, StrokeError
from dualmotion.sketch import Camera, Orbit, local_camera

CAMERAS = [  # eye, target, up, fov_deg, width, height
    ([3, 2, 5], [0.5, 0, -1], [0, 1, 0], 50, 1280, 800),
    ([-4, 6, 1], [0, 0, 0], [0, 1, 0], 35, 640, 480),
    ([0, 10, 0], [0, 0, 0], [0, 1, 0], 60, 500, 700),  # straight down: three.js nudges the view
]

# PerspectiveCamera(50, 1280 / 800, 0.1, 1000) at (3, 2, 5) after lookAt(0.5, 0, -1):
# projectionMatrix × matrixWorldInverse, as three.js 0.187 (node) prints its elements.
THREE_JS_ELEMENTS = [
    1.237215531063207, -0.24256505309846016, -0.3676808398619949, -0.367607311046904,
    0, 2.049674698681988, -0.29414467188959587, -0.29408584883752314,
    -0.5155064712763363, -0.5821561274363042, -0.8824340156687875, -0.8822575465125694,
    -1.134114236807939, -0.4608736008870742, 5.9034819397089136, 6.102281363378605,
]


def three_js_matrix(eye, target, up, fov_deg, width, height, near=0.1, far=1000.0):
    """makePerspective (symmetric frustum, WebGL clip space) times the inverse of lookAt's camera pose."""
    f = 1 / math.tan(math.radians(fov_deg) / 2)
    projection = np.array([[f * height / width, 0, 0, 0], [0, f, 0, 0],
                           [0, 0, -(far + near) / (far - near), -2 * far * near / (far - near)],
                           [0, 0, -1, 0]])
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    z = (eye - target) / np.linalg.norm(eye - target)
    if np.linalg.norm(np.cross(up, z)) == 0:  # lookAt's nudge when up and z are parallel
        z = z + [0, 0, 0.0001]
        z /= np.linalg.norm(z)
    x = np.cross(up, z) / np.linalg.norm(np.cross(up, z))
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    pose[:3, 3] = eye
    return projection @ np.linalg.inv(pose)


@pytest.mark.parametrize("setup", CAMERAS)
def test_look_at_is_three_js(setup):
    camera = Camera.look_at(*setup)
    assert np.allclose(camera.view_projection, three_js_matrix(*setup), atol=1e-12)


def test_look_at_matches_three_js_itself():
    assert np.allclose(Camera.look_at(*CAMERAS[0]).elements(), THREE_JS_ELEMENTS, atol=1e-12)


def test_matrix_is_serialised_column_major():
    camera = Camera.from_matrix(THREE_JS_ELEMENTS, 1280, 800)
    assert camera.view_projection[3, 3] == THREE_JS_ELEMENTS[15]
    assert camera.view_projection[0, 3] == THREE_JS_ELEMENTS[12]  # translation x lives in elements 12
    assert camera.elements() == THREE_JS_ELEMENTS
    assert Camera.from_json(camera.to_json()).elements() == THREE_JS_ELEMENTS


@pytest.mark.parametrize("setup", CAMERAS)
def test_projection_follows_the_spec(setup):
    camera = Camera.look_at(*setup)
    points = np.random.default_rng(1).normal(size=(20, 3))
    pixels, in_front = camera.project(points)
    clip = np.c_[points, np.ones(len(points))] @ three_js_matrix(*setup).T
    ndc = clip[:, :2] / clip[:, 3:]
    width, height = setup[4], setup[5]
    assert np.allclose(pixels, np.c_[(ndc[:, 0] + 1) / 2 * width, (1 - ndc[:, 1]) / 2 * height], atol=1e-9)
    assert (in_front == (clip[:, 3] > 0)).all()
    target_pixel, _ = camera.project([setup[1]])
    # (three.js's nudge of the straight-down view moves its target 0.06 px off centre)
    assert np.allclose(target_pixel, [[width / 2, height / 2]], atol=0.1)


def test_projection_orientation_on_the_canvas():
    camera = Camera.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0], 90, 200, 100)
    (right, up, behind), in_front = camera.project([[1, 0, 0], [0, 1, 0], [0, 0, 10]])
    assert right[0] > 100 and right[1] == pytest.approx(50)  # +X to the right
    assert up[1] < 50  # +Y up the screen is toward y_px = 0
    assert in_front.tolist() == [True, True, False]


@pytest.mark.parametrize("setup", CAMERAS)
def test_ground_rays_undo_projection(setup):
    camera = Camera.look_at(*setup)
    ground = np.random.default_rng(2).uniform(-2, 2, size=(30, 3)) * [1, 0, 1]
    pixels, in_front = camera.project(ground)
    hits = camera.unproject_to_ground(pixels[in_front])
    assert np.allclose(hits, ground[in_front], atol=1e-8)
    assert (hits[:, 1] == 0).all()


def test_ray_above_the_horizon_is_named():
    camera = Camera.look_at([0, 1.5, 5], [0, 1.5, 0], [0, 1, 0], 50, 800, 600)  # looking level
    assert camera.unproject_to_ground([[400, 599]])[0, 1] == 0
    with pytest.raises(StrokeError, match=r"stroke point 1 at \(400.0, 10.0\) px is above the horizon"):
        camera.unproject_to_ground([[400, 599], [400, 10]])
    with pytest.raises(StrokeError, match="above the horizon"):
        camera.unproject_to_ground([[400, 300]])  # parallel to the ground


def test_ray_through_the_eye_plane_is_a_miss_not_a_crash():
    # An invertible matrix whose near-plane point of this pixel sits at w = 0 (found by the browser tests).
    camera = Camera.from_matrix([1.2, 0, 0, 0, 0, 1.6, 0, 0, 0, 0, -1, -1, 0, -1, -0.1, 8], 1280, 800)
    with pytest.raises(StrokeError, match="stroke point 0"):
        camera.unproject_to_ground([[600, 500], [640, 480]])


@pytest.mark.parametrize("elements, message", [
    ([0.0] * 16, "singular"),
    (np.diag([1.0, 1.0, 0.0, 1.0]).ravel().tolist(), "singular"),
    ([1.0] * 15 + [float("nan")], "NaN or infinite"),
    ([1.0] * 15 + [float("inf")], "NaN or infinite"),
    ([1.0] * 12, "16 numbers"),
    ([[1.0] * 4] * 4, "16 numbers"),
    (["a"] * 16, "16 numbers"),
])
def test_bad_matrices(elements, message):
    with pytest.raises(CameraError, match=message):
        Camera.from_matrix(elements, 100, 100)


@pytest.mark.parametrize("width, height", [(0, 100), (100, -1), (float("nan"), 100), (100, float("inf")),
                                           (True, 100), ("800", 600), (None, 600)])
def test_bad_canvas(width, height):
    with pytest.raises(CameraError, match="canvas (width|height) must be a positive number"):
        Camera.from_matrix(np.eye(4).ravel(), width, height)
    with pytest.raises(CameraError, match="canvas"):
        Camera.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0], 50, width, height)


@pytest.mark.parametrize("data, message", [
    ({"eye": [0, 1, 5], "target": [0, 0, 0], "width": 10, "height": 10}, "lacks fov_deg"),
    ({"view_projection": [1.0] * 16, "width": 10}, "lacks height"),
    ({"eye": [0, 1], "target": [0, 0, 0], "fov_deg": 50, "width": 10, "height": 10}, "eye must be 3"),
    ({"eye": [0, 1, 5], "target": [0, 0, 0], "fov_deg": 200, "width": 10, "height": 10}, "field of view"),
    ({"eye": [0, 1, 5], "target": [0, 0, 0], "fov_deg": "wide", "width": 10, "height": 10}, "fov_deg must be"),
    ({"eye": [0, 1, 5], "target": [0, 0, 0], "fov_deg": 50, "near": 2, "far": 1, "width": 10, "height": 10},
     "near < far"),
    ([1, 2, 3], "JSON object"),
])
def test_bad_camera_json(data, message):
    with pytest.raises(CameraError, match=message):
        Camera.from_json(data)


def test_orbit_moves_around_its_target():
    view = Orbit(target=(1.0, 0.0, 2.0), azimuth=0.4, elevation=0.5, distance=6.0)
    assert np.linalg.norm(view.eye() - [1, 0, 2]) == pytest.approx(6.0)
    assert view.eye()[1] == pytest.approx(6 * math.sin(0.5))
    assert Orbit((0.0, 0.0, 0.0), 0.0, 0.0, 3.0).eye() == pytest.approx([0, 0, 3])  # azimuth 0: on +Z
    assert view.zoom(2.0).distance == pytest.approx(3.0)
    assert view.orbit(0.0, 10.0).elevation == pytest.approx(math.radians(89))  # short of the pole
    panned = view.pan(1.0, 2.0)
    assert panned.target[1] == 0.0
    assert np.linalg.norm(np.subtract(panned.target, view.target)) == pytest.approx(math.sqrt(5))
    camera = view.camera(800, 600)
    for v in (view, panned, view.orbit(1.0, 0.2)):
        pixel, _ = v.camera(800, 600).project([v.target])
        assert pixel[0] == pytest.approx([400, 300])
    # pan "right" moves the target to the right of the picture it was taken from
    right, _ = camera.project([view.pan(1.0, 0.0).target])
    assert right[0, 0] > 400 and right[0, 1] == pytest.approx(300, abs=1e-6)
    with pytest.raises(CameraError, match="distance must be positive"):
        Orbit((0.0, 0.0, 0.0), 0.0, 0.0, 0.0)


def test_local_camera_looks_at_the_centre_of_mass_from_the_front():
    camera = local_camera(2.5, 0.0, 0.0, 800, 600)
    (centre, front), _ = camera.project([[0, 0, 0], [0.3, 0, 0]])
    assert centre == pytest.approx([400, 300])
    # azimuth 0 faces the character (which faces +Z): its left (+X) is on the picture's right
    assert front[0] > 400
