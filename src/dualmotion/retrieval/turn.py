"""Which way a ground path goes, for turning candidates to a stroke's direction.

Angles follow the body frame's heading: 0 along +Z, positive turning +Z
toward +X, so a path heading ``a`` turned by ``R_y(yaw)`` heads ``a + yaw``.
A path's direction is the one from its first point to the mean of its
arc-length-resampled points: it agrees with first-to-last for a straight
path and, unlike first-to-last, still means something for a loop that
ends where it began. Points are ground ``(x, z)`` pairs.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Below this distance (metres) between a path's start and its mean point the
# path has no direction; it then counts as heading +Z (angle 0).
STILL = 1e-9


@njit(cache=True)
def heading_of(path: np.ndarray, count: int) -> float:
    """Direction angle of ``path[0 : count + 1]`` (ground ``(x, z)`` points evenly spaced by arc length)."""
    mx = 0.0
    mz = 0.0
    for i in range(count + 1):
        mx += np.float64(path[i, 0]) - np.float64(path[0, 0])
        mz += np.float64(path[i, 1]) - np.float64(path[0, 1])
    mx /= count + 1
    mz /= count + 1
    if mx * mx + mz * mz <= STILL * STILL:
        return 0.0
    return math.atan2(mx, mz)


@njit(cache=True)
def prefix_heading(path: np.ndarray, length: float, reach: float) -> float:
    """Direction of the first ``reach`` metres of ``path``, a path ``length`` metres long
    (``reach = inf``: the whole path).

    What a partial stroke ``reach`` metres long is compared with: the part of
    the candidate it has had time to cover.
    """
    n = path.shape[0]
    share = min(reach / length, 1.0) if length > 0 else 1.0
    return heading_of(path, max(int(round(share * (n - 1))), 1))


@njit(cache=True)
def wrap(angle: float) -> float:
    """``angle`` in ``(-pi, pi]``."""
    return math.atan2(math.sin(angle), math.cos(angle))


@njit(cache=True)
def turn_ground(x: float, z: float, yaw: float) -> tuple[float, float]:
    """Ground point ``(x, z)`` turned by ``R_y(yaw)`` about the origin."""
    c, s = math.cos(yaw), math.sin(yaw)
    return x * c + z * s, z * c - x * s
