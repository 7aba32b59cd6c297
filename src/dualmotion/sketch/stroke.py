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
    return clean_timed_stroke(points, None)[0]


def clean_timed_stroke(points: np.ndarray, times=None) -> tuple[np.ndarray, np.ndarray | None]:
    """:func:`clean_stroke` with each point's time (seconds, strictly increasing; None: an untimed
    stroke): ``(stroke (M, 2), times (M,) from 0, or None)``, or StrokeError naming the first bad value.

    A run of repeated points keeps its first time, except at the start, where the stroke begins
    when the pen starts moving (a pause before the first move is not part of the motion).

    >>> clean_timed_stroke([[0, 0], [0, 0], [3, 4], [6, 8]], [5.0, 5.5, 6.0, 7.0])[1].tolist()
    [0.0, 0.5, 1.5]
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
    seconds = None if times is None else check_times(times, len(stroke))
    moved = np.ones(len(stroke), dtype=bool)
    moved[1:] = (stroke[1:] != stroke[:-1]).any(axis=1)
    if seconds is not None:
        still = np.argmax(np.append(moved[1:], True))  # the last point before the pen first moves
        seconds = np.concatenate([[seconds[still]], seconds[1:][moved[1:]]]) - seconds[still]
    stroke = stroke[moved]
    if len(stroke) < 2:
        raise StrokeError(f"a stroke needs at least 2 distinct points, got {len(stroke)}")
    return np.ascontiguousarray(stroke), seconds


def check_times(times, points: int) -> np.ndarray:
    """``times`` as ``(points,)`` float seconds, or StrokeError naming ``times`` and the first bad index:
    one per point, finite, strictly increasing.

    >>> check_times([0.0, 0.02, 0.02], 3)
    Traceback (most recent call last):
    ...
    dualmotion.errors.StrokeError: times[2] is 0.02 s, not after times[1] (0.02 s): times must increase strictly
    """
    try:
        seconds = np.asarray(times, dtype=float)
    except (TypeError, ValueError):
        raise StrokeError("times must be a list of numbers (seconds, one per point)") from None
    if seconds.ndim != 1 or len(seconds) != points:
        raise StrokeError(f"times has {seconds.size} values for {points} points: give one time per point")
    finite = np.isfinite(seconds)
    if not finite.all():
        i = int(np.argmin(finite))
        raise StrokeError(f"times[{i}] is {seconds[i]}: times must be finite numbers of seconds")
    later = np.diff(seconds) > 0
    if not later.all():
        i = int(np.argmin(later)) + 1
        raise StrokeError(f"times[{i}] is {seconds[i]:g} s, not after times[{i - 1}] ({seconds[i - 1]:g} s): "
                          "times must increase strictly")
    return seconds


@njit(cache=True)
def resample(polyline: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced by arc length along ``polyline (M, D)``, ends kept exactly.

    A polyline of zero length gives ``n`` copies of its first point.

    >>> resample(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]), 4).tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 2.0]]
    """
    return resample_by(polyline, n, polyline.shape[1])


@njit(cache=True)
def resample_by(polyline: np.ndarray, n: int, measured: int) -> np.ndarray:
    """:func:`resample` with the arc length measured over the first ``measured`` coordinates only:
    the others (a time, say) are carried along, interpolated where the samples fall.

    >>> resample_by(np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 1.0], [4.0, 0.0, 3.0]]), 3, 2).tolist()
    [[0.0, 0.0, 0.0], [2.0, 0.0, 1.0], [4.0, 0.0, 3.0]]
    """
    m = polyline.shape[0]
    cumulative = np.zeros(m)
    for i in range(1, m):
        step = 0.0
        for d in range(measured):
            delta = polyline[i, d] - polyline[i - 1, d]
            step += delta * delta
        cumulative[i] = cumulative[i - 1] + np.sqrt(step)
    out = np.empty((n, polyline.shape[1]))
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
def resample_all(paths: np.ndarray, n: int, measured: int) -> np.ndarray:
    """Every path of ``paths (W, P, D)`` resampled by arc length over its first ``measured``
    coordinates to ``n`` points, ``(W, n, D)``."""
    out = np.empty((paths.shape[0], n, paths.shape[2]))
    for w in range(paths.shape[0]):
        out[w] = resample_by(paths[w].astype(np.float64), n, measured)
    return out
