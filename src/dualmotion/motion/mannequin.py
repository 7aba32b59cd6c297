"""A mannequin mesh for a skeleton: so that any glTF viewer shows a character, not bones.

Built in the rest pose (every local rotation identity): per bone (joint →
child, or joint → End Site) a tapered capsule, and a sphere for the head.
Bones are sized by the role they play (``detect_profile``: thighs thicker
than forearms, the torso thickest); a skeleton without a profile gets radii
from bone lengths. Each capsule follows the joint at its start; near either
end its vertices blend smoothly into the neighbouring joint, so elbows and
knees bend without cracks. A joint that moves away from its offset (a static
``joint_Root`` under a moving ``Hips``) gets no bone: it is not rigid.
Around 5,000 triangles for a CMU skeleton, light enough for a phone.

>>> mesh = mannequin(motion.skeleton, moving=[0])       # doctest: +SKIP
>>> mesh.positions.shape, mesh.joints.shape, mesh.triangles.shape  # doctest: +SKIP
((2600, 3), (2600, 4), (4960, 3))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dualmotion.errors import ProfileError
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.profile import SkeletonProfile, detect_profile
from dualmotion.motion.skeleton import Skeleton

# Radius in metres of a bone starting at a joint of each role; joints without a role
# take their nearest ancestor's (spine joints the root's, fingers the hand's).
ROLE_RADIUS = {
    "root": 0.10, "neck": 0.05, "head": 0.05, "clavicle": 0.05, "shoulder": 0.045, "elbow": 0.036,
    "hand": 0.028, "hip": 0.07, "knee": 0.05, "ankle": 0.04, "toe": 0.03,
}
HEAD_RADIUS = 0.1
SEGMENTS = 10  # vertices around a capsule
CAP_RINGS = 3  # rings of each hemispherical cap, the pole apart
BODY_RINGS = 3  # spans along the tapered middle
BLEND = 0.08  # metres over which a capsule's end blends into the next joint (at most 35% of the bone)
SHORT = 1e-3  # a bone shorter than this (coincident joints) is not drawn


@dataclass(frozen=True)
class Mesh:
    """Triangles in the rest pose, each vertex bound to up to four joints."""

    positions: np.ndarray  # (V, 3) float, metres
    normals: np.ndarray  # (V, 3) unit
    joints: np.ndarray  # (V, 4) joint indices
    weights: np.ndarray  # (V, 4) summing to 1
    triangles: np.ndarray  # (T, 3) vertex indices, counter-clockwise seen from outside


def rest_positions(skeleton: Skeleton) -> np.ndarray:
    """World position ``(J, 3)`` of every joint with every local rotation identity (the bind pose)."""
    identity = np.tile([0.0, 0.0, 0.0, 1.0], (1, len(skeleton), 1))
    return forward_kinematics(skeleton.parents, skeleton.offsets[None], identity)[0][0]


def mannequin(skeleton: Skeleton, moving=(), profile: SkeletonProfile | None = None) -> Mesh:
    """The mannequin of ``skeleton``; ``moving`` lists joints whose translations change (no bone to them).

    ``profile`` defaults to ``detect_profile(skeleton)``, or length-based radii where none is found.
    """
    if profile is None:
        try:
            profile = detect_profile(skeleton)
        except ProfileError:
            pass
    rest = rest_positions(skeleton)
    radius = _radii(skeleton, rest, profile)
    parents = skeleton.parents
    head = profile.head if profile else _head(skeleton)
    parts, drawn = [], set()
    for j in range(1, len(skeleton)):
        p = parents[j]
        key = (p, *np.round(rest[j], 3))
        if j in moving or np.linalg.norm(rest[j] - rest[p]) < SHORT or key in drawn:
            continue
        drawn.add(key)
        end = radius[j] if skeleton.children(j) or j in skeleton.end_sites else 0.8 * radius[p]
        parts.append(_capsule(rest[p], rest[j], radius[p], end, p, parents[p], j))
    for j, site in skeleton.end_sites.items():
        if j != head and np.linalg.norm(site) >= SHORT:
            parts.append(_capsule(rest[j], rest[j] + site, radius[j], 0.8 * radius[j], j, parents[j], -1))
    if head is not None:
        tip = skeleton.end_sites.get(head, np.array([0.0, 2 * HEAD_RADIUS, 0.0]))
        parts.append(_sphere(rest[head] + 0.5 * tip, HEAD_RADIUS, head))
    return _merge(parts)


def _radii(skeleton: Skeleton, rest: np.ndarray, profile: SkeletonProfile | None) -> np.ndarray:
    """Radius of a bone starting at each joint: by role, else a fifth of the bone's length."""
    if profile is None:
        lengths = np.linalg.norm(rest - rest[np.maximum(skeleton.parents, 0)], axis=1)
        return np.clip(0.2 * lengths, 0.02, 0.06)
    role_radius = {}
    for role, index in profile.names().items():
        role_radius[skeleton.index(index)] = ROLE_RADIUS[role.removeprefix("left_").removeprefix("right_")]
    radius = np.empty(len(skeleton))
    for j in range(len(skeleton)):
        p = skeleton.parents[j]
        radius[j] = role_radius.get(j, radius[p] if p >= 0 else ROLE_RADIUS["root"])
    return radius


