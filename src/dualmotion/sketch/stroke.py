"""Strokes: check and clean what the pointer gave, resample polylines by arc length.

A stroke and every candidate trajectory are resampled to the same number of
points, evenly spaced along their length in the space they are compared
in, so that drawing fast or slow, or a clip walking fast or slow, does not
change which points face each other in the Fréchet recurrence.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from dualmotion.errors import StrokeError

MAX_STROKE_POINTS = 10_000
N_SAMPLES = 64


def clean_stroke(points: np.ndarray) -> np.ndarray:
    """The stroke as ``(M, 2)`` float pixels without consecutive repeats, or StrokeError.

    >>> clean_stroke([[0, 0], [0, 0], [3, 4], [3, 4], [6, 8]]).tolist()
    [[0.0, 0.0], [3.0, 4.0], [6.0, 8.0]]
    """
    try:
        stroke = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise StrokeError("stroke points must be [x, y] pairs of numbers") from None
    if stroke.ndim != 2 or stroke.shape[1] != 2:
        raise StrokeError(f"stroke points must be [x, y] pairs, got an array of shape {stroke.shape}")
    if len(stroke) > MAX_STROKE_POINTS:
        raise StrokeError(f"a stroke has at most {MAX_STROKE_POINTS} points, got {len(stroke)}")
    finite = np.isfinite(stroke).all(axis=1)
    if not finite.all():
        i = int(np.argmin(finite))
        raise StrokeError(f"stroke point {i} is {stroke[i].tolist()}: coordinates must be finite numbers")
    moved = np.ones(len(stroke), dtype=bool)
    moved[1:] = (stroke[1:] != stroke[:-1]).any(axis=1)
    stroke = stroke[moved]
    if len(stroke) < 2:
        raise StrokeError(f"a stroke needs at least 2 distinct points, got {len(stroke)}")
    return np.ascontiguousarray(stroke)


@njit(cache=True)
def resample(polyline: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced by arc length along ``polyline (M, D)``, ends kept exactly.

    A polyline of zero length gives ``n`` copies of its first point.

    >>> resample(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]), 4).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 2.0]]
    """
    m, dims = polyline.shape
    cumulative = np.zeros(m)
    for i in range(1, m):
        step = 0.0
        for d in range(dims):
            delta = polyline[i, d] - polyline[i - 1, d]
            step += delta * delta
        cumulative[i] = cumulative[i - 1] + np.sqrt(step)
    out = np.empty((n, dims))
    resample_along(polyline, cumulative, out)
    return out


@njit(cache=True)
def resample_along(polyline: np.ndarray, cumulative: np.ndarray, out: np.ndarray) -> None:
    """:func:`resample` into ``out (n, D)`` given the arc length ``cumulative (M,)`` at each point, for a
    caller that measured it as it made the points and keeps its own buffers (the search)."""
    m, dims = polyline.shape
    n = out.shape[0]
    total = cumulative[m - 1]
    segment = 0
    for k in range(n):
        s = total * k / (n - 1)
        while segment < m - 2 and cumulative[segment + 1] <= s:
            segment += 1
        length = cumulative[segment + 1] - cumulative[segment] if m > 1 else 0.0
        t = (s - cumulative[segment]) / length if length > 0 else 0.0
        t = min(max(t, 0.0), 1.0)
        for d in range(dims):
            a = polyline[segment, d]
            b = polyline[segment + 1, d] if m > 1 else a
            out[k, d] = a + t * (b - a)
    for d in range(dims):
        out[0, d] = polyline[0, d]
        out[n - 1, d] = polyline[m - 1, d]


@njit(cache=True)
def resample_all(paths: np.ndarray, n: int) -> np.ndarray:
    """Every path of ``paths (W, P, D)`` resampled by arc length to ``n`` points, ``(W, n, D)``."""
    out = np.empty((paths.shape[0], n, paths.shape[2]))
    for w in range(paths.shape[0]):
        out[w] = resample(paths[w].astype(np.float64), n)
    return out
