"""A motion: a skeleton animated at a frame rate.

Data-oriented: one array of local translations and one of local rotations,
frames first. Rotations are unit quaternions in scipy's ``(x, y, z, w)``
order so that ``Rotation.from_quat(motion.rotations[:, j])`` is a joint's
rotation over time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.skeleton import Skeleton


@dataclass(eq=False)
class Motion:
    """``F`` frames of a skeleton.

    ``translations[f, j]`` is joint ``j``'s translation from its parent: the
    rest offset, or the position channels where the joint has them (the root
    always does). ``rotations[f, j]`` is its local rotation.

    >>> m = Motion.from_root(skeleton, fps=30, root_positions=p, rotations=q)  # doctest: +SKIP
    >>> m.global_positions().shape                                              # doctest: +SKIP
    (F, J, 3)
    """

    skeleton: Skeleton
    fps: float
    translations: np.ndarray  # (F, J, 3) metres
    rotations: np.ndarray  # (F, J, 4) quaternions (x, y, z, w)
    name: str = ""

    def __post_init__(self):
        f = self.translations.shape[0]
        j = len(self.skeleton)
        if self.translations.shape != (f, j, 3) or self.rotations.shape != (f, j, 4):
            raise ValueError(
                f"expected translations (F, {j}, 3) and rotations (F, {j}, 4), "
                f"got {self.translations.shape} and {self.rotations.shape}"
            )
        if not self.fps > 0:
            raise ValueError(f"frame rate must be positive, got {self.fps}")

    @classmethod
    def from_root(cls, skeleton: Skeleton, fps: float, root_positions: np.ndarray,
                  rotations: np.ndarray, name: str = "") -> Motion:
        """A motion whose only animated translation is the root's."""
        translations = np.repeat(skeleton.offsets[None], len(root_positions), axis=0)
        translations[:, 0] = root_positions
        return cls(skeleton, float(fps), translations, np.asarray(rotations, float), name)

    @property
    def n_frames(self) -> int:
        """Number of frames F."""
        return self.translations.shape[0]

    @property
    def root_positions(self) -> np.ndarray:
        """Joint 0's local translations ``(F, 3)``: its world positions, the root having no parent."""
        return self.translations[:, 0]

    def window(self, start: int, stop: int) -> Motion:
        """Frames ``start`` to ``stop`` (exclusive), as a new motion sharing no arrays."""
        return Motion(self.skeleton, self.fps, self.translations[start:stop].copy(),
                      self.rotations[start:stop].copy(), self.name)

    def global_positions(self) -> np.ndarray:
        """World position of every joint on every frame, ``(F, J, 3)``."""
        return forward_kinematics(self.skeleton.parents, self.translations, self.rotations)[0]
