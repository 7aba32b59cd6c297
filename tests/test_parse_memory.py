"""Reading a large motion file takes memory in proportion to the motion, not many times more.

A file may declare up to MAX_VALUES (50 million) values; split into one list
of Python strings their text took ~60 bytes a value, about 5 GB at the
limit. The readers convert a chunk of frames at a time into the motion's
own arrays, so the parse needs the motion plus a chunk.

Each test builds a file of a few million values from a real clip's frames
and reads it in a fresh interpreter: the peak of its resident memory during
the read (VmHWM, reset just before) minus what it held before is the cost.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from dualmotion.io import parse_bvh, read_amc, read_asf, read_text

FRAMES = 50_000
MB = 1 << 20
# What the interpreter's allocator and a chunk's tokens may add on top.
SLACK = 32 * MB

MEASURE = """
import gc, json, sys
import numpy as np
from dualmotion.io import parse_bvh, read_amc, read_asf, read_text

def status(field):
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) * 1024 for line in status if line.startswith(field + ":"))

path, asf = sys.argv[1], sys.argv[2]
text = read_text(path) if asf == "-" else None
asf = None if asf == "-" else read_asf(asf)
gc.collect()
with open("/proc/self/clear_refs", "w") as clear:
    clear.write("5")  # the peak (VmHWM) starts again from here
before = status("VmRSS")
motion = parse_bvh(text, path) if asf is None else read_amc(path, asf)
peak = status("VmHWM")
np.save(sys.argv[3], np.concatenate([motion.translations[::997].ravel(), motion.rotations[::997].ravel()]))
print(json.dumps({"cost": peak - before, "frames": motion.n_frames,
                  "motion": motion.translations.nbytes + motion.rotations.nbytes}))
"""


def measured(tmp_path, path, asf="-") -> dict:
    """The read's memory cost, the motion's size and frames, and every 997th frame (saved beside the file)."""
    sample = tmp_path / "sample.npy"
    done = subprocess.run([sys.executable, "-c", MEASURE, str(path), str(asf), str(sample)],
                          capture_output=True, text=True, check=True)
    return {**json.loads(done.stdout), "sample": np.load(sample)}


def repeated(motion, frames: int) -> np.ndarray:
    """What ``measured`` samples of ``motion``'s frames repeated to ``frames``, as a file built by repetition holds."""
    k = np.arange(0, frames, 997) % motion.n_frames
    return np.concatenate([motion.translations[k].ravel(), motion.rotations[k].ravel()])


def test_a_large_bvh_parses_in_under_three_times_its_values(mocap, tmp_path):
    clip = mocap / "cmu-bvh" / "02_01.bvh.gz"
    text = read_text(clip)
    head, _, tail = text.partition("\nMOTION\n")
    rows = [row for row in tail.split("\n")[2:] if row.strip()]
    per_frame = len(rows[0].split())
    path = tmp_path / "long.bvh"
    path.write_text(f"{head}\nMOTION\nFrames: {FRAMES}\nFrame Time: 0.008333\n"
                    + "\n".join(rows[k % len(rows)] for k in range(FRAMES)) + "\n")
    values = FRAMES * per_frame * 8  # float64
    assert values > 30 * MB

    read = measured(tmp_path, path)
    assert read["frames"] == FRAMES
    assert read["cost"] <= 3 * values + SLACK, f"{read['cost'] / MB:.0f} MB to parse {values / MB:.0f} MB of values"
    np.testing.assert_array_equal(read["sample"], repeated(parse_bvh(text, clip), FRAMES))


def test_a_large_amc_reads_in_its_text_and_its_motion(mocap, tmp_path):
    """An AMC's 62 values a frame make a motion of 31 joints × 7 numbers: the motion is 3.5× its values."""
    asf = mocap / "cmu-asfamc" / "02.asf"
    clip = mocap / "cmu-asfamc" / "02_01.amc.gz"
    lines = read_text(clip).split("\n")
    first = next(n for n, line in enumerate(lines) if line.strip().isdigit())
    frames, frame = [], []
    for line in lines[first:]:
        if line.strip().isdigit():
            frame = []
            frames.append(frame)
        elif line.strip():
            frame.append(line)
    path = tmp_path / "long.amc"
    path.write_text("\n".join(lines[:first]) + "\n" + "".join(
        f"{k + 1}\n" + "\n".join(frames[k % len(frames)]) + "\n" for k in range(FRAMES)))
    size = path.stat().st_size

    read = measured(tmp_path, path, asf)
    assert read["frames"] == FRAMES
    # read_text holds the file's bytes and its text at once for a moment; the parse, the text and the motion.
    assert read["cost"] <= max(2 * size, size + read["motion"]) + SLACK, \
        f"{read['cost'] / MB:.0f} MB to read a {size / MB:.0f} MB file into a {read['motion'] / MB:.0f} MB motion"
    np.testing.assert_array_equal(read["sample"], repeated(read_amc(clip, read_asf(asf)), FRAMES))

