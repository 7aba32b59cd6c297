"""Readers under fuzzing: mutated real files read, or fail with MotionFileError at a line.

Every example starts from a real file of the shared mocap data, shortened to
a few frames so an example takes milliseconds, and breaks it one way. The
reader must then either return a sane motion or raise the library's own
:class:`~dualmotion.errors.MotionFileError` naming a line of the file: never
another exception, never a hang (each example runs under an alarm).
"""

from __future__ import annotations

import gzip
import os
import re
import signal
import tracemalloc
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dualmotion.errors import MotionFileError
from dualmotion.io import read_bvh
from dualmotion.io import textfile
from dualmotion.io.textfile import MAX_VALUES, read_text
from dualmotion.motion.motion import Motion

# CI replays the same examples every run; DUALMOTION_FUZZ=explore draws fresh
# random ones, ten times as many, to look for new failures locally.
EXPLORE = os.environ.get("DUALMOTION_FUZZ") == "explore"
FUZZ = settings(
    max_examples=2000 if EXPLORE else 200,
    derandomize=not EXPLORE,
    database=None,
    deadline=None,  # time is bounded by the alarm below, not by hypothesis's flaky deadline
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
SECONDS_PER_READ = 5
FRAMES_KEPT = 12
NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
NOT_FINITE = ["nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e999", "-1e400"]
NOT_NUMBERS = ["x", "1.2.3", "--1", "0x10", "1,5", "²", "½", "1e", "e5", "1.5\x00", "٣.٥x", "9" * 5000]


@contextmanager
def time_limit(seconds: float):
    """Raise TimeoutError in the main thread if the block runs longer than ``seconds``."""
    def expire(signum, frame):
        raise TimeoutError(f"still reading after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def shortened_bvh(text: str, frames: int) -> str:
    """A real BVH cut to its first ``frames`` frames (hierarchy untouched)."""
    head, _, body = text.partition("\nMOTION\n")
    lines = body.split("\n")
    time_at = next(n for n, line in enumerate(lines) if line.startswith("Frame Time"))
    return f"{head}\nMOTION\nFrames: {frames}\n{lines[time_at]}\n" + "\n".join(lines[time_at + 1: time_at + 1 + frames]) + "\n"


@pytest.fixture(scope="module")
def bvh_seeds(mocap) -> list[str]:
    """Three real layouts: CMU (31 joints, 3-channel joints), Bandai Namco (6 channels everywhere), a 101-joint game rig."""
    files = [
        mocap / "cmu-bvh/02_01.bvh.gz",
        sorted(mocap.glob("bandai-namco/dataset-1/*.bvh.gz"))[0],
        mocap / "iclone-cmu07/002_03.bvh.gz",
    ]
    return [shortened_bvh(read_text(f), FRAMES_KEPT) for f in files]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz") / "mutated.bvh"


def read_or_error(path: Path) -> Motion | MotionFileError:
    """What reading ``path`` gives: the motion or the library's error; anything else propagates."""
    with time_limit(SECONDS_PER_READ):
        try:
            return read_bvh(path)
        except MotionFileError as error:
            return error


def assert_read_or_located(path: Path, n_lines: int) -> Motion | MotionFileError:
    """Reading gives a sane motion, or a MotionFileError naming this file and one of its lines."""
    result = read_or_error(path)
    if isinstance(result, MotionFileError):
        assert result.path == str(path)
        assert result.line is not None, f"no line number in: {result}"
        assert 1 <= result.line <= n_lines + 1, result
    else:
        assert np.isfinite(result.translations).all() and np.isfinite(result.rotations).all()
        assert np.isfinite(result.fps) and result.fps > 0
    return result


def numbers_at(lines: list[str]) -> list[tuple[int, int]]:
    """(line index, token index) of every numeric token: header counts, offsets and frame values."""
    spots = []
    for n, line in enumerate(lines):
        for k, token in enumerate(line.split()):
            if NUMBER.match(token):
                spots.append((n, k))
    return spots


def with_token(line: str, k: int, token: str) -> str:
    parts = line.split()
    parts[k] = token
    return " ".join(parts)


@st.composite
def mutations(draw, seeds: list[str]) -> tuple[str, str]:
    """(kind, mutated text) for one way of breaking one of the seed files."""
    lines = draw(st.sampled_from(seeds)).split("\n")
    kind = draw(st.sampled_from(["truncate", "delete", "duplicate", "swap", "splice"]))
    n = draw(st.integers(0, len(lines) - 1))
    if kind == "truncate":
        text = "\n".join(lines)
        return kind, text[: draw(st.integers(0, len(text)))]
    if kind == "delete":
        count = draw(st.integers(1, 3))
        return kind, "\n".join(lines[:n] + lines[n + count:])
    if kind == "duplicate":
        return kind, "\n".join(lines[: n + 1] + lines[n:])
    if kind == "swap":
        m = draw(st.integers(0, len(lines) - 1))
        lines[n], lines[m] = lines[m], lines[n]
        return kind, "\n".join(lines)
    # Splice in anything: random text, keywords and braces out of place.
    junk = draw(st.one_of(st.text(max_size=20), st.sampled_from(["{", "}", "JOINT x", "End Site", "MOTION", "ROOT r", "CHANNELS 3"])))
    lines.insert(n, junk)
    return kind, "\n".join(lines)


def test_shortened_seeds_read(bvh_seeds, scratch):
    # The fuzzing only means something if the unbroken seeds read.
    for text in bvh_seeds:
        scratch.write_text(text)
        motion = read_bvh(scratch)
        assert motion.n_frames == FRAMES_KEPT


@FUZZ
@given(data=st.data())
def test_bvh_structural_mutations_read_or_fail_at_a_line(bvh_seeds, scratch, data):
    kind, text = data.draw(mutations(bvh_seeds), label="mutation")
    scratch.write_text(text)
    if text.strip():
        assert_read_or_located(scratch, text.count("\n") + 1)
    else:
        with pytest.raises(MotionFileError, match="empty"):
            read_bvh(scratch)


@FUZZ
@given(data=st.data())
def test_bvh_bad_number_fails_on_its_line(bvh_seeds, scratch, data):
    # Any number (offset, channel count, frame count, frame time, frame value)
    # replaced by text or by a non-finite value must be reported on its own line.
    lines = data.draw(st.sampled_from(bvh_seeds)).split("\n")
    n, k = data.draw(st.sampled_from(numbers_at(lines)), label="spot")
    bad = data.draw(st.sampled_from(NOT_NUMBERS + NOT_FINITE), label="token")
    lines[n] = with_token(lines[n], k, bad)
    scratch.write_text("\n".join(lines))
    result = read_or_error(scratch)
    assert isinstance(result, MotionFileError), f"read {bad!r} at line {n + 1} without complaint"
    assert result.line == n + 1, result


@FUZZ
@given(data=st.data())
def test_bvh_wrong_channel_count_is_refused(bvh_seeds, scratch, data):
    lines = data.draw(st.sampled_from(bvh_seeds)).split("\n")
    spots = [n for n, line in enumerate(lines) if line.split()[:1] == ["CHANNELS"]]
    n = data.draw(st.sampled_from(spots), label="line")
    old = int(lines[n].split()[1])
    new = data.draw(st.integers(0, 12).filter(lambda c: c != old), label="count")
    lines[n] = with_token(lines[n], 1, str(new))
    scratch.write_text("\n".join(lines))
    result = read_or_error(scratch)
    assert isinstance(result, MotionFileError)
    assert result.line is not None and n + 1 <= result.line, result


@FUZZ
@given(data=st.data())
def test_bvh_bytes_that_are_not_utf8_name_their_line(bvh_seeds, scratch, data):
    raw = data.draw(st.sampled_from(bvh_seeds)).encode()
    at = data.draw(st.integers(0, len(raw)), label="offset")
    bad = data.draw(st.sampled_from([b"\xff", b"\xc3", b"\xe2\x82", b"\x80\x80", b"\xfe\xff"]), label="bytes")
    scratch.write_bytes(raw[:at] + bad + raw[at:])
    result = read_or_error(scratch)
    assert isinstance(result, MotionFileError)
    assert result.line == raw.count(b"\n", 0, at) + 1, result
    assert "UTF-8" in result.message


@FUZZ
@given(data=st.data())
def test_bvh_corrupt_gzip_is_refused_or_read(bvh_seeds, scratch, data):
    packed = bytearray(gzip.compress(data.draw(st.sampled_from(bvh_seeds)).encode(), mtime=0))
    kind = data.draw(st.sampled_from(["flip", "truncate", "zero-run"]), label="kind")
    at = data.draw(st.integers(2, len(packed) - 1), label="offset")  # keep the magic: a gzip file it claims to be
    if kind == "flip":
        packed[at] ^= data.draw(st.integers(1, 255), label="mask")
    elif kind == "truncate":
        del packed[at:]
    else:
        packed[at: at + 64] = bytes(len(packed[at: at + 64]))
    scratch.write_bytes(bytes(packed))
    with time_limit(SECONDS_PER_READ):
        try:
            motion = read_bvh(scratch)
        except MotionFileError as error:
            assert error.path == str(scratch)
        else:  # a flip in the header's flags or OS byte can leave the data intact
            assert motion.n_frames == FRAMES_KEPT


@pytest.mark.parametrize("frames", ["10000000", "1" + "0" * 12, "1" + "0" * 30, "9" * 5000])
def test_bvh_enormous_declared_frames_refused_before_reading(bvh_seeds, scratch, frames):
    text = re.sub(r"Frames: \d+", f"Frames: {frames}", bvh_seeds[0])
    scratch.write_text(text)
    line = text.split("\n").index(f"Frames: {frames}") + 1
    tracemalloc.start()
    try:
        with pytest.raises(MotionFileError) as caught, time_limit(SECONDS_PER_READ):
            read_bvh(scratch)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert caught.value.line == line
    assert peak < 20 * len(text) + (8 << 20), f"{peak} bytes to refuse a {len(text)}-character file"


def test_bvh_value_budget_is_what_the_frames_line_is_checked_against(bvh_seeds, scratch):
    channels = sum(int(line.split()[1]) for line in bvh_seeds[0].split("\n") if line.split()[:1] == ["CHANNELS"])
    just_over = MAX_VALUES // channels + 1
    scratch.write_text(re.sub(r"Frames: \d+", f"Frames: {just_over}", bvh_seeds[0]))
    with pytest.raises(MotionFileError, match="exceeds the limit"):
        read_bvh(scratch)
    scratch.write_text(re.sub(r"Frames: \d+", f"Frames: {just_over - 1}", bvh_seeds[0]))
    with pytest.raises(MotionFileError, match="file ends after"):  # within budget: the real count decides
        read_bvh(scratch)


@pytest.mark.parametrize("frame_time", ["0", "-0.03", "1e-320", "5e-324", "1e-310", "nan", "inf"])
def test_bvh_absurd_frame_time_is_refused_on_its_line(bvh_seeds, scratch, frame_time):
    text = re.sub(r"Frame Time:\s*\S+", f"Frame Time: {frame_time}", bvh_seeds[0])
    scratch.write_text(text)
    line = text.split("\n").index(f"Frame Time: {frame_time}") + 1
    result = read_or_error(scratch)
    assert isinstance(result, MotionFileError) and result.line == line, result


def nested_bvh(depth: int, close: bool = True) -> str:
    """A chain of ``depth`` JOINTs, each inside the last, with two frames."""
    opening = "".join(f"JOINT j{k}\n{{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n" for k in range(depth))
    closing = "}\n" * (depth + 1) if close else ""
    values = " ".join(["0"] * (6 + 3 * depth))
    return (f"HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
            f"{opening}End Site\n{{\nOFFSET 0 1 0\n}}\n{closing}MOTION\nFrames: 2\nFrame Time: 0.0333333\n{values}\n{values}\n")


def test_bvh_ten_thousand_nested_joints_read_without_recursion(scratch):
    scratch.write_text(nested_bvh(10_000))
    with time_limit(4 * SECONDS_PER_READ):
        motion = read_bvh(scratch, scale=1.0)
        positions = motion.global_positions()
    assert len(motion.skeleton) == 10_001
    assert positions[1, -1, 1] == pytest.approx(10_000.0)  # a straight chain of unit bones


def test_bvh_ten_thousand_nested_joints_left_open_name_the_innermost(scratch):
    text = nested_bvh(10_000, close=False)
    scratch.write_text(text)
    with time_limit(4 * SECONDS_PER_READ), pytest.raises(MotionFileError) as caught:
        read_bvh(scratch)
    assert caught.value.line == text.split("\n").index("MOTION") + 1
    assert "j9999" in caught.value.message


def test_gzip_bomb_stops_at_the_text_limit(scratch, monkeypatch):
    # A small file that inflates past the limit is refused without inflating it all.
    monkeypatch.setattr(textfile, "MAX_TEXT_BYTES", 1 << 20)
    scratch.write_bytes(gzip.compress(b"HIERARCHY\n" + b" " * (64 << 20), mtime=0))
    tracemalloc.start()
    try:
        with pytest.raises(MotionFileError, match="limit"):
            read_bvh(scratch)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 16 << 20
