"""How a body stands over its feet: the hull of its planted foot joints and the centre of mass's distance to it.

Static balance, as the issue measuring it put it: on a frame where foot
joints (ankles and below) are planted (lower than ``HEIGHT`` and slower
than ``SPEED`` over the ground), the support is the convex hull of their
ground points, and the body is balanced when its centre of mass projects
inside it. With at least ``SUPPORTED`` planted joints the hull has an area
(both feet down, or a whole foot and a toe); with one or two it is a point
or a segment, which the centre of mass is always at some distance from.

:func:`support_distance` is the signed distance from the centre of mass's
ground point to that hull (negative inside, metres), with the hull's
nearest boundary point, so that a correction knows which way to move.
:func:`outside_share` (of :func:`outside_frames`) is the figure the tests
and the study report: the share of supported frames whose centre of mass
is outside. Walking is
often outside this static hull (the body falls forward onto the next
step), which is why a composite is judged against its own body's share.

>>> d, nearest = support_distance(*support(motion.global_positions(), profile, motion.fps))  # doctest: +SKIP
>>> outside_share(motion, profile)                                                           # doctest: +SKIP
0.28
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from dualmotion.database.floor import foot_joints
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

HEIGHT = 0.08  # metres: a foot joint lower than this ...
SPEED = 0.4  # metres per second: ... and slower than this over the ground is planted
SUPPORTED = 3  # planted foot joints that make a support with an area


def support(positions: np.ndarray, profile: SkeletonProfile, fps: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(points (F, K, 2), planted (F, K), com (F, 2))``: the ground (x, z) of the ``K`` foot joints, which
    of them are planted, and the centre of mass's ground point, from world positions ``(F, J, 3)``.

    Speeds are central differences (one-sided at the ends), as :mod:`~dualmotion.compose.contacts` takes them.
    """
    feet = positions[:, foot_joints(profile)]
    ground = feet[..., [0, 2]]
    speed = np.linalg.norm(np.gradient(ground, axis=0), axis=-1) * fps if len(feet) > 1 else np.zeros(feet.shape[:2])
    planted = (feet[..., 1] < HEIGHT) & (speed < SPEED)
    return ground, planted, centre_of_mass(positions, profile)[:, [0, 2]]


def support_distance(points: np.ndarray, planted: np.ndarray, com: np.ndarray,
                     values: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(distance (F,), nearest (F, 2), corners (F,), value (F,))``: the signed distance from ``com (F, 2)``
    to the convex hull of the planted ones of ``points (F, K, 2)`` (negative inside), the hull's boundary
    point nearest to it, how many corners the hull has (1 a point, 2 a segment) and ``values (F, K)``
    (one per point, default 0) interpolated at the nearest point; NaN (0 corners) on frames with nothing
    planted.

    >>> square = np.array([[[0, 0], [1, 0], [1, 1], [0, 1]]], float)
    >>> d, q, corners, v = support_distance(square, np.ones((1, 4), bool), np.array([[0.5, 0.2]]),
    ...                                     np.array([[0.0, 1.0, 1.0, 0.0]]))
    >>> float(d[0]), q[0].tolist(), int(corners[0]), float(v[0])
    (-0.2, [0.5, 0.0], 4, 0.5)
    """
    values = np.zeros(planted.shape) if values is None else values
    return _distances(np.ascontiguousarray(points, dtype=np.float64), np.ascontiguousarray(planted),
                      np.ascontiguousarray(com, dtype=np.float64), np.ascontiguousarray(values, dtype=np.float64))


def outside_frames(motion: Motion, profile: SkeletonProfile) -> tuple[int, int]:
    """``(outside, supported)``: how many of ``motion``'s frames are supported (at least ``SUPPORTED`` foot
    joints planted), and on how many of those the centre of mass is outside the planted joints' hull.

    >>> outside, supported = outside_frames(compose(db, design), profile)  # doctest: +SKIP
    """
    points, planted, com = support(motion.global_positions(), profile, motion.fps)
    supported = planted.sum(axis=1) >= SUPPORTED
    distance = support_distance(points[supported], planted[supported], com[supported])[0]
    return int(np.sum(distance > 0)), int(supported.sum())


def outside_share(motion: Motion, profile: SkeletonProfile) -> float:
    """The share of ``motion``'s supported frames whose centre of mass is outside the planted joints' hull
    (:func:`outside_frames`); NaN when no frame is supported.

    >>> outside_share(compose(db, design), profile) <= outside_share(body, profile) + 0.05  # doctest: +SKIP
    True
    """
    outside, supported = outside_frames(motion, profile)
    return outside / supported if supported else math.nan


@njit(cache=True)
def _distances(points, planted, com, values):
    # Compiled: a 20 s design is 600 hulls of a few points each, and per-frame numpy calls cost more
    # than the geometry.
    n, k = planted.shape
    distance, value = np.full(n, np.nan), np.full(n, np.nan)
    nearest = np.full((n, 2), np.nan)
    corners = np.zeros(n, np.int64)
    hull = np.empty((2 * k + 1, 3))  # x, z and the point's value
    chosen = np.empty((k, 3))
    for f in range(n):
        m = 0
        for i in range(k):
            if planted[f, i]:
                chosen[m, 0], chosen[m, 1], chosen[m, 2] = points[f, i, 0], points[f, i, 1], values[f, i]
                m += 1
        if m == 0:
            continue
        h = _hull(chosen[:m], hull)
        cx, cy = com[f, 0], com[f, 1]
        best, qx, qy, qv = np.inf, hull[0, 0], hull[0, 1], hull[0, 2]
        inside = h >= 3
        for i in range(h):
            a, b = hull[i], hull[(i + 1) % h]
            ex, ey = b[0] - a[0], b[1] - a[1]
            length = ex * ex + ey * ey
            t = 0.0 if length == 0 else min(max(((cx - a[0]) * ex + (cy - a[1]) * ey) / length, 0.0), 1.0)
            px, py = a[0] + t * ex, a[1] + t * ey
            d = math.hypot(cx - px, cy - py)
            if d < best:
                best, qx, qy, qv = d, px, py, (1 - t) * a[2] + t * b[2]
            if ex * (cy - a[1]) - ey * (cx - a[0]) < 0:  # right of a counter-clockwise edge: outside
                inside = False
        distance[f] = -best if inside else best
        nearest[f, 0], nearest[f, 1], corners[f], value[f] = qx, qy, h, qv
    return distance, nearest, corners, value


@njit(cache=True)
def _hull(p, hull):
    """Andrew's monotone chain: the convex hull of ``p (m, 2 + v)`` (x, z and values carried along)
    counter-clockwise into ``hull``; returns
    its vertex count (1 for one distinct point, 2 for points on a line)."""
    m = len(p)
    order = np.argsort(p[:, 0] + 1e-9 * p[:, 1])  # x, then y: points of one x are rare and any order of them works
    h = 0
    for sweep in range(2):
        start = h
        for s in range(m):
            i = order[s] if sweep == 0 else order[m - 1 - s]
            while h >= start + 2 and ((hull[h - 1, 0] - hull[h - 2, 0]) * (p[i, 1] - hull[h - 2, 1])
                                      - (hull[h - 1, 1] - hull[h - 2, 1]) * (p[i, 0] - hull[h - 2, 0])) <= 0:
                h -= 1
            hull[h] = p[i]
            h += 1
        h -= 1  # each sweep's last point is the other's first
    if h < 1:
        return 1
    if h == 2 and hull[0, 0] == hull[1, 0] and hull[0, 1] == hull[1, 1]:
        return 1
    return h
