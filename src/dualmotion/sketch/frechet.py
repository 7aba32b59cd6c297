"""The discrete Fréchet distance (Eiter & Mannila 1994), compiled and as plain Python.

``D[i, j]`` is the smallest possible longest leash over couplings of the
first ``i + 1`` stroke points with the first ``j + 1`` trajectory points:
``D[i, j] = max(|p_i - q_j|, min(D[i-1, j], D[i-1, j-1], D[i, j-1]))``.
The full distance is ``D[n-1, m-1]``; the partial-stroke distance (the stroke
against the best prefix of the trajectory) is ``min_j D[n-1, j]``.

The compiled kernel works on squared distances (the recurrence only takes
maxima and minima, so the square root can wait until the end) and gives up
on a pair as soon as a whole row exceeds a limit: every later cell, and so
the answer, is at least that row's minimum.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def frechet_squared(p: np.ndarray, q: np.ndarray, limit: float, partial: bool) -> float:
    """Squared discrete Fréchet distance of ``p (n, 2)`` and ``q (m, 2)``, or ``inf`` once it exceeds ``limit``.

    ``limit`` is squared too; pass ``np.inf`` for the exact value.
    """
    n, m = p.shape[0], q.shape[0]
    previous = np.empty(m)
    current = np.empty(m)
    c = 0.0
    for j in range(m):
        dx, dy = p[0, 0] - q[j, 0], p[0, 1] - q[j, 1]
        c = max(c, dx * dx + dy * dy)
        previous[j] = c
    if previous[0] > limit:  # every cell is at least D[0, 0]
        return np.inf
    for i in range(1, n):
        px, py = p[i, 0], p[i, 1]
        dx, dy = px - q[0, 0], py - q[0, 1]
        c = max(previous[0], dx * dx + dy * dy)
        current[0] = c
        row_min = c
        for j in range(1, m):
            dx, dy = px - q[j, 0], py - q[j, 1]
            d = dx * dx + dy * dy
            reach = min(min(previous[j], previous[j - 1]), c)
            c = reach if reach > d else d
            current[j] = c
            row_min = min(row_min, c)
        if row_min > limit:
            return np.inf
        previous, current = current, previous
    best = previous.min() if partial else previous[m - 1]
    return best if best <= limit else np.inf


def frechet(p: np.ndarray, q: np.ndarray, partial: bool = False) -> float:
    """Discrete Fréchet distance between polylines ``p (n, 2)`` and ``q (m, 2)``.

    With ``partial``, ``p`` is matched against the best prefix of ``q``.

    >>> frechet(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 1.0], [1.0, 1.0]]))
    1.0
    >>> frechet(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 0.0], [1.0, 0.0], [5.0, 0.0]]), partial=True)
    0.0
    """
    p = np.ascontiguousarray(p, dtype=float)
    q = np.ascontiguousarray(q, dtype=float)
    return math.sqrt(frechet_squared(p, q, np.inf, partial))


def frechet_reference(p, q, partial: bool = False) -> float:
    """The same distance as the paper computes it: the plain recurrence in pure Python.

    Slow on purpose (the tests' and benchmarks' baseline); takes any
    sequences of ``(x, y)`` pairs.
    """
    p = [(float(x), float(y)) for x, y in p]
    q = [(float(x), float(y)) for x, y in q]
    n, m = len(p), len(q)
    table = [[0.0] * m for _ in range(n)]
    for i in range(n):
        for j in range(m):
            d = math.sqrt((p[i][0] - q[j][0]) ** 2 + (p[i][1] - q[j][1]) ** 2)
            if i == 0 and j == 0:
                table[i][j] = d
            elif i == 0:
                table[i][j] = max(table[i][j - 1], d)
            elif j == 0:
                table[i][j] = max(table[i - 1][j], d)
            else:
                table[i][j] = max(min(table[i - 1][j], table[i - 1][j - 1], table[i][j - 1]), d)
    return min(table[n - 1]) if partial else table[n - 1][m - 1]
