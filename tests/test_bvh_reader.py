"""BVH reading: every shared file, the conventions, units, odd layouts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.io import bvh_unit_scale, parse_bvh, read_bvh
from dualmotion.io.textfile import read_text
from dualmotion.io.units import UNITS


def bvh_files(mocap: Path) -> list[Path]:
    files = [*mocap.glob("cmu-bvh/*.bvh*"), *mocap.glob("iclone-cmu07/*.bvh*"), *mocap.glob("bandai-namco/*/*.bvh*")]
    return sorted(files)


def test_every_shared_bvh_reads_in_metres(mocap):
    files = bvh_files(mocap)
    assert len(files) >= 300
    for path in files:
        motion = read_bvh(path)
        assert motion.n_frames > 0, path
        assert np.isfinite(motion.translations).all() and np.isfinite(motion.rotations).all(), path
        # Standing people: the first non-T-pose frame is 1-2.1 m tall, whatever the file's unit.
        positions = motion.global_positions()[-1]
        height = np.ptp(positions[:, 1])
        assert 0.9 < height < 2.1, (path, height)


def test_units_inferred_per_dataset(mocap):
    cmu = read_bvh(mocap / "cmu-bvh/02_01.bvh.gz")
    raw = parse_bvh(read_text(mocap / "cmu-bvh/02_01.bvh.gz"))
    assert bvh_unit_scale(raw.skeleton) == UNITS["cmu"]
    np.testing.assert_allclose(cmu.skeleton.offsets, raw.skeleton.offsets * UNITS["cmu"])
    bandai = next(iter(sorted(mocap.glob("bandai-namco/dataset-1/*.bvh*"))))
    assert bvh_unit_scale(parse_bvh(read_text(bandai)).skeleton) == UNITS["cm"]
    rig = mocap / "iclone-cmu07/002_03.bvh.gz"
    assert bvh_unit_scale(parse_bvh(read_text(rig)).skeleton) == UNITS["cm"]


def test_cmu_header_facts(mocap):
    motion = read_bvh(mocap / "cmu-bvh/02_01.bvh.gz")
    assert motion.fps == 120.0
    assert motion.n_frames == 343
    assert len(motion.skeleton) == 31
    assert motion.skeleton.names[0] == "Hips"
    assert motion.skeleton.rotation_order(1) == "ZYX"
    assert motion.name == "02_01"


SMALL = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
\tJOINT Spine
\t{
\t\tOFFSET 0 10 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 5 0
\t\t}
\t}
\tJOINT Leg
\t{
\t\tOFFSET 0 -10 0
\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation
\t}
}
MOTION
Frames: 2
Frame Time: 8.333333e-03
1 2 3 10 20 30 40 50 60 7 8 9 70 80 90
0 0 0 0 0 0 0 0 0 0 -10 0 0 0 0
"""


def test_mixed_orders_intrinsic_per_joint_and_positions_replace_offsets():
    motion = parse_bvh(SMALL, "small.bvh")
    s = motion.skeleton
    assert [s.rotation_order(j) for j in range(3)] == ["YXZ", "ZXY", "XYZ"]
    assert motion.fps == 120.0
    expected = Rotation.from_euler("YXZ", [10, 20, 30], degrees=True).as_quat()
    np.testing.assert_allclose(np.abs(motion.rotations[0, 0] @ expected), 1.0)
    # Intrinsic, not extrinsic: the same angles read extrinsically differ.
    extrinsic = Rotation.from_euler("yxz", [10, 20, 30], degrees=True).as_quat()
    assert abs(motion.rotations[0, 0] @ extrinsic) < 0.999
    np.testing.assert_allclose(motion.translations[0, 0], [1, 2, 3])
    np.testing.assert_allclose(motion.translations[0, 1], [0, 10, 0])  # OFFSET: no position channels
    np.testing.assert_allclose(motion.translations[0, 2], [7, 8, 9])  # position channels replace OFFSET
    np.testing.assert_allclose(s.end_sites[1], [0, 5, 0])
    np.testing.assert_allclose(motion.global_positions()[1, 1], [0, 10, 0])


def test_crlf_tabs_and_float_forms_read_the_same():
    plain = parse_bvh(SMALL, "a.bvh")
    crlf = parse_bvh(SMALL.replace("\n", "\r\n").replace("\t", "  ").replace("8.333333e-03", "0.0083333"), "b.bvh")
    np.testing.assert_array_equal(plain.rotations, crlf.rotations)
    assert plain.fps == crlf.fps == 120.0


@pytest.mark.parametrize("frames", [0, 1])
def test_zero_or_one_frame(frames):
    header, frame_lines = SMALL.split("Frame Time: 8.333333e-03\n")
    text = header.replace("Frames: 2", f"Frames: {frames}") + "Frame Time: 0.0333\n"
    text += "".join(frame_lines.splitlines(keepends=True)[:frames])
    motion = parse_bvh(text, "short.bvh")
    assert motion.n_frames == frames
    assert motion.global_positions().shape == (frames, 3, 3)
