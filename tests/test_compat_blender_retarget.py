"""A design retargeted onto other rigs loads in Blender (Debian's 3.4) with our poses.

The BVH files ``dualmotion retarget`` writes for the iClone ``CC_Base`` rig, the Bandai
Namco skeleton, a Mixamo-named A-pose rig and Unreal mannequin names are imported by Blender; its bone heads on
several frames must be our forward kinematics to 1e-4 m (after its Y-up to Z-up turn).
Run by ``make test-compat``, which installs Blender; skipped without it.
"""

from __future__ import annotations

import pytest

from dualmotion.compose import Design, compose
from dualmotion.io import read_bvh, write_bvh
from dualmotion.retarget import retarget
from test_compat_blender import FRAMES, IMPORT_AND_REPORT, run_blender, worst_head_errors
from test_retarget import targets

pytestmark = pytest.mark.compat


def test_blender_poses_retargeted_files_as_we_do(db, mocap, tmp_path):
    design = compose(db, Design("05_01@0", limbs={"left_hand": "14_02@10"}))
    motions = {}
    for rig, target in targets(mocap).items():
        path = str(tmp_path / f"{rig}.bvh")
        write_bvh(retarget(design, target), path)
        motions[path] = read_bvh(path)
    report = run_blender(IMPORT_AND_REPORT, tmp_path / "heads.json", PATHS=list(motions), FRAMES=FRAMES)
    worst = worst_head_errors(motions, report, FRAMES)
    assert max(worst.values()) < 1e-4, worst
