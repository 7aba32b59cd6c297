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

import math

import numpy as np
from numba import njit

from dualmotion.motion.profile import SkeletonProfile

HEIGHT = 0.03  # metres above the floor
SPEED = 0.3  # metres per second over the ground
SIDES = ("left", "right")


def foot_contacts(positions: np.ndarray, profile: SkeletonProfile, fps: float) -> np.ndarray:
    """``(F, 2)`` booleans, left foot then right, from world joint positions ``(F, J, 3)``.

    Speeds are central differences (one-sided at the ends, as ``np.gradient`` takes them), so one
    frame alone is never planted.
    """
    if len(positions) < 2:
        return np.zeros((len(positions), len(SIDES)), bool)
    feet = [np.array(foot_joints(profile, name), np.int64) for name in SIDES]
    return _planted(np.ascontiguousarray(positions, dtype=np.float64), feet[0], feet[1], float(fps))


@njit(cache=True)
def _planted(positions, left, right, fps):
    # Compiled: every join reads the contacts of both segments, and numpy's per-call cost is most of it.
    n = len(positions)
    planted = np.zeros((n, 2), np.bool_)
    for side, feet in enumerate((left, right)):
        for f in range(n):
            low = 0
            for i in range(1, len(feet)):
                if positions[f, feet[i], 1] < positions[f, feet[low], 1]:
                    low = i
            j = feet[low]
            a, b = max(f - 1, 0), min(f + 1, n - 1)
            dx = (positions[b, j, 0] - positions[a, j, 0]) / (b - a)
            dz = (positions[b, j, 2] - positions[a, j, 2]) / (b - a)
            planted[f, side] = positions[f, j, 1] < HEIGHT and math.sqrt(dx * dx + dz * dz) * fps < SPEED
    return planted


def foot_joints(profile: SkeletonProfile, side: str) -> list[int]:
    """One side's ankle and every joint below it."""
    return profile.skeleton.descendants(profile.joint(f"{side}_ankle"))
