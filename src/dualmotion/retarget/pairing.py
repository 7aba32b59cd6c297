"""Pair the bones of two skeletons by their profiles' roles.

A bone is a joint and the joint it points to along a chain: clavicle ->
shoulder -> elbow -> hand, hip -> knee -> ankle -> toe, and along the body's
axis root -> ... -> neck -> ... -> head. Arms and legs pair role for role.
The axis has as many joints as each rig likes (CMU's ASF has lowerback,
upperback, thorax, lowerneck, upperneck; Bandai Namco has Spine, Chest,
Neck), so its two sections, root to neck and neck to head, pair by arc
length at rest: a target bone covering a stretch of its section points like
the chord over the same stretch of the source's section. The root, the
head, the hands and the toes only turn as their source joint turns (the
root as the source's root: the hips face the same way), and so do bones
of no length.

>>> bones = pair_bones(source_profile, source_rest.positions, target_profile, target_rest.positions)  # doctest: +SKIP
>>> [(target.names[b.joint], source.names[b.twist]) for b in bones][:2]                             # doctest: +SKIP
[('Hips', 'root'), ('Spine', 'lowerback')]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dualmotion.errors import ProfileError
from dualmotion.motion.profile import ARM, LEG, SkeletonProfile

# Shorter than this (metres) a bone has no direction to carry.
MIN_LENGTH = 1e-4
AXIS = (("root", "neck"), ("neck", "head"))
LIMBS = tuple((f"{side}_{a}", f"{side}_{b}") for side in ("left", "right") for part in (ARM, LEG)
              for a, b in zip(part, part[1:]))
ENDS = ("head", "left_hand", "right_hand", "left_toe", "right_toe")


@dataclass(frozen=True)
class Bone:
    """Target ``joint`` points at target ``end`` as the source points from ``source[0]`` to ``source[1]``,
    each a source point ``(a, b, f)``: ``(1 - f)`` of joint ``a``'s position plus ``f`` of joint ``b``'s.
    ``end`` is -1 for a joint with no bone to point (an end, or a bone of no length): it only turns as
    source joint ``twist`` turns, which every bone follows for its turn about itself."""

    joint: int
    end: int
    source: tuple[tuple[int, int, float], tuple[int, int, float]]
    twist: int


def pair_bones(source: SkeletonProfile, source_rest: np.ndarray,
               target: SkeletonProfile, target_rest: np.ndarray) -> list[Bone]:
    """Every paired bone of ``target``, parents first, given both skeletons' rest positions ``(J, 3)``."""
    bones = []
    for lower, upper in AXIS:
        bones += _section(source, source_rest, target, target_rest, lower, upper)
    for a, b in LIMBS:
        s, t = source.joint(a), source.joint(b)
        bones.append(_bone(target, target_rest, target.joint(a), target.joint(b), ((s, s, 0.0), (t, t, 0.0)), s))
    for role in ENDS:
        bones.append(Bone(target.joint(role), -1, ((0, 0, 0.0), (0, 0, 0.0)), source.joint(role)))
    # The root turns the whole body as the source's root does, so the hips face as the source's:
    # pointed along the spine it would follow the lower back's bend instead (50° in a cartwheel).
    root = next(k for k, b in enumerate(bones) if b.joint == target.root)
    bones[root] = Bone(target.root, -1, bones[root].source, source.root)
    return sorted(bones, key=lambda b: b.joint)


def source_points(positions: np.ndarray, points) -> np.ndarray:
    """World positions ``(F, 3)`` of source points ``(a, b, f)`` in source ``positions (F, J, 3)``."""
    (a, b, f) = points
    return (1.0 - f) * positions[:, a] + f * positions[:, b]


def between(profile: SkeletonProfile, lower: str, upper: str) -> list[int]:
    """The joints from role ``lower`` up to role ``upper``, both included, lower first."""
    joint, top, path = profile.joint(upper), profile.joint(lower), []
    while joint != top:
        if joint < 0:
            raise ProfileError(f"{upper} is not below {lower}")
        path.append(joint)
        joint = int(profile.skeleton.parents[joint])
    return [top] + path[::-1]


def _section(source, source_rest, target, target_rest, lower, upper) -> list[Bone]:
    s_path, t_path = between(source, lower, upper), between(target, lower, upper)
    s_arc, t_arc = _arc(source_rest[s_path]), _arc(target_rest[t_path])
    bones = []
    for k in range(len(t_path) - 1):
        a, b = _point(s_path, s_arc, t_arc[k]), _point(s_path, s_arc, t_arc[k + 1])
        twist = _point(s_path, s_arc, (t_arc[k] + t_arc[k + 1]) / 2)[0]  # the joint moving that stretch
        bones.append(_bone(target, target_rest, t_path[k], t_path[k + 1], (a, b), twist))
    return bones


def _bone(target, target_rest, joint, end, source_points_, twist) -> Bone:
    if np.linalg.norm(target_rest[end] - target_rest[joint]) < MIN_LENGTH:
        end = -1
    return Bone(joint, end, source_points_, twist)


def _arc(points: np.ndarray) -> np.ndarray:
    """Cumulative length along ``points (N, 3)``, from 0 to 1 (evenly spaced if all coincide)."""
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    total = steps.sum()
    if total < MIN_LENGTH:
        return np.linspace(0.0, 1.0, len(points))
    return np.concatenate([[0.0], np.cumsum(steps) / total])


def _point(path: list[int], arc: np.ndarray, u: float) -> tuple[int, int, float]:
    """The point at arc length ``u`` on the polyline through ``path``, as ``(a, b, f)``."""
    m = int(np.clip(np.searchsorted(arc, u, side="right") - 1, 0, len(path) - 2))
    span = arc[m + 1] - arc[m]
    f = float(np.clip((u - arc[m]) / span, 0.0, 1.0)) if span > 0 else 0.0
    return (path[m], path[m + 1], f)
