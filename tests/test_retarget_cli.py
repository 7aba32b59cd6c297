"""``dualmotion retarget`` from the command line: a composed design onto real rigs, clear refusals."""

from __future__ import annotations

import gzip
import json
import re

import numpy as np

from dualmotion.cli import main
from dualmotion.io import read_bvh, read_motion
from dualmotion.motion.profile import detect_profile


def test_retarget_writes_the_motion_on_the_target_skeleton(mocap, tmp_path, capsys):
    source, out = tmp_path / "walk.bvh", tmp_path / "walk-on-bandai.bvh"
    assert main(["compose", "--global", "05_01@0", "--left-hand", "14_02@10", "-o", str(source)]) == 0
    target = mocap / "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz"
    assert main(["retarget", str(source), "--to", str(target), "-o", str(out)]) == 0
    assert "on the 22 joints of dataset-1_walk_normal_001.bvh.gz" in capsys.readouterr().out
    moved, rig = read_bvh(out), read_motion(target).skeleton
    assert moved.skeleton.names == rig.names and moved.n_frames == read_bvh(source).n_frames
    assert np.allclose(moved.skeleton.offsets, rig.offsets, atol=1e-6)


def test_a_map_file_gives_the_roles_of_a_rig_with_unreadable_names(mocap, tmp_path, capsys):
    source, target = mocap / "cmu-bvh/02_01.bvh.gz", tmp_path / "rig.bvh"
    names = read_motion(source).skeleton.names
    lines = gzip.open(source, "rt").read().splitlines()
    target.write_text("\n".join(re.sub(r"^(\s*(ROOT|JOINT)) (\S+)$", lambda m: f"{m[1]} j{names.index(m[3])}", line)
                                for line in lines) + "\n")
    out = str(tmp_path / "out.bvh")
    assert main(["retarget", str(source), "--to", str(target), "-o", out]) == 1
    error = capsys.readouterr().err
    assert "the target skeleton" in error and "roles not found: root" in error and "--map FILE" in error
    mapping = tmp_path / "rig.json"
    roles = detect_profile(read_motion(source).skeleton).names()
    mapping.write_text(json.dumps({role: f"j{names.index(name)}" for role, name in roles.items()}))
    assert main(["retarget", str(source), "--to", str(target), "--map", str(mapping), "-o", out]) == 0
    assert read_bvh(out).skeleton.names == tuple(f"j{k}" for k in range(len(names)))


def test_a_target_that_is_not_a_bvh_is_refused(mocap, tmp_path, capsys):
    source = str(mocap / "cmu-bvh/02_01.bvh.gz")
    (tmp_path / "notes.bvh").write_text("not a skeleton\n")
    assert main(["retarget", source, "--to", str(mocap / "cmu-asfamc/02_01.amc.gz"), "-o", str(tmp_path / "o.bvh")]) == 1
    assert "a target skeleton is a BVH file" in capsys.readouterr().err
    assert main(["retarget", source, "--to", str(tmp_path / "notes.bvh"), "-o", str(tmp_path / "o.bvh")]) == 1
    assert "notes.bvh:1: expected 'HIERARCHY'" in capsys.readouterr().err
