"""Candidate trajectories as the search kernels read them, and the curve each one becomes.

A candidate array is ``(W, P, 2)`` ground paths ``(x, z)`` (on ``y = 0``) or
``(W, P, 3)`` points, float32 as the database stores them. A query turns
candidate ``w`` into the curve compared with the stroke in one of two ways:

- projected: its ``P`` points through a view-projection matrix (placement
  folded in) to canvas pixels, then resampled by arc length in pixels;
  no curve at all if a point is behind the eye;
- placed on the ground: its points (already resampled in metres) turned by
  ``yaws[w]`` about the start and moved to ``offset``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from dualmotion.sketch.camera import project_point
from dualmotion.sketch.stroke import resample
from dualmotion.sketch.turn import turn_ground


@njit(cache=True)
def point3(points: np.ndarray, w: int, t: int) -> tuple[float, float, float]:
    """Point ``t`` of candidate ``w`` in 3-D (ground paths lie on ``y = 0``)."""
    if points.shape[2] == 2:
        return float(points[w, t, 0]), 0.0, float(points[w, t, 1])
    return float(points[w, t, 0]), float(points[w, t, 1]), float(points[w, t, 2])


@njit(cache=True)
def candidate_curve(points, w, project, matrix, width, height, yaws, offset, n):
    """The ``(n, 2)`` curve candidate ``w`` is compared as, or ``(0, 2)`` if it is behind the eye."""
    length = points.shape[1]
    if project:
        pixels = np.empty((length, 2))
        for t in range(length):
            x, y, z = point3(points, w, t)
            pixels[t, 0], pixels[t, 1], cw = project_point(matrix, width, height, x, y, z)
            if cw <= 0:
                return np.empty((0, 2))
        return resample(pixels, n)
    curve = np.empty((length, 2))
    for t in range(length):
        x, z = turn_ground(float(points[w, t, 0]), float(points[w, t, 1]), yaws[w])
        curve[t, 0] = x + offset[0]
        curve[t, 1] = z + offset[1]
    return curve
