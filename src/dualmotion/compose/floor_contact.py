"""Keep a composite on the floor when a leg is grafted.

A grafted leg comes from another clip: planted there, it may reach below
the floor under this body, or hang in the air where this body stood. Where
the body's own feet touch the floor (its lowest foot joint at most ``FIRM``
above it) the composite keeps that contact: its lowest foot joint goes where
the body's was, or onto the floor if the capture dipped below it. Where the
body is in the air (``LOOSE`` or higher) the composite is only kept out of
the floor. In between the two rules blend, so the lift changes as smoothly
as the feet move. The lift moves the whole body straight up or down: paths
relative to the centre of mass, which the local stage draws and matches,
do not change.
"""

from __future__ import annotations

import numpy as np
from numba import vectorize

from dualmotion.database.floor import foot_joints
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile

FIRM = 0.01  # metres: the body's foot is planted
LOOSE = 0.05  # metres: the body's foot is in the air


@vectorize(["float64(float64, float64)"], cache=True)
def floor_lift(lowest: float, body_lowest: float) -> float:
    """How far to move a composite up, given its lowest foot joint's height and the body's own.

    Afterwards its lowest foot joint is at ``c * max(body_lowest, 0) + (1 - c) * max(lowest, 0)``,
    ``c`` going from 1 (body planted) to 0 (body in the air): never below the floor.
    A ufunc: arrays from Python, numbers inside compiled kernels.

    >>> float(floor_lift(-0.04, 0.0)), float(floor_lift(0.1, 0.0)), float(floor_lift(0.1, 0.3))
    (0.04, -0.1, 0.0)
    """
    contact = min(max((LOOSE - body_lowest) / (LOOSE - FIRM), 0.0), 1.0)
    return contact * (max(body_lowest, 0.0) - lowest) + (1.0 - contact) * max(-lowest, 0.0)


def lowest_foot(motion: Motion, profile: SkeletonProfile) -> np.ndarray:
    """Height ``(F,)`` of the lowest foot joint (ankles and below) on every frame."""
    return motion.global_positions()[:, foot_joints(profile), 1].min(axis=1)


def lifted(motion: Motion, amount: np.ndarray) -> Motion:
    """``motion`` moved up by ``amount (F,)`` metres (its top joint carries the whole body)."""
    translations = motion.translations.copy()
    translations[:, 0, 1] += amount
    return Motion(motion.skeleton, motion.fps, translations, motion.rotations.copy(), motion.name)
