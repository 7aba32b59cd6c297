"""Cheap lower bounds on each window's Fréchet distance, so the search can skip most windows.

Every bound is squared (like the kernel's distances) and rests on what any
coupling must pair:

- the first points (both modes);
- every stroke point with some trajectory point, so the stroke's extreme
  points cannot stick out of the trajectory's bounding box by more than the
  distance (both modes: a prefix lies inside the whole box);
- the last points, and every trajectory point with some stroke point, the
  box read the other way round (full mode only: in partial mode the stroke
  ends anywhere along the trajectory);
- for a partial stroke on the ground, turned per candidate, the stroke's
  farthest point from its start against the candidate's farthest (a bound
  that no turn changes).

In pixels the trajectory's box is the box of its 3-D bounding box's eight
corners on the canvas: a perspective view maps the 3-D box, when wholly in
front of the eye, onto a convex region holding the projected trajectory.
Windows with their first or last point behind the eye get ``inf``: they are
never candidates.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from dualmotion.sketch.camera import project_point
from dualmotion.sketch.candidates import point3
from dualmotion.sketch.turn import heading_of, prefix_heading, turn_ground, wrap

# Bounds computed along another arithmetic path than the distance (box
# corners, a rotated frame) may overshoot it by rounding; shrinking them by
# this much of the stroke's scale keeps them bounds.
SLACK = 1e-9
# Rough serial cost of one window's bound (ten projections; a prefix direction), for choosing threads.
PROJECTED_NS = 40.0
GROUND_NS = 150.0


@njit(cache=True)
def box_of(curve: np.ndarray) -> tuple[float, float, float, float]:
    """``(x_min, y_min, x_max, y_max)`` of ``curve (n, 2)``."""
    x0, y0, x1, y1 = curve[0, 0], curve[0, 1], curve[0, 0], curve[0, 1]
    for i in range(1, curve.shape[0]):
        x0, x1 = min(x0, curve[i, 0]), max(x1, curve[i, 0])
        y0, y1 = min(y0, curve[i, 1]), max(y1, curve[i, 1])
    return x0, y0, x1, y1


@njit(cache=True)
def box_gap(stroke_box, x0, y0, x1, y1, both: bool) -> float:
    """How far the stroke's box sticks out of box ``(x0, y0, x1, y1)`` (and, with ``both``, the reverse)."""
    sx0, sy0, sx1, sy1 = stroke_box
    gap = max(0.0, max(max(sx1 - x1, x0 - sx0), max(sy1 - y1, y0 - sy0)))
    if both:
        gap = max(gap, max(max(x1 - sx1, sx0 - x0), max(y1 - sy1, sy0 - y0)))
    return gap


@njit(cache=True)
def _shrink(bound_squared: float, slack: float) -> float:
    root = math.sqrt(bound_squared) - slack
    return root * root if root > 0 else 0.0


@njit(cache=True)
def _scale(curve: np.ndarray) -> float:
    return SLACK * (1.0 + np.abs(curve).max())


@njit(parallel=True, cache=True)
def projected_bounds(points, boxes, matrix, width, height, stroke, partial):
    """Squared lower bounds ``(W,)`` for candidates ``points`` projected through ``matrix``.

    ``boxes (W, 6)`` holds each candidate's 3-D box ``(min xyz, max xyz)``;
    ``stroke (n, 2)`` is the resampled stroke in pixels.
    """
    n_windows, last = points.shape[0], points.shape[1] - 1
    n = stroke.shape[0]
    stroke_box = box_of(stroke)
    slack = _scale(stroke)
    bounds = np.empty(n_windows)
    for w in prange(n_windows):
        x, y, z = point3(points, w, 0)
        fx, fy, fw = project_point(matrix, width, height, x, y, z)
        x, y, z = point3(points, w, last)
        lx, ly, lw = project_point(matrix, width, height, x, y, z)
        if fw <= 0 or lw <= 0:
            bounds[w] = np.inf
            continue
        bound = (stroke[0, 0] - fx) ** 2 + (stroke[0, 1] - fy) ** 2
        if not partial:
            bound = max(bound, (stroke[n - 1, 0] - lx) ** 2 + (stroke[n - 1, 1] - ly) ** 2)
        x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
        for corner in range(8):
            px, py, pw = project_point(matrix, width, height, boxes[w, 3 * (corner & 1)],
                                       boxes[w, 1 + 3 * ((corner >> 1) & 1)], boxes[w, 2 + 3 * (corner >> 2)])
            if pw <= 0:
                x0 = np.nan
                break
            x0, x1, y0, y1 = min(x0, px), max(x1, px), min(y0, py), max(y1, py)
        if not np.isnan(x0):
            bound = max(bound, box_gap(stroke_box, x0, y0, x1, y1, False) ** 2)
        bounds[w] = _shrink(bound, slack)
    return bounds


@njit(parallel=True, cache=True)
def ground_bounds(curves, lengths, headings, world_boxes, turned_boxes, turned_lasts, radii,
                  stroke, turn, partial):
    """Squared lower bounds ``(W,)`` and the yaw each candidate is turned by, on the ground.

    ``curves (W, n, 2)`` are the candidates resampled in metres, starting at
    the origin; ``stroke (n, 2)`` the stroke on the ground. With ``turn`` a
    candidate turns so that its direction (``headings``, or in partial mode
    the direction of its first stroke-length metres) matches the stroke's;
    ``turned_boxes``/``turned_lasts`` describe each candidate turned to
    heading 0, ``world_boxes`` as recorded, ``radii`` its farthest point from
    its start.
    """
    n_windows, n = curves.shape[0], stroke.shape[0]
    relative = stroke - stroke[0]
    stroke_heading = heading_of(relative, n - 1)
    stroke_length = 0.0
    for i in range(1, n):
        stroke_length += math.sqrt((relative[i, 0] - relative[i - 1, 0]) ** 2
                                   + (relative[i, 1] - relative[i - 1, 1]) ** 2)
    stroke_radius = math.sqrt(((relative ** 2).sum(axis=1)).max())
    # Turned to heading 0, the stroke can be compared with the candidates'
    # precomputed turned boxes and ends, whatever their yaw.
    frame = relative.copy()
    if turn and not partial:
        for i in range(n):
            frame[i, 0], frame[i, 1] = turn_ground(relative[i, 0], relative[i, 1], -stroke_heading)
    stroke_box = box_of(frame)
    slack = _scale(relative)
    bounds = np.empty(n_windows)
    yaws = np.zeros(n_windows)
    for w in prange(n_windows):
        if turn and partial:
            yaws[w] = wrap(stroke_heading - prefix_heading(curves[w], lengths[w], stroke_length))
            bound = max(0.0, stroke_radius - radii[w]) ** 2
        else:
            if turn:
                yaws[w] = wrap(stroke_heading - headings[w])
                box, lx, lz = turned_boxes[w], turned_lasts[w, 0], turned_lasts[w, 1]
            else:
                box, lx, lz = world_boxes[w], curves[w, n - 1, 0], curves[w, n - 1, 1]
            bound = box_gap(stroke_box, box[0], box[1], box[2], box[3], not partial) ** 2
            if not partial:
                bound = max(bound, (frame[n - 1, 0] - lx) ** 2 + (frame[n - 1, 1] - lz) ** 2)
        bounds[w] = _shrink(bound, slack)
    return bounds, yaws
