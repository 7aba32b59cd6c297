"""Forward kinematics over all frames at once.

One compiled pass over frames and joints in parent-before-child order:
each joint's world rotation is its parent's times its own, its world
position its parent's plus its offset turned by the parent. Quaternions
are scipy's ``(x, y, z, w)``; local rotations are normalised on the way in
(as ``Rotation.from_quat`` would), world rotations are plain products (no
sign is forced), as scipy's ``Rotation.__mul__`` gives them.
"""

from __future__ import annotations

import numpy as np
from numba import njit


def forward_kinematics(parents: np.ndarray, translations: np.ndarray,
                       rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions ``(F, J, 3)`` and world rotations ``(F, J, 4)``.

    ``translations`` ``(F, J, 3)`` are local (from the parent, in the parent's
    frame); ``rotations`` ``(F, J, 4)`` are local quaternions ``(x, y, z, w)``.

    >>> positions, world = forward_kinematics(m.skeleton.parents, m.translations, m.rotations)  # doctest: +SKIP
    >>> positions[:, m.skeleton.index("LeftHand")]  # the left hand's world path              # doctest: +SKIP
    """
    return _forward(np.ascontiguousarray(parents, dtype=np.int64), np.ascontiguousarray(translations, dtype=float),
                    np.ascontiguousarray(rotations, dtype=float))


# Serial: a call is a tenth of a millisecond for a window, and a parallel region can wait
# milliseconds for a busy core.
@njit(cache=True)
def _forward(parents, translations, rotations):
    frames, joints = translations.shape[0], translations.shape[1]
    positions = np.empty((frames, joints, 3))
    world = np.empty((frames, joints, 4))
    for f in range(frames):
        for j in range(joints):
            x, y, z, w = rotations[f, j, 0], rotations[f, j, 1], rotations[f, j, 2], rotations[f, j, 3]
            norm = np.sqrt(x * x + y * y + z * z + w * w)
            x, y, z, w = x / norm, y / norm, z / norm, w / norm
            tx, ty, tz = translations[f, j, 0], translations[f, j, 1], translations[f, j, 2]
            p = parents[j]
            if p >= 0:
                px, py, pz, pw = world[f, p, 0], world[f, p, 1], world[f, p, 2], world[f, p, 3]
                # The offset turned by the parent: t + 2 w (u x t) + 2 u x (u x t), u the vector part.
                cx, cy, cz = py * tz - pz * ty, pz * tx - px * tz, px * ty - py * tx
                tx, ty, tz = (tx + 2 * (pw * cx + py * cz - pz * cy), ty + 2 * (pw * cy + pz * cx - px * cz),
                              tz + 2 * (pw * cz + px * cy - py * cx))
                tx, ty, tz = tx + positions[f, p, 0], ty + positions[f, p, 1], tz + positions[f, p, 2]
                x, y, z, w = (pw * x + px * w + py * z - pz * y, pw * y - px * z + py * w + pz * x,
                              pw * z + px * y - py * x + pz * w, pw * w - px * x - py * y - pz * z)
            positions[f, j, 0], positions[f, j, 1], positions[f, j, 2] = tx, ty, tz
            world[f, j, 0], world[f, j, 1], world[f, j, 2], world[f, j, 3] = x, y, z, w
    return positions, world
