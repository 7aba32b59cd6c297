"""Follow my stroke from the command line and the HTTP API (issue 20): the interfaces as the issue writes them.

``dualmotion compose --global WINDOW --follow STROKE.json`` and ``--design
DESIGN.json --follow STROKE.json`` (BVH and glTF); ``"follow": {"points",
"camera"}`` and ``"limbs_follow"`` on ``POST /api/compose``,
``/api/compose/sequence`` and the exports; a saved design's state carries
the choice (``"follow": true``) through undo, reload and its exports. Bad
input is refused naming what is wrong.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from dataclasses import replace
from follow_strokes import bent_path, camera_over, com_on_ground, distance_to_stroke, drawn

from dualmotion.cli import main
from dualmotion.compose import Design
from dualmotion.compose.compose import composition
from dualmotion.compose.follow import DrawnStroke
from dualmotion.compose.sequence import Segment
from dualmotion.compose.sequence_design import SequenceDesign, design_composition
from dualmotion.io import parse_bvh, read_bvh
from dualmotion.sketch import Camera, local_camera

WINDOW = "16_13@10"  # a walk veering right
SEGMENTS = (Segment("16_15", 0, 90, {"translation": [0.0, 0.0, 0.0], "yaw": 0.0}),
            Segment("16_31", 10, 100, {"translation": [0.0, 0.0, 3.0], "yaw": 0.0}))
LOCAL = local_camera(radius=2.5, azimuth=0.5, elevation=0.2, width=800, height=600)


@pytest.fixture(scope="module")
def stroke(db):
    """A stroke bent off the window's own path, its camera."""
    unbent = composition(db, Design(WINDOW)).motion
    path = bent_path(com_on_ground(unbent, db.profile_of(db.window_index(WINDOW))), np.radians(20), 1.03)
    camera = camera_over(path)
    return drawn(path, camera, np.random.default_rng(4)), camera


@pytest.fixture(scope="module")
def sequence_stroke(db):
    unbent = design_composition(db, SequenceDesign(SEGMENTS)).motion
    path = bent_path(com_on_ground(unbent, db.profiles[0]), np.radians(-12), 0.98)
    camera = camera_over(path)
    return drawn(path, camera, np.random.default_rng(5)), camera


def stroke_file(path, points, camera, times=True):
    data = {"points": points.tolist(), "camera": camera.to_json()}
    if times:  # a timed stroke (issue 18): follow takes its points and camera
        data["times"] = list(np.linspace(0, 2000, len(points)))
    path.write_text(json.dumps(data))
    return str(path)


def test_the_cli_bends_a_window_and_a_sequence_design_onto_a_stroke(db, stroke, sequence_stroke, tmp_path, capsys):
    points, camera = stroke
    follow = stroke_file(tmp_path / "stroke.json", points, camera)
    expected = composition(db, Design(WINDOW, follow=DrawnStroke(points, camera))).motion
    for out in ("bent.bvh", "bent.glb"):
        assert main(["compose", "--global", WINDOW, "--follow", follow, "-o", str(tmp_path / out)]) == 0
    np.testing.assert_allclose(read_bvh(tmp_path / "bent.bvh").global_positions(), expected.global_positions(),
                               atol=1e-4)
    assert (tmp_path / "bent.glb").read_bytes()[:4] == b"glTF"
    assert distance_to_stroke(expected, db.profile_of(db.window_index(WINDOW)), points, camera) <= 0.03

    points, camera = sequence_stroke
    design = tmp_path / "design.json"
    design.write_text(json.dumps(SequenceDesign(SEGMENTS).to_json()))
    follow = stroke_file(tmp_path / "long.json", points, camera, times=False)
    assert main(["compose", "--design", str(design), "--follow", follow, "-o", str(tmp_path / "long.bvh")]) == 0
    bent = design_composition(db, SequenceDesign(SEGMENTS, follow=DrawnStroke(points, camera))).motion
    np.testing.assert_allclose(read_bvh(tmp_path / "long.bvh").global_positions(), bent.global_positions(), atol=1e-4)
    assert distance_to_stroke(bent, db.profiles[0], points, camera) <= 0.03
    capsys.readouterr()


