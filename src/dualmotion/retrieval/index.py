"""What the search reads from a database, computed on first use and kept with it.

The arrays depend on the database alone, never on a camera, so each is
built once per database. Candidates are reordered so that windows whose
bounds look alike (similar first and last points) sit together in leaves
of ``LEAF`` windows; each leaf keeps the union of its windows' features, so
one cheap bound on a leaf can skip all its windows at once. ``original[i]``
is the database index of row ``i``. Each row also keeps the time of each
of its points (seconds from the window's first frame) for timed strokes
(:mod:`dualmotion.retrieval.timing`).

Features are intervals, one ``(low, high)`` pair per quantity, so that a
window (``low == high``, or a box's extent) and a leaf (the span over its
windows) are bounded by the same code; :mod:`dualmotion.retrieval.bounds`
gives the layouts.
"""

from __future__ import annotations

import threading
import weakref
from dataclasses import dataclass

import numpy as np
from numba import njit

from dualmotion.database import LIMBS
from dualmotion.errors import DatabaseError
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.sketch.stroke import N_SAMPLES, resample_all
from dualmotion.retrieval.timing import window_times
from dualmotion.retrieval.turn import heading_of

# Windows per leaf: small leaves bound tightly, large ones are few to scan.
LEAF = 32
# Indexes of windows' first frames kept per database (retrieval.trim: one for each length a timed
# stroke is matched to, of 30 from a whole window's down; 2-9 MB each, 20-50 ms to build).
BEGINNINGS = 8

_kept: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_lock = threading.Lock()


@dataclass(frozen=True, eq=False)
class Candidates:
    """Candidate curves in leaf order with their features, ready for :func:`~dualmotion.retrieval.search.search`.

    ``points (W, P, 2 | 3)`` float32 and ``times (W, P)`` float32, the seconds of each point from the
    window's first frame; ``features (W, F)`` and
    ``leaf_features (leaves, F)``; leaf ``l`` holds rows
    ``leaf_start[l] : leaf_start[l + 1]``; row ``i`` is database window
    ``original[i]``, and database window ``w`` is row ``row_of[w]`` (-1 if
    it is not among the candidates).
    """

    points: np.ndarray
    times: np.ndarray
    features: np.ndarray
    leaf_features: np.ndarray
    leaf_start: np.ndarray
    original: np.ndarray
    row_of: np.ndarray


def global_candidates(db, frames: int | None = None) -> Candidates:
    """Every window's ground path of the centre of mass from the origin, ``(W, L, 2)``, seen through a camera;
    with ``frames``, of its first ``frames`` (:mod:`dualmotion.retrieval.trim`)."""
    return _kept_for(db, ("global", frames), lambda: _projected(db.global_trajectories(frames), _times(db, frames)))


def limb_candidates(db, limb: str) -> Candidates:
    """Every window's ``limb`` path in the body frame, ``(W, L, 3)``."""
    _check_limb(limb)
    return _kept_for(db, limb, lambda: _projected(db.limb_trajectories(limb), _times(db)))


def world_limb_candidates(db, limb: str) -> Candidates:
    """Every window's ``limb`` path in the world on the moving character, its centre of
    mass starting above the origin: ``com(t) - com(0) on the ground + R_y(heading(t)) limb(t)``."""
    _check_limb(limb)

    def build():
        rows = db.window_rows()
        com = np.asarray(db.com, dtype=float)[rows]
        com[..., [0, 2]] -= com[:, :1, [0, 2]]
        yaw = np.asarray(db.heading, dtype=float)[rows].reshape(-1)
        turns = yaw_rotation(yaw)
        body = np.asarray(db.limb_trajectories(limb), dtype=float).reshape(-1, 3)
        return _projected(com + turns.apply(body).reshape(com.shape), _times(db))

    return _kept_for(db, "world " + limb, build)


def ground_candidates(db, frames: int | None = None) -> Candidates:
    """Centre-of-mass paths resampled to ``N_SAMPLES`` points in metres, each from the origin, and
    the time each sample is reached: the ground space's camera-independent index; with ``frames``, of
    each window's first ``frames`` (:mod:`dualmotion.retrieval.trim`)."""

    def build():
        paths = db.global_trajectories(frames)
        timed = resample_all(np.concatenate([paths, _times(db, frames)[..., None]], axis=2), N_SAMPLES, 2)
        # The kernels read float32 curves: every derived figure comes from those exact values.
        points = np.ascontiguousarray(timed[..., :2], dtype=np.float32)
        times = np.ascontiguousarray(timed[..., 2], dtype=np.float32)
        curves = points.astype(float)
        headings = _headings(curves)
        # R_y(-heading) on the ground's (x, z): each path turned to head along +Z.
        # (Axis by axis: numpy reduces and multiplies a last axis of two slowly, 15 ms a step here.)
        undo = yaw_rotation(-headings).as_matrix()[:, [0, 2]][:, :, [0, 2]]
        x, z = curves[..., 0], curves[..., 1]
        turned = np.stack([undo[:, 0, :1] * x + undo[:, 0, 1:] * z, undo[:, 1, :1] * x + undo[:, 1, 1:] * z], axis=2)
        radii = np.sqrt(x * x + z * z).max(axis=1)
        quantities = np.column_stack([turned[:, -1], curves[:, -1], _box(turned), _box(curves), radii, times[:, -1]])
        return _leafed(points, times, np.repeat(quantities, 2, axis=1), np.column_stack([turned[:, -1], radii]))

    return _kept_for(db, ("ground", frames), build)


