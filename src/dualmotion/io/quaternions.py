"""Quaternion products in plain numpy, scipy's ``(x, y, z, w)`` order.

scipy's ``Rotation`` composes about 0.4 µs per rotation here (scipy 1.17);
reading every CMU AMC clip composes ~30 million, so the hot path multiplies
quaternion arrays directly. Results are ordinary scipy quaternions.
Both readers fill the arrays of :func:`at_rest` a chunk of frames at a time.
"""

from __future__ import annotations

import numpy as np

from dualmotion.motion.skeleton import Skeleton


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a ⊗ b`` (rotate by ``b``, then ``a``), broadcasting over leading axes.

    >>> from scipy.spatial.transform import Rotation
    >>> a, b = Rotation.from_euler("x", 30, degrees=True), Rotation.from_euler("y", 40, degrees=True)
    >>> bool(np.allclose(quat_multiply(a.as_quat(), b.as_quat()), (a * b).as_quat()))
    True
    """
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ], axis=-1)


def axis_angle_quats(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Quaternions ``(N, 4)`` turning ``angles`` ``(N,)`` radians about one unit ``axis`` ``(3,)``."""
    half = 0.5 * np.asarray(angles, float)
    return np.concatenate([np.sin(half)[:, None] * axis, np.cos(half)[:, None]], axis=1)


def at_rest(skeleton: Skeleton, frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Translations ``(frames, J, 3)`` at the rest offsets and rotations ``(frames, J, 4)`` at identity."""
    rotations = np.zeros((frames, len(skeleton), 4))
    rotations[..., 3] = 1.0
    return np.repeat(skeleton.offsets[None], frames, axis=0), rotations
