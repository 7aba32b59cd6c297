"""Candidates on the body they will be grafted onto: every window's limb path as ``compose`` will make it.

Grafting window ``w``'s ``limb`` onto a design copies the window's local
rotations along the chain; the body above the chain, its bone lengths and
its other limbs stay. Let ``P(t)``, ``R(t)`` be the world position and
rotation of the chain's parent joint on the design's body at frame ``t``,
and ``X_k(r)`` chain joint ``k``'s position relative to that parent, built
from database frame ``r``'s local rotations and the body's offsets. The
composite's joints on the chain are ``P + R X_k``, and its centre of mass
is the rest of the body's ``c(t)`` plus ``m_k (P + R X_k)`` over the chain's
mass weights ``m_k``. Heading comes from the root, which no chain holds. So
the limb's end ``e`` in the composite's body frame is

    R_y(-yaw) (P + R X_e - c - M P - R sum_k m_k X_k)
        = A(t) + B(t) v(r),   A = R_y(-yaw) ((1 - M) P - c),   B = R_y(-yaw) R,   v = X_e - sum_k m_k X_k

with ``M = sum_k m_k``: one vector ``v`` per database frame, which depends
on the body's skeleton alone (its offsets and mass weights), and one affine
map per frame of the body. The world path (the one-stage view) is
``P + R X_e`` plus the floor lift (:mod:`dualmotion.compose.floor_contact`),
which a grafted leg's own foot joints decide.

Per body skeleton the vectors of every database frame are computed once;
per design (a few kept) the window paths and their index; the search then
runs on them as on any other candidates, so its top-k is exactly what brute
force over the grafted paths gives. A window whose skeleton's chain has
other roles than the body's (:meth:`~dualmotion.motion.profile.SkeletonProfile.chain_roles`)
cannot be grafted and is left out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange
from scipy.spatial.transform import Rotation

from dualmotion.compose.compose import assemble
from dualmotion.compose.design import FEET, Design
from dualmotion.compose.floor_contact import floor_lift, lowest_foot
from dualmotion.database.floor import foot_joints
from dualmotion.errors import DatabaseError
from dualmotion.motion.body_frame import heading, yaw_rotation
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import mass_weights
from dualmotion.retrieval.chain_vectors import BODY, END, FEET_FROM, chain_vectors
from dualmotion.retrieval.index import Candidates, in_leaves, kd_order
from dualmotion.retrieval.kept import recent

# Designs (per database, limb and frame) whose candidates are kept: undo, redo and
# switching limbs go back to recent ones.
DESIGNS_KEPT = 8
FRAMES = ("body", "world")


@dataclass(frozen=True)
class LeftOut:
    """Windows a query could not consider, and why (``windows`` 0: none)."""

    windows: int
    reason: str

    def to_json(self) -> dict:
        return {"windows": self.windows, "reason": self.reason}


@dataclass(frozen=True)
class Grafted:
    """A design's candidates for one limb, and the windows left out of them."""

    candidates: Candidates
    left_out: LeftOut


def grafted_candidates(db, design: Design, limb: str, frame: str = "body") -> Grafted:
    """Every graftable window's ``limb`` path ``(W', L, 3)`` on ``design``'s body, as ``compose`` makes it:
    in the composite's body frame (``frame="body"``), or in the world (``"world"``, placement and floor
    lift included). The design's own choice for ``limb``, if any, is ignored: it is what is being chosen.

    >>> grafted = grafted_candidates(db, Design("05_01@0", limbs={"head": "14_02@10"}), "left_hand")  # doctest: +SKIP
    >>> grafted.candidates.points.shape, grafted.left_out.windows                                     # doctest: +SKIP
    ((6669, 100, 3), 0)
    """
    if frame not in FRAMES:
        raise DatabaseError(f"unknown frame {frame!r}: choose one of {', '.join(FRAMES)}")
    body = design.without_limb(limb)
    key = (frame, limb, body.global_window, tuple(sorted(body.limbs.items())),
           _placement_key(body.placement) if frame == "world" else None)
    return recent(db, "grafted", key, lambda: _build(db, body, limb, frame), DESIGNS_KEPT)


def _build(db, design: Design, limb: str, frame: str) -> Grafted:
    g = db.window_index(design.global_window)
    body, motion = assemble(db, design)
    return on_body(db, g, body, motion, limb, frame, bool(FEET & design.limbs.keys()))


