"""Move a motion onto another skeleton: world bone directions carried across, frame by frame.

For every paired bone (:mod:`~dualmotion.retarget.pairing`) the target
joint's world rotation is the source joint's turn from its rest, applied to
the target's rest posed like the source's (:func:`~dualmotion.retarget.rest.reconcile`),
then nudged by the smallest rotation that points the target bone exactly
along the source bone (the chord, along the spine). So every paired bone
points as the source's does in every frame, whatever the two rests (T-pose
or A-pose, bones along X or along Y, two spine joints or five), and turns
about itself as the source's does. The root's path is scaled by the ratio
of leg lengths (hip -> knee -> ankle) about its first position and the
floor; feet in contact stay on the floor (:mod:`~dualmotion.retarget.feet`).
Joints no role covers keep their rest rotation, and the output skeleton is
the target's, names, hierarchy and offsets.

>>> motion = compose(db, Design("05_01@0"))                              # doctest: +SKIP
>>> on_rig = retarget(motion, read_bvh("character.bvh"))                # doctest: +SKIP
>>> write_bvh(on_rig, "walk-on-my-character.bvh")                       # doctest: +SKIP
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.errors import MotionFileError, ProfileError
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import SkeletonProfile, detect_profile
from dualmotion.retarget.feet import contact_lift, foot_heights
from dualmotion.retarget.pairing import Bone, pair_bones, source_points
from dualmotion.retarget.rest import Rest, bone_vector, reconcile, rest_pose, swing


def retarget(motion: Motion, target: Motion, target_mapping: dict[str, str] | None = None,
             source_mapping: dict[str, str] | None = None, rest: str = "auto", floor: float = 0.0) -> Motion:
    """``motion`` moved onto the skeleton of ``target`` (a motion read from the target's BVH; its
    offsets or its first frame are its rest: ``rest`` as in :func:`~dualmotion.retarget.rest.rest_pose`).

    ``target_mapping`` / ``source_mapping`` (role -> joint name) give roles detection cannot find;
    ``floor`` is the height of ``motion``'s floor. Raises ProfileError naming the skeleton whose
    roles are missing.
    """
    if not motion.n_frames:
        raise MotionFileError(motion.name or "the motion", None, "has no frames to retarget")
    source_profile = _profile(motion, source_mapping, "the motion", "--source-map")
    target_profile = _profile(target, target_mapping, "the target skeleton", "--map")
    source_rest = rest_pose(motion, source_profile)
    target_rest = rest_pose(target, target_profile, rest)
    bones = pair_bones(source_profile, source_rest.positions, target_profile, target_rest.positions)
    positions, world = forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)
    posed = reconcile(target_rest, target_profile, bones, source_rest, source_profile)
    rotations = _local(_world(positions, world, bones, source_rest, target_rest, posed), target_profile, target_rest)
    scale = _leg_length(target_rest, target_profile) / _leg_length(source_rest, source_profile)
    path = _scaled_path(positions[:, source_profile.root], scale, floor)
    translations = np.repeat(target_rest.translations[None], motion.n_frames, axis=0)
    _carry(translations, target_rest, target_profile, path)
    moved = Motion(target.skeleton, motion.fps, translations, rotations, motion.name)
    lift = contact_lift(foot_heights(positions, source_profile, floor),
                        foot_heights(moved.global_positions(), target_profile, floor))
    _carry(translations, target_rest, target_profile, path + np.outer(lift, [0.0, 1.0, 0.0]))
    return moved


def _profile(motion: Motion, mapping: dict[str, str] | None, what: str, option: str) -> SkeletonProfile:
    try:
        return detect_profile(motion.skeleton, mapping)
    except ProfileError as error:
        name = f" {motion.name!r}" if motion.name else ""
        raise ProfileError(f"{what}{name}: {str(error).replace('--mapping FILE', f'{option} FILE')}") from None


def _world(positions: np.ndarray, world: np.ndarray, bones: list[Bone], source_rest: Rest,
           target_rest: Rest, posed: Rotation) -> dict[int, Rotation]:
    """World rotations ``(F)`` of every paired target joint: the source's turn since rest applied to the
    posed rest, then pointed exactly along the source bone."""
    chosen = {}
    for bone in bones:
        turn = Rotation.from_quat(world[:, bone.twist]) * source_rest.world[bone.twist].inv()
        rotation = turn * posed[bone.joint]
        if bone.end >= 0:
            wanted = source_points(positions, bone.source[1]) - source_points(positions, bone.source[0])
            rotation = swing(rotation.apply(bone_vector(target_rest, bone)), wanted) * rotation
        chosen[bone.joint] = rotation
    return chosen


def _local(chosen: dict[int, Rotation], profile: SkeletonProfile, rest: Rest) -> np.ndarray:
    """Local rotations ``(F, J, 4)``: the chosen world rotations, every other joint its rest rotation."""
    parents = profile.skeleton.parents
    frames = len(next(iter(chosen.values())))
    local = np.empty((frames, len(parents), 4))
    world: list[Rotation] = []
    for k, parent in enumerate(parents):
        if k in chosen:
            rotation = chosen[k]
            local[:, k] = (rotation if parent < 0 else world[parent].inv() * rotation).as_quat()
        else:
            rotation = Rotation.from_quat(np.tile(rest.rotations[k], (frames, 1)))
            if parent >= 0:
                rotation = world[parent] * rotation
            local[:, k] = rest.rotations[k]
        world.append(rotation)
    return local


def _leg_length(rest: Rest, profile: SkeletonProfile) -> float:
    """Mean over both legs of hip -> knee -> ankle at rest."""
    p = rest.positions
    return float(np.mean([np.linalg.norm(p[profile.joint(f"{side}_knee")] - p[profile.joint(f"{side}_hip")])
                          + np.linalg.norm(p[profile.joint(f"{side}_ankle")] - p[profile.joint(f"{side}_knee")])
                          for side in ("left", "right")]))


def _scaled_path(root: np.ndarray, scale: float, floor: float) -> np.ndarray:
    """The root's world path ``(F, 3)`` scaled by ``scale`` about its first ground position and the floor."""
    origin = np.array([root[0, 0], floor, root[0, 2]])
    return origin + scale * (root - origin)


def _carry(translations: np.ndarray, rest: Rest, profile: SkeletonProfile, path: np.ndarray) -> None:
    """Put the target's root on ``path (F, 3)``: moving the root itself when it has position channels (Bandai
    Namco's Hips), else the top joint (the iClone rig's RL_BoneRoot), whose joints down to the root keep
    their rest."""
    skeleton = profile.skeleton
    carrier = profile.root if skeleton.has_positions(profile.root) else 0
    top = path - (rest.positions[profile.root] - rest.positions[carrier])
    parent = skeleton.parents[carrier]
    translations[:, carrier] = top if parent < 0 else rest.world[parent].inv().apply(top - rest.positions[parent])
