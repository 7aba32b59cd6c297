"""The one-stage baseline, the timeline, the character before the first stroke, reference motions,
the design list and error messages."""

from __future__ import annotations

import math

import numpy as np

from driver import (DESKTOP, densify, distance_to, mouse_stroke, open_app, orbit_by_drag, path_stroke, project,
                    state, wait_for, wait_idle, world_from_body)

MOCAP_BVH = "cmu-bvh/02_01.bvh.gz"


def with_a_path(browser, server, query: str = "?mode=two-stage"):
    page = open_app(browser, server.url + query, DESKTOP)
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    wait_for(page, "s.chosen.global !== null && s.design !== null")
    return page


def test_one_stage_mode_has_no_local_stage_and_matches_limbs_on_the_moving_character(browser, server):
    page = with_a_path(browser, server, "?mode=one-stage")
    assert page.get_by_test_id("stage-local").is_hidden()
    assert page.get_by_test_id("limb-body").is_visible()
    page.keyboard.press("l")
    assert state(page)["stage"] == "global"
    assert page.get_by_test_id("toast-info").last.inner_text().startswith("One-stage mode")

    page.get_by_test_id("limb-left_hand").click()
    s = wait_idle(page)
    assert s["context"] == "one-stage-limb" and s["stage"] == "global" and s["shadows"] == 0
    # Trace the left hand's world path, a hand higher: a limb stroke in the global view.
    motion = server.get(f"api/designs/{s['design']}/motion").json()
    hand = world_from_body(motion, "left_hand") + [0, 0.1, 0]
    mouse_stroke(page, densify(project(s["camera"], hand[::4])))
    s = wait_for(page, "s.chosen.limbs.left_hand !== undefined && s.shadows === 5")
    saved = server.get(f"api/designs/{s['design']}").json()["state"]
    assert saved["mode"] == "one-stage" and saved["stage"] == "global"
    assert saved["limbs"]["left_hand"]["window"] == s["chosen"]["limbs"]["left_hand"]
    # The limb was matched under the global camera, the one the page drew with.
    assert saved["limbs"]["left_hand"]["camera"] == saved["global"]["camera"]
    # The shadows are the limb's world paths on this body: the hand the page draws lies on the chosen
    # one, and still does once the camera has orbited.
    chosen = s["shadowWindows"].index(s["chosen"]["limbs"]["left_hand"])
    drawn = wait_for(page, "s.limbPath !== null && s.limbPath.length > 0")
    assert max(distance_to(drawn["shadowPaths"][chosen], p) for p in drawn["limbPath"]) < 1.0
    orbit_by_drag(page, (900, 200), (760, 260))
    orbited = wait_idle(page)
    assert orbited["camera"]["view_projection"] != s["camera"]["view_projection"]
    assert orbited["shadows"] == 5 and all(orbited["shadowPaths"])
    assert max(distance_to(orbited["shadowPaths"][chosen], p) for p in orbited["limbPath"]) < 1.0
    assert "mode=one-stage" in page.url
    assert page.errors == []
    page.context.close()


def test_the_timeline_overlays_sampled_frames_at_the_chosen_interval(browser, server):
    page = with_a_path(browser, server)
    page.get_by_test_id("timeline").check()
    frames = state(page)["frames"]
    assert state(page)["timelineGhosts"] == math.ceil(frames / 10)
    page.get_by_test_id("interval").fill("25")
    assert state(page)["timelineGhosts"] == math.ceil(frames / 25)
    page.get_by_test_id("frame").fill("40")  # the highlighted frame; moving it pauses playback
    s = state(page)
    assert s["frame"] == 40 and not s["playing"]
    page.get_by_test_id("play").click()
    assert state(page)["playing"]
    page.get_by_test_id("timeline").uncheck()
    assert state(page)["timelineGhosts"] == 0
    assert page.errors == []
    page.context.close()


def test_a_reference_bvh_plays_beside_the_character_in_its_own_view(browser, server, mocap):
    page = with_a_path(browser, server)
    page.get_by_test_id("load").click()
    page.get_by_test_id("reference-file").set_input_files(str(mocap / MOCAP_BVH))
    page.wait_for_function("() => window.dualmotion.state().reference > 0")
    assert page.get_by_test_id("reference").is_visible()
    assert state(page)["chosen"]["global"] is not None  # the design is untouched
    page.get_by_test_id("reference-close").click()
    assert state(page)["reference"] == 0 and page.get_by_test_id("reference").is_hidden()
    assert page.errors == []
    page.context.close()


def test_a_fresh_design_shows_the_character_standing_where_the_first_stroke_goes(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    s = wait_for(page, "s.character === 'rest'")
    # Standing, not playing: no frames to play until a motion is applied.
    assert s["design"] is None and s["frames"] == 0 and s["hint"] == "Draw where the character should go"
    rest = server.get("api/rest-pose").json()
    joints = project(s["camera"], rest["positions"][0])
    assert (joints > 0).all() and (joints < [s["canvas"]["width"], s["canvas"]["height"]]).all()
    # Near the middle of the view, where the ground's origin is.
    origin = project(s["camera"], [[0, 0, 0]])[0]
    assert np.linalg.norm(joints.mean(0) - origin) < 0.25 * s["canvas"]["height"]
    # test_layout.py saves its picture (test-artifacts/*-start.png).
    mouse_stroke(page, path_stroke(s["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.character === 'motion'")
    # As many frames as the applied window's motion lasts (not always 100: short clips are one window).
    matches = server.get(f"api/designs/{s['design']}").json()["state"]["global"]["matches"]
    assert s["frames"] == next(m["frames"] for m in matches if m["window"] == s["chosen"]["global"])
    assert page.errors == []
    page.context.close()


def test_a_reference_is_kept_with_the_design_across_reloads_until_closed(browser, server, mocap):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    page.get_by_test_id("load").click()
    page.get_by_test_id("reference-file").set_input_files(str(mocap / MOCAP_BVH))
    s = wait_for(page, "s.reference > 0 && s.design !== null")  # the design is created for it
    design, frames = s["design"], s["reference"]
    page.reload()
    s = wait_for(page, f"s.reference === {frames}")
    assert s["design"] == design and page.get_by_test_id("reference").is_visible()
    page.get_by_test_id("reference-close").click()
    wait_idle(page)
    page.reload()
    page.wait_for_function("() => !!window.dualmotion")
    s = wait_idle(page)
    assert s["design"] == design and s["reference"] == 0 and page.get_by_test_id("reference").is_hidden()
    assert page.errors == []
    page.context.close()


def test_a_broken_reference_file_is_a_readable_message(browser, server, tmp_path):
    broken = tmp_path / "broken.bvh"
    broken.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    page.get_by_test_id("load").click()
    page.get_by_test_id("reference-file").set_input_files(str(broken))
    toast = page.get_by_test_id("toast-error")
    toast.wait_for()
    assert "broken.bvh" in toast.inner_text()
    s = wait_idle(page)
    assert s["reference"] == 0 and s["design"] is None  # no empty design left behind
    page.context.close()


def test_the_load_dialog_reopens_a_past_design(browser, server):
    first = with_a_path(browser, server)
    first_state = state(first)
    first.context.close()
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    assert state(page)["design"] is None
    page.get_by_test_id("load").click()
    page.get_by_test_id(f"design-{first_state['design']}").click()
    s = wait_for(page, f"s.design === {first_state['design']} && s.shadows === 5")
    assert s["chosen"] == first_state["chosen"]
    assert np.allclose(s["camera"]["view_projection"], first_state["camera"]["view_projection"])
    page.context.close()
