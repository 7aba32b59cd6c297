"""A design retargeted onto other rigs loads in Blender (Debian's 3.4) with our poses.

The BVH files ``dualmotion retarget`` writes for the iClone ``CC_Base`` rig, the Bandai
Namco skeleton and a Mixamo-named A-pose rig are imported by Blender; its bone heads on
several frames must be our forward kinematics to 1e-4 m (after its Y-up to Z-up turn).
Run by ``make test-compat``, which installs Blender; skipped without it.
"""

from __future__ import annotations

import json
import shutil
import subprocess

import numpy as np
import pytest

from dualmotion.compose import Design, compose
from dualmotion.io import read_bvh, write_bvh
from dualmotion.retarget import retarget
from test_compat_blender import FRAMES, IMPORT_AND_REPORT, Y_UP_TO_Z_UP
from test_retarget import targets

pytestmark = pytest.mark.compat


def test_blender_poses_retargeted_files_as_we_do(db, mocap, tmp_path):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (make test-compat installs Debian's blender)")
    design = compose(db, Design("05_01@0", limbs={"left_hand": "14_02@10"}))
    paths = []
    for rig, target in targets(mocap).items():
        paths.append(str(tmp_path / f"{rig}.bvh"))
        write_bvh(retarget(design, target), paths[-1])
    out = tmp_path / "heads.json"
    script = f"PATHS = {paths!r}\nFRAMES = {FRAMES!r}\nOUT = {str(out)!r}\n" + IMPORT_AND_REPORT
    run = subprocess.run([blender, "-b", "--factory-startup", "--python-expr", script],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and out.exists(), run.stdout[-2000:] + run.stderr[-2000:]
    report = json.loads(out.read_text())
    worst = {}
    for path in paths:
        motion = read_bvh(path)
        ours = motion.global_positions() @ Y_UP_TO_Z_UP.T
        for frame in FRAMES:
            theirs = np.array([report[path][str(frame)][name] for name in motion.skeleton.names])
            worst[path] = max(worst.get(path, 0.0), float(np.abs(theirs - ours[frame]).max()))
    print({p.rsplit("/", 1)[-1]: f"{e:.2e} m" for p, e in worst.items()})
    assert max(worst.values()) < 1e-4, worst
