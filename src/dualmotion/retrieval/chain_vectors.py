"""A limb's chain on a body's skeleton, for every frame of the database: what grafted paths are made of.

Chain joint ``k``'s position relative to the chain's parent joint, in that
joint's frame, is a sum of the body's offsets along the chain, each turned
by its parent's frame: ``X_k = sum over a on the way to k of G_a @ o_a``.
The frames ``G_a`` come from each database frame's own local rotations, so
they are built once per database and limb (:func:`chain_frames`); the
offsets ``o_a`` and mass weights are the body skeleton's, so each body
skeleton needs one weighted sum of them (:func:`chain_vectors`).

>>> vectors = chain_vectors(db, db.window_index("05_01@0"), "left_hand")  # doctest: +SKIP
>>> vectors[:, BODY]  # per frame, the hand relative to the composite's centre of mass, before the body's turn
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from dualmotion.database.floor import foot_joints
from dualmotion.motion.mass import mass_weights
from dualmotion.retrieval.kept import recent

# Body skeletons (per database and limb) whose per-frame chain vectors are kept.
SKELETONS_KEPT = 4
# What chain_vectors gives per database frame, in this order: the limb's end X_e, the body-frame
# vector v, then the chain's foot joints (a leg's ankle and below).
END, BODY, FEET_FROM = 0, 1, 2



def chain_vectors(db, g: int, limb: str) -> np.ndarray:
    """``(N, 2 + f, 3)`` float32: per database frame, the limb's chain with the bones of window ``g``'s
    skeleton (relative to the chain's parent joint, in its frame; zero where it cannot be grafted)."""
    skeleton = db.clips[int(db.window_clip[g])].skeleton
    return recent(db, "chain vectors", (limb, skeleton), lambda: _vectors(db, db.profile_of(g), limb),
                  SKELETONS_KEPT)


def _vectors(db, profile, limb: str) -> np.ndarray:
    chain, roles = profile.chain(limb), profile.chain_roles(limb)
    rows, frames = chain_frames(db, limb, roles)
    # Joint k is the sum of the offsets on its way from the chain's start, each turned by its
    # parent's frame: X_k = sum over a on the way to k of frames[:, a] @ offset_a.
    on_way = np.array([[a in _way(profile, chain, k) for a in range(len(chain))] for k in range(len(chain))], float)
    end = on_way[chain.index(profile.end(limb))]
    mass = mass_weights(profile)[chain]
    feet = [k for k, j in enumerate(chain) if j in foot_joints(profile)]
    share = np.vstack([end, end - mass @ on_way, on_way[feet]])
    vectors = np.zeros((len(db.com), len(share), 3), np.float32)
    vectors[rows] = _turned_sums(frames, share[:, :, None] * profile.skeleton.offsets[chain][None])
    return vectors


def _way(profile, chain: list[int], k: int) -> set[int]:
    """Positions in ``chain`` of joint ``k`` and its ancestors within the chain."""
    way, parents = set(), profile.skeleton.parents
    j = chain[k]
    while j in chain:
        way.add(chain.index(j))
        j = int(parents[j])
    return way


def chain_frames(db, limb: str, roles: tuple) -> tuple[np.ndarray, np.ndarray]:
    """Every database frame whose skeleton's ``limb`` chain has ``roles``: its rows ``(n,)`` and each chain
    joint's parent frame relative to the chain's parent joint, ``(n, K, 3, 3)`` float32 (the identity for
    the chain's first joint). They depend on the database alone, so they are kept with it."""
    return recent(db, "chain frames", (limb, roles), lambda: _frames(db, limb, roles))


def _frames(db, limb: str, roles: tuple) -> tuple[np.ndarray, np.ndarray]:
    parents = np.array([parent for _, parent in roles], np.int64)
    rows, frames = [], []
    for s, profile in enumerate(db.profiles):
        if profile.chain_roles(limb) == roles:
            r, quats = db.joint_rotations(s, profile.chain(limb))
            rows.append(r)
            frames.append(_parent_frames(quats, parents))
    if not rows:
        return np.zeros(0, np.int64), np.zeros((0, len(roles), 3, 3), np.float32)
    return np.concatenate(rows), np.concatenate(frames)


@njit(parallel=True, cache=True)
def _parent_frames(quats, parents):
    """``(n, K, 3, 3)`` float32: joint k's parent's rotation relative to the chain's parent joint
    (identity for k = 0), from local rotations ``quats (n, K, 4)`` (scipy's x, y, z, w) and
    chain-local ``parents``."""
    n, K = quats.shape[0], quats.shape[1]
    out = np.empty((n, K, 3, 3), np.float32)
    for i in prange(n):
        world = np.empty((K, 4))
        for k in range(K):
            x, y, z, w = (np.float64(quats[i, k, 0]), np.float64(quats[i, k, 1]), np.float64(quats[i, k, 2]),
                          np.float64(quats[i, k, 3]))
            p = parents[k]
            if p >= 0:  # world[k] = world[p] * local
                px, py, pz, pw = world[p, 0], world[p, 1], world[p, 2], world[p, 3]
                x, y, z, w = (pw * x + px * w + py * z - pz * y, pw * y - px * z + py * w + pz * x,
                              pw * z + px * y - py * x + pz * w, pw * w - px * x - py * y - pz * z)
            world[k, 0], world[k, 1], world[k, 2], world[k, 3] = x, y, z, w
            if p < 0:
                for a in range(3):
                    for b in range(3):
                        out[i, k, a, b] = 1.0 if a == b else 0.0
            else:
                _matrix(world[p], out[i, k])
    return out


@njit(cache=True)
def _matrix(q, out):
    """Rotation matrix of unit quaternion ``q`` (x, y, z, w) into ``out (3, 3)``."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    out[0, 0], out[0, 1], out[0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    out[1, 0], out[1, 1], out[1, 2] = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    out[2, 0], out[2, 1], out[2, 2] = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)


@njit(parallel=True, cache=True)
def _turned_sums(frames, share):
    """``out[n, q] = sum_a frames[n, a] @ share[q, a]``: ``(n, Q, 3)`` float32."""
    n, K, Q = frames.shape[0], frames.shape[1], share.shape[0]
    out = np.empty((n, Q, 3), np.float32)
    for i in prange(n):
        for q in range(Q):
            for d in range(3):
                total = 0.0
                for a in range(K):
                    total += (frames[i, a, d, 0] * share[q, a, 0] + frames[i, a, d, 1] * share[q, a, 1]
                              + frames[i, a, d, 2] * share[q, a, 2])
                out[i, q, d] = total
    return out
