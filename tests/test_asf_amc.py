"""CMU ASF/AMC: every shared clip reads in metres, Y up, and agrees with the BVH conversions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.errors import MotionFileError
from dualmotion.io import read_amc, read_asf, read_bvh, read_motion
from dualmotion.io.textfile import read_text
from dualmotion.motion.kinematics import forward_kinematics


def test_every_clip_reads_in_metres_y_up(mocap):
    clips = sorted(mocap.glob("cmu-asfamc/*.amc.gz"))
    assert len(clips) == 245
    skeletons = {}
    for clip in clips:
        subject = clip.name.split("_")[0]
        asf = skeletons.setdefault(subject, read_asf(mocap / f"cmu-asfamc/{subject}.asf"))
        motion = read_amc(clip, asf)
        assert motion.n_frames > 0 and motion.fps == 120.0, clip
        assert np.isfinite(motion.translations).all() and np.isfinite(motion.rotations).all(), clip
        every_tenth = motion.skeleton.parents, motion.translations[::10], motion.rotations[::10]
        positions = forward_kinematics(*every_tenth)[0]
        # Someone of 1.5-1.9 m, arms up at most ~2.1 m, crouching or not at some point standing.
        tallest = np.ptp(positions[..., 1], axis=1).max()
        assert 1.2 < tallest < 2.2, (clip, tallest)
        head = asf.skeleton.index("head")
        assert np.median(positions[:, head, 1] - positions[:, 0, 1]) > 0.1, clip  # Y is up


def test_units_and_layout(mocap):
    asf = read_asf(mocap / "cmu-asfamc/02.asf")
    assert asf.length_scale == pytest.approx(0.0254 / 0.45)
    s = asf.skeleton
    assert len(s) == 31 and s.names[0] == "root"
    assert asf.dofs[0] == ("tx", "ty", "tz", "rx", "ry", "rz")
    assert asf.dofs[s.index("ltibia")] == ("rx",)
    assert s.channels[0] == ("Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation")
    assert all(c == ("Zrotation", "Yrotation", "Xrotation") for c in s.channels[1:])
    # lfemur starts where lhipjoint ends: direction x length x (1/0.45 inch).
    lhip = s.index("lhipjoint")
    np.testing.assert_allclose(s.offsets[s.index("lfemur")],
                               np.array([0.655637, -0.713449, 0.247245]) / np.linalg.norm([0.655637, -0.713449, 0.247245])
                               * 2.52691 * 0.0254 / 0.45, rtol=1e-5)
    assert lhip not in s.end_sites and s.index("ltoes") in s.end_sites


def test_matches_the_exact_conversion_of_01_01(mocap):
    """cmu-bvh/01_01 is a direct conversion (same units, T-pose frame 0): world orientations agree exactly."""
    amc = read_motion(mocap / "cmu-asfamc/01_01.amc.gz")
    bvh = read_bvh(mocap / "cmu-bvh/01_01.bvh.gz")
    assert bvh.n_frames == amc.n_frames + 1
    np.testing.assert_allclose(bvh.root_positions[1:], amc.root_positions, atol=1e-4)
    world_amc = forward_kinematics(amc.skeleton.parents, amc.translations, amc.rotations)[1]
    world_bvh = forward_kinematics(bvh.skeleton.parents, bvh.translations, bvh.rotations)[1][1:]
    for j in range(len(amc.skeleton)):  # joints correspond one to one, in the same order
        angle = (Rotation.from_quat(world_amc[:, j]).inv() * Rotation.from_quat(world_bvh[:, j])).magnitude()
        assert np.degrees(angle).max() < 1e-3, (amc.skeleton.names[j], bvh.skeleton.names[j])


def test_root_trajectory_of_02_01_matches_bvh_up_to_one_scale(mocap):
    amc = read_motion(mocap / "cmu-asfamc/02_01.amc.gz")
    bvh = read_bvh(mocap / "cmu-bvh/02_01.bvh.gz")
    # This conversion has no T-pose frame: its frame 0 is AMC frame 1 (root 11.077 vs 10.4194 units).
    assert bvh.n_frames == amc.n_frames
    a, b = amc.root_positions, bvh.root_positions
    scale = float((a * b).sum() / (a * a).sum())
    assert 1.06 < scale < 1.08
    assert np.abs(scale * a - b).max() < 0.02  # 2 cm over a 2.9 s walk of ~1.6 m
    # The limbs agree too: bone directions of thighs, shins and arms within a few degrees
    # (the conversion retargets onto slightly different rest bones).
    pa, pb = amc.global_positions(), bvh.global_positions()
    for ours, theirs, child_ours, child_theirs in [
        ("lfemur", "LeftUpLeg", "ltibia", "LeftLeg"), ("rfemur", "RightUpLeg", "rtibia", "RightLeg"),
        ("ltibia", "LeftLeg", "lfoot", "LeftFoot"), ("lhumerus", "LeftArm", "lradius", "LeftForeArm"),
        ("rhumerus", "RightArm", "rradius", "RightForeArm"), ("lowerneck", "Neck", "upperneck", "Neck1"),
    ]:
        da = pa[:, amc.skeleton.index(child_ours)] - pa[:, amc.skeleton.index(ours)]
        db = pb[:, bvh.skeleton.index(child_theirs)] - pb[:, bvh.skeleton.index(theirs)]
        cos = (da * db).sum(1) / np.linalg.norm(da, axis=1) / np.linalg.norm(db, axis=1)
        assert np.degrees(np.arccos(np.clip(cos, -1, 1))).mean() < 8, ours


def test_local_rotation_is_axis_conjugated_dof_rotation(mocap):
    """L = C·M·C⁻¹ with M the dofs applied in listed order, checked with scipy alone."""
    asf = read_asf(mocap / "cmu-asfamc/02.asf")
    motion = read_amc(mocap / "cmu-asfamc/02_01.amc.gz", asf)
    j = asf.skeleton.index("lfoot")  # axis -90 0 20 XYZ, dof rx rz
    line = next(t for t in read_text(mocap / "cmu-asfamc/02_01.amc.gz").split("\n") if t.startswith("lfoot"))
    rx, rz = map(float, line.split()[1:])
    c = Rotation.from_euler("xyz", [-90, 7.62852e-16, 20], degrees=True)
    m = Rotation.from_euler("xz", [rx, rz], degrees=True)
    expected = (c * m * c.inv()).as_quat()
    assert abs(np.dot(motion.rotations[0, j], expected)) == pytest.approx(1.0, abs=1e-12)



TINY_ASF = """# a two-bone arm in inches and radians
:version 1.10
:name tiny
:units
  mass 1.0
  length 1.0
  angle rad
