"""Save offers the database skeleton or the user's own: a design saved onto a loaded BVH
skeleton downloads a BVH whose skeleton is that file's (names, hierarchy, offsets)."""

from __future__ import annotations

import numpy as np

from driver import DESKTOP, mouse_stroke, open_app, path_stroke, state, wait_for
from dualmotion.io import read_bvh, read_motion

TARGET = "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz"


def test_save_onto_a_loaded_skeleton_downloads_that_skeleton(browser, server, mocap, tmp_path):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.design !== null")
    saves = {}
    for kind in ("database", "target"):
        page.get_by_test_id("save").click()
        dialog = page.get_by_test_id("save-dialog")
        dialog.wait_for(state="visible")
        with page.expect_download() as download:
            if kind == "database":
                page.get_by_test_id("save-database").click()
            else:
                page.get_by_test_id("save-target-file").set_input_files(str(mocap / TARGET))
        saves[kind] = tmp_path / download.value.suggested_filename
        download.value.save_as(saves[kind])
        assert not dialog.is_visible()
    assert saves["target"].name.endswith("-on-dataset-1_walk_normal_001.bvh")
    database = server.get(f"api/designs/{s['design']}/export.bvh").text
    assert saves["database"].read_text() == database
    moved, rig = read_bvh(saves["target"]), read_motion(mocap / TARGET).skeleton
    assert moved.skeleton.names == rig.names and np.array_equal(moved.skeleton.parents, rig.parents)
    assert np.allclose(moved.skeleton.offsets, rig.offsets, atol=1e-6)
    assert moved.n_frames == read_bvh(saves["database"]).n_frames
    assert page.errors == []
    page.context.close()
