"""Exact top-k Fréchet search: what brute force returns, without computing most of it.

Order is ``(distance, database window index)``, so ties go to the earlier
window. The search

1. bounds every leaf of windows (:mod:`dualmotion.retrieval.index`) from below;
2. evaluates, as a first round and one at a time, the windows with the
   smallest bounds in the most promising leaves;
3. bounds the windows of every leaf whose bound does not exceed the limit
   (the k-th best distance found so far, or less);
4. evaluates the windows whose bound does not exceed the limit, by
   increasing bound (in leaf order when they are very many): the first
   one at a time, the rest in rounds spread over the cores.

Before a candidate's distance is computed, its points bound it once more
(:func:`~dualmotion.retrieval.bounds.path_within`: a projected candidate's
canvas points before its curve is made, a ground candidate's curve), in time
as well for a timed stroke. A round couples each
candidate with the stroke at the same pace: that
coupling's longest leash is an upper bound, so the k-th smallest of them
lowers the limit before the exact distances; each recurrence then computes
only cells within the limit (or the candidate's own upper bound, if lower)
and gives up once a row exceeds it.

A window is dropped only when its distance provably exceeds the final k-th
distance, so the result equals sorting every window's distance.

A timed stroke (``(n, 3)``, :mod:`dualmotion.retrieval.timing`) makes every
candidate's curve timed too: its points carry ``lam ×`` their times, and each
distance and upper bound counts the time as a third coordinate. The bounds
read the path alone, which never costs more, so they hold unchanged.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from dualmotion.retrieval.bounds import (CHUNKS, lower_bound, path_within, summarise, timed_end_bound,
                                         turned_prefix_bound)
from dualmotion.retrieval.candidates import arc_lengths, ground_curve, path_length, project_path, stamp
from dualmotion.retrieval.frechet import frechet_within, gap
from dualmotion.sketch.stroke import resample_along
from dualmotion.retrieval.index import LEAF
from dualmotion.retrieval.threads import cores_for

# The first round (windows with the smallest bounds: they bring the limit
# down most) takes one window in FIRST_SHARE, at least k, at most FIRST_ROUND.
# Up to SORTED remaining windows within the limit go by increasing bound: the
# first SERIAL one at a time, each with the limit the ones before leave (a
# parallel round costs more to start than a few windows take); more go in
# leaf order (sorting them would cost more than the order saves). Rounds
# grow to ROUND, enough to keep both cores busy.
FIRST_SHARE = 16
FIRST_ROUND = 64
SORTED = 4096
SERIAL = 128
ROUND = 256
# Serial cost of bounding one window (its first point, last point and box through the camera: ten
# projections, about 90 ns) and of evaluating one (its points through the camera and path_within,
# and for one in ten its curve and distance: about 1 us), for choosing how many cores each step of a
# search uses.
BOUND_NS = 90.0
CANDIDATE_NS = 1000.0
# A parallel loop's candidates go in runs of PART, each run with buffers of its own: allocating in
# every iteration (as making an array of a row does) serialises the threads.
PART = 16


def search(points, times, features, leaf_features, leaf_start, original, project, query, stroke, lam, k, partial):
    """Database indices and distances of the ``k`` best candidates, best first (fewer if fewer are valid),
    and how many windows were bounded one by one and how many built as curves.

    ``points``, ``times``, ``features``, ``leaf_features``, ``leaf_start`` and
    ``original`` are a :class:`~dualmotion.retrieval.index.Candidates`;
    ``project`` and ``query`` say how a candidate becomes a curve
    (:mod:`dualmotion.retrieval.candidates`); ``stroke (n, 2)`` is resampled, or ``(n, 3)`` with its
    times scaled by ``lam`` (``lam`` 0 for an untimed stroke); ``partial`` matches the stroke to the
    best prefix of each candidate.

    Each step runs on as many cores as its work is worth (:func:`~dualmotion.retrieval.threads.cores_for`):
    the leaves' bounds by their number, the windows' bounds and the other rounds by what is left
    once the first round has set the limit.
    """
    with cores_for(len(leaf_features) * BOUND_NS):  # the leaves' bounds (the first round goes one by one)
        how, found, leaf_bound, first = _first(points, times, lam, features, leaf_features, leaf_start, original,
                                               project, query, stroke, k, partial)
    upper, best, best_window = found[1], found[2], found[3]
    limit = min(upper[k - 1], best[k - 1])
    rows = _rows_of(leaf_start, np.nonzero(leaf_bound <= limit)[0])
    summary = how[6]
    with cores_for(len(rows) * BOUND_NS):
        bound = _bounds(features, rows, project, query, summary, partial, limit)
        if not project and partial and lam > 0:  # the cheaper first: the turned bound reads every point
            _tighten_timed(points, times, rows, bound, limit, summary)
        if not project and query[4] != 0 and partial:
            _tighten_turned(points, features, rows, bound, limit, summary)
    with cores_for(np.count_nonzero(bound <= limit) * CANDIDATE_NS):
        built = len(first) + _other_rounds(rows, bound, first, how, found)
    valid = best_window >= 0
    return best_window[valid], np.sqrt(best[valid]), np.array([len(rows), built])


@njit(cache=True)
def _first(points, times, lam, features, leaf_features, leaf_start, original, project, query, stroke, k, partial):
    """The leaves' bounds and the first round: what the search needs to go on (its ``how`` and ``found``),
    the leaves' bounds and the first round's rows."""
    summary = summarise(stroke, project, query, lam)
    # The calling thread's buffers, and the rounds' curves (once: hundreds of kilobytes, a round's own
    # would be mapped afresh every time).
    how = (points, times, lam, project, query, stroke, summary, partial, _scratch(points, stroke.shape),
           np.empty((ROUND, stroke.shape[0], stroke.shape[1])))
    leaf_bound = _bounds(leaf_features, np.arange(len(leaf_features)), project, query, summary, partial, np.inf)
    # Each window is in one round, so the rounds' upper bounds are of distinct windows.
    found = (original, np.full(k, np.inf), np.full(k, np.inf), np.full(k, -1, dtype=np.int64))
    return how, found, leaf_bound, _first_round(features, leaf_bound, leaf_start, how, found)


@njit(cache=True)
def _first_round(features, leaf_bound, leaf_start, how, found):
    """Evaluate the windows with the smallest bounds in the leaves with the smallest bounds, to bring
    the limit down before any other window is looked at; their rows, sorted."""
    points, _, _, project, query, _, summary, partial, _, _ = how
    size = max(len(found[2]), min(len(points) // FIRST_SHARE, FIRST_ROUND))
    rows = _rows_of(leaf_start, _smallest(leaf_bound, size // LEAF + 2))
    bound = _bounds(features, rows, project, query, summary, partial, np.inf)
    chosen = _smallest(bound, size)
    for c in chosen:  # by increasing bound, each distance within the limit the ones before leave
        _one(rows[c], bound[c], how, found)
    return np.sort(rows[chosen])


@njit(cache=True)
def _other_rounds(rows, bound, done, how, found):
    """Evaluate ``rows`` but those ``done`` (sorted), each skipped if its bound exceeds the limit by its
    turn: up to ``SORTED`` by increasing bound, the first ``SERIAL`` of them one at a time, more in
    leaf order; the rest in rounds growing to ``ROUND``; how many were built."""
    _, upper, best, _ = found
    k = len(best)
    # The limit only falls: windows above it now never matter, and sorting the rest alone is cheap
    # unless they are very many.
    limit = min(upper[k - 1], best[k - 1])
    within = np.flatnonzero((bound <= limit) & (bound < np.inf))
    ordered = len(within) <= SORTED
    order = within[np.argsort(bound[within])] if ordered else within
    built, position = 0, 0
    while ordered and position < len(order) and built < SERIAL:
        at = order[position]
        if bound[at] > min(upper[k - 1], best[k - 1]):
            return built
        if not _contains(done, rows[at]):
            _one(rows[at], bound[at], how, found)
            built += 1
        position += 1
    size = ROUND // 4 if ordered else ROUND
    batch = np.empty(ROUND, dtype=np.int64)
    batch_bound = np.empty(ROUND)
    while position < len(order):
        limit = min(upper[k - 1], best[k - 1])
        count = 0
        while position < len(order) and count < size:
            at = order[position]
            position += 1
            if bound[at] > limit:
                if ordered:  # every window after it is above the limit too
                    position = len(order)
            elif not _contains(done, rows[at]):
                batch[count], batch_bound[count] = rows[at], bound[at]
                count += 1
        _round(batch[:count], batch_bound[:count], how, found)
        built += count
        size = min(2 * size, ROUND)
    return built


@njit(cache=True)
def _one(row, bound, how, found):
    """Evaluate one candidate in the calling thread, unless its ``bound`` exceeds the limit: its upper
    bound, then its distance within the limit that leaves, into the top k."""
    points, times, lam, project, query, stroke, summary, partial, scratch, _ = how
    original, upper, best, best_window = found
    k = len(best)
    if bound > min(upper[k - 1], best[k - 1]):
        return
    if not _curve_within(points, times, lam, row, project, query, stroke, summary[9], min(upper[k - 1], best[k - 1]),
                         scratch):
        return
    curve = scratch[3]
    aligned = _aligned(stroke, curve, summary[11], partial)
    _push(upper, aligned)
    limit = min(upper[k - 1], best[k - 1])
    if bound <= limit:  # within its own upper bound the distance is exact, and computed in a narrower band
        _insert(best, best_window, frechet_within(stroke, curve, min(limit, aligned), partial, scratch[4]),
                original[row])


@njit(cache=True)
def _contains(ordered, value):
    """Whether sorted ``ordered`` holds ``value``."""
    at = np.searchsorted(ordered, value)
    return at < len(ordered) and ordered[at] == value


@njit(cache=True)
def _round(batch, bound, how, found):
    """Evaluate candidates ``batch`` (lower bounds ``bound``): their upper bounds first lower the limit,
    then the exact distances of those whose lower bound stays within it go into the top k."""
    points, times, lam, project, query, stroke, summary, partial, _, curves = how
    original, upper, best, best_window = found
    k = len(best)
    aligned = _curves(points, times, lam, batch, project, query, stroke, summary, partial,
                      min(upper[k - 1], best[k - 1]), curves)
    for i in range(len(batch)):
        _push(upper, aligned[i])
    limit = min(upper[k - 1], best[k - 1])
    for i in range(len(batch)):
        if bound[i] > limit:
            aligned[i] = np.inf  # cannot be among the best: no distance needed
    distances = _distances(curves, aligned, stroke, limit, partial)
    for i in range(len(batch)):
        _insert(best, best_window, distances[i], original[batch[i]])


@njit(parallel=True, cache=True)
def _bounds(features, rows, project, query, summary, partial, limit):
    """Lower bounds of ``rows`` of ``features`` (those above ``limit`` perhaps not all of it)."""
    out = np.empty(len(rows))
    for i in prange(len(rows)):
        out[i] = lower_bound(features, rows[i], project, query, summary, partial, limit)
    return out


@njit(parallel=True, cache=True)
def _tighten_turned(points, features, rows, bound, limit, summary):
    """Raise the bounds (those not already above ``limit``) of ground windows turned to a partial stroke."""
    for i in prange(len(rows)):
        if bound[i] <= limit:
            bound[i] = max(bound[i], turned_prefix_bound(points[rows[i]], features[rows[i]], summary))


@njit(parallel=True, cache=True)
def _tighten_timed(points, times, rows, bound, limit, summary):
    """Raise the bounds (those not already above ``limit``) of ground windows against a timed partial stroke."""
    for i in prange(len(rows)):
        if bound[i] <= limit:
            bound[i] = max(bound[i], timed_end_bound(points[rows[i]], times[rows[i]], summary, limit))


@njit(parallel=True, cache=True)
def _curves(points, times, lam, rows, project, query, stroke, summary, partial, limit, curves):
    """The curves of candidates ``rows`` into ``curves[:len(rows)]`` and their upper bounds (``inf``: no
    curve, or one provably beyond ``limit``)."""
    n, dims = stroke.shape
    aligned = np.full(len(rows), np.inf)
    for part in prange((len(rows) + PART - 1) // PART):
        scratch = _scratch(points, stroke.shape)
        curve = scratch[3]
        for i in range(part * PART, min((part + 1) * PART, len(rows))):
            if _curve_within(points, times, lam, rows[i], project, query, stroke, summary[9], limit, scratch):
                aligned[i] = _aligned(stroke, curve, summary[11], partial)
                for t in range(n):
                    for d in range(dims):
                        curves[i, t, d] = curve[t, d]
    return aligned


@njit(cache=True)
def _curve_within(points, times, lam, row, project, query, stroke, slack, limit, scratch) -> bool:
    """Candidate ``row``'s curve into ``scratch``'s (timed when the stroke is); False if it has none
    (behind the eye) or its points already show it beyond ``limit``
    (:func:`~dualmotion.retrieval.bounds.path_within`: cheaper than the distance it saves, and a
    projected candidate's curve resampling too; a ground candidate is resampled already, and
    tested as its curve)."""
    pixels, cumulative, boxes, curve, _ = scratch
    timed = stroke.shape[1] > 2
    if not project:
        if points.shape[1] != len(stroke):  # ground paths are resampled as the stroke is
            return False
        ground_curve(points, row, query, curve)
        if timed:
            stamp(times, row, lam, curve)
        return path_within(curve, stroke, limit, slack, boxes)
    if not project_path(points, row, query, pixels):
        return False
    if timed:
        stamp(times, row, lam, pixels)
    if not path_within(pixels, stroke, limit, slack, boxes):
        return False
    arc_lengths(pixels, cumulative)
    resample_along(pixels, cumulative, curve)
    return True


@njit(cache=True)
def _scratch(points, shape):
    """Buffers for evaluating candidates of ``points`` against a stroke of ``shape`` (its points, and 2 or,
    timed, 3 coordinates), one at a time: canvas points, their arc lengths, path_within's boxes, the
    curve, Fréchet's two rows."""
    length = points.shape[1]
    n, dims = shape
    return (np.empty((length, dims)), np.empty(length), np.empty((CHUNKS, 6)), np.empty((n, dims)),
            np.empty((2, n)))


