"""Which foot is planted on which frame, from its height and speed.

A foot is planted when its lowest joint (the ankle or one below it) is
within ``HEIGHT`` of the floor (y = 0, where the database puts it) and
that joint moves slower than ``SPEED`` over the ground. Height alone
would call a foot skimming the floor mid-swing planted; speed alone a foot
held still in the air.

>>> planted = foot_contacts(motion.global_positions(), profile, motion.fps)  # doctest: +SKIP
>>> planted[:, 0]  # the left foot, frame by frame                            # doctest: +SKIP
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.profile import SkeletonProfile

HEIGHT = 0.03  # metres above the floor
SPEED = 0.3  # metres per second over the ground
SIDES = ("left", "right")


def foot_contacts(positions: np.ndarray, profile: SkeletonProfile, fps: float) -> np.ndarray:
    """``(F, 2)`` booleans, left foot then right, from world joint positions ``(F, J, 3)``.

    Speeds are central differences (one-sided at the ends), so one frame alone is never planted.
    """
    planted = np.zeros((len(positions), len(SIDES)), bool)
    if len(positions) < 2:
        return planted
    for side, name in enumerate(SIDES):
        feet = positions[:, foot_joints(profile, name)]
        lowest = np.argmin(feet[..., 1], axis=1)
        ground = np.linalg.norm(np.gradient(feet[..., [0, 2]], axis=0), axis=-1) * fps
        rows = np.arange(len(positions))
        planted[:, side] = (feet[rows, lowest, 1] < HEIGHT) & (ground[rows, lowest] < SPEED)
    return planted


def foot_joints(profile: SkeletonProfile, side: str) -> list[int]:
    """One side's ankle and every joint below it."""
    return profile.skeleton.descendants(profile.joint(f"{side}_ankle"))
