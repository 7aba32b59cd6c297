"""A long design in the browser (issue 10): a 12-metre path with a turn becomes a sequence of clip
segments, one segment is changed alone, the motion is extended from its end, the design comes back
through undo, redo and a reload, a hand is grafted over the whole sequence in the local stage, and
Save downloads a BVH of the sequence's frames.

The tests of this module share one page and run in order, as a person works. The screenshot of the
README (docs/long-design.png) is test-artifacts/long-design.png, taken here.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from test_layout import check_layout
from test_two_stage import design, session  # noqa: F401 (session: one page for the module, as there)

from driver import (DESKTOP, PHONE, canvas_origin, click_canvas, densify, distance_to, mouse_stroke, open_app, project,
                    state, wait_for, wait_idle, wave_stroke)
from dualmotion.io import parse_bvh


def frames(segments) -> int:
    return sum(s["stop"] - s["start"] for s in segments)


def route() -> np.ndarray:
    """12 m on the ground: 7 m ahead, a quarter turn, 4 m on (world points)."""
    ahead = np.c_[np.full(50, -2.0), np.zeros(50), np.linspace(4.5, -2.5, 50)]
    turn = np.linspace(0, np.pi / 2, 12)[1:]
    arc = np.c_[-2.0 + 0.8 - 0.8 * np.cos(turn), np.zeros(11), -2.5 - 0.8 * np.sin(turn)]
    on = np.c_[np.linspace(-1.2, 2.8, 30)[1:], np.zeros(29), np.full(29, -3.3)]
    return np.vstack([ahead, arc, on])


def path_length(points) -> float:
    return float(np.linalg.norm(np.diff(np.asarray(points)[:, [0, 2]], axis=0), axis=1).sum())


def lonely(paths: list, index: int, avoid: list | None = None) -> list[float]:
    """The point of ``paths[index]`` farthest from the other paths and from ``avoid`` (the applied path)."""
    return _apart(paths, index, avoid)[0]


def loneliest(paths: list) -> int:
    """Of the shadows after the first, the one a click can pick most surely: two shadows may differ only
    in a last piece that hardly moves the limb."""
    return max(range(1, len(paths)), key=lambda i: _apart(paths, i)[1])


def _apart(paths: list, index: int, avoid: list | None = None) -> tuple[list[float], float]:
    others = [p for i, p in enumerate(paths) if i != index and p] + ([avoid] if avoid else [])
    candidates = np.asarray(paths[index], float)
    score = [min(distance_to(o, c) for o in others) for c in candidates]
    return candidates[int(np.argmax(score))].tolist(), float(max(score))


def test_a_long_path_shows_five_sequence_shadows_while_drawing_and_applies_the_best(session, server):
    page, facts = session
    x0, y0 = canvas_origin(page)
    page.mouse.move(x0 + 640, y0 + 400)
    page.mouse.wheel(0, 260)  # zoom out: the whole route in view
    s = wait_idle(page)
    assert path_length(route()) == pytest.approx(12.0, abs=0.3)
    points = densify(project(s["camera"], route()))
    assert all(0 < x < s["canvas"]["width"] and 0 < y < s["canvas"]["height"] for x, y in points)
    during = {}

    def before_release():
        # Partial queries answer while the button is still down: sequences, once the stroke is long.
        page.wait_for_function("() => { const s = window.dualmotion.state();"
                               " return s.shadows === 5 && s.shadowKind === 'sequence'; }", timeout=60_000)
        during.update(state(page))

    mouse_stroke(page, points, before_release)
    s = wait_for(page, "s.sequence !== null && s.design !== null")
    assert during["drawing"] and during["shadows"] == 5 and during["shadowKind"] == "sequence"
    assert s["shadows"] == 5 and s["shadowKind"] == "sequence" and len(set(s["shadowWindows"])) == 5
    assert s["sequence"]["key"] == s["shadowWindows"][0]  # the best is applied at once
    segments = s["sequence"]["segments"]
    assert len(segments) >= 3 and s["frames"] == frames(segments) and s["chosen"]["global"] is None
    saved = design(server, page)["state"]
    assert saved["sequence"]["segments"] == segments and saved["global"] is None
    assert [m["segments"] for m in saved["sequence"]["matches"]] == [json.loads(k) for k in s["shadowWindows"]]
    assert np.allclose(saved["sequence"]["stroke"], points, atol=0.01)
    times = [t for t in s["queryTimes"] if t["kind"] == "sequence"]
    partial = [t["total"] for t in times if t["partial"]]
    full = [t for t in times if not t["partial"]]
    print(f"sequence queries seen by the page: {len(partial)} partial, p50 {np.median(partial):.0f} ms "
          f"(server {np.median([t['server'] for t in times if t['partial']]):.0f} ms); the full one "
          f"{full[-1]['total']:.0f} ms (server {full[-1]['server']:.0f} ms); {len(segments)} segments, "
          f"{s['frames']} frames")
    assert partial and full


def test_the_timeline_shows_where_segments_meet_and_playback_runs_the_whole_sequence(session, artifacts):
    page, facts = session
    page.get_by_test_id("timeline").check()
    s = wait_for(page, "s.timelineJunctions > 0")
    junctions = s["sequence"]["junctions"]
    segments = s["sequence"]["segments"]
    assert s["timelineJunctions"] == len(junctions) == len(segments) - 1
    assert junctions == list(np.cumsum([seg["stop"] - seg["start"] for seg in segments])[:-1])
    # The segment bar: one button per segment, as wide as it is long, so its boundaries are the junctions.
    widths = [page.get_by_test_id(f"segment-{i}").bounding_box()["width"] for i in range(len(segments))]
    lengths = np.array([seg["stop"] - seg["start"] for seg in segments], float)
    assert np.allclose(np.asarray(widths) / sum(widths), lengths / lengths.sum(), atol=0.03)
    # Playback goes through every segment: past the last junction, then round again.
    page.wait_for_function(f"() => window.dualmotion.state().frame > {junctions[-1]}", timeout=60_000)
    page.get_by_test_id("frame").fill(str(junctions[0] + 20))
    page.evaluate("document.querySelectorAll('.toast').forEach((t) => t.remove())")
    page.wait_for_timeout(400)
    page.screenshot(path=artifacts / "long-design.png")
    check_layout(page, DESKTOP)  # the segment bar overlaps no other control
    page.get_by_test_id("timeline").uncheck()
    page.get_by_test_id("play").click()


def test_tapping_a_segment_offers_other_motions_for_it_alone(session, server):
    page, facts = session
    s = wait_idle(page)
    before = s["sequence"]["segments"]
    i = 1
    # Tap the applied path in the middle of segment i.
    middle = s["sequence"]["junctions"][i - 1] + (before[i]["stop"] - before[i]["start"]) // 2
    click_canvas(page, s["sequence"]["path"][middle])
    s = wait_for(page, f"s.sequence.segment === {i} && s.shadows === 5")
    assert page.get_by_test_id(f"segment-{i}").get_attribute("aria-pressed") == "true"
    # The caption says what the teal lines are.
    assert page.get_by_test_id("candidate").inner_text().startswith(f"Teal: other motions for segment {i + 1}")
    for key in s["shadowWindows"]:
        other = json.loads(key)
        assert other[:i] == before[:i] and other[i] != before[i]
    # Take the third alternative: only segment i changes; later segments keep their frames and turns.
    pick = 2
    click_canvas(page, lonely(s["shadowPaths"], pick, s["sequence"]["path"]))
    s = wait_for(page, f"s.sequence.key === {json.dumps(s['shadowWindows'][pick])}")
    after = s["sequence"]["segments"]
    assert after[:i] == before[:i] and (after[i]["clip"], after[i]["start"]) != (before[i]["clip"], before[i]["start"])
    same = lambda segs: [(g["clip"], g["start"], g["stop"], g["placement"]["yaw"]) for g in segs]  # noqa: E731
    assert same(after[i + 1:]) == same(before[i + 1:])
    assert design(server, page)["state"]["sequence"]["segments"] == after
    # The segment bar selects too.
    page.get_by_test_id("segment-0").click()
    s = wait_for(page, "s.sequence.segment === 0 && s.shadows === 5")
    assert all(json.loads(k)[1:] != after[1:] or json.loads(k)[0] != after[0] for k in s["shadowWindows"])
    facts["changed"] = after


def test_a_stroke_from_the_last_position_extends_the_motion(session, server):
    page, facts = session
    s = wait_idle(page)
    before = s["sequence"]["segments"]
    motion = server.get(f"api/designs/{s['design']}/motion").json()
    end = np.asarray(motion["com"][-1]) * [1, 0, 1]
    heading = np.asarray(motion["com"][-1]) - np.asarray(motion["com"][-15])
    ahead = heading[[0, 2]] / np.linalg.norm(heading[[0, 2]])
    t = np.linspace(0, 5, 30)[:, None]
    extension = end + np.c_[ahead[0] * t, np.zeros_like(t), ahead[1] * t]
    points = densify(project(s["camera"], extension))
    assert np.linalg.norm(np.asarray(points[0]) - s["sequence"]["path"][-1]) < 3  # it starts where the character stops
    mouse_stroke(page, points)
    s = wait_for(page, f"s.sequence.segments.length > {len(before)}")
    assert s["sequence"]["segments"][:len(before)] == before and s["shadowKind"] == "sequence"
    assert s["frames"] == frames(s["sequence"]["segments"])
    extend = [t for t in s["queryTimes"] if t["kind"] == "extend"]
    segment = [t for t in s["queryTimes"] if t["kind"] == "segment"]
    print(f"extend queries seen by the page: {len(extend) - 1} partial, p50 "
          f"{np.median([t['total'] for t in extend if t['partial']]):.0f} ms, the full one {extend[-1]['total']:.0f} ms "
          f"(server {extend[-1]['server']:.0f} ms); segment alternatives {segment[-1]['total']:.0f} ms "
          f"(server {segment[-1]['server']:.0f} ms)")
    assert any(not t["partial"] for t in extend)
    longer = server.get(f"api/designs/{s['design']}/motion").json()
    assert np.linalg.norm(np.asarray(longer["com"][-1])[[0, 2]] - extension[-1, [0, 2]]) < 1.5
    facts["extended"] = s["sequence"]["segments"]


def test_undo_redo_and_a_reload_restore_the_sequence_design(session, server):
    page, facts = session
    page.keyboard.press("Control+z")  # the extension
    s = wait_for(page, f"s.sequence.segments.length === {len(facts['changed'])}")
    assert s["sequence"]["segments"] == facts["changed"] and s["frames"] == frames(facts["changed"])
    page.get_by_test_id("redo").click()
    s = wait_for(page, f"s.sequence.segments.length === {len(facts['extended'])}")
    assert s["sequence"]["segments"] == facts["extended"] and s["frames"] == frames(facts["extended"])
    page.wait_for_timeout(500)  # any camera move is saved within 400 ms
    before = wait_idle(page)
    page.reload()
    page.wait_for_function("() => !!window.dualmotion")
    after = wait_for(page, "s.sequence !== null && s.shadows === 5 && s.sequence.path !== null")
    for key in ("design", "mode", "stage", "sequence", "shadowWindows", "canUndo", "canRedo", "frames"):
        assert after[key] == before[key], key
    assert after["camera"]["view_projection"] == pytest.approx(before["camera"]["view_projection"])


def test_a_hand_drawn_in_the_local_stage_is_grafted_over_the_whole_sequence(session, server):
    page, facts = session
    page.keyboard.press("2")  # the left hand, in the local stage
    s = wait_idle(page)
    assert s["stage"] == "local" and s["shadows"] == 0 and "over the whole motion" in s["hint"]
    mouse_stroke(page, wave_stroke(s["camera"]))
    s = wait_for(page, "s.sequence.limbs.left_hand !== undefined && s.shadows === 5")
    assert s["sequence"]["segments"] == facts["extended"]
    assert json.loads(s["shadowWindows"][0]) == s["sequence"]["limbs"]["left_hand"]  # the best, applied
    pick = loneliest(s["shadowPaths"])
    click_canvas(page, lonely(s["shadowPaths"], pick))
    s = wait_for(page, f"JSON.stringify(s.sequence.limbs.left_hand) === {json.dumps(s['shadowWindows'][pick])}")
    saved = design(server, page)["state"]["sequence"]
    assert saved["limbs"]["left_hand"]["pieces"] == s["sequence"]["limbs"]["left_hand"]
    # The hand the page draws (the composite's, body frame) lies on the chosen shadow.
    drawn = wait_for(page, "s.limbPath !== null && s.limbPath.length > 0")
    assert np.median([distance_to(drawn["shadowPaths"][pick], p) for p in drawn["limbPath"]]) < 1.0
    times = [t for t in s["queryTimes"] if t["kind"] == "limb-sequence"]
    print(f"left hand over {s['frames']} frames: {len(saved['limbs']['left_hand']['pieces'])} pieces, the query "
          f"{times[-1]['total']:.0f} ms in the page (server {times[-1]['server']:.0f} ms)")
    page.get_by_test_id("stage-global").click()
    assert wait_idle(page)["stage"] == "global"
    facts["hand"] = s["sequence"]["limbs"]["left_hand"]


def test_save_downloads_a_bvh_of_the_whole_sequence(session, server, tmp_path):
    page, facts = session
    page.get_by_test_id("save").click()
    with page.expect_download() as download:
        page.get_by_test_id("save-database").click()
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    saved = parse_bvh(path.read_text())
    assert path.suffix == ".bvh" and saved.n_frames == frames(facts["extended"]) == state(page)["frames"]
    composed = server.post("api/export/sequence", {"segments": facts["extended"], "limbs": {"left_hand": facts["hand"]}})
    assert np.allclose(saved.global_positions(), parse_bvh(composed.text).global_positions(), atol=1e-6)
    with page.expect_download() as download:
        page.get_by_test_id("save-glb").click()
    assert download.value.suggested_filename.endswith(".glb")


def test_a_long_design_fits_a_phone(browser, server, artifacts):
    page = open_app(browser, server.url + "?mode=two-stage", PHONE)
    x0, y0 = canvas_origin(page)
    page.mouse.move(x0 + 195, y0 + 300)
    page.mouse.wheel(0, 700)  # zoom out: the whole route on a narrow screen
    s = wait_idle(page)
    points = densify(project(s["camera"], route()))
    assert all(0 < x < s["canvas"]["width"] and 0 < y < s["canvas"]["height"] for x, y in points)
    mouse_stroke(page, points)
    s = wait_for(page, "s.sequence !== null && s.design !== null")
    page.get_by_test_id("timeline").check()
    wait_for(page, "s.timelineJunctions > 0")
    page.evaluate("document.querySelectorAll('.toast').forEach((t) => t.remove())")
    check_layout(page, PHONE)
    page.screenshot(path=artifacts / "phone-long-design.png")
    assert page.errors == []
    page.context.close()
