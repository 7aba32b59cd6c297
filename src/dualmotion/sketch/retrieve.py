"""The two stages' queries: a stroke and its camera in, the k best windows out.

>>> camera = Camera.look_at([0, 6, 8], [0, 0, 0], [0, 1, 0], 50, 1280, 800)   # doctest: +SKIP
>>> query_global(db, points_px, camera, space="screen", k=5)                  # doctest: +SKIP
>>> query_global(db, points_px, camera, space="ground", turn=True)            # doctest: +SKIP
>>> query_local(db, "left_hand", points_px, local_camera, k=5, partial=True)  # doctest: +SKIP

Global, ``space="screen"`` (the paper): every window's ground path of the
centre of mass starts where the stroke's first point meets the ground and is
projected through the camera; stroke and paths are compared in pixels.
``space="ground"``: the stroke is cast onto the ground and compared in
metres with paths placed at its start and, with ``turn``, each turned about
+Y so that its direction matches the stroke's (see
:mod:`dualmotion.sketch.turn`; in partial mode the candidate's direction is
that of its first stroke-length metres). Local: a limb's path in the body
frame through the local camera (whose matrix is in body-frame coordinates).
Whatever the space, stroke and candidates are resampled by arc length to
``N_SAMPLES`` points in the space they are compared in.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.compose.placement import parse_placement
from dualmotion.errors import CameraError, DatabaseError
from dualmotion.sketch.bounds import GROUND_NS, PROJECTED_NS, ground_bounds, projected_bounds
from dualmotion.sketch.camera import Camera, project_points
from dualmotion.sketch.index import Trajectories, global_paths, ground_paths, limb_paths, world_limb_paths
from dualmotion.sketch.match import Match
from dualmotion.sketch.search import top_k
from dualmotion.sketch.stroke import N_SAMPLES, clean_stroke, resample
from dualmotion.sketch.threads import cores_for

SPACES = ("screen", "ground")
# Canvas coordinates beyond this are off any screen; clamping keeps shadows finite.
FAR_PIXELS = 1e6
_UNUSED = np.zeros(1)
_IDENTITY = np.eye(4)


def query_global(db, points_px: np.ndarray, camera: Camera, space: str = "screen", k: int = 5,
                 partial: bool = False, turn: bool = True) -> list[Match]:
    """The ``k`` windows whose centre-of-mass path best matches a stroke on the ground, best first.

    ``points_px (M, 2)`` canvas pixels drawn under ``camera``; ``partial``
    matches the stroke to the best beginning of each path (shadows while
    drawing); ``turn`` (ground space only) turns candidates to the stroke.
    Each match's placement puts the window where the stroke starts.
    """
    _check_k(k)
    if space not in SPACES:
        raise DatabaseError(f"unknown space {space!r}: choose one of {', '.join(SPACES)}")
    stroke_px = clean_stroke(points_px)
    start = camera.unproject_to_ground(stroke_px[:1])[0]
    paths = global_paths(db)
    if space == "screen":
        matrix = camera.view_projection @ _placement_matrix(start)
        found, distances = _projected_top_k(paths, matrix, camera, resample(stroke_px, N_SAMPLES), k, partial)
        yaws = np.zeros(len(found))
    else:
        stroke = resample(camera.unproject_to_ground(stroke_px)[:, [0, 2]], N_SAMPLES)
        ground = ground_paths(db)
        with cores_for(len(ground.curves) * (GROUND_NS if turn and partial else PROJECTED_NS)):
            bounds, all_yaws = ground_bounds(ground.curves, ground.lengths, ground.headings, ground.world_boxes,
                                             ground.turned_boxes, ground.turned_lasts, ground.radii,
                                             stroke, bool(turn), bool(partial))
        found, distances = top_k(ground.curves, False, _IDENTITY, 1.0, 1.0, all_yaws, stroke[0],
                                 stroke, bounds, k, bool(partial))
        yaws = all_yaws[found]
        matrix = None
    placements = [{"translation": [float(start[0]), 0.0, float(start[2])], "yaw": float(yaw)} for yaw in yaws]
    if matrix is None:
        turns = Rotation.from_rotvec(np.outer(yaws, [0.0, 1.0, 0.0])).as_matrix()
        polylines = [_polyline(paths.points[w], camera.view_projection @ _placement_matrix(start, turn), camera)
                     for w, turn in zip(found, turns)]
    else:
        polylines = [_polyline(paths.points[w], matrix, camera) for w in found]
    return _matches(db, found, distances, polylines, placements)


def query_local(db, limb: str, points_px: np.ndarray, camera: Camera, k: int = 5,
                partial: bool = False) -> list[Match]:
    """The ``k`` windows whose ``limb`` path (body frame) best matches a stroke under the local camera.

    ``camera``'s matrix takes body-frame coordinates (origin at the centre
    of mass, facing +Z). Matches carry no placement.
    """
    _check_k(k)
    paths = limb_paths(db, limb)
    found, distances = _projected_top_k(paths, camera.view_projection, camera,
                                        resample(clean_stroke(points_px), N_SAMPLES), k, partial)
    polylines = [_polyline(paths.points[w], camera.view_projection, camera) for w in found]
    return _matches(db, found, distances, polylines, [None] * len(found))


def query_one_stage_limb(db, limb: str, points_px: np.ndarray, camera: Camera, placement: Mapping,
                         k: int = 5, partial: bool = False) -> list[Match]:
    """The paper's one-stage baseline: windows whose ``limb`` path in the world, on the
    moving character placed by ``placement``, best matches a stroke in the global view.
    """
    _check_k(k)
    translation, yaw = parse_placement(placement)
    turn = Rotation.from_rotvec([0.0, yaw, 0.0]).as_matrix()
    matrix = camera.view_projection @ _placement_matrix(translation, turn)
    paths = world_limb_paths(db, limb)
    found, distances = _projected_top_k(paths, matrix, camera, resample(clean_stroke(points_px), N_SAMPLES),
                                        k, partial)
    placed = {"translation": [float(v) for v in translation], "yaw": yaw}
    polylines = [_polyline(paths.points[w], matrix, camera) for w in found]
    return _matches(db, found, distances, polylines, [placed] * len(found))


def _projected_top_k(paths: Trajectories, matrix: np.ndarray, camera: Camera, stroke: np.ndarray,
                     k: int, partial: bool) -> tuple[np.ndarray, np.ndarray]:
    matrix = np.ascontiguousarray(matrix)
    with cores_for(len(paths.points) * PROJECTED_NS):
        bounds = projected_bounds(paths.points, paths.boxes, matrix, camera.width, camera.height, stroke,
                                  bool(partial))
    found, distances = top_k(paths.points, True, matrix, camera.width, camera.height, _UNUSED, _UNUSED,
                             stroke, bounds, k, bool(partial))
    if len(paths.points) and not len(found):
        raise CameraError("the camera puts every window's trajectory behind the eye: look toward the character")
    return found, distances


def _placement_matrix(translation: np.ndarray, turn: np.ndarray | None = None) -> np.ndarray:
    """4×4 of a placement: ``turn`` (3×3 about +Y), then move by ``translation``."""
    m = np.eye(4)
    if turn is not None:
        m[:3, :3] = turn
    m[:3, 3] = translation
    return m


def _polyline(points: np.ndarray, matrix: np.ndarray, camera: Camera) -> np.ndarray:
    """A candidate's frames ``(L, 2 | 3)`` through ``matrix`` in canvas pixels, those behind the eye left out."""
    flat = np.zeros((len(points), 3))
    flat[:, [0, 2] if points.shape[1] == 2 else [0, 1, 2]] = points
    pixels, w = np.empty((len(points), 2)), np.empty(len(points))
    project_points(np.ascontiguousarray(matrix), camera.width, camera.height, flat, pixels, w)
    return np.clip(pixels[w > 0], -FAR_PIXELS, FAR_PIXELS)


def _matches(db, found, distances, polylines, placements) -> list[Match]:
    return [Match(db.window_ids[w], db.clips[int(db.window_clip[w])].id, int(db.window_start[w]), float(d),
                  polyline, placement)
            for w, d, polyline, placement in zip(found.tolist(), distances.tolist(), polylines, placements)]


def _check_k(k: int) -> None:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
        raise DatabaseError(f"k, the number of matches, must be a whole number of at least 1, got {k!r}")
