"""Euler angles of local rotations, in a joint's own channel order, as BVH stores them."""

from __future__ import annotations

import warnings

import numpy as np
from scipy.spatial.transform import Rotation


def euler_degrees(quats: np.ndarray, order: str, fill: str) -> np.ndarray:
    """``(F, 3)`` intrinsic Euler angles in degrees of quaternions ``(F, 4)``.

    ``order`` is a joint's rotation order (``Skeleton.rotation_order``, one
    to three axes); the axes it lacks follow in the order they have in
    ``fill``, so the angles of ``order`` come first. A joint that turns only
    about its own axes has zeros after them.

    >>> q = Rotation.from_euler("X", [[30.0], [45.0]], degrees=True).as_quat()
    >>> euler_degrees(q, "X", "XYZ").round(6).tolist()
    [[30.0, 0.0, 0.0], [45.0, 0.0, 0.0]]
    """
    full = order + "".join(axis for axis in fill if axis not in order)
    # At gimbal lock scipy warns but still returns a valid decomposition:
    # such poses are real data, not errors.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return Rotation.from_quat(quats).as_euler(full, degrees=True)
