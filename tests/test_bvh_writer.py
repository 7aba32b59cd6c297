"""BVH writing: read-back within 1e-4 m, an independent reader agrees, writes are atomic."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.errors import MotionFileError
from dualmotion.io import bvh_text, parse_bvh, read_bvh, read_motion, write_bvh
from dualmotion.io.bvh_writer import depth_first
from dualmotion.motion.motion import Motion
from dualmotion.motion.skeleton import Skeleton

with warnings.catch_warnings():
    warnings.simplefilter("ignore", PendingDeprecationWarning)  # bvhio's `import glm`, not ours to fix
    import bvhio

ROUND_TRIP = 1e-4  # metres, on every joint of every frame


def sources(mocap):
    """One of each layout: CMU ASF/AMC, CMU BVH, Bandai Namco (6 channels everywhere), the 101-joint CC_Base rig."""
    return {
        "asf-amc": mocap / "cmu-asfamc/02_01.amc.gz",
        "cmu-bvh": mocap / "cmu-bvh/05_06.bvh.gz",
        "bandai": sorted(mocap.glob("bandai-namco/dataset-2/*.bvh.gz"))[0],
        "cc-base": mocap / "iclone-cmu07/007_01.bvh.gz",
    }


def by_name(motion: Motion, names) -> np.ndarray:
    """World positions of ``motion`` with joints in the order of ``names``."""
    return motion.global_positions()[:, [motion.skeleton.index(n) for n in names]]


@pytest.mark.parametrize("kind", ["asf-amc", "cmu-bvh", "bandai", "cc-base"])
def test_round_trip_every_frame_within_a_tenth_of_a_millimetre(mocap, tmp_path, kind):
    motion = read_motion(sources(mocap)[kind])
    path = tmp_path / "out.bvh"
    write_bvh(motion, path)
    back = read_bvh(path)  # unit inference must recognise metres
    assert back.n_frames == motion.n_frames and back.fps == motion.fps
    assert back.skeleton.names == tuple(motion.skeleton.names[j] for j in depth_first(motion.skeleton))
    error = np.abs(by_name(back, motion.skeleton.names) - motion.global_positions()).max()
    assert error < ROUND_TRIP, error
    # The layout survives: same channels per joint.
    for name, channels in zip(motion.skeleton.names, motion.skeleton.channels):
        assert back.skeleton.channels[back.skeleton.index(name)] == channels


def test_bone_lengths_constant_over_frames(mocap):
    motion = read_motion(sources(mocap)["asf-amc"])
    positions = motion.global_positions()
    parents = motion.skeleton.parents
    bones = np.linalg.norm(positions[:, 1:] - positions[:, parents[1:]], axis=2)
    np.testing.assert_allclose(bones, np.broadcast_to(np.linalg.norm(motion.skeleton.offsets[1:], axis=1), bones.shape),
                               atol=1e-9)


@pytest.mark.parametrize("kind", ["asf-amc", "bandai", "cc-base"])
def test_an_independent_reader_sees_the_same_pose(mocap, tmp_path, kind):
    """bvhio (its own parser, glm float32 maths) reads what we write with the same joint positions."""
    motion = read_motion(sources(mocap)[kind]).window(0, 12)
    path = tmp_path / "out.bvh"
    write_bvh(motion, path)
    root = bvhio.readAsHierarchy(str(path))
    joints = {joint.Name: joint for joint, _, _ in root.layout()}
    ours = motion.global_positions()
    for frame in (0, 5, 11):
        root.loadPose(frame)
        theirs = np.array([list(joints[name].PositionWorld) for name in motion.skeleton.names])
        np.testing.assert_allclose(theirs, ours[frame], atol=1e-5)  # float32 over 2 m: ~1e-6


def test_motion_needing_more_channels_gets_them():
    """A joint that moves without position channels, or turns with one rotation channel, is not flattened."""
    skeleton = Skeleton(("hips", "knee", "foot"), np.array([-1, 0, 1]),
                        np.array([[0, 1, 0], [0, -0.5, 0], [0, -0.5, 0]]),
                        (("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"),
                         ("Xrotation",), ()))
    frames = 3
    rotations = Rotation.from_euler("ZXY", np.random.default_rng(1).uniform(-60, 60, (frames * 3, 3)),
                                    degrees=True).as_quat().reshape(frames, 3, 4)
    translations = np.repeat(skeleton.offsets[None], frames, 0)
    translations[:, 2] += [0.01, 0.02, 0.03]  # the foot slides along its bone
    motion = Motion(skeleton, 30.0, translations, rotations, "odd")
    back = parse_bvh(bvh_text(motion), "odd.bvh")
    assert back.skeleton.channels[1] == ("Xrotation", "Zrotation", "Yrotation")
    assert back.skeleton.has_positions(2)
    np.testing.assert_allclose(back.global_positions(), motion.global_positions(), atol=ROUND_TRIP)


def test_layout_kept_when_the_motion_fits_it():
    skeleton = Skeleton(("hips", "knee"), np.array([-1, 0]), np.array([[0, 1, 0], [0, -0.5, 0]]),
                        (("Xposition", "Yposition", "Zposition", "Yrotation"), ("Xrotation",)))
    angles = np.array([[10.0], [20.0], [30.0]])
    rotations = np.stack([Rotation.from_euler("y", angles, degrees=True).as_quat(),
                          Rotation.from_euler("x", -angles, degrees=True).as_quat()], axis=1)
    translations = np.repeat(skeleton.offsets[None], 3, 0)
    text = bvh_text(Motion(skeleton, 120.0, translations, rotations))
    assert "CHANNELS 4 Xposition Yposition Zposition Yrotation" in text
    assert "CHANNELS 1 Xrotation" in text
    assert text.splitlines()[-1] == "0.000000 1.000000 0.000000 30.000000 -30.000000"


def test_failed_write_leaves_the_old_file_and_no_debris(mocap, tmp_path, monkeypatch):
    motion = read_motion(sources(mocap)["cmu-bvh"]).window(0, 5)
    path = tmp_path / "clip.bvh"
    path.write_text("old contents")

    def full_disk(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", full_disk)
    with pytest.raises(MotionFileError, match="clip.bvh: cannot write: No space left on device"):
        write_bvh(motion, path)
    assert path.read_text() == "old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["clip.bvh"]


def test_unwritable_places_and_bad_motions_are_reported(tmp_path, mocap):
    motion = read_motion(sources(mocap)["cmu-bvh"]).window(0, 2)
    with pytest.raises(MotionFileError, match="cannot write here"):
        write_bvh(motion, tmp_path / "missing-dir" / "x.bvh")
    motion.rotations[1, 3] = np.nan
    with pytest.raises(MotionFileError, match="non-finite rotations \\(frame 1, joint"):
        write_bvh(motion, tmp_path / "x.bvh")
    assert not (tmp_path / "x.bvh").exists()


def test_gimbal_lock_angles_still_round_trip():
    """At 90° about the middle axis the Euler angles are not unique; the pose must still be."""
    skeleton = Skeleton(("hips", "spine", "head"), np.array([-1, 0, 1]),
                        np.array([[0, 1, 0], [0, 0.3, 0.1], [0.1, 0.3, 0]]),
                        (("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"),
                         ("Zrotation", "Yrotation", "Xrotation"), ("Yrotation", "Xrotation", "Zrotation")))
    euler = np.array([[[30, 90, 10], [-20, 90, 40], [5, -90, 60]], [[0, 90, 0], [45, -90, 45], [10, 90, -10]]])
    rotations = np.stack([Rotation.from_euler(skeleton.rotation_order(j), euler[:, j], degrees=True).as_quat()
                          for j in range(3)], axis=1)
    motion = Motion(skeleton, 30.0, np.repeat(skeleton.offsets[None], 2, 0), rotations)
    back = parse_bvh(bvh_text(motion), "locked.bvh")
    np.testing.assert_allclose(back.global_positions(), motion.global_positions(), atol=1e-6)
    np.testing.assert_allclose(np.abs((back.rotations * motion.rotations).sum(-1)), 1.0, atol=1e-9)
