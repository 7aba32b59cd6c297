"""Drop the T-pose frame the community BVH conversions of CMU start with.

Those conversions prepend a hand-made calibration pose: every joint angle in
it a whole number of degrees (mostly 0, a few like -17 or 21), then the
capture, which no longer is. Real capture never gives whole degrees on every
joint, and a hand-made pose is never where the capture starts, so the rule
is: frame 0 goes when all its joint angles (in each joint's own channel
order) are whole degrees and the next frame turns some joint by more than
:data:`JUMP_DEG`.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.motion.euler import euler_degrees
from dualmotion.motion.motion import Motion

WHOLE_DEG_TOLERANCE = 1e-4
JUMP_DEG = 1.0


def drop_leading_tpose(motion: Motion) -> Motion:
    """``motion`` without its first frame if that frame is a T-pose (see the module docstring).

    >>> drop_leading_tpose(read_bvh("cmu-bvh/01_01.bvh.gz")).n_frames  # one frame fewer  # doctest: +SKIP
    """
    return motion.window(1, motion.n_frames) if has_leading_tpose(motion) else motion


def has_leading_tpose(motion: Motion) -> bool:
    """True when frame 0 is a hand-made pose: whole degrees on every joint, then a jump."""
    if motion.n_frames < 2:
        return False
    skeleton = motion.skeleton
    for j in range(len(skeleton)):
        order = skeleton.rotation_order(j)
        if not order:
            continue
        angles = euler_degrees(motion.rotations[:1, j], order, "XYZ")
        if np.abs(angles - np.round(angles)).max() > WHOLE_DEG_TOLERANCE:
            return False
    first, second = Rotation.from_quat(motion.rotations[0]), Rotation.from_quat(motion.rotations[1])
    return bool(np.degrees((first.inv() * second).magnitude()).max() > JUMP_DEG)
