"""The fast top-k search returns exactly what brute force returns, on random and real queries.

Brute force here builds every window's candidate curve with plain numpy and
scipy (its own projection, placement and turning), computes every distance
with the kernel left to run to the end, and sorts by (distance, window).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.database import LIMBS
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.sketch import Camera, Orbit, local_camera
from dualmotion.retrieval.bounds import CHUNKS, SLACK, path_within
from dualmotion.retrieval.frechet import frechet, frechet_reference, frechet_squared
from dualmotion.retrieval.candidates import path_length
from dualmotion.retrieval.index import ground_candidates
from dualmotion.sketch.stroke import clean_stroke, resample, resample_by
from dualmotion.retrieval.turn import heading_of, prefix_heading

N = 64


def best_k(distances: np.ndarray, k: int) -> tuple[list[int], np.ndarray]:
    order = np.lexsort((np.arange(len(distances)), distances))
    order = [int(w) for w in order if np.isfinite(distances[w])][:k]
    return order, distances[order]


def distances_to(stroke: np.ndarray, curves, partial: bool) -> np.ndarray:
    return np.array([np.inf if c is None else frechet(stroke, c, partial) for c in curves])


def projected_curves(points: np.ndarray, camera: Camera) -> list:
    """Every window's ``(W, L, 3)`` points on the canvas, resampled in pixels (None: behind the eye)."""
    pixels, in_front = camera.project(points.reshape(-1, 3))
    pixels, in_front = pixels.reshape(*points.shape[:2], 2), in_front.reshape(points.shape[:2])
    return [resample(p, N) if f.all() else None for p, f in zip(pixels, in_front)]


def on_ground(paths: np.ndarray) -> np.ndarray:
    return np.stack([paths[..., 0], np.zeros(paths.shape[:-1]), paths[..., 1]], axis=-1)


def brute_global(db, points_px, camera, space, partial, turn=True) -> np.ndarray:
    stroke_px = clean_stroke(points_px)
    start = camera.unproject_to_ground(stroke_px[:1])[0]
    if space == "screen":
        curves = projected_curves(on_ground(db.global_trajectories().astype(float)) + start, camera)
        return distances_to(resample(stroke_px, N), curves, partial)
    stroke = resample(camera.unproject_to_ground(stroke_px)[:, [0, 2]], N)
    ground = ground_candidates(db)
    curves = ground.points[ground.row_of].astype(float)  # the index's float32 curves, in database order
    yaws = np.zeros(len(curves))
    if turn:
        reach = path_length(stroke) if partial else np.inf
        own = [prefix_heading(c, path_length(c), reach) for c in curves]
        yaws = heading_of(stroke - stroke[0], N - 1) - np.asarray(own)
    turned = Rotation.from_rotvec(np.outer(np.repeat(yaws, N), [0, 1, 0])).apply(on_ground(curves).reshape(-1, 3))
    placed = turned.reshape(-1, N, 3)[..., [0, 2]] + stroke[0]
    return distances_to(stroke, placed, partial)


def brute_local(db, limb, points_px, camera, partial) -> np.ndarray:
    curves = projected_curves(db.limb_trajectories(limb).astype(float), camera)
    return distances_to(resample(clean_stroke(points_px), N), curves, partial)


def brute_one_stage(db, limb, points_px, camera, placement, partial) -> np.ndarray:
    rows = db.window_rows()
    com = db.com[rows].astype(float)
    com[..., [0, 2]] -= com[:, :1, [0, 2]]
    heading = Rotation.from_euler("y", db.heading[rows].astype(float).reshape(-1, 1))
    world = com + heading.apply(db.limb_trajectories(limb).astype(float).reshape(-1, 3)).reshape(com.shape)
    world = world.astype(np.float32).astype(float)  # candidates are kept as float32, like the database
    place = Rotation.from_euler("y", placement["yaw"])
    placed = place.apply(world.reshape(-1, 3)).reshape(world.shape) + placement["translation"]
    return distances_to(resample(clean_stroke(points_px), N), projected_curves(placed, camera), partial)


def assert_same(matches, distances, k):
    windows, expected = best_k(distances, k)
    assert [m.window for m in matches] == [DB_IDS[w] for w in windows]
    assert np.allclose([m.distance for m in matches], expected, rtol=1e-9, atol=0)


DB_IDS: list[str] = []


