"""Hand-written broken files (tests/malformed/): each fails with the file, the right line and what was expected."""

from __future__ import annotations

from pathlib import Path

import pytest

from dualmotion.errors import MotionFileError
from dualmotion.io import read_asf, read_motion

MALFORMED = Path(__file__).parent / "malformed"

# file, line the error must name, words the message must contain
CASES = [
    ("truncated.bvh", 30, "expected 12 values on a frame line, got 5"),
    ("truncated_hierarchy.bvh", 11, "file ends where '{' was expected"),
    ("wrong_channel_count.bvh", 5, "expected 6 channel names for joint 'Hips'"),
    ("text_for_number.bvh", 8, "expected a number for OFFSET of 'Spine', got 'ten'"),
    ("text_in_frame.bvh", 28, "expected a finite number as value 8, got 'two'"),
    ("short_frame_line.bvh", 28, "expected 12 values on a frame line, got 11"),
    ("long_frame_line.bvh", 28, "expected 12 values on a frame line, got 13"),
    ("unknown_keyword.bvh", 15, "unknown keyword 'JOINTT' (expected JOINT, End Site, OFFSET, CHANNELS or '}')"),
    ("missing_brace.bvh", 24, "missing '}' closing joint 'Hips' (opened at line 2) before MOTION"),
    ("too_few_frames.bvh", 30, "file ends after 3 of the 4 frames declared on line 26"),
    ("too_many_frames.bvh", 30, "more frame lines than the 2 declared on line 26"),
    ("nan_value.bvh", 29, "expected a finite number as value 5, got 'nan'"),
    ("tiny_unknown_bone.amc", 11, "unknown bone 'lknee': not in the ASF skeleton tiny.asf"),
    ("tiny_wrong_dof_count.amc", 10, "bone 'lfemur' has dof rx ry rz: expected 3 values, got 2"),
    ("tiny_text_for_number.amc", 7, "expected a number for bone 'head', got 'two'"),
    ("tiny_missing_bone.amc", 12, "frame 2 (line 8) has no line for bone 'ltibia'"),
]


@pytest.mark.parametrize("name, line, expected", CASES, ids=[c[0] for c in CASES])
def test_malformed_file_names_file_line_and_expectation(name, line, expected):
    with pytest.raises(MotionFileError) as caught:
        read_motion(MALFORMED / name)
    error = caught.value
    assert Path(error.path).name == name
    assert error.line == line, str(error)
    assert expected in error.message
    assert str(error) == f"{MALFORMED / name}:{line}: {error.message}"


def test_nan_in_a_frame_is_an_error_not_a_value():
    """Decision: NaN (or inf) in a frame is refused, naming the line; a motion never carries NaN."""
    with pytest.raises(MotionFileError, match=r"nan_value.bvh:29: "):
        read_motion(MALFORMED / "nan_value.bvh")


def test_asf_unknown_keyword():
    with pytest.raises(MotionFileError) as caught:
        read_asf(MALFORMED / "tiny_unknown_keyword.asf")
    assert caught.value.line == 26
    assert "unknown bone keyword 'lenght'" in caught.value.message


def test_the_good_tiny_skeleton_reads():
    """The malformed AMC files differ from a good one by one edit: the skeleton itself is fine."""
    asf = read_asf(MALFORMED / "tiny.asf")
    assert asf.skeleton.names == ("root", "lfemur", "ltibia", "head")


@pytest.mark.parametrize("content, message", [
    (b"", "file is empty"),
    (b"\x1f\x8b\x08\x00garbage", "corrupt gzip data"),
    (b"HIERARCHY\nROOT H\xe9ros\n", "not UTF-8 text"),
])
def test_files_that_are_not_text(tmp_path, content, message):
    path = tmp_path / "clip.bvh"
    path.write_bytes(content)
    with pytest.raises(MotionFileError, match=message):
        read_motion(path)


def test_missing_file_and_unknown_type(tmp_path):
    with pytest.raises(MotionFileError, match="nowhere.bvh: no such file"):
        read_motion(tmp_path / "nowhere.bvh")
    (tmp_path / "notes.txt").write_text("hello")
    with pytest.raises(MotionFileError, match="unknown motion file type"):
        read_motion(tmp_path / "notes.txt")


def test_declared_size_beyond_the_limit_is_refused_before_parsing(tmp_path):
    text = (MALFORMED / "truncated.bvh").read_text().replace("Frames: 3", "Frames: 9000000")
    (tmp_path / "huge.bvh").write_text(text)
    with pytest.raises(MotionFileError, match=r"huge.bvh:26: 9000000 frames x 12 values exceeds the limit"):
        read_motion(tmp_path / "huge.bvh")
