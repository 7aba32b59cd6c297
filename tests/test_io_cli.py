"""`dualmotion convert` and `dualmotion inspect`, and how the CLI reports bad files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from dualmotion.cli import main
from dualmotion.io import read_bvh, read_motion

MALFORMED = Path(__file__).parent / "malformed"


def test_convert_amc_with_its_asf_to_bvh(mocap, tmp_path, capsys):
    out = tmp_path / "02_01.bvh"
    code = main(["convert", str(mocap / "cmu-asfamc/02_01.amc.gz"), "--asf", str(mocap / "cmu-asfamc/02.asf"),
                 "-o", str(out)])
    assert code == 0
    assert "31 joints, 343 frames at 120 fps" in capsys.readouterr().out
    original, converted = read_motion(mocap / "cmu-asfamc/02_01.amc.gz"), read_bvh(out)
    assert converted.fps == 120.0
    np.testing.assert_allclose(converted.global_positions(), original.global_positions(), atol=1e-4)


def test_convert_finds_the_asf_and_takes_a_rate(mocap, tmp_path):
    out = tmp_path / "walk.bvh"
    assert main(["convert", str(mocap / "cmu-asfamc/02_01.amc.gz"), "--fps", "60", "-o", str(out)]) == 0
    assert read_bvh(out).fps == 60.0


def test_inspect_text_and_json(mocap, capsys):
    assert main(["inspect", str(mocap / "cmu-bvh/02_01.bvh.gz")]) == 0
    text = capsys.readouterr().out
    assert "343 at 120 fps (2.85 s)" in text and "0.0564444 m per file unit" in text
    bandai = sorted(mocap.glob("bandai-namco/dataset-1/*.bvh.gz"))[0]
    assert main(["inspect", str(bandai), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["format"] == "BVH" and summary["unit_scale"] == 0.01 and summary["fps"] == 30.0
    assert summary["joints"][:2] == ["joint_Root", "Hips"] and len(summary["joints"]) == 22
    assert summary["duration"] == (summary["frames"] - 1) / 30.0
    assert main(["inspect", str(mocap / "cmu-asfamc/02_01.amc.gz"), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["format"] == "CMU AMC" and summary["unit_scale"] == 0.0254 / 0.45


def test_bad_file_is_one_line_no_traceback_nonzero_exit(tmp_path):
    bad = MALFORMED / "short_frame_line.bvh"
    run = subprocess.run([sys.executable, "-m", "dualmotion.cli", "convert", str(bad), "-o", str(tmp_path / "x.bvh")],
                         capture_output=True, text=True)
    assert run.returncode != 0
    assert run.stderr == f"dualmotion: error: {bad}:28: expected 12 values on a frame line, got 11\n"
    assert not (tmp_path / "x.bvh").exists()


def test_missing_skeleton_and_wrong_options_are_reported(mocap, tmp_path, capsys):
    lonely = tmp_path / "77_01.amc"
    lonely.write_text("1\nroot 0 0 0 0 0 0\n")
    assert main(["inspect", str(lonely)]) == 1
    assert "no skeleton for this AMC: expected" in capsys.readouterr().err
    assert main(["convert", str(mocap / "cmu-bvh/02_01.bvh.gz"), "--asf", "02.asf", "-o", str(tmp_path / "x.bvh")]) == 1
    assert capsys.readouterr().err.startswith("dualmotion: error: ")
