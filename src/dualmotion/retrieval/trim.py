"""A timed stroke's match lasts as long as the pen drew: each window ends where its best beginning does.

A window lasts what it lasts (``window_length`` frames, or all of a shorter clip); a stroke drawn in
less time asks for less of it, and matched whole against the window it comes back slower than drawn.
(Strokes over the first 35-70 % of a window's path, drawn at its pace with the study's noise, seeds
0 and 1, 80 strokes each: best matches within 30 % of that pace for 24-38 % of walks and 77-81 % of
runs when matched whole, lasting 1.4-1.9 times as long as drawn (medians); for 84-94 % and 88-92 %
trimmed, lasting 1.0-1.08 times.) So a timed global query matches the stroke
to each window's best beginning, the one the window reaches at the pen's time (the partial distance,
whose top k the search gives exactly), and each match keeps the frames up to where that beginning
ends: its shadow, its pace and the motion chosen are the beginning's.

>>> stops = prefix_stops(db, candidates, found, stroke, query, project=False, lam=lam)  # doctest: +SKIP
"""

from __future__ import annotations

import numpy as np

from dualmotion.retrieval.candidates import candidate_curve
from dualmotion.retrieval.frechet import best_prefix
from dualmotion.retrieval.index import Candidates
from dualmotion.sketch.stroke import N_SAMPLES

SHORTEST = 10  # frames: a trimmed body, or a sequence's segment, lasts at least a third of a second


def prefix_stops(db, candidates: Candidates, found: np.ndarray, stroke: np.ndarray, query: np.ndarray,
                 project: bool, lam: float) -> np.ndarray:
    """``(k,)`` for each of the ``found`` windows, how many of its frames its best beginning for the timed
    ``stroke`` (the query's curve, ``lam`` × seconds its last coordinate) lasts: up to the frame its last
    point is reached at (the curve's time there), at least ``SHORTEST``, at most all of them."""
    stops = []
    for w in found.tolist():
        curve = candidate_curve(candidates.points, candidates.times, candidates.row_of[w], project, query,
                                N_SAMPLES, lam)
        _, j = best_prefix(stroke, curve)
        stops.append(int(round(curve[j, -1] / lam * db.fps)) + 1)
    return np.clip(stops, SHORTEST, db.window_frames[found]).astype(np.int64)


def kept_rows(db, found: np.ndarray, stops: np.ndarray) -> np.ndarray:
    """``(k, L)`` which of each found window's ``window_length`` rows show its first ``stops`` frames (a
    short window's rows repeat its frames at an even pace, :meth:`~dualmotion.database.Database.window_rows`)."""
    frames = np.arange(db.window_length) * db.window_frames[found][:, None] // db.window_length
    return frames < stops[:, None]