:root
   order TX TY TZ RZ RY RX
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name upper
     direction 1 0 0
     length 10
     axis 0 0 1.5707963267948966 XYZ
     dof rx ry
     limits (-3.0 3.0)
            (-3.0 3.0)
  end
  begin
     id 2
     name lower
     direction 0 1 0
     length 5
     axis 0 0 0 XYZ
  end
:hierarchy
  begin
    root upper
    upper lower
  end
"""


def test_units_axis_and_dof_order_by_hand(tmp_path):
    (tmp_path / "tiny.asf").write_text(TINY_ASF)
    (tmp_path / "tiny_01.amc").write_text(":FULLY-SPECIFIED\n:RADIANS\n1\nroot 1 2 3 0 0 0\nupper 1.5707963267948966 0\n")
    motion = read_motion(tmp_path / "tiny_01.amc", fps=60)
    inch = 0.0254
    assert motion.fps == 60.0
    np.testing.assert_allclose(motion.skeleton.offsets[2], [10 * inch, 0, 0])
    np.testing.assert_allclose(motion.skeleton.end_sites[2], [0, 5 * inch, 0])
    # upper's axis frame is turned 90° about z, so its dof rx turns about world y:
    # lower (10 in along +x from the root) swings to -z.
    positions = motion.global_positions()[0]
    np.testing.assert_allclose(positions[0], np.array([1, 2, 3]) * inch, atol=1e-12)
    np.testing.assert_allclose(positions[2] - positions[0], [0, 0, -10 * inch], atol=1e-12)


def test_any_bone_order_per_frame_reads_the_same(mocap, tmp_path):
    text = read_text(mocap / "cmu-asfamc/02_01.amc.gz").split("\n")
    head = [t for t in text[:3]]
    frames = "\n".join(text[3:]).split("\n2\n")[0].split("\n")  # frame 1: number + 29 bone lines
    shuffled = head + [frames[0]] + frames[:0:-1]  # bones listed in reverse order
    (tmp_path / "02_01.amc").write_text("\n".join(shuffled) + "\n")
    asf = read_asf(mocap / "cmu-asfamc/02.asf")
    ours = read_amc(tmp_path / "02_01.amc", asf)
    reference = read_amc(mocap / "cmu-asfamc/02_01.amc.gz", asf).window(0, 1)
    np.testing.assert_allclose(ours.rotations, reference.rotations, atol=1e-12)
    np.testing.assert_allclose(ours.translations, reference.translations, atol=1e-12)


def test_read_motion_finds_the_subject_skeleton_or_says_which_is_missing(mocap, tmp_path):
    motion = read_motion(mocap / "cmu-asfamc/02_01.amc.gz")
    assert motion.name == "02_01" and len(motion.skeleton) == 31
    lonely = tmp_path / "77_01.amc"
    lonely.write_text("1\nroot 0 0 0 0 0 0\n")
    with pytest.raises(MotionFileError, match=r"77_01.amc: no skeleton for this AMC: expected .*77.asf"):
        read_motion(lonely)
    with pytest.raises(MotionFileError, match="--asf and --fps are for AMC"):
        read_motion(mocap / "cmu-bvh/02_01.bvh.gz", fps=30)
