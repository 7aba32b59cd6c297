"""What the search reads from a database, computed on first use and kept with it.

A database answers many queries; the arrays here (candidate points in the
kernels' layout, their bounding boxes, the ground paths resampled in metres
and their directions) depend on the database alone, never on a camera, so
each is built once per database and reused.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.spatial.transform import Rotation

from dualmotion.errors import DatabaseError
from dualmotion.sketch.stroke import N_SAMPLES, resample_all
from dualmotion.sketch.turn import heading_of

LIMBS = ("head", "left_hand", "right_hand")

_kept: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class Trajectories:
    """Candidates seen through a camera: ``points (W, L, 2 | 3)`` float32 and their 3-D boxes ``(W, 6)``."""

    points: np.ndarray
    boxes: np.ndarray


@dataclass(frozen=True)
class GroundPaths:
    """Centre-of-mass paths resampled in metres, each from the origin, with what turning them needs.

    ``curves (W, n, 2)`` ground ``(x, z)``; ``lengths`` in metres; ``headings``
    their directions (see :mod:`dualmotion.sketch.turn`); ``world_boxes`` and,
    turned to heading 0, ``turned_boxes`` ``(x_min, z_min, x_max, z_max)`` and
    ``turned_lasts``; ``radii`` the farthest point from the start.
    """

    curves: np.ndarray
    lengths: np.ndarray
    headings: np.ndarray
    world_boxes: np.ndarray
    turned_boxes: np.ndarray
    turned_lasts: np.ndarray
    radii: np.ndarray


def global_paths(db) -> Trajectories:
    """Every window's ground path of the centre of mass from the origin, ``(W, L, 2)``."""
    return _kept_for(db, "global", lambda: _trajectories(db.global_trajectories()))


def limb_paths(db, limb: str) -> Trajectories:
    """Every window's ``limb`` path in the body frame, ``(W, L, 3)``."""
    _check_limb(limb)
    return _kept_for(db, limb, lambda: _trajectories(db.limb_trajectories(limb)))


def world_limb_paths(db, limb: str) -> Trajectories:
    """Every window's ``limb`` path in the world on the moving character, its centre of
    mass starting above the origin: ``com(t) - com(0) on the ground + R_y(heading(t)) limb(t)``."""
    _check_limb(limb)

    def build():
        rows = db.window_rows()
        com = np.asarray(db.com, dtype=float)[rows]
        com[..., [0, 2]] -= com[:, :1, [0, 2]]
        yaw = np.asarray(db.heading, dtype=float)[rows].reshape(-1)
        turns = Rotation.from_rotvec(np.outer(yaw, [0.0, 1.0, 0.0]))
        body = np.asarray(db.limb_trajectories(limb), dtype=float).reshape(-1, 3)
        return _trajectories(com + turns.apply(body).reshape(com.shape))

    return _kept_for(db, "world " + limb, build)


def ground_paths(db) -> GroundPaths:
    """The ground index: camera-independent, built once per database."""

    def build():
        # The kernels read float32 curves: every derived figure comes from those exact values.
        stored = np.ascontiguousarray(resample_all(global_paths(db).points, N_SAMPLES), dtype=np.float32)
        curves = stored.astype(float)
        headings = _headings(curves)
        undo = Rotation.from_rotvec(np.outer(-headings, [0.0, 1.0, 0.0])).as_matrix()
        flat = np.stack([curves[..., 0], np.zeros(curves.shape[:2]), curves[..., 1]], axis=-1)
        turned = np.einsum("wij,wtj->wti", undo, flat)[..., [0, 2]]
        return GroundPaths(
            curves=stored,
            lengths=np.linalg.norm(np.diff(curves, axis=1), axis=2).sum(axis=1),
            headings=headings,
            world_boxes=_boxes_2d(curves), turned_boxes=_boxes_2d(turned),
            turned_lasts=np.ascontiguousarray(turned[:, -1]),
            radii=np.linalg.norm(curves, axis=2).max(axis=1))

    return _kept_for(db, "ground", build)


def _trajectories(points: np.ndarray) -> Trajectories:
    points = np.ascontiguousarray(points, dtype=np.float32)
    low, high = points.min(axis=1), points.max(axis=1)
    if points.shape[2] == 2:  # ground paths lie on y = 0
        low, high = (np.insert(b, 1, 0.0, axis=1) for b in (low, high))
    return Trajectories(points, np.ascontiguousarray(np.hstack([low, high]), dtype=float))


def _boxes_2d(curves: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.hstack([curves.min(axis=1), curves.max(axis=1)]), dtype=float)


@njit(cache=True)
def _headings(curves):
    out = np.empty(curves.shape[0])
    for w in range(curves.shape[0]):
        out[w] = heading_of(curves[w], curves.shape[1] - 1)
    return out


def _check_limb(limb: str) -> None:
    if limb not in LIMBS:
        raise DatabaseError(f"unknown limb {limb!r}: choose one of {', '.join(LIMBS)}")


def _kept_for(db, key: str, build):
    kept = _kept.setdefault(db, {})
    if key not in kept:
        kept[key] = build()
    return kept[key]
