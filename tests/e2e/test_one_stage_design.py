"""A one-stage design stays one-stage, however it was started: a reference before any stroke, a reload, an undo."""

from __future__ import annotations

from driver import DESKTOP, mouse_stroke, open_app, path_stroke, state, wait_for, wait_idle

MOCAP_BVH = "cmu-bvh/02_01.bvh.gz"


def test_a_reference_before_any_stroke_keeps_one_stage_across_a_reload(browser, server, mocap):
    page = open_app(browser, server.url + "?mode=one-stage", DESKTOP)
    page.get_by_test_id("load").click()
    page.get_by_test_id("reference-file").set_input_files(str(mocap / MOCAP_BVH))
    s = wait_for(page, "s.reference > 0 && s.design !== null")  # the design is created for the reference
    assert s["mode"] == "one-stage"
    assert server.get(f"api/designs/{s['design']}").json()["state"]["mode"] == "one-stage"
    design = s["design"]
    page.reload()
    s = wait_for(page, "s.reference > 0")
    assert s["design"] == design and s["mode"] == "one-stage" and "mode=one-stage" in page.url
    assert page.get_by_test_id("stage-local").is_hidden()
    assert page.errors == []
    page.context.close()


def test_undoing_the_first_stroke_of_a_one_stage_design_stays_one_stage(browser, server):
    page = open_app(browser, server.url + "?mode=one-stage", DESKTOP)
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.design !== null")
    page.get_by_test_id("undo").click()
    s = wait_for(page, "s.chosen.global === null")
    assert s["mode"] == "one-stage" and not s["canUndo"]
    page.reload()
    assert wait_idle(page)["mode"] == "one-stage"
    assert page.errors == []
    page.context.close()
