"""Forward kinematics over all frames at once.

One pass over the joints in parent-before-child order; each step is
vectorised over frames, so the cost is ``J`` scipy calls, not ``F × J``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def forward_kinematics(parents: np.ndarray, translations: np.ndarray,
                       rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions ``(F, J, 3)`` and world rotations ``(F, J, 4)``.

    ``translations`` ``(F, J, 3)`` are local (from the parent, in the parent's
    frame); ``rotations`` ``(F, J, 4)`` are local quaternions ``(x, y, z, w)``.

    >>> positions, world = forward_kinematics(m.skeleton.parents, m.translations, m.rotations)  # doctest: +SKIP
    >>> positions[:, m.skeleton.index("LeftHand")]  # the left hand's world path              # doctest: +SKIP
    """
    f, j = translations.shape[:2]
    positions = np.empty((f, j, 3))
    world = np.empty((f, j, 4))
    world_rot: list[Rotation] = []
    for k in range(j):
        local = Rotation.from_quat(rotations[:, k]) if f else Rotation.identity(0)
        p = parents[k]
        if p < 0:
            rot = local
            positions[:, k] = translations[:, k]
        else:
            parent_rot = world_rot[p]
            rot = parent_rot * local
            positions[:, k] = positions[:, p] + parent_rot.apply(translations[:, k]) if f else 0.0
        world_rot.append(rot)
        if f:
            world[:, k] = rot.as_quat()
    return positions, world
