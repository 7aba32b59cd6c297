"""Where a capture's floor is, from its feet.

Captures put the floor anywhere: the iClone exports that are rooted at the
hips hang the body a metre below y = 0, and the CMU toes rest a few
centimetres above it. A foot in stance is on the floor, so the floor is the
height the lowest foot joint (ankle, toes and whatever lies below the
ankle) keeps coming back to: a low percentile of that height over the clip,
which rejects the odd glitch below the floor and holds for clips that
spend most of their time in the air, like jumps, as long as the feet touch
down in a few percent of the frames.
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.profile import SkeletonProfile

PERCENTILE = 5.0


def foot_joints(profile: SkeletonProfile) -> list[int]:
    """Both ankles and every joint below them."""
    skeleton = profile.skeleton
    return skeleton.descendants(profile.left_ankle) + skeleton.descendants(profile.right_ankle)


def floor_height(positions: np.ndarray, profile: SkeletonProfile) -> float:
    """Height of the floor under world ``positions`` ``(F, J, 3)``.

    >>> floor_height(motion.global_positions(), detect_profile(motion.skeleton))  # doctest: +SKIP
    0.021
    """
    lowest = positions[:, foot_joints(profile), 1].min(axis=1)
    return float(np.percentile(lowest, PERCENTILE))
