"""What a viewer sees of a motion: joints, centre of mass, heading, limbs in the body frame.

The database precomputes these for every clip, the server sends them to the
page and the study reads its references through them. One definition keeps
the three in agreement: a limb path drawn in the page is the path retrieval
searched.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dualmotion.motion.body_frame import heading, to_body_frame
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import LIMBS, SkeletonProfile



@dataclass(frozen=True, eq=False)
class BodyPaths:
    """What :func:`body_paths` derives from a motion, frame by frame."""

    positions: np.ndarray  # (F, J, 3) world joint positions
    world_rotations: np.ndarray  # (F, J, 4) world joint rotations
    com: np.ndarray  # (F, 3) centre of mass
    heading: np.ndarray  # (F,) yaw about +Y
    limbs: np.ndarray  # (F, 5, 3) each limb's end (LIMBS order) relative to the centre of mass, body frame


def body_paths(motion: Motion, profile: SkeletonProfile) -> BodyPaths:
    """Forward kinematics and the paths derived from it, for every frame of ``motion``.

    >>> paths = body_paths(db.window_motion(0), db.profile_of(0))  # doctest: +SKIP
    >>> paths.limbs[:, LIMBS.index("left_hand")].shape             # doctest: +SKIP
    (100, 3)
    """
    skeleton = motion.skeleton
    positions, world = forward_kinematics(skeleton.parents, motion.translations, motion.rotations)
    com = centre_of_mass(positions, profile)
    yaw = heading(world, profile)
    limbs = np.stack([to_body_frame(positions[:, profile.end(limb)], com, yaw) for limb in LIMBS], axis=1)
    return BodyPaths(positions, world, com, yaw, limbs)


def path_lengths(paths: np.ndarray) -> np.ndarray:
    """Length ``(N,)`` of each polyline in ``paths (N, L, D)``.

    >>> path_lengths(db.limb_trajectories("left_hand"))  # how far each window's hand travels  # doctest: +SKIP
    """
    return np.linalg.norm(np.diff(paths, axis=1), axis=-1).sum(axis=1)
