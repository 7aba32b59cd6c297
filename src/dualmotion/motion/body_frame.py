"""The body frame: origin at the centre of mass, turned with the character's heading.

Heading is a yaw about +Y: 0 when the character faces +Z, positive turning
+Z toward +X, ``yaw = atan2(forward_x, forward_z)``. Forward is the root's
forward direction (``cross(left_hip - right_hip, up)``, left and up taken in
the root's own frame) turned by the root's world rotation and projected on
the ground. In the body frame the character faces +Z, its left is +X and up
is +Y.

Rest poses differ (Bandai Namco's bones lie along their local X, the iClone
rig rests lying down in Z-up), so the root's own left and up are measured
over the motion rather than read off a rest pose: the hip-to-hip vector
and world +Y expressed in the root's frame, averaged over the frames. For
an upright rest pose with hips fixed to the root (CMU ASF) this is exactly
``cross(left_hip - right_hip, +Y)`` at rest.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.motion.profile import SkeletonProfile
from dualmotion.motion.skeleton import Skeleton

UP = np.array([0.0, 1.0, 0.0])


def heading(world_quats: np.ndarray, profile: SkeletonProfile, skeleton: Skeleton) -> np.ndarray:
    """Yaw ``(F,)`` in radians of the character on every frame.

    ``world_quats`` ``(F, J, 4)`` are world rotations, as
    :func:`~dualmotion.motion.kinematics.forward_kinematics` returns them.

    >>> positions, world = forward_kinematics(s.parents, m.translations, m.rotations)  # doctest: +SKIP
    >>> yaw = heading(world, detect_profile(s), s)                                     # doctest: +SKIP
    """
    root = Rotation.from_quat(world_quats[:, profile.root])
    across = (_offset_from(skeleton, world_quats, profile.root, profile.left_hip)
              - _offset_from(skeleton, world_quats, profile.root, profile.right_hip))
    left_in_root = root.inv().apply(across).mean(axis=0)
    up_in_root = root.inv().apply(UP).reshape(-1, 3).mean(axis=0)
    forward = root.apply(np.cross(left_in_root, up_in_root)).reshape(-1, 3)
    return np.arctan2(forward[:, 0], forward[:, 2])


def yaw_rotation(yaw: np.ndarray) -> Rotation:
    """Rotations about +Y by ``yaw`` radians (+Z turns toward +X)."""
    return Rotation.from_rotvec(np.multiply.outer(yaw, UP))


def to_body_frame(points: np.ndarray, com: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """``R_y(-yaw) (points - com)``: points ``(F, 3)`` seen from the body.

    A point on the +X side of a body facing +X is in front of it:

    >>> to_body_frame(np.array([[1.0, 1, 0]]), np.zeros((1, 3)), np.array([np.pi / 2])).round(6)
    array([[0., 1., 1.]])
    """
    return yaw_rotation(-np.asarray(yaw)).apply(points - com)


def _offset_from(skeleton: Skeleton, world_quats: np.ndarray, ancestor: int, joint: int) -> np.ndarray:
    """World vector ``(F, 3)`` from ``ancestor`` to ``joint`` along the rest offsets."""
    vector = np.zeros((len(world_quats), 3))
    while joint != ancestor:
        parent = int(skeleton.parents[joint])
        vector += Rotation.from_quat(world_quats[:, parent]).apply(skeleton.offsets[joint])
        joint = parent
    return vector