def test_a_design_file_carries_the_strokes_it_follows_as_the_http_api_does(db, sequence_stroke, tmp_path, capsys):
    # A sequence design's "follow" and "limbs_follow" (as POST /api/compose/sequence takes them) bend it
    # from the file alone; --follow takes the place of the file's own.
    points, camera = sequence_stroke
    follow = {"points": points.tolist(), "camera": camera.to_json()}
    design = tmp_path / "design.json"
    design.write_text(json.dumps({**SequenceDesign(SEGMENTS).to_json(), "follow": follow}))
    assert main(["compose", "--design", str(design), "-o", str(tmp_path / "own.bvh")]) == 0
    bent = design_composition(db, SequenceDesign(SEGMENTS, follow=DrawnStroke(points, camera))).motion
    np.testing.assert_allclose(read_bvh(tmp_path / "own.bvh").global_positions(), bent.global_positions(), atol=1e-4)

    straight = stroke_file(tmp_path / "straight.json", camera.project(np.c_[
        np.zeros(2), np.zeros(2), [0.0, 5.0]] + camera.unproject_to_ground(points[:1]))[0], camera, times=False)
    assert main(["compose", "--design", str(design), "--follow", straight, "-o", str(tmp_path / "given.bvh")]) == 0
    given = design_composition(db, SequenceDesign(SEGMENTS, follow=DrawnStroke(*_stroke_of(straight)))).motion
    np.testing.assert_allclose(read_bvh(tmp_path / "given.bvh").global_positions(), given.global_positions(),
                               atol=1e-4)

    hand = {"points": [[300.0, 200.0], [420.0, 260.0], [500.0, 240.0]], "camera": LOCAL.to_json(), "span": [20, 80]}
    design.write_text(json.dumps({**SequenceDesign(SEGMENTS).to_json(), "limbs_follow": {"left_hand": hand}}))
    assert main(["compose", "--design", str(design), "-o", str(tmp_path / "hand.bvh")]) == 0
    pinned = design_composition(db, SequenceDesign(SEGMENTS, limbs_follow={"left_hand": DrawnStroke(
        np.array(hand["points"]), LOCAL, (20, 80))})).motion
    np.testing.assert_allclose(read_bvh(tmp_path / "hand.bvh").global_positions(), pinned.global_positions(),
                               atol=1e-4)
    capsys.readouterr()
    for bad, words in (({"follow": {"camera": camera.to_json()}}, '"follow": a stroke to follow needs "points"'),
                       ({"follow": [1, 2]}, '"follow": a stroke is a JSON object'),
                       ({"limbs_follow": {"tail": hand}}, '"limbs_follow": '),
                       ({"limbs_follow": {"left_hand": {**hand, "span": [5]}}}, '"span" is [first, stop)'),
                       ({"limbs_follow": ["left_hand"]}, '"limbs_follow" maps a limb')):
        design.write_text(json.dumps({**SequenceDesign(SEGMENTS).to_json(), **bad}))
        assert main(["compose", "--design", str(design), "-o", str(tmp_path / "bad.bvh")]) == 1
        assert words in capsys.readouterr().err, bad
    assert not (tmp_path / "bad.bvh").exists()


def _stroke_of(path):
    data = json.loads(Path(path).read_text())
    return np.array(data["points"], float), Camera.from_json(data["camera"])


def test_the_cli_says_when_a_motion_was_bent_less_than_asked_and_refuses_bad_strokes(db, stroke, tmp_path, capsys):
    points, camera = stroke
    long = stroke_file(tmp_path / "long.json", camera.project(np.c_[
        np.zeros(2), np.zeros(2), [0.0, 12.0]] + camera.unproject_to_ground(points[:1]))[0], camera)
    assert main(["compose", "--global", WINDOW, "--follow", long, "-o", str(tmp_path / "a.bvh")]) == 0
    assert "bent less than the stroke asked: its path 15% longer" in capsys.readouterr().out
    (tmp_path / "dot.json").write_text(json.dumps({"points": [[3, 3]], "camera": camera.to_json()}))
    (tmp_path / "none.json").write_text(json.dumps({"camera": camera.to_json()}))
    for bad, words in (("dot.json", "at least 2 distinct"), ("none.json", 'needs "points"'),
                       ("missing.json", "cannot read")):
        assert main(["compose", "--global", WINDOW, "--follow", str(tmp_path / bad), "-o", str(tmp_path / "b.bvh")]) == 1
        assert words in capsys.readouterr().err
    assert not (tmp_path / "b.bvh").exists()
    assert main(["compose", "--global", WINDOW, "--follow-limb", "left_hand", "-o", str(tmp_path / "c.bvh")]) == 1
    assert "LIMB=STROKE.json" in capsys.readouterr().err