@pytest.fixture(scope="module", autouse=True)
def _ids(db):
    DB_IDS[:] = db.window_ids


def smooth_noise(rng, n, scale):
    """Wobble a hand adds: a few slow waves plus jitter, ``scale`` pixels."""
    t = np.linspace(0, 1, n)[:, None]
    waves = sum(rng.normal(0, scale, 2) * np.sin(2 * np.pi * (f * t + rng.uniform())) for f in (0.5, 1, 2))
    return waves + rng.normal(0, scale / 4, (n, 2))


def global_view(rng) -> Camera:
    return Orbit((rng.uniform(-1, 1), 0.0, rng.uniform(-1, 1)), rng.uniform(-math.pi, math.pi),
                 rng.uniform(0.4, 1.2), rng.uniform(4, 10)).camera(1280, 800)


def drawn_global(db, rng, camera) -> np.ndarray:
    """A real window's centre-of-mass path, started at the view's target, as a hand would draw it."""
    w = rng.integers(db.n_windows)
    path = on_ground(db.global_trajectories()[w].astype(float)) + camera_target(camera)
    pixels, _ = camera.project(path)
    return pixels + smooth_noise(rng, len(pixels), rng.uniform(1, 8))


def camera_target(camera: Camera) -> np.ndarray:
    return camera.unproject_to_ground([[camera.width / 2, camera.height / 2]])[0]


def random_stroke(rng, camera) -> np.ndarray:
    steps = rng.normal(0, 6, (rng.integers(5, 120), 2)) + rng.normal(0, 4, 2)
    return np.cumsum(steps, axis=0) + [camera.width / 2, camera.height / 2]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("space", ["screen", "ground"])
def test_global_equals_brute_force(db, seed, space):
    rng = np.random.default_rng(seed)
    camera = global_view(rng)
    partial = seed % 2 == 1
    k = int(rng.choice([1, 5, 12]))
    for points in (drawn_global(db, rng, camera), random_stroke(rng, camera)):
        matches = query_global(db, points, camera, space=space, k=k, partial=partial)
        assert_same(matches, brute_global(db, points, camera, space, partial), k)


@pytest.mark.parametrize("partial", [False, True])
def test_ground_without_turning_equals_brute_force(db, partial):
    rng = np.random.default_rng(11)
    camera = global_view(rng)
    points = drawn_global(db, rng, camera)
    matches = query_global(db, points, camera, space="ground", partial=partial, turn=False)
    assert_same(matches, brute_global(db, points, camera, "ground", partial, turn=False), 5)


@pytest.mark.parametrize("limb", LIMBS)
@pytest.mark.parametrize("seed", range(3))
def test_local_equals_brute_force(db, limb, seed):
    rng = np.random.default_rng(100 + seed)
    camera = local_camera(rng.uniform(1.5, 4), rng.uniform(-math.pi, math.pi), rng.uniform(-0.5, 0.8), 800, 600)
    w = rng.integers(db.n_windows)
    drawn, _ = camera.project(db.limb_trajectories(limb)[w].astype(float))
    drawn += smooth_noise(rng, len(drawn), rng.uniform(1, 6))
    for points, partial in ((drawn, seed == 1), (random_stroke(rng, camera), seed != 1)):
        matches = query_local(db, limb, points, camera, k=5, partial=partial)
        assert_same(matches, brute_local(db, limb, points, camera, partial), 5)


@pytest.mark.parametrize("limb", LIMBS)
def test_one_stage_equals_brute_force(db, limb):
    rng = np.random.default_rng(200)
    camera = Orbit((0.5, 1.0, -0.5), 0.7, 0.3, 5.0).camera(1024, 768)
    placement = {"translation": [0.5, 0.0, -0.5], "yaw": 0.9}
    points = random_stroke(rng, camera)
    for partial in (False, True):
        matches = query_one_stage_limb(db, limb, points, camera, placement, k=5, partial=partial)
        assert_same(matches, brute_one_stage(db, limb, points, camera, placement, partial), 5)


def test_close_camera_with_windows_behind_the_eye(db):
    # Low over the ground, looking across it: many paths pass behind the eye and are not candidates.
    camera = Camera.look_at([0, 0.4, 1.0], [0, 0, -3], [0, 1, 0], 70, 800, 600)
    points = np.array([[400.0, 590.0], [420.0, 450.0], [430.0, 380.0]])
    distances = brute_global(db, points, camera, "screen", False)
    assert np.isinf(distances).any() and np.isfinite(distances).any()
    assert_same(query_global(db, points, camera, k=20), distances, 20)


