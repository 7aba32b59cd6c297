"""Retargeting a CMU design onto other rigs: bones point as the source's, feet stay planted, the skeleton
is the target's.

Targets: the iClone ``CC_Base`` game rig (101 joints, Z-up root, twist bones), the Bandai Namco
skeleton (bones along local X, rest taken from its first frame), a Mixamo-named rig in an A-pose
and the Bandai Namco skeleton with Unreal mannequin names.
The written BVH is read back, so what is checked is what a user gets.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.compose import Design, compose
from dualmotion.errors import ProfileError
from dualmotion.io import read_bvh, read_motion, write_bvh
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.profile import detect_profile
from dualmotion.retarget import retarget
from dualmotion.retarget.feet import CONTACT, foot_heights
from dualmotion.retarget.pairing import pair_bones, source_points
from dualmotion.retarget.rest import rest_pose
from retarget_rigs import mixamo, unreal

MAX_ANGLE_DEG = 2.0
FOOT_TOLERANCE = 0.02  # metres from the floor
MAX_TURN_DEG = 3.0


def targets(mocap):
    return {"cc-base": read_motion(mocap / "iclone-cmu07/007_01.bvh.gz"),
            "bandai-namco": read_motion(mocap / "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz"),
            "mixamo": mixamo(mocap), "unreal": unreal(mocap)}


@pytest.fixture(scope="module")
def design(db):
    """A CMU walk with a boxing left arm."""
    return compose(db, Design("05_01@0", limbs={"left_hand": "14_02@10"}))


def bone_angles(source, result, target):
    """Degrees ``(F, bones)`` between each paired target bone and its source bone, and the bones' names."""
    source_profile, target_profile = detect_profile(source.skeleton), detect_profile(target.skeleton)
    bones = [b for b in pair_bones(source_profile, rest_pose(source, source_profile).positions,
                                   target_profile, rest_pose(target, target_profile).positions) if b.end >= 0]
    ours, theirs = result.global_positions(), source.global_positions()
    angles = []
    for b in bones:
        d_t = ours[:, b.end] - ours[:, b.joint]
        d_s = source_points(theirs, b.source[1]) - source_points(theirs, b.source[0])
        cosine = np.sum(d_t * d_s, axis=1) / (np.linalg.norm(d_t, axis=1) * np.linalg.norm(d_s, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cosine, -1, 1))))
    return np.stack(angles, axis=1), [target.skeleton.names[b.joint] for b in bones]


@pytest.mark.parametrize("rig", ["cc-base", "bandai-namco", "mixamo", "unreal"])
def test_a_design_on_another_rig_points_every_bone_as_the_source_and_keeps_its_feet(rig, design, mocap, tmp_path):
    target = targets(mocap)[rig]
    write_bvh(retarget(design, target), tmp_path / "out.bvh")
    result = read_bvh(tmp_path / "out.bvh")
    skeleton = result.skeleton
    assert skeleton.names == target.skeleton.names
    assert np.array_equal(skeleton.parents, target.skeleton.parents)
    assert np.allclose(skeleton.offsets, target.skeleton.offsets, atol=1e-6)
    assert result.n_frames == design.n_frames and result.fps == design.fps

    angles, names = bone_angles(design, result, target)
    assert len(names) >= 14, names  # arms and legs, three bones each, and the spine
    worst = angles.max(axis=0)
    source_feet = foot_heights(design.global_positions(), detect_profile(design.skeleton), 0.0)
    target_feet = foot_heights(result.global_positions(), detect_profile(skeleton), 0.0)
    contact = source_feet <= CONTACT
    print(f"{rig}: worst bone {worst.max():.1e}° ({names[worst.argmax()]}), feet in contact "
          f"{target_feet[contact].min():+.4f}..{target_feet[contact].max():+.4f} m over {contact.sum()} foot-frames")
    assert worst.max() <= MAX_ANGLE_DEG, dict(zip(names, worst.round(2)))
    assert contact.sum() > 20
    assert np.abs(target_feet[contact]).max() <= FOOT_TOLERANCE
    turn = (facing(result) - facing(design) + 180) % 360 - 180
    assert np.abs(turn).max() < MAX_TURN_DEG  # it faces where the source faces, whichever way its rest faced


