"""Cheap lower bounds on a window's (or a whole leaf's) Fréchet distance to the stroke.

Every bound is squared, like the kernel's distances, and rests on what any
coupling must pair:

- the first points (both modes);
- every stroke point with some trajectory point, so the stroke's extreme
  points cannot stick out of the trajectory's box by more than the distance
  (both modes: a prefix lies inside the whole box);
- the last points, and every trajectory point with some stroke point, the
  box read the other way round (full mode only: in partial mode the stroke
  ends anywhere along the trajectory);
- for a partial stroke on the ground, each candidate turned its own way, the
  stroke's farthest point from its start against the candidate's farthest
  (which no turn changes), and for single windows the stroke side of the box
  once the window's turn is known (:func:`turned_prefix_bound`);
- for a projected window about to be built, its canvas points, each segment
  in its box, taken in order (:func:`path_within`): the curve is a tenth of
  the work it saves, and on one body, where every head path rides the same
  torso and hundreds of windows pass the other bounds, it leaves a few dozen;
  a ground window's curve the same way, before its distance (a partial
  stroke turned on the ground has few other bounds); each box spanning its
  frames' times too for a timed stroke;
- for a timed stroke (:mod:`dualmotion.retrieval.timing`), the last points'
  times too: the stroke's last point at its time against the window's last
  frame at its duration (full mode), or against none later than its
  duration (partial mode, when the stroke has lasted longer); and for a
  timed partial stroke on the ground, its last point against every point of
  the window in distance from the start and in time
  (:func:`timed_end_bound`: the prefix ends at one of them).

Features are ``(low, high)`` intervals (see :mod:`dualmotion.retrieval.index`):

- projected (pixels): pairs 0-2 first point x, y, z; 3-5 last point;
  6-8 the path's box; 9 the duration (seconds to the last point). A box is drawn as the canvas box of its eight
  corners: a perspective view maps a 3-D box wholly in front of the eye onto
  a convex region holding everything inside it. A box wholly behind the eye
  means no candidate (``inf``); partly behind, no bound from it.
- ground (metres, relative to the start): pairs 0-1 last point x, z turned
  to heading 0; 2-3 last point as recorded; 4-7 box x0, z0, x1, z1 turned;
  8-11 box as recorded; 12 distance of the farthest point; 13 the duration.

Query vectors: projected ``[matrix (16, row-major), width, height]``; ground
``[start x, start z, stroke heading, reach, turn]``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from dualmotion.sketch.camera import project_point
from dualmotion.retrieval.candidates import path_length
from dualmotion.retrieval.turn import heading_of, prefix_heading, turn_ground

# Runs of frames path_within() boxes a projected candidate's canvas points in, for a first test.
CHUNKS = 8
# Bounds computed along another arithmetic path than the distance (box
# corners, a turned frame) may overshoot it by rounding; shrinking them by
# this much of the stroke's scale keeps them bounds.
SLACK = 1e-9


@njit(cache=True)
def summarise(stroke, project, query, lam):
    """What the bounds need of the stroke:
    ``[first x, y, last x, y, box x0, y0, x1, y1, radius, slack, reach, length, last time, lam]``
    (the last time already times ``lam``, both 0 for an untimed stroke).

    On the ground the stroke is taken relative to its start and, when
    candidates turn, turned to heading 0 like their turned features.
    """
    n = stroke.shape[0]
    out = np.empty(14)
    turned = not project and query[4] != 0
    out[4] = out[5] = np.inf
    out[6] = out[7] = -np.inf
    out[8] = out[9] = 0.0
    for i in range(n):
        x, y = stroke[i, 0], stroke[i, 1]
        if not project:
            x, y = x - stroke[0, 0], y - stroke[0, 1]
            if turned:
                x, y = turn_ground(x, y, -query[2])
        if i == 0:
            out[0], out[1] = x, y
        out[2], out[3] = x, y
        out[4], out[5], out[6], out[7] = min(out[4], x), min(out[5], y), max(out[6], x), max(out[7], y)
        out[8] = max(out[8], math.hypot(x - out[0], y - out[1]))
        out[9] = max(out[9], abs(x), abs(y))
    out[9] = SLACK * (1.0 + out[9])
    out[10] = np.inf if project else query[3]
    out[11] = path_length(stroke)
    out[12] = stroke[n - 1, 2] if stroke.shape[1] > 2 else 0.0
    out[13] = lam
    return out


@njit(cache=True)
def lower_bound(features, row, project, query, summary, partial, limit) -> float:
    """Squared lower bound for row ``row`` of ``features`` (a window's or a leaf's; ``inf``: no
    candidate); once it exceeds ``limit`` (squared), the rest may be left out: nothing above it is
    looked at again. (A row is read in place: making an array of it in every thread's loop costs
    more than the bound.)"""
    if project:
        bound = _projected(features, row, query, summary, partial, limit)
    else:
        bound = _ground(features, row, query, summary, partial)
    return _shrink(bound, summary[9])


@njit(cache=True)
def _shrink(bound, slack):
    root = math.sqrt(bound) - slack
    return bound if bound == np.inf else (root * root if root > 0 else 0.0)


@njit(cache=True)
def turned_prefix_bound(path, f, summary) -> float:
    """Squared bound for ground window ``path`` (features ``f``) turned to a partial stroke.

    Turned, the window is its heading-0 self turned by the difference
    between its whole direction and the direction of the prefix the stroke's
    length selects; the box of its heading-0 box so turned holds it.
    """
    reach = summary[10]
    turn = heading_of(path, path.shape[0] - 1) - prefix_heading(path, path_length(path), reach)
    x0, z0, x1, z1 = np.inf, np.inf, -np.inf, -np.inf
    for corner in range(4):
        x, z = turn_ground(f[8 + 4 * (corner & 1)], f[10 + 4 * (corner >> 1)], turn)
        x0, x1, z0, z1 = min(x0, x), max(x1, x), min(z0, z), max(z1, z)
    return _shrink(_sticks_out(summary, x0, z0, x1, z1), summary[9])


@njit(cache=True)
def timed_end_bound(path, times, summary, limit) -> float:
    """Squared bound for ground window ``path`` (``(n, 2)`` from the origin, reached at ``times``) placed at
    the start of a timed partial stroke: the stroke's last point is paired with the prefix's last, whose
    distance from the start is that of some point of the path (no turn changes it) and whose time is
    that point's; by the triangle inequality (both start at the stroke's start) the pair is at least
    as far apart as those distances differ, and as their times do. So a window that, by the time the
    pen stopped, is much farther from the start than the pen got, or much nearer (a faster one, a
    slower one), is out, with no curve made. Only the points within ``limit`` of the stroke's last time
    are read one by one: the nearest one earlier and the nearest later are as near in time as any
    beyond them.
    """
    reach, end, lam = math.hypot(summary[2], summary[3]), summary[12], summary[13]
    leash = math.sqrt(limit)
    lo = np.searchsorted(times, (end - leash) / lam)
    hi = np.searchsorted(times, (end + leash) / lam, side="right")
    bound = np.inf
    for j in range(lo, hi):
        gap = reach - math.hypot(path[j, 0], path[j, 1])
        late = lam * times[j] - end
        bound = min(bound, gap * gap + late * late)
    for j in (lo - 1, hi):
        if 0 <= j < path.shape[0]:
            late = lam * times[j] - end
            bound = min(bound, late * late)
    return _shrink(bound, summary[9])


@njit(cache=True)
def path_within(pixels, stroke, limit, slack, boxes) -> bool:
    """Whether a candidate may lie within ``limit`` (squared) of the stroke, from its canvas points
    ``pixels (P, 2)`` before its curve is made, or from a ground candidate's curve (False proves it
    does not).

    Every point of the curve lies on a segment between two frames, so in that segment's box, the
    curve's points in order; a coupling pairs each stroke point with a curve point on a segment no
    earlier than the previous stroke point's, the first with the first frame. Such an assignment
    with every stroke point within the limit of its segment's box exists if and only if the greedy
    one does, which leaves each stroke point on the earliest segment it can reach (never later than
    any other assignment's): one pass along the stroke and the frames, full or partial. The same
    holds for runs of frames, each in its box (``CHUNKS`` of them, in ``boxes (CHUNKS, 4)``, the
    caller's scratch), a looser test that is cheaper to fail: it goes first, and the segments' pass
    skips every run whose box is out of reach. The limit is widened by ``slack`` (the summary's), as
    every bound is shrunk by it.

    A timed stroke's points (``(n, 3)``) and the candidate's (``pixels (P, 3)``, stamped) carry their
    scaled times, which only grow along either: a segment's or a run's box then spans the times of its
    first and last frame too, and a stroke point must reach it in time as well as on the canvas.
    """
    reach = (math.sqrt(limit) + slack) ** 2
    last = pixels.shape[0] - 1
    timed = stroke.shape[1] > 2
    runs = CHUNKS if last >= CHUNKS else 0  # too few frames for runs: the segments alone
    for c in range(runs):
        x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
        first, final = c * last // runs, (c + 1) * last // runs
        for t in range(first, final + 1):
            x0, x1 = min(x0, pixels[t, 0]), max(x1, pixels[t, 0])
            y0, y1 = min(y0, pixels[t, 1]), max(y1, pixels[t, 1])
        boxes[c, 0], boxes[c, 1], boxes[c, 2], boxes[c, 3] = x0, y0, x1, y1
        if timed:
            boxes[c, 4], boxes[c, 5] = pixels[first, 2], pixels[final, 2]
    run = 0
    for i in range(stroke.shape[0] if runs else 0):
        while _to_run(stroke, i, timed, boxes, run) > reach:
            run += 1
            if i == 0 or run == runs:
                return False
    # Segment j is in run c while j < (c + 1) * last // runs (its two frames both are).
    segment, run = 0, 0
    for i in range(stroke.shape[0]):
        while _to_segment_box(stroke, i, timed, pixels, segment) > reach:
            if i == 0:
                return False
            if runs and _to_run(stroke, i, timed, boxes, run) > reach:
                segment = (run + 1) * last // runs  # none of the run's segments is in reach
            else:
                segment += 1
            if segment >= last:
                return False
            while runs and segment >= (run + 1) * last // runs:
                run += 1
    return True


@njit(cache=True)
def _to_segment_box(stroke, i, timed, pixels, j):
    """Squared distance from stroke point ``i`` to the box of the segment from ``pixels[j]`` to
    ``pixels[j + 1]`` (the point itself for a path of one point), its time span too when ``timed``."""
    k = min(j + 1, pixels.shape[0] - 1)
    ax, ay, bx, by = pixels[j, 0], pixels[j, 1], pixels[k, 0], pixels[k, 1]
    d = _to_box(stroke[i, 0], stroke[i, 1], min(ax, bx), min(ay, by), max(ax, bx), max(ay, by))
    return d + _outside(stroke[i, 2], pixels[j, 2], pixels[k, 2]) if timed else d


@njit(cache=True)
def _to_run(stroke, i, timed, boxes, c):
    """Squared distance from stroke point ``i`` to run ``c``'s box (``boxes[c]``: x0, y0, x1, y1, and
    the run's first and last time)."""
    d = _to_box(stroke[i, 0], stroke[i, 1], boxes[c, 0], boxes[c, 1], boxes[c, 2], boxes[c, 3])
    return d + _outside(stroke[i, 2], boxes[c, 4], boxes[c, 5]) if timed else d


@njit(cache=True)
def _outside(t, t0, t1):
    """Squared: how far ``t`` lies outside ``[t0, t1]``."""
    return max(max(t0 - t, t - t1), 0.0) ** 2


@njit(cache=True)
def _projected(features, row, query, summary, partial, limit):
    bound = 0.0
    for part in range(3):  # first point, last point, path: the cheapest first (a box is eight corners)
        seen, x0, y0, x1, y1 = _canvas_box(query, features, row, 6 * part)
        if seen < 0:
            return np.inf
        if seen == 0 or (part == 1 and partial):
            continue
        if part == 2:
            bound = max(bound, _sticks_out(summary, x0, y0, x1, y1))
        elif part == 1:
            bound = max(bound, _to_box(summary[2], summary[3], x0, y0, x1, y1) + _late(features, row, summary, False))
        else:
            bound = max(bound, _to_box(summary[0], summary[1], x0, y0, x1, y1))
        if bound > limit:
            return bound
    return max(bound, _late(features, row, summary, True)) if partial else bound


@njit(cache=True)
def _late(features, row, summary, partial):
    """Squared: how far apart in (scaled) time the stroke's last point and the candidate's last frame are
    (features' last pair, the duration), or, ``partial``, how much longer than the candidate the stroke
    has lasted (its last point pairs with a frame no later than the last)."""
    at = features.shape[1] - 2
    low, high = summary[13] * features[row, at], summary[13] * features[row, at + 1]
    gap = summary[12] - high if partial else max(low - summary[12], summary[12] - high)
    return max(gap, 0.0) ** 2


@njit(cache=True)
def _ground(features, row, query, summary, partial):
    f = features[row]
    turn = query[4] != 0
    if turn and partial:
        return max(max(summary[8] - f[25], 0.0) ** 2, _late(features, row, summary, True))
    last, box = (0, 8) if turn else (4, 16)
    gap = 0.0
    for c in range(4):  # x0, z0, x1, z1
        low, high, s = f[box + 2 * c], f[box + 2 * c + 1], summary[4 + c]
        stroke_side = low - s if c < 2 else s - high
        gap = max(gap, stroke_side if partial else max(low - s, s - high))
    bound = max(gap, 0.0) ** 2
    if not partial:
        bound = max(bound, _to_box(summary[2], summary[3], f[last], f[last + 2], f[last + 1], f[last + 3])
                    + _late(features, row, summary, False))
    else:
        bound = max(bound, _late(features, row, summary, True))
    return bound


@njit(cache=True)
def _sticks_out(summary, x0, y0, x1, y1):
    """Squared: how far the stroke's box sticks out of the box ``[x0, x1] x [y0, y1]``."""
    gap = max(max(summary[6] - x1, x0 - summary[4]), max(summary[7] - y1, y0 - summary[5]))
    return max(gap, 0.0) ** 2


@njit(cache=True)
def _to_box(px, py, x0, y0, x1, y1):
    """Squared distance from ``(px, py)`` to the box ``[x0, x1] x [y0, y1]``."""
    dx = max(max(x0 - px, px - x1), 0.0)
    dy = max(max(y0 - py, py - y1), 0.0)
    return dx * dx + dy * dy


@njit(cache=True)
def _canvas_box(query, features, row, at):
    """Canvas box of the 3-D box in pairs ``at .. at + 5`` of ``features[row]``, and whether it is
    seen: 1 wholly in front of the eye, 0 partly, -1 wholly behind."""
    f = features
    point = f[row, at] == f[row, at + 1] and f[row, at + 2] == f[row, at + 3] and f[row, at + 4] == f[row, at + 5]
    x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
    front = behind = 0
    for corner in range(1 if point else 8):
        px, py, w = project_point(query, f[row, at + (corner & 1)], f[row, at + 2 + ((corner >> 1) & 1)],
                                  f[row, at + 4 + (corner >> 2)])
        if w > 0:
            front += 1
            x0, x1, y0, y1 = min(x0, px), max(x1, px), min(y0, py), max(y1, py)
        else:
            behind += 1
    seen = -1 if front == 0 else (1 if behind == 0 else 0)
    return seen, x0, y0, x1, y1
