"""Skeleton profiles: detected on every rig in the shared data, mappings for the rest."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dualmotion.errors import ProfileError
from dualmotion.io import read_asf, read_bvh
from dualmotion.motion.profile import ROLES, detect_profile, read_mapping
from dualmotion.motion.skeleton import Skeleton

EXAMPLE_MAPPING = Path(__file__).resolve().parents[1] / "src/dualmotion/motion/profiles/cmu-asf.json"

# What a person reading each rig's names would pick, role by role.
EXPECTED = {
    "cmu-asf": ("root", "lowerneck", "head", "lclavicle", "lhumerus", "lradius", "lwrist",
                "rclavicle", "rhumerus", "rradius", "rwrist", "lfemur", "ltibia", "lfoot", "ltoes",
                "rfemur", "rtibia", "rfoot", "rtoes"),
    "motionbuilder": ("Hips", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                      "RightShoulder", "RightArm", "RightForeArm", "RightHand", "LeftUpLeg", "LeftLeg",
                      "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"),
    "3dsmax": ("Hips", "lowerneck", "Head", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist",
               "RightCollar", "RightShoulder", "RightElbow", "RightWrist", "LeftHip", "LeftKnee",
               "LeftAnkle", "LeftToe", "RightHip", "RightKnee", "RightAnkle", "RightToe"),
    "bandai-namco": ("Hips", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
                     "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L",
                     "Foot_L", "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"),
    "iclone": tuple("CC_Base_" + n for n in (
        "Hip", "NeckTwist01", "Head", "L_Clavicle", "L_Upperarm", "L_Forearm", "L_Hand",
        "R_Clavicle", "R_Upperarm", "R_Forearm", "R_Hand", "L_Thigh", "L_Calf", "L_Foot", "L_ToeBase",
        "R_Thigh", "R_Calf", "R_Foot", "R_ToeBase")),
}


def rig_files(mocap: Path) -> list[tuple[str, Path]]:
    """Every skeleton file of every rig we have (BVH files carry their skeleton)."""
    return ([("cmu-asf", p) for p in sorted((mocap / "cmu-asfamc").glob("*.asf"))]
            + [("3dsmax" if p.name.startswith("131_") else "motionbuilder", p)
               for p in sorted((mocap / "cmu-bvh").glob("*.bvh.gz"))]
            + [("iclone", p) for p in sorted((mocap / "iclone-cmu07").glob("*.bvh.gz"))]
            + [("bandai-namco", sorted((mocap / "bandai-namco" / d).glob("*.bvh.gz"))[0])
               for d in ("dataset-1", "dataset-2")])


def read_skeleton(path: Path) -> Skeleton:
    return read_asf(path).skeleton if path.suffix == ".asf" else read_bvh(path).skeleton


def renamed(skeleton: Skeleton) -> Skeleton:
    """The same hierarchy with names nobody could guess roles from."""
    return replace(skeleton, names=tuple(f"j{k}" for k in range(len(skeleton))))


def test_every_rig_in_the_shared_data_gets_its_profile(mocap):
    files = rig_files(mocap)
    assert len(files) == 13 + 7 + 4 + 2
    for rig, path in files:
        profile = detect_profile(read_skeleton(path))
        assert tuple(profile.names().values()) == EXPECTED[rig], path.name


def test_chains_are_the_joints_a_limb_replaces(mocap):
    asf = read_asf(mocap / "cmu-asfamc/02.asf").skeleton
    profile = detect_profile(asf)
    names = lambda limb: [asf.names[j] for j in profile.chain(limb)]
    assert names("head") == ["lowerneck", "upperneck", "head"]
    assert names("left_hand") == ["lclavicle", "lhumerus", "lradius", "lwrist", "lhand", "lfingers", "lthumb"]
    assert names("right_hand")[0] == "rclavicle" and len(names("right_hand")) == 7
    with pytest.raises(ProfileError, match="unknown limb 'tail'"):
        profile.chain("tail")


def test_game_rig_chains_carry_their_helper_bones(mocap):
    skeleton = read_bvh(mocap / "iclone-cmu07/007_01.bvh.gz").skeleton
    profile = detect_profile(skeleton)
    left = [skeleton.names[j] for j in profile.chain("left_hand")]
    assert "CC_Base_L_ForearmTwist01" in left and "CC_Base_L_Thumb3" in left
    assert "CC_Base_JawRoot" in [skeleton.names[j] for j in profile.chain("head")]


def test_unknown_skeleton_lists_every_missing_role_and_the_mapping_format(mocap):
    skeleton = renamed(read_bvh(mocap / "cmu-bvh/02_01.bvh.gz").skeleton)
    with pytest.raises(ProfileError) as error:
        detect_profile(skeleton)
    message = str(error.value)
    assert message.startswith("roles not found: " + ", ".join(ROLES))
    assert "JSON mapping file" in message and '"root": "Hips"' in message and "--mapping" in message


def test_a_mapping_file_profiles_an_unknown_skeleton(mocap, tmp_path):
    original = read_bvh(mocap / "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz").skeleton
    expected = detect_profile(original)
    skeleton = renamed(original)
    path = tmp_path / "rig.json"
    path.write_text(json.dumps({role: skeleton.names[expected.joint(role)] for role in ROLES}))
    profile = detect_profile(skeleton, read_mapping(path))
    assert [profile.joint(r) for r in ROLES] == [expected.joint(r) for r in ROLES]


def test_a_partial_mapping_overrides_only_its_roles(mocap):
    skeleton = read_asf(mocap / "cmu-asfamc/02.asf").skeleton
    profile = detect_profile(skeleton, {"left_hand": "lhand", "head": "upperneck"})
    assert profile.names()["left_hand"] == "lhand" and profile.names()["left_elbow"] == "lwrist"
    assert profile.names()["head"] == "upperneck" and profile.names()["right_hand"] == "rwrist"


def test_the_shipped_example_mapping_is_the_cmu_profile(mocap):
    skeleton = read_asf(mocap / "cmu-asfamc/02.asf").skeleton
    assert read_mapping(EXAMPLE_MAPPING) == detect_profile(skeleton).names()


@pytest.mark.parametrize("mapping, complaint", [
    ({"left_hand": "lpalm"}, "no such joints (left_hand: 'lpalm')"),
    ({"tail": "root"}, "unknown roles 'tail'"),
    ({"left_elbow": "lradius", "left_hand": "rwrist"}, "left_hand 'rwrist' is not below left_elbow 'lradius'"),
    ({"left_hand": "rwrist"}, "the left_hand and right_hand chains overlap"),
    ({"left_toe": "lfemur"}, "left_toe 'lfemur' is not below left_ankle 'lfoot'"),
    ({"neck": "thorax"}, "the head and left_hand chains overlap"),
])
def test_mappings_that_contradict_the_skeleton_are_refused(mocap, mapping, complaint):
    skeleton = read_asf(mocap / "cmu-asfamc/02.asf").skeleton
    with pytest.raises(ProfileError) as error:
        detect_profile(skeleton, mapping)
    assert complaint in str(error.value)


def test_unreadable_mapping_files_name_the_file_and_line(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text('{\n  "root": "Hips",\n  "neck" "Neck"\n}')
    with pytest.raises(ProfileError, match=r"broken.json:3: not JSON"):
        read_mapping(broken)
    listed = tmp_path / "list.json"
    listed.write_text('["Hips"]')
    with pytest.raises(ProfileError, match="a mapping is a JSON object from role to joint name"):
        read_mapping(listed)
    with pytest.raises(ProfileError, match="cannot read mapping file"):
        read_mapping(tmp_path / "absent.json")


def test_ambiguous_names_are_reported_not_guessed():
    names = ("Hips", "Spine", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHandA",
             "LeftHandB", "RightShoulder", "RightArm", "RightForeArm", "RightHand",
             "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe", "RightUpLeg", "RightLeg", "RightFoot", "RightToe")
    parents = np.array([-1, 0, 1, 2, 1, 4, 5, 6, 6, 1, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19])
    skeleton = Skeleton(names, parents, np.ones((len(names), 3)), (("Zrotation",),) * len(names))
    with pytest.raises(ProfileError, match=r"left_hand is ambiguous \(LeftHandA, LeftHandB\)"):
        detect_profile(skeleton)


def test_mixamo_and_unreal_names_are_detected(mocap):
    from retarget_rigs import mixamo, unreal
    assert detect_profile(mixamo(mocap).skeleton).names() == {
        role: "mixamorig:" + name for role, name in zip(ROLES, (
            "Hips", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder",
            "RightArm", "RightForeArm", "RightHand", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
            "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"))}
    assert tuple(detect_profile(unreal(mocap).skeleton).names().values()) == (
        "pelvis", "neck_01", "head", "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l", "clavicle_r", "upperarm_r",
        "lowerarm_r", "hand_r", "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r", "ball_r")