def facing(motion):
    """Degrees about +Y the hips face on every frame (forward = cross(left hip - right hip, up))."""
    profile, positions = detect_profile(motion.skeleton), motion.global_positions()
    forward = np.cross(positions[:, profile.left_hip] - positions[:, profile.right_hip], [0.0, 1.0, 0.0])
    return np.degrees(np.arctan2(forward[:, 0], forward[:, 2]))


def test_a_target_without_roles_is_refused_naming_them_and_the_map_option(design, mocap):
    original = read_motion(mocap / "cmu-bvh/02_01.bvh.gz")
    target = replace(original, skeleton=replace(original.skeleton, names=tuple(f"j{k}" for k in range(31))))
    with pytest.raises(ProfileError) as error:
        retarget(design, target)
    message = str(error.value)
    assert message.startswith("the target skeleton") and "roles not found: root, neck, head" in message
    assert "--map FILE" in message


def test_a_map_file_names_the_roles_of_an_unknown_target(design, mocap):
    original = read_motion(mocap / "cmu-bvh/02_01.bvh.gz")
    names = detect_profile(original.skeleton).names()
    renamed = replace(original.skeleton, names=tuple(f"j{k}" for k in range(len(original.skeleton))))
    mapping = {role: renamed.names[original.skeleton.index(name)] for role, name in names.items()}
    target = replace(original, skeleton=renamed)
    assert np.allclose(retarget(design, target, mapping).global_positions(),
                       retarget(design, original).global_positions())


def test_onto_its_own_skeleton_every_paired_joint_turns_exactly_as_before(design):
    """Twist included: carried world rotations, not only directions. Joints no role covers (CMU's
    lhand, lfingers, lthumb) keep their rest instead."""
    result = retarget(design, design)
    ours = Rotation.from_quat(forward_kinematics(result.skeleton.parents, result.translations, result.rotations)[1]
                              .reshape(-1, 4))
    theirs = Rotation.from_quat(forward_kinematics(design.skeleton.parents, design.translations, design.rotations)[1]
                                .reshape(-1, 4))
    turned = np.degrees((ours.inv() * theirs).magnitude()).reshape(design.n_frames, -1).max(axis=0)
    unpaired = {"lhand", "lfingers", "lthumb", "rhand", "rfingers", "rthumb"}
    assert {name for name, angle in zip(design.skeleton.names, turned) if angle > 1e-6} == unpaired
    assert np.abs(result.global_positions() - design.global_positions()).max() < FOOT_TOLERANCE


def test_rests_and_pairs_of_real_rigs(design, mocap):
    """The offsets are the rest where they stand (CMU, Mixamo), else the first frame (the iClone rig's
    Z-up root, Bandai Namco's bones along X); limbs pair role for role, the spine by arc length."""
    source_profile = detect_profile(design.skeleton)
    source_rest = rest_pose(design, source_profile)
    kinds = {}
    for rig, target in targets(mocap).items():
        profile = detect_profile(target.skeleton)
        rest = rest_pose(target, profile)
        kinds[rig] = rest.kind
        bones = pair_bones(source_profile, source_rest.positions, profile, rest.positions)
        named = {target.skeleton.names[b.joint]: design.skeleton.names[b.twist] for b in bones}
        if rig == "bandai-namco":
            assert named == {"Hips": "root", "Spine": "upperback", "Chest": "thorax", "Neck": "lowerneck",
                             "Head": "head", **{f"{bandai}_{s}": f"{s.lower()}{cmu}" for s in "LR" for bandai, cmu in (
                                 ("Shoulder", "clavicle"), ("UpperArm", "humerus"), ("LowerArm", "radius"),
                                 ("Hand", "wrist"), ("UpperLeg", "femur"), ("LowerLeg", "tibia"), ("Foot", "foot"),
                                 ("Toes", "toes"))}}
    assert kinds == {"cc-base": "first frame", "bandai-namco": "first frame", "mixamo": "offsets",
                     "unreal": "first frame"}
    assert source_rest.kind == "offsets"
