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
:mod:`dualmotion.retrieval.turn`; in partial mode the candidate's direction is
that of its first stroke-length metres). Local: a limb's path in the body
frame through the local camera (whose matrix is in body-frame coordinates).
Whatever the space, stroke and candidates are resampled by arc length to
``N_SAMPLES`` points in the space they are compared in.

Every query takes the stroke's ``times`` (seconds, one per point): the
distance then weighs how long each candidate takes and where it is fast or
slow (:mod:`dualmotion.retrieval.timing`), and a global match lasts what the
pen drew (its window's beginning of that length: :mod:`dualmotion.retrieval.trim`).
And ``words``: only windows of clips whose description has one of them are
candidates (:mod:`dualmotion.retrieval.words`). Either way the top k stay exact.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dualmotion.compose.placement import parse_placement
from dualmotion.compose.design import Design
from dualmotion.errors import CameraError, CompositionError, DatabaseError, StrokeError
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.sketch.camera import FAR_PIXELS, Camera, flat_view, project_points
from dualmotion.retrieval.balanced_matches import balanced_matches
from dualmotion.retrieval.candidates import ground_yaw, path_length
from dualmotion.retrieval.grafted import LeftOut, grafted_candidates
from dualmotion.retrieval.index import (Candidates, global_candidates, ground_candidates, limb_candidates,
                                     world_limb_candidates)
from dualmotion.retrieval.match import Match
from dualmotion.retrieval.search import search
from dualmotion.sketch.stroke import N_SAMPLES, clean_timed_stroke
from dualmotion.retrieval.timing import pace_weight, timed_curve
from dualmotion.retrieval.trim import kept_rows, lasting
from dualmotion.retrieval.turn import heading_of
from dualmotion.retrieval.words import matching_windows, restrict

SPACES = ("screen", "ground")
# Metres from the origin a placement may reach (the HTTP API's bound): farther,
# float32 positions would lose millimetres.
WORLD = 1e4


def query_global(db, points_px: np.ndarray, camera: Camera, space: str = "screen", k: int = 5,
                 partial: bool = False, turn: bool = True, times=None, words=None) -> list[Match]:
    """The ``k`` windows whose centre-of-mass path best matches a stroke on the ground, best first.

    ``points_px (M, 2)`` canvas pixels drawn under ``camera``, optionally at
    ``times (M,)`` seconds; ``partial`` matches the stroke to the best
    beginning of each path (shadows while drawing; a timed stroke is matched
    to beginnings lasting what the pen drew so far, whole or not); ``turn`` (ground space
    only) turns candidates to the stroke; ``words`` keeps the windows of clips
    described by one of them. Each match's placement puts the window where
    the stroke starts.

    >>> best = query_global(db, [[400, 500], [700, 420], [900, 300]], camera, k=5)[0]  # doctest: +SKIP
    >>> walk = query_global(db, points, camera, times=[0.0, 1.4, 2.9], words=["walk"])  # doctest: +SKIP
    >>> design = Design(best.window, best.placement)                                     # doctest: +SKIP
    """
    _check_k(k)
    if space not in SPACES:
        raise DatabaseError(f"unknown space {space!r}: choose one of {', '.join(SPACES)}")
    stroke_px, seconds = clean_timed_stroke(points_px, times)
    start = placeable(camera.unproject_to_ground(stroke_px[:1]))[0]
    matrix = camera.view_projection @ placement_matrix(start)
    allowed = None if words is None else matching_windows(db, words)
    # A timed stroke, whole or being drawn, is matched whole to each window's beginning lasting what the
    # pen drew so far (retrieval.trim).
    frames = None if seconds is None else lasting(db, float(seconds[-1]))
    partial = partial and seconds is None
    if space == "screen":
        lam = pace_weight(stroke_px, seconds)
        stroke, query = timed_curve(stroke_px, seconds, N_SAMPLES, lam), projection_query(matrix, camera)
        searched = among(global_candidates(db, frames), allowed)
        found, distances = _search(searched, True, query, stroke, lam, k, partial)
        yaws = np.zeros(len(found))
    else:
        path = camera.unproject_to_ground(stroke_px)[:, [0, 2]]
        lam = pace_weight(path, seconds)
        stroke = timed_curve(path, seconds, N_SAMPLES, lam)
        query = ground_query(stroke, partial, turn)
        searched = among(ground_candidates(db, frames), allowed)
        found, distances = _search(searched, False, query, stroke, lam, k, partial)
        yaws = np.array([ground_yaw(searched.points[searched.row_of[w]], query) for w in found])
    placements = [{"translation": [float(start[0]), 0.0, float(start[2])], "yaw": float(yaw)} for yaw in yaws]
    stops = None if seconds is None else np.minimum(db.window_frames[found], frames or db.window_length)
    shown = global_candidates(db)
    rows = None if stops is None else kept_rows(db, found, stops)
    polylines = _polylines(shown, found, matrix, camera, yaws if space == "ground" else None, rows)
    return _matches(db, found, distances, polylines, placements, _speeds(shown, found, rows), stops=stops)


def query_local(db, limb: str, points_px: np.ndarray, camera: Camera, k: int = 5, partial: bool = False,
                design: Design | None = None, times=None, words=None) -> list[Match]:
    """The ``k`` windows whose ``limb`` path (body frame) best matches a stroke under the local camera.

    ``camera``'s matrix takes body-frame coordinates (origin at the centre
    of mass, facing +Z). With ``design``, each window is judged as it will
    be once grafted onto that design's body (its torso, bone lengths, other
    limbs, centre of mass and heading; the design's own ``limb`` choice is
    ignored), so each match's ``path`` is exactly the grafted limb's; windows
    that cannot be grafted are left out (:func:`left_out` says how many and
    why). With ``design.balance`` the body is the one its other limbs
    balance, and the matches of a whole stroke are then shown composed
    balanced with them (:mod:`~dualmotion.retrieval.balanced_matches`); a
    partial stroke's, the shadows while the pen moves, are the ranking's
    (a composition per match would slow them tenfold). Without it,
    each window is matched on its own clip's torso, as in the paper. Matches
    carry no placement. ``times`` and ``words`` as for :func:`query_global`.

    >>> hand_view = local_camera(2.5, 0.0, 0.2, 800, 600)                                       # doctest: +SKIP
    >>> best = query_local(db, "left_hand", points, hand_view, design=design)[0]                 # doctest: +SKIP
    >>> design = design.with_limb("left_hand", best.window)  # its left hand follows best.path   # doctest: +SKIP
    """
    _check_k(k)
    paths = limb_candidates(db, limb) if design is None else grafted_candidates(db, design, limb).candidates
    paths = among(paths, None if words is None else matching_windows(db, words))
    stroke, lam = drawn_curve(points_px, times)
    found, distances = _search(paths, True, projection_query(camera.view_projection, camera), stroke, lam, k, partial)
    polylines = _polylines(paths, found, camera.view_projection, camera)
    paths_3d = paths.points[paths.row_of[found]].astype(float)
    matches = _matches(db, found, distances, polylines, [None] * len(found), _speeds(paths, found), paths_3d)
    if design is None or partial:
        return matches
    return balanced_matches(db, design, limb, matches, camera, stroke, lam)


def query_one_stage_limb(db, limb: str, points_px: np.ndarray, camera: Camera, placement: Mapping | None = None,
                         k: int = 5, partial: bool = False, design: Design | None = None, times=None,
                         words=None) -> list[Match]:
    """The paper's one-stage baseline: windows whose ``limb`` path in the world, on the
    moving character placed by ``placement``, best matches a stroke in the global view.

    With ``design``, each window's limb moves as it will once grafted onto that design's body,
    placed by the design's own placement (``placement`` is then not needed), and each match's
    ``path`` is that limb's world path (balanced, as :func:`query_local`'s). ``times`` and ``words`` as for
    :func:`query_global`.

    >>> query_one_stage_limb(db, "left_hand", points, camera, best.placement, k=5)  # doctest: +SKIP
    >>> query_one_stage_limb(db, "left_foot", points, camera, design=design)        # doctest: +SKIP
    """
    _check_k(k)
    if design is None and placement is None:
        raise CompositionError("a one-stage limb query needs the body's placement, or a design")
    translation, yaw = parse_placement(placement if design is None else design.placement)
    if design is not None:  # the candidates are placed already, as compose places the design
        paths = grafted_candidates(db, design, limb, frame="world").candidates
        matrix = camera.view_projection
    else:
        paths = world_limb_candidates(db, limb)
        matrix = camera.view_projection @ placement_matrix(translation, yaw_rotation(yaw).as_matrix())
    paths = among(paths, None if words is None else matching_windows(db, words))
    stroke, lam = drawn_curve(points_px, times)
    found, distances = _search(paths, True, projection_query(matrix, camera), stroke, lam, k, partial)
    placed = {"translation": [float(v) for v in translation], "yaw": yaw}
    # About a design the candidates are world paths already: the page can draw them under any camera.
    world = paths.points[paths.row_of[found]].astype(float) if design is not None else None
    matches = _matches(db, found, distances, _polylines(paths, found, matrix, camera), [placed] * len(found),
                       _speeds(paths, found), world)
    if design is None or partial:
        return matches
    return balanced_matches(db, design, limb, matches, camera, stroke, lam, "world")


def left_out(db, limb: str, design: Design | None) -> LeftOut:
    """The windows a local or one-stage query about ``design`` cannot consider, and why
    (none without a design: every window is matched on its own torso).

    >>> left_out(db, "left_hand", design).to_json()  # doctest: +SKIP
    {'windows': 0, 'reason': ''}
    """
    return LeftOut(0, "") if design is None else grafted_candidates(db, design, limb).left_out


def drawn_curve(points_px, times) -> tuple[np.ndarray, float]:
    """A stroke drawn on the canvas (optionally timed) as the search compares it, and its λ."""
    stroke_px, seconds = clean_timed_stroke(points_px, times)
    lam = pace_weight(stroke_px, seconds)
    return timed_curve(stroke_px, seconds, N_SAMPLES, lam), lam


def among(candidates: Candidates, allowed: np.ndarray | None) -> Candidates:
    """``candidates`` narrowed to the ``allowed`` windows (all of them for None)."""
    return candidates if allowed is None else restrict(candidates, allowed)


def _search(candidates: Candidates, project: bool, query: np.ndarray, stroke: np.ndarray, lam: float, k: int,
            partial: bool) -> tuple[np.ndarray, np.ndarray]:
    if not len(candidates.points):
        return np.zeros(0, np.int64), np.zeros(0)
    found, distances, _ = search(candidates.points, candidates.times, candidates.features,
                                 candidates.leaf_features, candidates.leaf_start, candidates.original, project,
                                 query, stroke, float(lam), k, bool(partial))
    if project and len(candidates.points) and not len(found):
        raise CameraError("the camera puts every window's trajectory behind the eye: look toward the character")
    return found, distances


def placeable(ground: np.ndarray) -> np.ndarray:
    """``ground (M, 3)``, a stroke cast onto the ground, or StrokeError if it starts beyond ``WORLD``
    metres of the origin, where no character can be placed."""
    start = ground[0]
    if np.abs(start).max() > WORLD:
        raise StrokeError(f"the stroke starts at x = {start[0]:.0f} m, z = {start[2]:.0f} m on the ground, "
                          f"beyond the {WORLD:.0f} m around the origin where characters can be placed")
    return ground


def projection_query(matrix: np.ndarray, camera: Camera) -> np.ndarray:
    """The search's query vector for candidates seen through ``matrix`` on ``camera``'s canvas."""
    return flat_view(matrix, camera.width, camera.height)


def ground_query(stroke: np.ndarray, partial: bool, turn: bool) -> np.ndarray:
    """The search's query vector for ground candidates placed at the start of ``stroke`` (metres),
    turned to its heading over the stroke's length (partial) or over their own (full)."""
    reach = path_length(stroke) if partial else np.inf
    return np.array([stroke[0, 0], stroke[0, 1], heading_of(stroke, len(stroke) - 1), reach, float(bool(turn))])


def placement_matrix(translation: np.ndarray, turn: np.ndarray | None = None) -> np.ndarray:
    """4×4 of a placement: ``turn`` (3×3 about +Y), then move by ``translation``."""
    m = np.eye(4)
    if turn is not None:
        m[:3, :3] = turn
    m[:3, 3] = translation
    return m


def _polylines(candidates: Candidates, found: np.ndarray, matrix: np.ndarray, camera: Camera,
               yaws: np.ndarray | None = None, rows: np.ndarray | None = None) -> list[np.ndarray]:
    """The found windows' frames (the ``rows (k, L)`` kept of them, or all), each first turned by its yaw
    about the start, through ``matrix`` in canvas pixels, those behind the eye left out."""
    points = candidates.points[candidates.row_of[found]]
    flat = np.zeros((*points.shape[:2], 3))
    flat[..., [0, 2] if points.shape[2] == 2 else [0, 1, 2]] = points
    if yaws is not None:
        flat = np.einsum("kij,ktj->kti", yaw_rotation(yaws).as_matrix(), flat)
    pixels, w = np.empty((*flat.shape[:2], 2)), np.empty(flat.shape[:2])
    project_points(projection_query(matrix, camera), flat.reshape(-1, 3), pixels.reshape(-1, 2), w.reshape(-1))
    # One clip for all: np.clip per polyline took most of a fast query's time outside the search.
    np.clip(pixels, -FAR_PIXELS, FAR_PIXELS, out=pixels)
    shown = w > 0 if rows is None else (w > 0) & rows
    return [p[s] for p, s in zip(pixels, shown)]


def _speeds(candidates: Candidates, found: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
    """Mean speed (m/s) along each found window's own path in ``candidates`` (a short window's repeated
    rows add no length), over the ``rows (k, L)`` kept of it (a first stretch of rows) or all."""
    index = candidates.row_of[found]
    points = candidates.points[index].astype(float)
    steps = np.linalg.norm(np.diff(points, axis=1), axis=2)
    if rows is None:
        return steps.sum(axis=1) / np.maximum(candidates.times[index, -1].astype(float), 1e-9)
    last = rows.sum(axis=1) - 1
    length = np.where(np.arange(steps.shape[1]) < last[:, None], steps, 0.0).sum(axis=1)
    return length / np.maximum(candidates.times[index, last].astype(float), 1e-9)


def _matches(db, found, distances, polylines, placements, speeds, paths=None, stops=None) -> list[Match]:
    """The found windows as matches, each lasting its ``stops`` frames (or all of its window)."""
    paths = [None] * len(found) if paths is None else list(paths)
    stops = db.window_frames[found] if stops is None else stops
    windows = found.tolist()
    clips = [db.clips[c] for c in db.window_clip[found].tolist()]
    return [Match(db.window_ids[w], clip.id, clip.description, start, frames, d, polyline, placement, path, speed)
            for w, clip, start, frames, d, polyline, placement, path, speed
            in zip(windows, clips, db.window_start[found].tolist(), np.asarray(stops).tolist(),
                   distances.tolist(), polylines, placements, paths, speeds.tolist())]


def _check_k(k: int) -> None:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
        raise DatabaseError(f"k, the number of matches, must be a whole number of at least 1, got {k!r}")
