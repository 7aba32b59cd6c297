"""Centre of mass and body frame on real captures of every rig."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.io import read_motion
from dualmotion.motion.body_frame import heading, to_body_frame, yaw_rotation
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import DE_LEVA_1996, centre_of_mass, mass_weights
from dualmotion.motion.motion import Motion
from dualmotion.motion.profile import detect_profile

WALKS = ["cmu-asfamc/02_01.amc.gz", "cmu-bvh/02_01.bvh.gz", "iclone-cmu07/007_01.bvh.gz",
         "iclone-cmu07/007_02.bvh.gz", "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz"]


def analysed(path):
    motion = read_motion(path)
    profile = detect_profile(motion.skeleton)
    positions, world = forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)
    return motion, profile, positions, world


def test_de_leva_table_covers_the_whole_body():
    female = sum(v[2] for v in DE_LEVA_1996.values())
    male = sum(v[3] for v in DE_LEVA_1996.values())
    assert female == pytest.approx(100, abs=0.02) and male == pytest.approx(100, abs=0.02)


def test_weights_sum_to_one_and_give_the_centre_of_mass(mocap):
    motion, profile, positions, _ = analysed(mocap / WALKS[0])
    weights = mass_weights(profile)
    assert weights.sum() == pytest.approx(1.0) and np.all(weights >= 0)
    np.testing.assert_allclose(centre_of_mass(positions, profile), positions.transpose(0, 2, 1) @ weights)
    assert centre_of_mass(positions[0], profile).shape == (3,)


@pytest.mark.parametrize("walk", WALKS)
def test_centre_of_mass_sits_in_the_pelvis_between_feet_and_head(mocap, walk):
    motion, profile, positions, world = analysed(mocap / walk)
    com = centre_of_mass(positions, profile)
    lowest_foot = positions[:, [profile.left_toe, profile.right_toe, profile.left_ankle, profile.right_ankle], 1].min(1)
    head = positions[:, profile.head, 1]
    height = (com[:, 1] - lowest_foot) / (head - lowest_foot)
    # About 55 % of stature, a little more of the height to the head joint.
    assert np.all((0.55 < height) & (height < 0.72)), (height.min(), height.max())
    hips = (positions[:, profile.left_hip] + positions[:, profile.right_hip]) / 2
    assert np.linalg.norm(com - hips, axis=1).max() < 0.15
    # Fixed to the pelvis up to what the arms and legs do: within a few centimetres.
    in_root = Rotation.from_quat(world[:, profile.root]).inv().apply(com - positions[:, profile.root])
    assert in_root.std(axis=0).max() < 0.03


def test_standing_rest_pose_has_its_centre_of_mass_over_the_hips(mocap):
    motion = read_motion(mocap / WALKS[0])
    skeleton = motion.skeleton
    rest = Motion.from_root(skeleton, 30, np.zeros((1, 3)), np.tile([0.0, 0, 0, 1], (1, len(skeleton), 1)))
    positions = rest.global_positions()
    profile = detect_profile(skeleton)
    com = centre_of_mass(positions, profile)[0]
    hips = (positions[0, profile.left_hip] + positions[0, profile.right_hip]) / 2
    assert np.hypot(*(com - hips)[[0, 2]]) < 0.03
    assert 0.0 < com[1] - hips[1] < 0.15


@pytest.mark.parametrize("walk", WALKS)
def test_heading_follows_the_direction_of_travel(mocap, walk):
    motion, profile, positions, world = analysed(mocap / walk)
    yaw = heading(world, profile)
    com = centre_of_mass(positions, profile)
    step = int(motion.fps / 4)  # a quarter second smooths the sway of each step
    travel = com[step:] - com[:-step]
    moving = np.hypot(travel[:, 0], travel[:, 2]) * motion.fps / step > 0.3
    direction = np.arctan2(travel[:, 0], travel[:, 2])
    off = np.degrees(np.abs(np.angle(np.exp(1j * (yaw[:-step] - direction)))))[moving]
    assert moving.mean() > 0.8 and np.mean(off < 30) > 0.9, np.median(off)


def test_heading_turns_with_the_character(mocap):
    motion, profile, _, _ = analysed(mocap / WALKS[0])
    turn = Rotation.from_euler("y", 70, degrees=True)
    turned = motion.rotations.copy()
    turned[:, 0] = (turn * Rotation.from_quat(motion.rotations[:, 0])).as_quat()
    s = motion.skeleton
    before = heading(forward_kinematics(s.parents, motion.translations, motion.rotations)[1], profile)
    after = heading(forward_kinematics(s.parents, motion.translations, turned)[1], profile)
    np.testing.assert_allclose(np.angle(np.exp(1j * (after - before))), np.radians(70), atol=1e-9)


def test_body_frame_faces_plus_z_with_the_left_hand_on_plus_x(mocap):
    for walk in WALKS:
        motion, profile, positions, world = analysed(mocap / walk)
        com = centre_of_mass(positions, profile)
        yaw = heading(world, profile)
        left = to_body_frame(positions[:, profile.left_hand], com, yaw)
        right = to_body_frame(positions[:, profile.right_hand], com, yaw)
        head = to_body_frame(positions[:, profile.head], com, yaw)
        assert np.all(left[:, 0] > 0.05) and np.all(right[:, 0] < -0.05), walk
        assert np.all(head[:, 1] > 0.3) and np.abs(head[:, [0, 2]]).max() < 0.2, walk


def test_to_body_frame_is_r_y_of_minus_yaw_about_the_centre_of_mass():
    rng = np.random.default_rng(0)
    points, com, yaw = rng.normal(size=(50, 3)), rng.normal(size=(50, 3)), rng.uniform(-np.pi, np.pi, 50)
    local = to_body_frame(points, com, yaw)
    c, s = np.cos(yaw), np.sin(yaw)
    d = points - com
    np.testing.assert_allclose(local, np.stack([c * d[:, 0] - s * d[:, 2], d[:, 1], s * d[:, 0] + c * d[:, 2]], 1),
                               atol=1e-12)
    np.testing.assert_allclose(yaw_rotation(np.array([np.pi / 2])).apply([0, 0, 1]), [[1, 0, 0]], atol=1e-12)