def _times(db, frames: int | None = None) -> np.ndarray:
    """Every window's times, a row for each of ``db.window_rows(frames)``."""
    length = frames or db.window_length
    return window_times(np.minimum(db.window_frames, length), length, db.fps)


def _projected(paths: np.ndarray, times: np.ndarray) -> Candidates:
    points = np.ascontiguousarray(paths, dtype=np.float32)
    spatial = points if points.shape[2] == 3 else np.insert(points, 1, 0.0, axis=2)  # ground paths: y = 0
    first, last = spatial[:, 0].astype(float), spatial[:, -1].astype(float)
    box = np.column_stack([f(spatial[..., d], axis=1) for d in range(3) for f in (np.min, np.max)]).astype(float)
    duration = np.repeat(times[:, -1:].astype(float), 2, axis=1)
    features = np.hstack([np.repeat(first, 2, axis=1), np.repeat(last, 2, axis=1), box, duration])
    return _leafed(points, times, features, np.hstack([first, last]))


def _leafed(points: np.ndarray, times: np.ndarray, features: np.ndarray, keys: np.ndarray) -> Candidates:
    order = kd_order(np.ascontiguousarray(keys, dtype=np.float64))
    return in_leaves(np.ascontiguousarray(points[order]), times[order], np.ascontiguousarray(features[order]),
                     order, len(order))


def in_leaves(points: np.ndarray, times: np.ndarray, features: np.ndarray, original: np.ndarray,
              n_windows: int) -> Candidates:
    """Candidates whose rows are already in leaf order: row ``i`` is database window ``original[i]``
    of ``n_windows``, its points reached at ``times[i]`` seconds; every ``LEAF`` rows make a leaf."""
    leaf_start = np.append(np.arange(0, len(points), LEAF), len(points)).astype(np.int64)
    leaf_features = features[:0].copy()
    if len(points):
        # (low, high) pairs: a leaf spans its windows' lowest low and highest high.
        leaf_features = np.minimum.reduceat(features, leaf_start[:-1], axis=0)
        leaf_features[:, 1::2] = np.maximum.reduceat(features[:, 1::2], leaf_start[:-1], axis=0)
    original = np.asarray(original, np.int64)
    row_of = np.full(n_windows, -1, np.int64)  # -1: not a candidate
    row_of[original] = np.arange(len(original))
    times = np.ascontiguousarray(times, dtype=np.float32)
    return Candidates(points, times, features, leaf_features, leaf_start, original, row_of)


@njit(cache=True)
def kd_order(keys: np.ndarray) -> np.ndarray:
    """Windows ordered so that each run of ``LEAF`` is a compact cell of a k-d split of ``keys (W, D)``:
    each cell is split at a multiple of ``LEAF`` (so that every leaf but the last is full) along
    its widest axis, the lower half first."""
    order = np.arange(len(keys))
    stack = [(0, len(keys))]
    while stack:
        lo, hi = stack.pop()
        if hi - lo <= LEAF:
            continue
        part = order[lo:hi]
        axis, widest = 0, -1.0
        for a in range(keys.shape[1]):
            values = keys[part, a]
            if values.max() - values.min() > widest:
                axis, widest = a, values.max() - values.min()
        order[lo:hi] = part[np.argsort(keys[part, axis], kind="mergesort")]
        half = max(LEAF, ((hi - lo) // 2) // LEAF * LEAF)
        stack.append((lo + half, hi))
        stack.append((lo, lo + half))
    return order


def _box(curves: np.ndarray) -> np.ndarray:
    """``(W, 2 D)`` each curve's lowest coordinates, then its highest."""
    axes = range(curves.shape[2])
    return np.column_stack([curves[..., d].min(axis=1) for d in axes] + [curves[..., d].max(axis=1) for d in axes])


@njit(cache=True)
def _headings(curves):
    out = np.empty(curves.shape[0])
    for w in range(curves.shape[0]):
        out[w] = heading_of(curves[w], curves.shape[1] - 1)
    return out


def _check_limb(limb: str) -> None:
    if limb not in LIMBS:
        raise DatabaseError(f"unknown limb {limb!r}: choose one of {', '.join(LIMBS)}")


def _kept_for(db, key, build):
    """What ``build`` gives, kept with ``db`` under ``key``; of the indexes of windows' beginnings
    (a key ``(space, frames)``), the ``BEGINNINGS`` used last. Queries run in the server's threads:
    two may build the same index at once, and the first kept is the one both use."""
    with _lock:
        kept = _kept.setdefault(db, {})
        found = kept.get(key)
    if found is None:
        found = build()
    with _lock:
        found = kept.setdefault(key, found)
        if isinstance(key, tuple) and key[1] is not None:
            recent = kept.setdefault("beginnings", [])
            if key in recent:
                recent.remove(key)
            recent.append(key)
            while len(recent) > BEGINNINGS:
                kept.pop(recent.pop(0), None)
    return found