def test_the_cli_pins_a_limb_to_its_stroke(db, tmp_path, capsys):
    design = Design("16_15@0", limbs={"left_hand": "14_02@100"})
    motion = composition(db, design).motion
    from dualmotion.motion.body_paths import body_paths
    profile = db.profile_of(db.window_index("16_15@0"))
    hand = LOCAL.project(body_paths(motion, profile).limbs[:, 1])[0] + [0.0, -20.0]
    path = stroke_file(tmp_path / "hand.json", hand, LOCAL)
    out = tmp_path / "hand.bvh"
    assert main(["compose", "--global", "16_15@0", "--left-hand", "14_02@100", "--follow-limb", f"left_hand={path}",
                 "-o", str(out)]) == 0
    expected = composition(db, replace(design, limbs_follow={"left_hand": DrawnStroke(hand, LOCAL)})).motion
    np.testing.assert_allclose(read_bvh(out).global_positions(), expected.global_positions(), atol=1e-4)
    assert not np.allclose(expected.global_positions(), motion.global_positions(), atol=1e-3)
    capsys.readouterr()


def follow_json(points, camera):
    return {"points": points.tolist(), "camera": camera.to_json()}


def test_the_http_api_composes_and_exports_bent_designs(client, db, stroke, sequence_stroke):
    points, camera = stroke
    choice = {"global": {"window": WINDOW}, "follow": follow_json(points, camera)}
    expected = composition(db, Design(WINDOW, follow=DrawnStroke(points, camera)))
    shown = client.post("/api/compose", json=choice)
    assert shown.status_code == 200, shown.text
    body = shown.json()
    assert body["follow"] == {**expected.bend.to_json()} and body["follow"]["full"]
    np.testing.assert_allclose(body["positions"], expected.motion.global_positions(), atol=1e-4)
    assert "follow" not in client.post("/api/compose", json={"global": {"window": WINDOW}}).json()
    bvh = client.post("/api/export", json=choice)
    np.testing.assert_allclose(parse_bvh(bvh.text).global_positions(), expected.motion.global_positions(), atol=1e-4)
    glb = client.post("/api/export.glb", json=choice)
    assert glb.status_code == 200 and glb.content[:4] == b"glTF"

    points, camera = sequence_stroke
    design = {**SequenceDesign(SEGMENTS).to_json(), "follow": follow_json(points, camera)}
    bent = design_composition(db, SequenceDesign(SEGMENTS, follow=DrawnStroke(points, camera))).motion
    shown = client.post("/api/compose/sequence", json=design)
    assert shown.status_code == 200 and shown.json()["follow"]["full"]
    np.testing.assert_allclose(shown.json()["positions"], bent.global_positions(), atol=1e-4)
    bvh = client.post("/api/export/sequence", json=design)
    np.testing.assert_allclose(parse_bvh(bvh.text).global_positions(), bent.global_positions(), atol=1e-4)
    assert client.post("/api/export/sequence.glb", json=design).content[:4] == b"glTF"


def test_limbs_follow_over_the_http_api(client, db):
    from dualmotion.motion.body_paths import body_paths
    design = Design("16_15@0", limbs={"left_hand": "14_02@100"})
    profile = db.profile_of(db.window_index("16_15@0"))
    hand = LOCAL.project(body_paths(composition(db, design).motion, profile).limbs[:, 1])[0] + [0.0, -20.0]
    choice = {"global": {"window": "16_15@0"}, "limbs": {"left_hand": "14_02@100"},
              "limbs_follow": {"left_hand": follow_json(hand, LOCAL)}}
    expected = composition(db, replace(design, limbs_follow={"left_hand": DrawnStroke(hand, LOCAL)})).motion
    shown = client.post("/api/compose", json=choice)
    assert shown.status_code == 200 and "follow" not in shown.json()
    np.testing.assert_allclose(shown.json()["positions"], expected.global_positions(), atol=1e-4)
    sequence = {**SequenceDesign(SEGMENTS).to_json(), "limbs": {"left_hand": [{"window": "14_02@100", "at": 60}]},
                "limbs_follow": {"left_hand": {**follow_json(hand, LOCAL), "span": [60, 160]}}}
    assert client.post("/api/compose/sequence", json=sequence).status_code == 200
    outside = {**sequence, "limbs_follow": {"left_hand": {**follow_json(hand, LOCAL), "span": [60, 900]}}}
    refused = client.post("/api/compose/sequence", json=outside)
    assert refused.status_code == 422 and "span" in refused.json()["detail"]


