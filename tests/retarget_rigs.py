"""Target skeletons for retargeting tests, made from real files by renaming joints (and re-posing rests).

- :func:`mixamo`: the CMU BVH conversion's skeleton (``cmu-bvh/01_01``) with Mixamo's names
  (``mixamorig:Hips``, ``mixamorig:Spine``, ...) and its arms' rest turned 45° down: an A-pose
  where the source has a T-pose, so the rests must really be reconciled.
- :func:`unreal`: the Bandai Namco skeleton with the Unreal mannequin's names (``root``,
  ``pelvis``, ``spine_01``, ``clavicle_l``, ``ball_r``, ...), bones along their local X.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from dualmotion.io import read_motion
from dualmotion.motion.motion import Motion

MIXAMO = {"LowerBack": "Spine", "Spine": "Spine1", "Spine1": "Spine2", "Neck1": "Neck1",
          "LThumb": "LeftHandThumb1", "RThumb": "RightHandThumb1",
          "LeftFingerBase": "LeftHandMiddle1", "RightFingerBase": "RightHandMiddle1"}
UNREAL = {"joint_Root": "root", "Hips": "pelvis", "Spine": "spine_01", "Chest": "spine_02", "Neck": "neck_01",
          "Head": "head", **{f"{bandai}_{side}": f"{unreal}_{side.lower()}" for side in "LR" for bandai, unreal in (
              ("Shoulder", "clavicle"), ("UpperArm", "upperarm"), ("LowerArm", "lowerarm"), ("Hand", "hand"),
              ("UpperLeg", "thigh"), ("LowerLeg", "calf"), ("Foot", "foot"), ("Toes", "ball"))}}
A_POSE_DEG = 45.0


def mixamo(mocap: Path) -> Motion:
    """A Mixamo-named rig in an A-pose at rest (its frames are the file's, for a skeleton only)."""
    motion = read_motion(mocap / "cmu-bvh/01_01.bvh.gz").window(0, 2)
    skeleton = motion.skeleton
    offsets = skeleton.offsets.copy()
    end_sites = dict(skeleton.end_sites)
    for arm, sign in (("LeftArm", -1.0), ("RightArm", 1.0)):
        down = Rotation.from_euler("z", sign * A_POSE_DEG, degrees=True)  # +X (left) or -X (right) toward -Y
        below = skeleton.descendants(skeleton.index(arm))[1:]
        offsets[below] = down.apply(offsets[below])
        for j in [skeleton.index(arm)] + below:
            if j in end_sites:
                end_sites[j] = down.apply(end_sites[j])
    names = tuple("mixamorig:" + MIXAMO.get(n, n) for n in skeleton.names)
    skeleton = replace(skeleton, names=names, offsets=offsets, end_sites=end_sites)
    translations = np.repeat(offsets[None], motion.n_frames, axis=0)
    translations[:, 0] = motion.root_positions
    return Motion(skeleton, motion.fps, translations, motion.rotations, "mixamo-a-pose")


def unreal(mocap: Path) -> Motion:
    """The Bandai Namco walk with Unreal mannequin names."""
    motion = read_motion(mocap / "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz")
    skeleton = replace(motion.skeleton, names=tuple(UNREAL.get(n, n) for n in motion.skeleton.names))
    return Motion(skeleton, motion.fps, motion.translations, motion.rotations, "unreal-names")
