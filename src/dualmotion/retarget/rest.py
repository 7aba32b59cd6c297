"""Rest poses: what each skeleton looks like before it moves, and the target posed like the source.

Carrying world bone directions (:mod:`~dualmotion.retarget.retarget`) makes the
rest pose irrelevant to where a bone points, but the rest still says how a
bone is twisted about itself, which way the body faces, and what a joint no
role covers (a finger, a twist helper) does. A BVH's rest is its offsets
with every rotation the identity: a T-pose for the CMU and Mixamo rigs, but
no body at all for Bandai Namco (every bone along its parent's X) or the
iClone rig (legs and spine both along +Y under a Z-up root). So the rest is
the offsets when they stand (:func:`stands`: both legs point away from the
spine), else the file's first frame.

>>> rest = rest_pose(read_bvh("dataset-1_walk_normal_001.bvh.gz"), profile)  # doctest: +SKIP
>>> rest.kind                                                                # doctest: +SKIP
'first frame'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile
from dualmotion.retarget.pairing import Bone, source_points

RESTS = ("auto", "offsets", "first-frame")
# A leg "points away from the spine" when hip -> ankle is more than this from root -> neck.
STANDING_DEG = 120.0


@dataclass(frozen=True, eq=False)
class Rest:
    """One pose of a skeleton: local ``translations (J, 3)`` and ``rotations (J, 4)``, and from them the
    world ``positions (J, 3)`` and rotations ``world`` (J)."""

    kind: str  # "offsets" or "first frame"
    translations: np.ndarray
    rotations: np.ndarray
    positions: np.ndarray
    world: Rotation


def rest_pose(motion: Motion, profile: SkeletonProfile, rest: str = "auto") -> Rest:
    """The rest pose of ``motion``'s skeleton: ``"offsets"``, ``"first-frame"``, or ``"auto"`` (the offsets
    if they stand, else the first frame)."""
    if rest not in RESTS:
        raise ValueError(f"rest is one of {RESTS}, got {rest!r}")
    skeleton = motion.skeleton
    offsets = _pose("offsets", skeleton.offsets, np.tile([0.0, 0, 0, 1], (len(skeleton), 1)), skeleton.parents)
    if rest == "offsets" or (rest == "auto" and stands(offsets.positions, profile)) or not motion.n_frames:
        return offsets
    return _pose("first frame", motion.translations[0], motion.rotations[0], skeleton.parents)


def stands(positions: np.ndarray, profile: SkeletonProfile) -> bool:
    """True when both legs (hip -> ankle) point away from the spine (root -> neck) in ``positions (J, 3)``."""
    spine = positions[profile.neck] - positions[profile.root]
    for side in ("left", "right"):
        leg = positions[profile.joint(f"{side}_ankle")] - positions[profile.joint(f"{side}_hip")]
        cosine = spine @ leg / max(np.linalg.norm(spine) * np.linalg.norm(leg), 1e-12)
        if cosine > np.cos(np.radians(STANDING_DEG)):
            return False
    return True


def reconcile(target: Rest, target_profile: SkeletonProfile, bones: list[Bone],
              source: Rest, source_profile: SkeletonProfile) -> Rotation:
    """World rotations ``(J)`` of the target's rest posed like the source's: T-pose against A-pose.

    Top down, each paired bone turns by the smallest rotation that points it
    like its source bone at rest, carrying its children along, so a child's
    turn about itself follows its parent's as a rigid arm's would; the root
    turns so that its spine (root -> neck) and hip line face as the source's
    do. Unpaired joints keep their rest rotation relative to their parent.
    """
    parents = target_profile.skeleton.parents
    local = Rotation.from_quat(target.rotations)
    paired = {bone.joint: bone for bone in bones}
    world: list[Rotation] = []
    for k in range(len(parents)):
        turned = target.world[k] if parents[k] < 0 else world[parents[k]] * local[k]
        if k == target_profile.root:
            turned = frame_turn(*_body_axes(target.positions, target_profile),
                                *_body_axes(source.positions, source_profile)) * turned
        bone = paired.get(k)
        if bone is not None and bone.end >= 0:
            direction = turned.apply(bone_vector(target, bone))
            wanted = source_points(source.positions[None], bone.source[1]) - source_points(
                source.positions[None], bone.source[0])
            turned = swing(direction, wanted[0]) * turned
        world.append(turned)
    return Rotation.concatenate(world)


def bone_vector(rest: Rest, bone: Bone) -> np.ndarray:
    """The target bone in its joint's own frame (unpaired joints between keep their rest rotation)."""
    return rest.world[bone.joint].inv().apply(rest.positions[bone.end] - rest.positions[bone.joint])


def _body_axes(positions: np.ndarray, profile: SkeletonProfile) -> tuple[np.ndarray, np.ndarray]:
    """Up the spine (root -> neck) and along the hips (right -> left) at rest."""
    return (positions[profile.neck] - positions[profile.root],
            positions[profile.left_hip] - positions[profile.right_hip])


def _pose(kind: str, translations: np.ndarray, rotations: np.ndarray, parents: np.ndarray) -> Rest:
    positions, world = forward_kinematics(parents, translations[None], rotations[None])
    return Rest(kind, np.array(translations, float), np.array(rotations, float), positions[0],
                Rotation.from_quat(world[0]))


def swing(a: np.ndarray, b: np.ndarray) -> Rotation:
    """The smallest rotations turning directions ``a`` into ``b`` (``(..., 3)`` each, any lengths).

    Opposite directions turn by 180° about an axis perpendicular to ``a``.

    >>> swing(np.array([1.0, 0, 0]), np.array([0.0, 2, 0])).as_rotvec().round(4)
    array([0.    , 0.    , 1.5708])
    """
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    a = a / np.maximum(np.linalg.norm(a, axis=-1, keepdims=True), 1e-12)
    b = b / np.maximum(np.linalg.norm(b, axis=-1, keepdims=True), 1e-12)
    axis = np.cross(a, b)
    sine, cosine = np.linalg.norm(axis, axis=-1), np.sum(a * b, axis=-1)
    # Opposite directions: any axis perpendicular to a (a x X, or a x Y when a is along X).
    fallback = np.cross(a, np.where(np.abs(a[..., :1]) < 0.9, [1.0, 0, 0], [0.0, 1, 0]))
    axis = np.where((sine < 1e-9)[..., None] & (cosine < 0)[..., None], fallback, axis)
    norm = np.maximum(np.linalg.norm(axis, axis=-1, keepdims=True), 1e-12)
    return Rotation.from_rotvec(axis / norm * np.arctan2(sine, cosine)[..., None])


def frame_turn(primary_from, secondary_from, primary_to, secondary_to) -> Rotation:
    """The rotation taking ``primary_from`` onto ``primary_to`` exactly, and ``secondary_from`` as near
    ``secondary_to`` as that allows (the root: its spine, root -> neck, then the hip line)."""
    return Rotation.from_matrix(_basis(primary_to, secondary_to) @ _basis(primary_from, secondary_from).T)


def _basis(primary, secondary) -> np.ndarray:
    x = primary / np.linalg.norm(primary)
    z = np.cross(x, secondary)
    z /= np.linalg.norm(z)
    return np.stack([x, np.cross(z, x), z], axis=-1)
