"""A stroke file: a stroke as JSON, the form ``dualmotion query`` reads and a design file holds.

``{"points": [[x, y], ...], "times": [t0, t1, ...], "camera": CAMERA}`` with CAMERA
``{"view_projection": [16 numbers, column-major], "width", "height"}`` or ``{"eye", "target", "up",
"fov_deg", "width", "height"}``; ``times`` (seconds, one per point, strictly increasing) is optional.
Every problem is an error naming the file (or where in a design) and what is wrong.

>>> points, times, camera = read_stroke("stroke.json")  # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dualmotion.errors import CameraError, DualMotionError, StrokeError
from dualmotion.io.json_file import read_json
from dualmotion.sketch.camera import Camera
from dualmotion.sketch.stroke import check_times, clean_stroke


def load_stroke(path: Path) -> tuple[np.ndarray | None, Camera]:
    """``(points (M, 2) or None, camera)`` from a stroke file, or an error naming the file and the problem
    (its ``times``, if any, checked and left out: :func:`read_stroke` gives them)."""
    points, _, camera = read_stroke(path)
    return points, camera


def read_stroke(path: Path) -> tuple[np.ndarray | None, np.ndarray | None, Camera]:
    """``(points (M, 2) or None, times (M,) or None, camera)`` from a stroke file, the points and times
    as the file gives them, or an error naming the file and the problem."""
    return stroke_fields(read_json(path, "stroke", StrokeError), str(path), "stroke file")


def stroke_fields(data, where: str, what: str = "stroke") -> tuple[np.ndarray | None, np.ndarray | None, Camera]:
    """:func:`read_stroke` of a stroke's JSON ``data`` (a stroke file's, or one a design file holds), the
    errors naming ``where`` and calling it ``what``."""
    if not isinstance(data, dict):
        raise StrokeError(f"{where}: a {what} is a JSON object with \"points\" and \"camera\"")
    if "camera" not in data:
        raise CameraError(f"{where}: no \"camera\" in the {what}")
    if "times" in data and "points" not in data:
        raise StrokeError(f"{where}: \"times\" without \"points\": give one time per point")
    try:
        camera = Camera.from_json(data["camera"])
        points = None if "points" not in data else _points(data["points"])
        times = None if "times" not in data else _times(data["times"], points)
    except DualMotionError as error:
        raise type(error)(f"{where}: {error}") from None
    return points, times, camera


def _points(points) -> np.ndarray:
    if not isinstance(points, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                        for v in p) for p in points):
        raise StrokeError('"points" must be a list of [x, y] number pairs')
    points = np.array(points, dtype=float).reshape(-1, 2)
    clean_stroke(points)  # refused now, naming the file, rather than at the query
    return points


def _times(times, points: np.ndarray) -> np.ndarray:
    if not isinstance(times, list) or not all(isinstance(t, (int, float)) and not isinstance(t, bool) for t in times):
        raise StrokeError('"times" must be a list of numbers: seconds, one per point')
    return check_times(times, len(points))
