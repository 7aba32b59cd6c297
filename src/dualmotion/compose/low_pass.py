"""Smooth a correction in time: a low-pass that weighs what each frame asks for.

:func:`whittaker` is the Whittaker-Henderson smoother: the curve ``y``
minimising ``sum w_t |y_t - x_t|² + sum lam_t |y_(t+1) - 2 y_t + y_(t-1)|²``.
Frames with a large weight are followed closely, frames with none are
bridged by the smoothest curve (a cubic spline through the others), and
``lam`` sets the time scale: a signal of period ``2 pi lam^(1/4)`` frames
passes at half its amplitude where the weight is one (:func:`stiffness`
gives ``lam`` for a period in seconds); a larger ``lam`` on some frames makes
the curve change more slowly there. The system is banded, so a 20 s
correction costs a few tens of microseconds.

:func:`speed_limited` keeps a curve's steps within a length: the mean of
a follower running forward and one running back, each stepping toward
the curve by at most that length. Where the curve keeps within it both
are the curve; around a step too long they lag on either side, so the
mean goes through it early and late, by half each.

>>> y = whittaker(x, weights, stiffness(0.5, 30.0))  # doctest: +SKIP
>>> y = speed_limited(y, 0.5 / 30.0)  # half a metre a second, at 30 fps  # doctest: +SKIP
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.linalg import solveh_banded

SECOND = (1.0, -2.0, 1.0)  # the second difference's coefficients


def stiffness(period: float, fps: float, weight: float = 1.0) -> float:
    """``lam`` for :func:`whittaker` that halves a signal of ``period`` seconds where frames weigh ``weight``.

    >>> round(stiffness(0.5, 30.0), 2)
    32.48
    """
    return weight * (period * fps / (2 * math.pi)) ** 4


def whittaker(x: np.ndarray, weights: np.ndarray, lam, still: np.ndarray | None = None) -> np.ndarray:
    """The smooth curve ``(F, D)`` that follows ``x (F, D)`` where ``weights (F,)`` are large (module docstring).

    ``lam`` is a number or one per second difference ``(F - 2,)`` (the one centred on frame ``t + 1``);
    ``still (F - 1,)`` adds ``still_t |y_(t+1) - y_t|²``: frame pairs where the curve should hardly move.
    Weights must be positive somewhere.

    >>> y = whittaker(np.array([[0.0], [0.0], [1.0], [0.0], [0.0]]), np.ones(5), 1.0)
    >>> y.round(3).ravel().tolist(), round(float(y.sum()), 6)
    ([0.042, 0.25, 0.417, 0.25, 0.042], 1.0)
    """
    n = len(x)
    if n < 3:
        return x.astype(float)
    lam = np.broadcast_to(np.asarray(lam, dtype=float), (n - 2,))
    bands = np.zeros((3, n))  # upper form: bands[2] the diagonal, bands[1, 1:] the first, bands[0, 2:] the second
    for a in range(3):
        for b in range(a, 3):
            bands[2 - (b - a), b:n - 2 + b] += lam * SECOND[a] * SECOND[b]
    if still is not None:
        bands[2, :-1] += still
        bands[2, 1:] += still
        bands[1, 1:] -= still
    bands[2] += weights
    return solveh_banded(bands, weights[:, None] * x, check_finite=False)


def speed_limited(x: np.ndarray, step: float) -> np.ndarray:
    """``x (F, D)`` with no step from one frame to the next longer than ``step`` (module docstring).

    >>> speed_limited(np.array([[0.0], [0.0], [1.0], [1.0], [1.0]]), 0.25).ravel().tolist()
    [0.25, 0.375, 0.625, 0.75, 0.875]
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    if len(x) < 2:
        return x.copy()
    return 0.5 * (_follow(x, step) + _follow(x[::-1], step)[::-1])


@njit(cache=True)
def _follow(x, step):
    # A sequential recurrence, so compiled: each frame steps from the last toward x by at most step.
    y = np.empty_like(x)
    y[0] = x[0]
    for t in range(1, len(x)):
        gap = 0.0
        for d in range(x.shape[1]):
            gap += (x[t, d] - y[t - 1, d]) ** 2
        gap = np.sqrt(gap)
        share = 1.0 if gap <= step else step / gap
        for d in range(x.shape[1]):
            y[t, d] = y[t - 1, d] + share * (x[t, d] - y[t - 1, d])
    return y
