"""Exact top-k Fréchet search: what brute force returns, without computing most of it.

Order is ``(distance, window index)``, so ties go to the earlier window.
The search takes a cheap upper bound on the k-th distance from the windows
with the smallest lower bounds, keeps only windows whose lower bound does
not exceed it, and evaluates those in order of bound, in batches spread
over the cores; each evaluation abandons its recurrence once a row exceeds
the current limit (the k-th distance found, or the upper bound), and the
search stops at the first window whose lower bound exceeds it.
A window is dropped only when its distance provably exceeds the final k-th,
so the result equals sorting every window's distance.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from dualmotion.sketch.candidates import candidate_curve
from dualmotion.sketch.frechet import frechet_squared
from dualmotion.sketch.threads import cores_for

# The windows with the smallest lower bounds whose cheap upper bounds set the
# first abandoning limit; batches then start small (early evaluations tighten
# the limit most) and double up to MAX_BATCH.
SEEDS = 16
MAX_BATCH = 512
# Rough serial cost of evaluating one candidate, for choosing threads.
EVALUATION_NS = 5000.0


def top_k(points, project, matrix, width, height, yaws, offset, stroke, bounds, k, partial):
    """Indices and distances of the ``k`` best candidates (best first, fewer if fewer are valid).

    ``points``, ``project``, ``matrix``, ``width``, ``height``, ``yaws`` and
    ``offset`` say how each candidate becomes a curve (see
    :func:`~dualmotion.sketch.candidates.candidate_curve`); ``bounds (W,)``
    are squared lower bounds on each candidate's squared distance to
    ``stroke (n, 2)``; ``partial`` matches the stroke to the best prefix.
    """
    how = (points, project, matrix, width, height, yaws, offset)
    order, limit = _plan(*how, stroke, bounds, k)
    with cores_for(len(order) * EVALUATION_NS):
        return _evaluate(*how, stroke, bounds, k, partial, order, limit)


@njit(cache=True)
def _plan(points, project, matrix, width, height, yaws, offset, stroke, bounds, k):
    """The windows worth evaluating, by increasing lower bound, and a first abandoning limit."""
    seeds = _smallest(bounds, max(k, SEEDS))
    # Pairing point i with point i is one coupling, so its longest leash bounds
    # the distance from above: k seeds under a limit mean the k-th best is too.
    upper = np.empty(len(seeds))
    for b in range(len(seeds)):
        curve = candidate_curve(points, seeds[b], project, matrix, width, height, yaws, offset, len(stroke))
        upper[b] = _diagonal(stroke, curve)
    limit = np.sort(upper)[k - 1] if len(upper) >= k else np.inf
    return _survivors(bounds, limit), limit


@njit(parallel=True, cache=True)
def _evaluate(points, project, matrix, width, height, yaws, offset, stroke, bounds, k, partial, order, limit):
    """Exact distances of ``order``'s windows in batches, abandoning above the k-th found or ``limit``."""
    best = np.full(k, np.inf)
    best_index = np.full(k, -1, dtype=np.int64)
    position, size = 0, k
    while position < len(order):
        limit = min(limit, best[k - 1])
        stop = min(position + size, len(order))
        while stop > position and bounds[order[stop - 1]] > limit:
            stop -= 1
        if stop == position:
            break
        found = np.empty(stop - position)
        for b in prange(stop - position):
            curve = candidate_curve(points, order[position + b], project, matrix, width, height, yaws, offset,
                                    len(stroke))
            found[b] = frechet_squared(stroke, curve, limit, partial) if len(curve) else np.inf
        for b in range(stop - position):
            _insert(best, best_index, found[b], order[position + b])
        position, size = stop, min(2 * size, MAX_BATCH)
    valid = best_index >= 0
    return best_index[valid], np.sqrt(best[valid])


@njit(cache=True)
def _diagonal(stroke, curve):
    """Squared longest leash of pairing ``stroke[i]`` with ``curve[i]`` (``inf`` for no curve)."""
    if len(curve) != len(stroke):
        return np.inf
    longest = 0.0
    for i in range(len(stroke)):
        longest = max(longest, (stroke[i, 0] - curve[i, 0]) ** 2 + (stroke[i, 1] - curve[i, 1]) ** 2)
    return longest


@njit(cache=True)
def _insert(best, best_index, distance, index):
    """Put ``(distance, index)`` into the sorted top-k if it belongs there."""
    k = len(best)
    if not distance < np.inf:
        return
    if distance > best[k - 1] or (distance == best[k - 1] and 0 <= best_index[k - 1] < index):
        return
    i = k - 1
    while i > 0 and (best[i - 1] > distance or (best[i - 1] == distance and best_index[i - 1] > index)):
        best[i], best_index[i] = best[i - 1], best_index[i - 1]
        i -= 1
    best[i], best_index[i] = distance, index


@njit(cache=True)
def _smallest(bounds, k):
    """The ``k`` windows with the smallest finite bounds, by ``(bound, index)``."""
    chosen = np.full(k, np.inf)
    chosen_index = np.full(k, -1, dtype=np.int64)
    for w in range(len(bounds)):
        if bounds[w] < chosen[k - 1]:
            _insert(chosen, chosen_index, bounds[w], w)
    return chosen_index[chosen_index >= 0]


@njit(cache=True)
def _survivors(bounds, limit):
    """Windows whose finite bound does not exceed ``limit``, by increasing bound."""
    keep = (bounds <= limit) & (bounds < np.inf)
    survivors = np.nonzero(keep)[0]
    return survivors[np.argsort(bounds[survivors], kind="mergesort")]
