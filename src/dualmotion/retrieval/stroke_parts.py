"""A long stroke cut into parts, one for each segment of the sequence that will follow it.

A part is at most ``PART`` metres of stroke on the ground, and a timed stroke's part lasts at most
``PART_TIME`` of a window (no window lasts longer than it, so a longer part has none that keeps the
pen's pace). :func:`part_cuts` cuts as few parts as both allow: an untimed stroke into equal lengths,
a timed one finer only where it was drawn slowly (equal lengths would cut the whole stroke as finely
as its slowest stretch needs). :func:`timed_parts` resamples each part, its times from its own start,
as the search compares it. A limb's stroke over stretches of a design's frames is cut one part a
stretch (:func:`stretch_parts`).

>>> cuts = part_cuts(path, seconds, db.window_length / db.fps)           # doctest: +SKIP
>>> parts = timed_parts(np.column_stack([path, seconds]), len(cuts) - 1, lam, cuts)  # doctest: +SKIP
"""

from __future__ import annotations

import math

import numpy as np

from dualmotion.errors import StrokeError
from dualmotion.sketch.stroke import N_SAMPLES, resample_by

PART = 4.0  # metres of stroke one segment is asked to cover, at most: a walk's window covers about that
# Of a window's duration, the most a timed stroke's part may last: a longer part has no window that
# lasts as long as the pen did. (0.9 cut 10 % more parts, each junction costing its bound and
# compositions, and walked then ran no more often: 80 %/94 %, seeds 0/1, either way.)
PART_TIME = 1.0
MAX_PARTS = 50  # a design is at most a minute or so long: 200 m is a minute of running, 50 windows 167 s


def part_cuts(path: np.ndarray, seconds: np.ndarray | None, window_seconds: float) -> np.ndarray:
    """``(n + 1,)`` the arc lengths at which a stroke on the ground is cut into ``n`` parts: as few as keep
    each at most ``PART`` metres long and, drawn at ``seconds``, lasting at most ``PART_TIME`` of a
    window, cut where the part nearest either limit is furthest from it. Untimed, equal lengths; timed,
    a stretch drawn slowly is cut finer and the rest not (equal lengths would cut the whole stroke as
    finely as its slowest stretch needs). StrokeError if ``MAX_PARTS`` parts cannot keep within both.

    >>> part_cuts(np.array([[0.0, 0.0], [0.0, 6.0], [0.0, 18.0]]), np.array([0.0, 6.0, 9.0]), 3.0).round(3).tolist()
    [0.0, 3.0, 6.0, 10.0, 14.0, 18.0]
    """
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    if seconds is None:
        return np.linspace(0.0, arc[-1], max(1, math.ceil(arc[-1] / PART)) + 1)
    limit = PART_TIME * window_seconds

    def greedy(load: float) -> list[float] | None:  # each part as long as ``load`` of either limit allows
        cuts = [0.0]
        while cuts[-1] < arc[-1]:
            if len(cuts) > MAX_PARTS:
                return None
            timed = float(np.interp(np.interp(cuts[-1], arc, seconds) + load * limit, seconds, arc))
            cuts.append(min(cuts[-1] + load * PART, timed, arc[-1]))
        return cuts

    def fits(load: float, parts: int) -> bool:
        cuts = greedy(load)
        return cuts is not None and len(cuts) - 1 <= parts

    within = greedy(1.0)  # every part within both limits, greedily: as few parts as they allow
    if within is None:  # parts lasting longer than any window would come back faster than drawn
        raise StrokeError(f"the stroke lasts {seconds[-1] - seconds[0]:.0f} s over {arc[-1]:.0f} m on the ground: "
                          f"a sequence of at most {MAX_PARTS} clips keeps the pen's pace for about "
                          f"{MAX_PARTS * limit:.0f} s; draw it faster, give a time_scale under 1, "
                          "or leave its times out")
    n = len(within) - 1
    low, high = 0.0, 1.0
    while high - low > 1e-6 * high:  # the least load that n parts carry
        middle = 0.5 * (low + high)
        low, high = (low, middle) if fits(middle, n) else (middle, high)
    return np.array(greedy(high))


def _parts(path: np.ndarray, n: int) -> list[np.ndarray]:
    """``path (M, 2 + t)`` cut by arc length (over its first two coordinates) into ``n`` equal parts, each
    resampled to ``N_SAMPLES`` points; a third coordinate, a time, is carried along."""
    dense = resample_by(np.ascontiguousarray(path, dtype=float), n * (N_SAMPLES - 1) + 1, 2)
    return [resample_by(dense[i * (N_SAMPLES - 1):(i + 1) * (N_SAMPLES - 1) + 1], N_SAMPLES, 2) for i in range(n)]


def _cut(path: np.ndarray, cuts: np.ndarray) -> list[np.ndarray]:
    """``path (M, 2 + t)`` cut at the arc lengths ``cuts (n + 1,)`` (over its first two coordinates), each
    part resampled to ``N_SAMPLES`` points."""
    path = np.asarray(path, dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1))])
    at = lambda s: np.array([np.interp(s, arc, column) for column in path.T])
    return [resample_by(np.vstack([at(a), path[(arc > a) & (arc < b)], at(b)]), N_SAMPLES, 2)
            for a, b in zip(cuts[:-1], cuts[1:])]


def timed_parts(path: np.ndarray, n: int, lam: float, cuts: np.ndarray | None = None) -> list[np.ndarray]:
    """``path`` cut into ``n`` parts of equal length (:func:`_parts`) or at the arc lengths ``cuts``
    (``n + 1``, :func:`part_cuts`), each part's times (a third column, if any) from its own start and
    scaled by ``lam``, as the search compares a timed stroke."""
    parts = _parts(path, n) if cuts is None else _cut(path, cuts)
    for part in parts:
        if part.shape[1] > 2:
            part[:, 2] = lam * (part[:, 2] - part[0, 2])
    return parts


def stretch_parts(stroke: np.ndarray, seconds: np.ndarray | None, at: list[int], lam: float) -> list[np.ndarray]:
    """The stroke's part for each stretch of frames between ``at``: untimed, equal lengths; timed, what
    the pen drew while the body went through that stretch (its times spread over the span as the
    stretches' frames are), each part's times from its start and scaled by ``lam``."""
    n = len(at) - 1
    if seconds is None:
        return timed_parts(stroke, n, lam)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(stroke, axis=0), axis=1))])
    share = (np.asarray(at, float) - at[0]) / (at[-1] - at[0])
    cuts = np.interp(seconds[0] + share * (seconds[-1] - seconds[0]), seconds, arc)
    return timed_parts(np.column_stack([stroke, seconds]), n, lam, cuts)
