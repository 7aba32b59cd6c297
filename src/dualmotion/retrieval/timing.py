"""Timed strokes: how fast the pen went, as a third coordinate of every curve the search compares.

A stroke may carry each point's time (seconds: the pointer's timestamps). Stroke and candidates
are resampled by arc length in the space they are compared in, as always, and each resampled point
also carries the time its arc length was reached: the stroke's as drawn, a candidate's its frames'
(frame / fps from the window's first, linear in between). The distance is the discrete Fréchet
distance between these space-time curves, each pair of points measured by

    d((p, t), (q, u))² = |p − q|² + (λ (t − u))²,    λ = TIME_WEIGHT · S / T

with ``S`` the stroke's size in the compared space (the diagonal of its box, in pixels or in metres
on the ground) and ``T`` its duration: a second early or late costs ``TIME_WEIGHT`` of the stroke's
size per second of it, whatever the zoom or the pace. (The size, not the length: a hand waving back
and forth draws a long stroke in a small space, and the path distance scales with the space.) The
path distance and the timing distance are the two
sides of that right angle, and ``TIME_WEIGHT`` the one weight between them. Coupled ends say how
long the candidate takes to cover the path (a whole stroke's last point pairs with the last frame of
the beginning of the window it is matched to, which lasts what the pen drew to within 5 %,
:mod:`~dualmotion.retrieval.trim`: so where that frame is says how far the candidate gets in the
pen's time), coupled points along the way where it is fast or slow, and a partial stroke's best
prefix is the one the candidate reaches at the pen's time. The path alone never costs more than this, so
every lower bound of the search still holds and its top k stay exact for the combined distance.
Without times λ is 0 and the curves keep two coordinates: the distance of an untimed stroke, to the bit.

>>> lam = pace_weight(np.array([[0.0, 0.0], [3.0, 4.0]]), np.array([0.0, 2.0]))  # 5 px in 2 s
>>> round(lam, 3)
1.25
>>> timed_curve(np.array([[0.0, 0.0], [3.0, 4.0]]), np.array([0.0, 2.0]), 3, lam).tolist()
[[0.0, 0.0, 0.0], [1.5, 2.0, 1.25], [3.0, 4.0, 2.5]]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from dualmotion.errors import StrokeError
from dualmotion.sketch.stroke import resample, resample_by

# A second off costs this share of the distance the stroke covers in a second (see the module docstring).
TIME_WEIGHT = 0.5
# The HTTP API's and the CLI's time_scale: drawn times are multiplied by it, within these.
TIME_SCALES = (0.01, 100.0)


def pace_weight(stroke: np.ndarray, times: np.ndarray | None) -> float:
    """λ for ``stroke (M, D)`` drawn at ``times (M,)``: ``TIME_WEIGHT`` × its size (the diagonal of its
    box) ÷ its duration (0 without times)."""
    if times is None:
        return 0.0
    return TIME_WEIGHT * _diagonal(np.ascontiguousarray(stroke, dtype=float)) / float(times[-1] - times[0])


@njit(cache=True)
def _diagonal(points):
    """The diagonal of the box of ``points (M, D)`` (a kernel: numpy's reductions on a short stroke
    cost more to call than to run)."""
    squared = 0.0
    for d in range(points.shape[1]):
        low, high = points[0, d], points[0, d]
        for i in range(1, points.shape[0]):
            low, high = min(low, points[i, d]), max(high, points[i, d])
        squared += (high - low) ** 2
    return math.sqrt(squared)


def timed_curve(stroke: np.ndarray, times: np.ndarray | None, n: int, lam: float) -> np.ndarray:
    """``stroke (M, D)`` resampled by arc length to ``n`` points, with ``λ × time`` as a last coordinate
    when it has times: ``(n, D)`` untimed, ``(n, D + 1)`` timed. What the search compares."""
    if times is None:
        return resample(np.ascontiguousarray(stroke, dtype=float), n)
    dims = stroke.shape[1]
    curve = resample_by(np.column_stack([stroke, times - times[0]]).astype(float), n, dims)
    curve[:, dims] *= lam
    return curve


def window_times(frames: np.ndarray, length: int, fps: float) -> np.ndarray:
    """``(W, length)`` float32 seconds of each row of windows ``frames (W,)`` long from their first
    frame (a short window's frames at an even pace, as
    :meth:`~dualmotion.database.Database.window_rows` lists them).

    >>> window_times(np.array([100, 50]), 4, 30.0).astype(float).round(3).tolist()
    [[0.0, 0.833, 1.667, 2.5], [0.0, 0.4, 0.833, 1.233]]
    """
    steps = np.arange(length) * np.asarray(frames, np.int64)[:, None] // length
    return (steps / fps).astype(np.float32)


def scaled_times(times, time_scale: float = 1.0) -> np.ndarray | None:
    """Drawn ``times`` multiplied by ``time_scale`` (for users who draw slower or faster than the
    character should move), or None for an untimed stroke; StrokeError for a scale outside ``TIME_SCALES``."""
    low, high = TIME_SCALES
    if isinstance(time_scale, bool) or not low <= time_scale <= high:  # NaN fails this too
        raise StrokeError(f"time_scale is {time_scale!r}: give a number from {low:g} to {high:g} "
                          "(drawn times are multiplied by it)")
    if times is None:
        return None
    try:
        return np.asarray(times, dtype=float) * float(time_scale)
    except (TypeError, ValueError):
        raise StrokeError("times must be a list of numbers (seconds, one per point)") from None