@njit(parallel=True, cache=True)
def _distances(curves, aligned, stroke, limit, partial):
    """Squared distances of the first ``len(aligned)`` ``curves`` to ``stroke`` (``inf`` above ``limit`` or
    without a curve), each computed within the smaller of the limit and its upper bound ``aligned``,
    below which it lies."""
    out = np.full(len(aligned), np.inf)
    for part in prange((len(aligned) + PART - 1) // PART):
        rows = np.empty((2, curves.shape[1]))
        for i in range(part * PART, min((part + 1) * PART, len(aligned))):
            if aligned[i] < np.inf:
                out[i] = frechet_within(stroke, curves[i], min(limit, aligned[i]), partial, rows)
    return out


@njit(cache=True)
def _aligned(stroke, curve, stroke_length, partial):
    """Squared longest leash of a coupling walking both curves (of as many points) at the same
    pace: point i with point i, or in partial mode with the point as far along the curve as the
    stroke is long. Any coupling bounds the distance from above.
    """
    n = len(stroke)
    timed = stroke.shape[1] > 2
    pace = 1.0
    if partial:
        length = path_length(curve)
        pace = min(1.0, stroke_length / length) if length > 0 else 1.0
    longest = 0.0
    for i in range(n):
        j = min(n - 1, int(i * pace))
        longest = max(longest, gap(stroke[i, 0], stroke[i, 1], stroke[i, timed * 2], curve, j, timed))
    return longest


@njit(cache=True)
def _push(smallest, value):
    """Keep ``value`` in the sorted array ``smallest`` if it is smaller than its last."""
    i = len(smallest) - 1
    if not value < smallest[i]:
        return
    while i > 0 and smallest[i - 1] > value:
        smallest[i] = smallest[i - 1]
        i -= 1
    smallest[i] = value


@njit(cache=True)
def _insert(best, best_window, distance, window):
    """Put ``(distance, window)`` into the sorted top-k if it belongs there."""
    k = len(best)
    if not distance < np.inf:
        return
    if distance > best[k - 1] or (distance == best[k - 1] and 0 <= best_window[k - 1] < window):
        return
    i = k - 1
    while i > 0 and (best[i - 1] > distance or (best[i - 1] == distance and best_window[i - 1] > window)):
        best[i], best_window[i] = best[i - 1], best_window[i - 1]
        i -= 1
    best[i], best_window[i] = distance, window


@njit(cache=True)
def _smallest(values, k):
    """Positions of the ``k`` smallest finite ``values``."""
    chosen = np.full(k, np.inf)
    at = np.full(k, -1, dtype=np.int64)
    for i in range(len(values)):
        if values[i] < chosen[k - 1]:
            _insert(chosen, at, values[i], i)
    return at[at >= 0]


@njit(cache=True)
def _rows_of(leaf_start, leaves):
    """Every row of ``leaves``."""
    count = 0
    for leaf in leaves:
        count += leaf_start[leaf + 1] - leaf_start[leaf]
    rows = np.empty(count, dtype=np.int64)
    at = 0
    for leaf in leaves:
        for row in range(leaf_start[leaf], leaf_start[leaf + 1]):
            rows[at] = row
            at += 1
    return rows
