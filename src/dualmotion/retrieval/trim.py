"""A timed stroke's match lasts as long as the pen drew: each window is matched by its first frames.

A window lasts what it lasts (``window_length`` frames, or all of a shorter clip); a stroke drawn in
less time asks for less of it, and matched whole against the window it comes back slower than drawn.
(Strokes over the first 35-70 % of a window's path, drawn at its pace with the study's noise, seeds
0 and 1, 80 strokes each: best matches within 30 % of that pace for 24-38 % of walks and 77-81 % of
runs when matched whole, lasting 1.4-1.9 times as long as drawn (medians); matched by beginnings
as long as drawn, for 85-88 % and 88-92 %, lasting 0.99-1.01 times.) So a timed stroke is matched whole to each window's beginning that lasts as long as the pen drew: :func:`lasting`
frames, the pen's frames rounded to a series of lengths a tenth apart, so that one index of beginnings
(:func:`~dualmotion.retrieval.index.global_candidates` with ``frames``) serves every stroke drawn
within 5 % of that time; its shadow, its pace and the motion chosen are those frames'. Matched whole,
the beginning's last frame pairs with the pen's last point, so its path's end bounds the search as a
whole window's does, and a timed query costs what an untimed one does.

A stroke being drawn is matched the same way, to beginnings lasting what the pen drew so far: the
shadows while drawing are what the pen would get were it lifted there, and they cost what whole
strokes do (the partial search's bounds cannot use where a window ends: 4.5-5.5 ms a query, against
0.9 ms).

>>> frames = lasting(db, 1.2)  # doctest: +SKIP
"""

from __future__ import annotations

import bisect
import functools
import math

import numpy as np

SHORTEST = 10  # frames: a trimmed body, or a sequence's segment, lasts at least a third of a second
STEP = 1.1  # the beginnings' lengths: a whole window's, a tenth less each, down to SHORTEST frames


def lasting(db, seconds: float) -> int | None:
    """How many frames of each window a stroke drawn in ``seconds`` is matched to: of the
    lengths from ``db.window_length`` down to ``SHORTEST`` a tenth apart (:func:`_lengths`), the one
    nearest (by ratio) the frames the pen drew; None for a whole window.

    >>> [lasting(db, s) for s in (0.1, 1.0, 1.1, 3.0, 10.0)]  # at 30 fps, windows of 100 frames  # doctest: +SKIP
    [10, 30, 33, 91, None]
    """
    lengths = _lengths(db.window_length)  # shortest first
    drawn = seconds * db.fps + 1
    above = min(bisect.bisect_left(lengths, drawn), len(lengths) - 1)
    frames = lengths[above] if above == 0 or lengths[above] * lengths[above - 1] < drawn * drawn else lengths[above - 1]
    return None if frames >= db.window_length else frames


@functools.cache
def _lengths(whole: int) -> tuple[int, ...]:
    """From a whole window's frames down, each length the least that is at most ``STEP`` shorter than
    the one before, down to ``SHORTEST``; shortest first. Every stroke's frames are within the square
    root of ``STEP`` of one."""
    lengths = [whole]
    while lengths[-1] > SHORTEST:
        lengths.append(max(SHORTEST, min(lengths[-1] - 1, math.ceil(lengths[-1] / STEP))))
    return tuple(reversed(lengths))


def kept_rows(db, found: np.ndarray, stops: np.ndarray) -> np.ndarray:
    """``(k, L)`` which of each found window's ``window_length`` rows show its first ``stops`` frames (a
    short window's rows repeat its frames at an even pace, :meth:`~dualmotion.database.Database.window_rows`)."""
    frames = np.arange(db.window_length) * db.window_frames[found][:, None] // db.window_length
    return frames < stops[:, None]