def test_bad_follow_input_is_refused_naming_the_field(client, stroke):
    points, camera = stroke
    base = {"global": {"window": WINDOW}}
    good = follow_json(points, camera)
    cases = [
        ({"follow": {**good, "points": []}}, "follow.points"),
        ({"follow": {**good, "points": [[1, 2]]}}, "follow stroke: a stroke needs at least 2 distinct points"),
        ({"follow": {**good, "points": [[1, 2], ["NaN", 3]]}}, "follow.points"),
        ({"follow": {**good, "points": [[1, 2], [2e6, 3]]}}, "follow.points"),
        ({"follow": {**good, "points": [[1, 2]] * 10_001}}, "follow.points"),
        ({"follow": {**good, "points": [[640, -90000], [650, -80000]]}}, "follow stroke: stroke point 0"),
        ({"follow": {"points": good["points"]}}, "follow.camera"),
        ({"follow": {**good, "camera": {**good["camera"], "view_projection": [0.0] * 16}}}, "singular"),
        ({"follow": {**good, "colour": "red"}}, "follow.colour"),
        ({"limbs_follow": {"tail": good}}, "limbs_follow.tail"),
        ({"limbs_follow": {"left_hand": {**good, "points": [[4, 4]]}}}, "left_hand follow stroke"),
    ]
    for extra, words in cases:
        answer = client.post("/api/compose", json={**base, **extra})
        assert answer.status_code == 422, (extra.keys(), answer.text[:200])
        assert words in answer.json()["detail"], (words, answer.json()["detail"][:300])


def test_a_saved_design_carries_the_follow_choice(client, db, stroke):
    points, camera = stroke
    made = client.post("/api/designs", json={"name": "follow"}).json()
    entry = {"window": WINDOW, "placement": {"translation": [0.0, 0.0, 0.0], "yaw": 0.0},
             "stroke": points.tolist(), "camera": camera.to_json(), "matches": []}
    plain = {"mode": "two-stage", "stage": "global", "limb": "left_hand", "global": entry, "limbs": {}}
    step = client.post(f"/api/designs/{made['id']}/steps",
                       json={"base_revision": made["revision"], "label": "Path stroke", "state": plain}).json()
    assert "follow" not in step["state"]  # a state that does not follow is kept as before
    unbent = np.array(client.get(f"/api/designs/{made['id']}/motion").json()["positions"])
    step = client.post(f"/api/designs/{made['id']}/steps", json={
        "base_revision": step["revision"], "label": "Follow stroke", "state": {**plain, "follow": True}}).json()
    assert step["state"]["follow"] is True and step["can_undo"]
    expected = composition(db, Design(WINDOW, follow=DrawnStroke(points, camera))).motion
    shown = client.get(f"/api/designs/{made['id']}/motion").json()
    assert shown["follow"]["full"]
    np.testing.assert_allclose(shown["positions"], expected.global_positions(), atol=1e-4)
    # Reloaded, and exported, it is the bent motion; undone, the motion as it was.
    assert client.get(f"/api/designs/{made['id']}").json()["state"]["follow"] is True
    bvh = client.get(f"/api/designs/{made['id']}/export.bvh").text
    np.testing.assert_allclose(parse_bvh(bvh).global_positions(), expected.global_positions(), atol=1e-4)
    assert client.get(f"/api/designs/{made['id']}/export.glb").content[:4] == b"glTF"
    undone = client.post(f"/api/designs/{made['id']}/undo").json()
    assert "follow" not in undone["state"]
    np.testing.assert_allclose(client.get(f"/api/designs/{made['id']}/motion").json()["positions"], unbent, atol=1e-9)
    wrong = client.post(f"/api/designs/{made['id']}/steps", json={
        "base_revision": undone["revision"], "label": "x", "state": {**plain, "follow": "yes"}})
    assert wrong.status_code == 422 and "state.follow" in wrong.json()["detail"]
