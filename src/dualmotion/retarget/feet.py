"""Feet that touched the floor still touch it on the target.

Bones point as the source's do, but the target's proportions differ (a
longer shin against a shorter thigh, a higher ankle, hips placed lower on
the pelvis), so its feet land a few centimetres off where the source's are.
Wherever a source foot touches the floor (its lowest joint, the ankle or
below, at most :data:`CONTACT` above it), the target body moves straight up
or down so that its feet in contact are as high as the source's, and
within :data:`BAND` of the floor where two planted feet allow it (their
heights may differ by a centimetre or two); between contacts the lift goes
linearly from one to the next, so it never jumps. Moving the whole body
keeps every bone direction.

>>> lift = contact_lift(foot_heights(source_positions, source_profile, 0.0),  # doctest: +SKIP
...                     foot_heights(target_positions, target_profile, 0.0))
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.profile import SkeletonProfile

CONTACT = 0.02  # metres: a source foot this near the floor touches it
BAND = 0.015  # metres: target feet in contact are kept this near the floor, above or below, when both allow


def foot_heights(positions: np.ndarray, profile: SkeletonProfile, floor: float) -> np.ndarray:
    """Height ``(F, 2)`` above ``floor`` of each foot's lowest joint (left, right) in ``positions (F, J, 3)``."""
    skeleton = profile.skeleton
    return np.stack([positions[:, skeleton.descendants(profile.joint(f"{side}_ankle")), 1].min(axis=1)
                     for side in ("left", "right")], axis=1) - floor


def contact_lift(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """How far to move the target up ``(F,)``, given both motions' foot heights ``(F, 2)``.

    On a frame with a source foot in contact, the target's feet in contact end
    as high as the source's (on average, when both are), kept within
    :data:`BAND` of the floor when the two feet allow; on other frames the
    lift is interpolated, and zero without any contact.

    >>> contact_lift(np.array([[0.0, 0.3], [0.2, 0.2], [0.01, 0.3]]), np.array([[0.05, 0.3], [0.2, 0.2], [0.04, 0.3]]))
    array([-0.05, -0.04, -0.03])
    """
    frames = len(source)
    contact = source <= CONTACT
    touching = np.flatnonzero(contact.any(axis=1))
    if not len(touching):
        return np.zeros(frames)
    contact, source, target = contact[touching], source[touching], target[touching]
    need = np.where(contact, np.maximum(source, 0.0) - target, 0.0).sum(axis=1) / contact.sum(axis=1)
    low = np.where(contact, -BAND - target, -np.inf).max(axis=1)
    high = np.where(contact, BAND - target, np.inf).min(axis=1)
    need = np.where(low <= high, np.clip(need, low, high), (low + high) / 2)
    return np.interp(np.arange(frames), touching, need)
