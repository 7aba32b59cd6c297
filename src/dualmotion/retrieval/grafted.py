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

from dataclasses import dataclass, replace

import numpy as np
from numba import njit, prange
from scipy.spatial.transform import Rotation

from dualmotion.compose.compose import assemble, compose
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
from dualmotion.retrieval.timing import window_times

# Designs (per database, limb and frame) whose candidates are kept: undo, redo and
# switching limbs go back to recent ones.
DESIGNS_KEPT = 8
# Skeletons' graftable windows (per database, limb, length and frame) kept.
GRAFTABLE_KEPT = 16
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
    With ``design.balance`` (and other limbs chosen) the body is the design less ``limb``, balanced.

    >>> grafted = grafted_candidates(db, Design("05_01@0", limbs={"head": "14_02@10"}), "left_hand")  # doctest: +SKIP
    >>> grafted.candidates.points.shape, grafted.left_out.windows                                     # doctest: +SKIP
    ((6669, 100, 3), 0)
    """
    if frame not in FRAMES:
        raise DatabaseError(f"unknown frame {frame!r}: choose one of {', '.join(FRAMES)}")
    body = design.without_limb(limb)
    key = (frame, limb, body.global_window, body.frames, tuple(sorted(body.limbs.items())),
           _placement_key(body.placement) if frame == "world" else None, body.balance and bool(body.limbs))
    return recent(db, "grafted", key, lambda: _build(db, body, limb, frame), DESIGNS_KEPT)


def _build(db, design: Design, limb: str, frame: str) -> Grafted:
    g = db.window_index(design.global_window)
    body, motion = assemble(db, design)
    if design.balance and design.limbs:
        # The body as its other limbs balance it (compose.balance): what a candidate then changes of
        # the balance is its own part, and the matches are composed balanced with it
        # (retrieval.balanced_matches). Lifted already, so the world frame's lift adds nothing more.
        motion = compose(db, replace(design, follow=None, limbs_follow={}))  # shadows show motions unbent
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
    vectors = chain_vectors(db, g, limb)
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
    windows, first, left_out = graftable(db, g, limb, L, which)
    times = window_times(np.full(len(first), L), L, db.fps)  # a grafted window's first L frames, in turn
    points, features = _paths(first, A, B, vectors, which, lift, feet, P, R, rest_low, body_low, float(times[0, -1]))
    return Grafted(in_leaves(points, times, features, windows, db.n_windows), left_out)


def graftable(db, g: int, limb: str, frames: int, which: int) -> tuple[np.ndarray, np.ndarray, LeftOut]:
    """The windows whose ``limb`` can be grafted onto ``frames`` frames of window ``g``'s skeleton, in
    leaf order, with each one's first database frame, and those left out. They are the same for
    every skeleton whose chain has the same roles, so they are kept per roles.

    Leaves hold paths that start and end alike, as in every index. At each frame a grafted end is
    chain vector ``which`` (:mod:`~dualmotion.retrieval.chain_vectors`) turned and moved rigidly by
    the body, the same for every window, so the vectors' own first and last values make leaves as
    compact as the paths' would; those of the first skeleton with these roles serve every body.
    """
    roles = db.profile_of(g).chain_roles(limb)
    windows, first, out = recent(db, "graftable", (limb, roles, frames, which),
                                 lambda: _graftable(db, limb, roles, frames, which), GRAFTABLE_KEPT)
    return windows, first, _left_out(db, out, limb, g, frames)


def _graftable(db, limb: str, roles: tuple, frames: int, which: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    clip_skeleton = np.array([clip.skeleton for clip in db.clips])[db.window_clip]
    skeletons = [s for s, profile in enumerate(db.profiles) if profile.chain_roles(limb) == roles]
    # A limb covers the body's frames: a window shorter than the body (a short clip's) cannot.
    fits = np.isin(clip_skeleton, skeletons) & (db.window_frames >= frames)
    windows = np.flatnonzero(fits)
    first = np.array([clip.frame_offset for clip in db.clips], np.int64)[db.window_clip[windows]] \
        + db.window_start[windows]
    vectors = chain_vectors(db, int(np.argmax(clip_skeleton == skeletons[0])), limb)
    order = kd_order(np.hstack([vectors[first, which], vectors[first + frames - 1, which]]).astype(float))
    return windows[order], first[order], np.flatnonzero(~fits)


@njit(parallel=True, cache=True)
def _paths(first, A, B, vectors, which, lift, feet, P, R, rest_low, body_low, duration):
    """Points ``A[t] + B[t] vectors[first[i] + t, which] + lift`` for every window ``i`` (float32) and
    their features (first point, last point, box, ``duration``, as :mod:`~dualmotion.retrieval.bounds`
    reads them).
    The lift is ``lift[t]`` or, with ``feet`` foot vectors, the floor lift they decide through ``P``, ``R``
    against the other foot's lowest ``rest_low`` and the body's own ``body_low``."""
    n, length = len(first), len(A)
    points = np.empty((n, length, 3), np.float32)
    features = np.empty((n, 20))
    for i in prange(n):
        x0 = y0 = z0 = np.inf
        x1 = y1 = z1 = -np.inf
        for t in range(length):
            r = first[i] + t
            up = lift[t]
            if feet:
                low_foot = rest_low[t]
                for k in range(FEET_FROM, FEET_FROM + feet):
                    low_foot = min(low_foot, P[t, 1] + R[t, 1, 0] * vectors[r, k, 0] + R[t, 1, 1] * vectors[r, k, 1]
                                   + R[t, 1, 2] * vectors[r, k, 2])
                up = floor_lift(low_foot, body_low[t])
            vx, vy, vz = vectors[r, which, 0], vectors[r, which, 1], vectors[r, which, 2]
            # Stored as float32; the features read the stored points, as the search's bounds do.
            x = np.float32(A[t, 0] + B[t, 0, 0] * vx + B[t, 0, 1] * vy + B[t, 0, 2] * vz)
            y = np.float32(A[t, 1] + B[t, 1, 0] * vx + B[t, 1, 1] * vy + B[t, 1, 2] * vz + up)
            z = np.float32(A[t, 2] + B[t, 2, 0] * vx + B[t, 2, 1] * vy + B[t, 2, 2] * vz)
            points[i, t, 0], points[i, t, 1], points[i, t, 2] = x, y, z
            x0, y0, z0 = min(x0, np.float64(x)), min(y0, np.float64(y)), min(z0, np.float64(z))
            x1, y1, z1 = max(x1, np.float64(x)), max(y1, np.float64(y)), max(z1, np.float64(z))
        for d in range(3):
            features[i, 2 * d] = features[i, 2 * d + 1] = points[i, 0, d]
            features[i, 6 + 2 * d] = features[i, 7 + 2 * d] = points[i, length - 1, d]
        features[i, 12], features[i, 13], features[i, 14] = x0, x1, y0
        features[i, 15], features[i, 16], features[i, 17] = y1, z0, z1
        features[i, 18] = features[i, 19] = duration
    return points, features


def _left_out(db, out: np.ndarray, limb: str, g: int, frames: int) -> LeftOut:
    """Why windows ``out`` are left out of a query on window ``g``'s skeleton, ``frames`` long."""
    if not len(out):
        return LeftOut(0, "")

    def sample(windows: np.ndarray, field: str) -> str:
        names = sorted({getattr(db.clips[c], field) for c in np.unique(db.window_clip[windows]).tolist()})
        return ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")

    is_short = db.window_frames[out] < frames
    short, other = out[is_short], out[~is_short]  # the others are long enough: left out for their chain
    body = db.clips[int(db.window_clip[g])].source
    reasons = []
    if len(other):
        reasons.append(f"{len(other)} windows have a {limb} chain whose joints or roles differ from the "
                       f"body's ({body}), so they cannot be grafted onto it: clips from "
                       + sample(other, "source"))
    if len(short):
        reasons.append(f"{len(short)} windows are shorter than the body's {frames} frames, so their {limb} "
                       f"cannot cover it: clips " + sample(short, "id"))
    return LeftOut(len(out), "; ".join(reasons))


def _placement_key(placement) -> tuple:
    return (tuple(float(v) for v in placement["translation"]), float(placement["yaw"]))
