"""Change a motion's frame rate: translations linearly, rotations by slerp."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from dualmotion.motion.motion import Motion


def resample(motion: Motion, fps: float) -> Motion:
    """``motion`` sampled at ``fps`` over the same duration.

    The first frame is kept; new frames fall every ``1/fps`` seconds up to the
    last original frame (never beyond it: no extrapolation).

    >>> resample(motion_at_120, 30).n_frames == (motion_at_120.n_frames - 1) // 4 + 1  # doctest: +SKIP
    True
    """
    if not fps > 0:
        raise ValueError(f"frame rate must be positive, got {fps}")
    n = motion.n_frames
    if n < 2 or fps == motion.fps:
        return Motion(motion.skeleton, float(fps), motion.translations.copy(), motion.rotations.copy(), motion.name)
    duration = (n - 1) / motion.fps
    # A small tolerance keeps the last frame when duration*fps is an integer up to rounding.
    m = int(np.floor(duration * fps + 1e-9)) + 1
    t_old = np.arange(n) / motion.fps
    t_new = np.arange(m) / fps
    translations = np.empty((m, len(motion.skeleton), 3))
    rotations = np.empty((m, len(motion.skeleton), 4))
    for j in range(len(motion.skeleton)):
        for a in range(3):
            translations[:, j, a] = np.interp(t_new, t_old, motion.translations[:, j, a])
        rotations[:, j] = Slerp(t_old, Rotation.from_quat(motion.rotations[:, j]))(t_new).as_quat()
    return Motion(motion.skeleton, float(fps), translations, rotations, motion.name)