def _head(skeleton: Skeleton) -> int | None:
    heads = [j for j, name in enumerate(skeleton.names) if name.lower().endswith("head")]
    return heads[-1] if heads else None


def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to ``axis`` and to each other (right-handed with it)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _lathe(centre, axis, poles, profile_x, profile_r, normal_x, normal_r):
    """Rings of a surface of revolution plus a pole at each end: positions, normals, triangles.

    ``poles`` are the ends' axial positions; ``profile_*`` run from the start pole
    to the end pole (poles excluded): axial position, radius, and the normal's
    axial and radial parts.
    """
    u, v = _frame(axis)
    angle = np.linspace(0, 2 * np.pi, SEGMENTS, endpoint=False)
    around = np.cos(angle)[:, None] * u + np.sin(angle)[:, None] * v  # (S, 3)
    ring_points = centre + profile_x[:, None, None] * axis + profile_r[:, None, None] * around
    ring_normals = normal_x[:, None, None] * axis + normal_r[:, None, None] * around
    ends = centre + np.outer(poles, axis)
    positions = np.concatenate([ends[:1], ring_points.reshape(-1, 3), ends[1:]])
    normals = np.concatenate([[-axis], ring_normals.reshape(-1, 3), [axis]])
    rings, s = len(profile_x), SEGMENTS
    k = np.arange(s)
    nxt = (k + 1) % s
    faces = [np.stack([np.zeros(s, int), 1 + nxt, 1 + k], 1)]
    for r in range(rings - 1):
        a, b = 1 + r * s + k, 1 + (r + 1) * s + k
        a2, b2 = 1 + r * s + nxt, 1 + (r + 1) * s + nxt
        faces += [np.stack([a, a2, b2], 1), np.stack([a, b2, b], 1)]
    last = 1 + (rings - 1) * s
    faces.append(np.stack([last + k, last + nxt, np.full(s, len(positions) - 1)], 1))
    return positions, normals, np.concatenate(faces)


def _capsule(a, b, r0, r1, joint, before, after):
    """A tapered capsule from ``a`` to ``b`` following ``joint``, blending into ``before`` at ``a``
    and ``after`` at ``b`` (-1: no blend)."""
    length = np.linalg.norm(b - a)
    axis = (b - a) / length
    cap = np.linspace(0, np.pi / 2, CAP_RINGS + 1)[1:]  # from the pole to the equator
    body = np.linspace(0, 1, BODY_RINGS + 1)[1:-1]
    slope = np.arctan2(r0 - r1, length)
    x = np.concatenate([-r0 * np.cos(cap), body * length, length + r1 * np.cos(cap[::-1])])
    r = np.concatenate([r0 * np.sin(cap), r0 + (r1 - r0) * body, r1 * np.sin(cap[::-1])])
    nx = np.concatenate([-np.cos(cap), np.full(len(body), np.sin(slope)), np.cos(cap[::-1])])
    nr = np.concatenate([np.sin(cap), np.full(len(body), np.cos(slope)), np.sin(cap[::-1])])
    positions, normals, triangles = _lathe(a, axis, [-r0, length + r1], x, r, nx, nr)
    along = np.clip((positions - a) @ axis, 0, length)
    zone = min(BLEND, 0.35 * length)
    w_before = 0.5 * _smooth(1 - along / zone) if before >= 0 else 0 * along
    w_after = 0.5 * _smooth(1 - (length - along) / zone) if after >= 0 else 0 * along
    weights = np.stack([1 - w_before - w_after, w_before, w_after, 0 * along], 1)
    joints = np.tile([joint, max(before, 0), max(after, 0), 0], (len(positions), 1))
    return positions, normals, joints, weights, triangles


def _sphere(centre, radius, joint):
    """A sphere following ``joint`` alone."""
    polar = np.linspace(0, np.pi, 2 * CAP_RINGS + 3)[1:-1]
    axis = np.array([0.0, 1.0, 0.0])
    positions, normals, triangles = _lathe(centre, axis, [-radius, radius], -radius * np.cos(polar),
                                           radius * np.sin(polar), -np.cos(polar), np.sin(polar))
    joints = np.tile([joint, 0, 0, 0], (len(positions), 1))
    weights = np.tile([1.0, 0.0, 0.0, 0.0], (len(positions), 1))
    return positions, normals, joints, weights, triangles


def _smooth(t):
    t = np.clip(t, 0, 1)
    return t * t * (3 - 2 * t)


def _merge(parts) -> Mesh:
    offsets = np.cumsum([0] + [len(part[0]) for part in parts[:-1]])
    weights = np.concatenate([part[3] for part in parts])
    # An unused influence names joint 0: glTF wants no joint where the weight is zero.
    joints = np.where(weights > 0, np.concatenate([part[2] for part in parts]), 0)
    return Mesh(
        positions=np.concatenate([part[0] for part in parts]),
        normals=np.concatenate([part[1] for part in parts]),
        joints=joints,
        weights=weights,
        triangles=np.concatenate([part[4] + o for part, o in zip(parts, offsets)]),
    )