def on_body(db, g: int, body, motion, limb: str, frame: str = "body", legs_grafted: bool = False) -> Grafted:
    """Every graftable window's ``limb`` path on any composed ``motion`` moving window ``g``'s skeleton (a
    design's window, or a stretch of a sequence), as :func:`grafted_candidates` gives them: each window's
    first ``motion.n_frames`` frames. ``body`` is ``motion`` before its own grafted limbs, and
    ``legs_grafted`` whether those include a leg (the world frame's floor lift reads both).

    >>> stretch = composite.window(100, 184)  # frames 100 to 183 of a sequence, no left hand grafted  # doctest: +SKIP
    >>> on_body(db, g, stretch, stretch, "left_hand").candidates.points.shape                          # doctest: +SKIP
    (6760, 84, 3)
    """
    profile = db.profile_of(g)
    chain = profile.chain(limb)
    parent = int(profile.skeleton.parents[chain[0]])
    positions, world = forward_kinematics(profile.skeleton.parents, motion.translations, motion.rotations)
    P = positions[:, parent]
    R = Rotation.from_quat(world[:, parent]).as_matrix()
    vectors, skeletons = chain_vectors(db, g, limb)
    clip_skeleton = np.array([clip.skeleton for clip in db.clips])
    # A limb covers the body's frames: a window shorter than the body (a short clip's) cannot.
    windows = np.flatnonzero(np.isin(clip_skeleton[db.window_clip], skeletons) & (db.window_frames >= len(P)))
    first = np.array([clip.frame_offset for clip in db.clips], np.int64)[db.window_clip[windows]] \
        + db.window_start[windows]
    L = len(P)
    lift, feet, rest_low, body_low = np.zeros(L), 0, np.zeros(L), np.zeros(L)
    if frame == "body":
        weights = mass_weights(profile)
        outside = np.ones(len(weights), bool)
        outside[chain] = False
        rest = np.einsum("fjd,j->fd", positions[:, outside], weights[outside])
        unturn = yaw_rotation(-heading(world, profile)).as_matrix()
        A, B, which = np.einsum("fij,fj->fi", unturn, (1 - weights[chain].sum()) * P - rest), unturn @ R, BODY
    else:
        A, B, which = P, R, END
        if limb in FEET:  # the candidate's own foot decides the lift
            feet = vectors.shape[1] - FEET_FROM
            others = [j for j in foot_joints(profile) if j not in chain]
            rest_low, body_low = positions[:, others, 1].min(axis=1), lowest_foot(body, profile)
        elif legs_grafted:
            lift = floor_lift(lowest_foot(motion, profile), lowest_foot(body, profile))
    # Leaves of paths that start and end alike, as in every index (the ends' keys leave the lift out).
    ends = [A[t] + vectors[first + t, which].astype(float) @ B[t].T for t in (0, L - 1)]
    order = kd_order(np.hstack(ends))
    points, features = _paths(first[order], A, B, vectors, which, lift, feet, P, R, rest_low, body_low)
    return Grafted(in_leaves(points, features, windows[order], db.n_windows), _left_out(db, windows, limb, g, L))


@njit(parallel=True, cache=True)
def _paths(first, A, B, vectors, which, lift, feet, P, R, rest_low, body_low):
    """Points ``A[t] + B[t] vectors[first[i] + t, which] + lift`` for every window ``i`` (float32) and
    their features (first point, last point, box, as :mod:`~dualmotion.retrieval.bounds` reads them).
    The lift is ``lift[t]`` or, with ``feet`` foot vectors, the floor lift they decide through ``P``, ``R``
    against the other foot's lowest ``rest_low`` and the body's own ``body_low``."""
    n, length = len(first), len(A)
    points = np.empty((n, length, 3), np.float32)
    features = np.empty((n, 18))
    for i in prange(n):
        for t in range(length):
            r = first[i] + t
            up = lift[t]
            if feet:
                low = rest_low[t]
                for k in range(FEET_FROM, FEET_FROM + feet):
                    low = min(low, P[t, 1] + R[t, 1, 0] * vectors[r, k, 0] + R[t, 1, 1] * vectors[r, k, 1]
                              + R[t, 1, 2] * vectors[r, k, 2])
                up = floor_lift(low, body_low[t])
            for d in range(3):
                points[i, t, d] = (A[t, d] + B[t, d, 0] * vectors[r, which, 0] + B[t, d, 1] * vectors[r, which, 1]
                                   + B[t, d, 2] * vectors[r, which, 2] + (up if d == 1 else 0.0))
        for d in range(3):
            x0, x1 = np.float64(points[i, 0, d]), np.float64(points[i, length - 1, d])
            features[i, 2 * d] = features[i, 2 * d + 1] = x0
            features[i, 6 + 2 * d] = features[i, 7 + 2 * d] = x1
            low, high = np.inf, -np.inf
            for t in range(length):
                low, high = min(low, np.float64(points[i, t, d])), max(high, np.float64(points[i, t, d]))
            features[i, 12 + 2 * d], features[i, 13 + 2 * d] = low, high
    return points, features


def _left_out(db, windows: np.ndarray, limb: str, g: int, frames: int) -> LeftOut:
    """Why the windows not in ``windows`` are left out of a query on window ``g``'s skeleton, ``frames`` long."""
    missing = db.n_windows - len(windows)
    if not missing:
        return LeftOut(0, "")

    def sample(names: set[str]) -> str:
        names = sorted(names)
        return ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")

    out = np.setdiff1d(np.arange(db.n_windows), windows)
    short = out[db.window_frames[out] < frames]
    other = np.setdiff1d(out, short)  # long enough, so left out for their chain
    body = db.clips[int(db.window_clip[g])].source
    reasons = []
    if len(other):
        reasons.append(f"{len(other)} windows have a {limb} chain whose joints or roles differ from the "
                       f"body's ({body}), so they cannot be grafted onto it: clips from "
                       + sample({db.clips[int(c)].source for c in db.window_clip[other]}))
    if len(short):
        reasons.append(f"{len(short)} windows are shorter than the body's {frames} frames, so their {limb} "
                       f"cannot cover it: clips " + sample({db.clips[int(c)].id for c in db.window_clip[short]}))
    return LeftOut(missing, "; ".join(reasons))


def _placement_key(placement) -> tuple:
    return (tuple(float(v) for v in placement["translation"]), float(placement["yaw"]))