class Copies:
    """A stand-in database holding each of 30 random paths three times (windows w, w + 30, w + 60)."""

    def __init__(self, seed):
        base = np.cumsum(np.random.default_rng(seed).normal(0, 0.1, (30, 100, 2)), axis=1).astype(np.float32)
        self.paths = np.concatenate([base, base, base])
        self.n_windows = len(self.paths)
        self.window_ids = [f"c{w}@0" for w in range(self.n_windows)]
        self.window_clip = np.arange(self.n_windows)
        self.window_start = np.zeros(self.n_windows, int)
        self.window_frames = np.full(self.n_windows, 100)
        self.window_length, self.fps = 100, 30.0
        self.clips = [type("Clip", (), {"id": f"c{w}", "description": ""}) for w in range(self.n_windows)]

    def global_trajectories(self, frames=None):
        return self.paths[:, :frames]


def test_ties_go_to_the_earlier_window():
    camera = Camera.look_at([0, 6, 6], [0, 0, 0], [0, 1, 0], 50, 800, 600)
    copies = Copies(5)
    rng = np.random.default_rng(6)
    for _ in range(10):
        points = random_stroke(rng, camera)
        for partial in (False, True):
            for space in ("screen", "ground"):
                for k in (1, 4, 9, 67, 100):
                    matches = query_global(copies, points, camera, space=space, k=k, partial=partial)
                    windows, expected = best_k(brute_global(copies, points, camera, space, partial), k)
                    assert [m.window for m in matches] == [copies.window_ids[w] for w in windows]
                    assert np.allclose([m.distance for m in matches], expected, rtol=1e-9, atol=0)
                    assert len({m.window for m in matches}) == len(matches)


def test_kernel_distances_are_the_papers_recurrence(db):
    rng = np.random.default_rng(8)
    camera = global_view(rng)
    points = drawn_global(db, rng, camera)
    stroke_px = clean_stroke(points)
    start = camera.unproject_to_ground(stroke_px[:1])[0]
    matches = query_global(db, points, camera, k=3)
    for m in matches:
        path = on_ground(db.global_trajectories()[db.window_index(m.window)].astype(float)) + start
        curve = resample(camera.project(path)[0], N)
        assert frechet_reference(resample(stroke_px, N), curve) == pytest.approx(m.distance, rel=1e-12)


@pytest.mark.parametrize("timed", [False, True])
@pytest.mark.parametrize("partial", [False, True])
def test_path_within_never_drops_a_candidate_within_its_distance(partial, timed):
    # The test read off a candidate's projected points before its curve is made: random walks,
    # loops and paths doubling back, against the curve itself, its beginnings, and noisy copies;
    # timed, each frame's time (at an uneven pace) a third coordinate, the stroke's off by noise too.
    rng = np.random.default_rng(11)
    t = np.linspace(0, 1, 100)[:, None]
    boxes = np.empty((CHUNKS, 6))
    tight = 0
    for trial in range(600):
        size = rng.uniform(20, 200)
        pixels = [np.cumsum(rng.normal(0, size / 30, (100, 2)), axis=0),
                  size * np.hstack([np.cos(6 * t + rng.uniform()), np.sin(6 * t)]),
                  size * np.hstack([np.sin(np.pi * t), t * rng.uniform(-1, 1)])][trial % 3]
        if timed:
            pixels = np.hstack([pixels, np.cumsum(rng.uniform(0, size / 50, (100, 1)), axis=0)])
        curve = resample_by(pixels, N, 2)
        start = curve[: rng.integers(2, N + 1)] if trial % 2 else curve
        noisy = start + rng.normal(0, rng.uniform(0, size / 5), start.shape) * (trial % 5 > 0)
        stroke = resample_by(noisy, N, 2)
        exact = frechet_squared(stroke, curve, np.inf, partial)
        # With the slack the limit is widened by (the search's summary): rounding never drops the curve.
        slack = SLACK * (1 + np.abs(stroke).max())
        assert path_within(pixels, stroke, exact, slack, boxes), (trial, exact)
        tight += not path_within(pixels, stroke, 0.5 * exact, slack, boxes)
    assert tight > 150  # and it is not a trivial test
