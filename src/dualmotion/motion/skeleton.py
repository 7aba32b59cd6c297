"""A skeleton: joint names, a parent array and rest offsets.

Joints are stored parent-before-child (``parents[j] < j``, root first with
parent -1), so forward kinematics is one pass over the array. The BVH
channel layout of every joint is kept so that a motion read from BVH is
written back with the same channels, and CMU ASF skeletons get a layout
that says which rotations they animate.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")


@dataclass(frozen=True, eq=False)
class Skeleton:
    """Joint hierarchy in metres, Y up.

    >>> s = Skeleton(("Hips", "Spine"), np.array([-1, 0]),
    ...              np.array([[0, 0.9, 0], [0, 0.1, 0]]),
    ...              (("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"),
    ...               ("Zrotation", "Xrotation", "Yrotation")))
    >>> s.index("Spine"), s.rotation_order(1)
    (1, 'ZXY')
    """

    names: tuple[str, ...]
    parents: np.ndarray  # (J,) int, -1 for the root, parents[j] < j
    offsets: np.ndarray  # (J, 3) rest translation from the parent, metres
    channels: tuple[tuple[str, ...], ...]  # BVH channel names per joint
    end_sites: dict[int, np.ndarray] = field(default_factory=dict)  # joint -> End Site offset

    def __post_init__(self):
        n = len(self.names)
        if len(set(self.names)) != n:
            raise ValueError("joint names must be unique")
        if self.parents.shape != (n,) or self.offsets.shape != (n, 3) or len(self.channels) != n:
            raise ValueError("names, parents, offsets and channels must have one entry per joint")
        if n and (self.parents[0] != -1 or np.any(self.parents[1:] >= np.arange(1, n)) or np.any(self.parents[1:] < 0)):
            raise ValueError("joints must be ordered parent before child with a single root first")

    def __len__(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """Index of the joint called ``name`` (KeyError naming it if absent)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no joint named {name!r}") from None

    def children(self, joint: int) -> list[int]:
        """The joints whose parent is ``joint``, in skeleton order."""
        return [j for j in range(len(self)) if self.parents[j] == joint]

    def descendants(self, joint: int) -> list[int]:
        """``joint`` and every joint below it, in skeleton order."""
        inside = np.zeros(len(self), bool)
        inside[joint] = True
        for j in range(joint + 1, len(self)):
            inside[j] = inside[self.parents[j]]
        return [int(j) for j in np.flatnonzero(inside)]

    def has_positions(self, joint: int) -> bool:
        """True when the joint's BVH channels include positions (it may move off its offset)."""
        return any(c in POSITION_CHANNELS for c in self.channels[joint])

    def rotation_order(self, joint: int) -> str:
        """Intrinsic Euler order of the joint's rotation channels, e.g. ``'ZXY'``."""
        return "".join(c[0] for c in self.channels[joint] if c in ROTATION_CHANNELS)

    def same_topology(self, other: Skeleton) -> bool:
        """True when both skeletons have the same joint names and parents."""
        return self.names == other.names and np.array_equal(self.parents, other.parents)
