"""Where a window goes in the world: a turn about +Y, then a move on the ground.

A placement is the JSON the retrieval results carry,
``{"translation": [x, 0, z], "yaw": radians}``. The window is normalised
(its centre of mass starts above the origin), so turning it about the
origin's vertical axis turns it on the spot.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.errors import CompositionError
from dualmotion.motion.body_frame import yaw_rotation
from dualmotion.motion.motion import Motion

IDENTITY = {"translation": [0.0, 0.0, 0.0], "yaw": 0.0}


def place(motion: Motion, placement: Mapping) -> Motion:
    """``motion`` turned by ``placement["yaw"]`` about +Y around the origin, then moved.

    Only the top joint changes (its translation and rotation), so every other
    joint's local rotation is kept and the whole body moves rigidly.

    >>> placed = place(walk, {"translation": [2.0, 0.0, -1.0], "yaw": math.pi / 2})  # doctest: +SKIP
    >>> placed.global_positions()[0, 0] - walk.global_positions()[0, 0]              # doctest: +SKIP
    """
    translation, yaw = parse_placement(placement)
    turn = yaw_rotation(yaw)
    translations = motion.translations.copy()
    rotations = motion.rotations.copy()
    translations[:, 0] = turn.apply(translations[:, 0]) + translation
    rotations[:, 0] = (turn * Rotation.from_quat(rotations[:, 0])).as_quat()
    return Motion(motion.skeleton, motion.fps, translations, rotations, motion.name)


def parse_placement(placement: Mapping) -> tuple[np.ndarray, float]:
    """``(translation (3,), yaw)`` from a placement, or CompositionError saying what is wrong.

    >>> parse_placement({"translation": [1, 0, 2], "yaw": 0.5})
    (array([1., 0., 2.]), 0.5)
    """
    if not isinstance(placement, Mapping) or set(placement) != {"translation", "yaw"}:
        raise CompositionError(f"a placement is {{'translation': [x, 0, z], 'yaw': radians}}, got {placement!r}")
    try:
        translation = np.asarray(placement["translation"], float)
        yaw = float(placement["yaw"])
    except (TypeError, ValueError):
        raise CompositionError(f"placement values must be numbers, got {placement!r}") from None
    if translation.shape != (3,) or not np.all(np.isfinite(translation)) or not math.isfinite(yaw):
        raise CompositionError(f"placement translation must be 3 finite numbers and yaw finite, got {placement!r}")
    return translation, yaw
