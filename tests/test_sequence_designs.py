"""Sequence designs on the server: the design state that holds a sequence (and limbs over it), its
undo history and exports, and the endpoints that change one segment (``/api/query/segment``) or go on from the end
(``/api/query/extend``), on the default database."""

from __future__ import annotations

import numpy as np
import pytest
from test_sequence import route

from dualmotion.io import parse_bvh
from dualmotion.sketch import Orbit


@pytest.fixture(scope="module")
def camera():
    return Orbit(target=[1.8, 0.0, 2.5], azimuth=-2.4, elevation=0.95, distance=10.0).camera(1280, 800)


@pytest.fixture(scope="module")
def found(client, camera):
    answer = client.post("/api/query/sequence", json={"points": camera.project(route())[0].tolist(),
                                                      "camera": camera.to_json()})
    assert answer.status_code == 200, answer.text
    return answer.json()["sequences"]


def sequence_state(found, camera, **changes) -> dict:
    return {"mode": "two-stage", "stage": "global", "sequence": {
        "segments": found[0]["segments"], "stroke": [[1, 2], [30, 40]], "camera": camera.to_json(),
        "matches": found, "segment": None, "limbs": {}, **changes}}


def new_design(client) -> dict:
    return client.post("/api/designs", json={"name": "long walk"}).json()


def step(client, design: dict, state: dict):
    return client.post(f"/api/designs/{design['id']}/steps",
                       json={"base_revision": design["revision"], "label": "step", "state": state})


def frames(segments) -> int:
    return sum(s["stop"] - s["start"] for s in segments)


def test_a_sequence_design_is_kept_undone_redone_and_exported(client, found, camera):
    design = new_design(client)
    first = sequence_state(found, camera)
    design = step(client, design, first).json()
    other = sequence_state(found, camera, segments=found[1]["segments"])
    design = step(client, design, other).json()
    assert design["state"]["sequence"] == other["sequence"] and design["state"]["global"] is None
    back = client.post(f"/api/designs/{design['id']}/undo").json()
    assert back["state"]["sequence"] == first["sequence"]
    again = client.post(f"/api/designs/{design['id']}/redo").json()
    assert again["state"]["sequence"] == other["sequence"]
    # What the design shows and exports is the sequence's composed motion, every frame of it.
    shown = client.get(f"/api/designs/{design['id']}/motion").json()
    direct = client.post("/api/compose/sequence", json={"segments": other["sequence"]["segments"]}).json()
    assert shown["frames"] == frames(found[1]["segments"]) and shown["positions"] == direct["positions"]
    bvh = parse_bvh(client.get(f"/api/designs/{design['id']}/export.bvh").text)
    assert bvh.n_frames == shown["frames"]
    glb = client.get(f"/api/designs/{design['id']}/export.glb")
    assert glb.status_code == 200 and glb.content[:4] == b"glTF"
    direct_glb = client.post("/api/export/sequence.glb", json={"segments": other["sequence"]["segments"]})
    assert direct_glb.status_code == 200 and direct_glb.content == glb.content


def test_a_limb_over_the_sequence_is_kept_with_it(client, found, camera):
    segments = found[0]["segments"]
    hand = Orbit(target=[0, 0, 0], azimuth=0.0, elevation=0.2, distance=2.5).camera(800, 600)
    t = np.linspace(0, 1, 40)
    wave = np.c_[0.3 + 0.15 * np.sin(6 * np.pi * t), 0.1 + 0.6 * np.minimum(1, 3 * t), 0.2 + 0 * t]
    stroke = hand.project(wave)[0].tolist()
    answer = client.post("/api/query/sequence", json={"points": stroke, "camera": hand.to_json(), "limb": "left_hand",
                                                      "design": {"segments": segments}})
    assert answer.status_code == 200, answer.text
    matches = answer.json()["sequences"]
    limb = {"pieces": matches[0]["limbs"]["left_hand"], "stroke": stroke, "camera": hand.to_json(),
            "matches": matches}
    state = sequence_state(found, camera, limbs={"left_hand": limb})
    design = step(client, new_design(client), state).json()
    assert design["state"]["sequence"]["limbs"]["left_hand"] == limb
    shown = client.get(f"/api/designs/{design['id']}/motion").json()
    direct = client.post("/api/compose/sequence", json={"segments": segments,
                                                        "limbs": {"left_hand": limb["pieces"]}}).json()
    assert shown["positions"] == direct["positions"]
    unknown = sequence_state(found, camera, limbs={"left_hand": {**limb, "pieces": [{"window": "nope@0", "at": 0}]}})
    refused = step(client, client.get(f"/api/designs/{design['id']}").json(), unknown)
    assert refused.status_code == 404 and "nope" in refused.json()["detail"]


def test_designs_of_one_window_still_open_as_they_were(client, camera):
    match = client.post("/api/query/global", json={"points": [[600, 500], [650, 450], [700, 420], [760, 400]],
                                                   "camera": camera.to_json(), "space": "ground"}).json()["matches"][0]
    # A state saved before designs could be sequences: no "sequence" key at all.
    old = {"mode": "two-stage", "stage": "global", "limb": "left_hand", "limbs": {}, "camera_state": {},
           "global": {"window": match["window"], "placement": match["placement"], "stroke": [[1, 2], [3, 4]],
                      "camera": camera.to_json(), "matches": [match]}}
    design = step(client, new_design(client), old).json()
    opened = client.get(f"/api/designs/{design['id']}").json()
    assert opened["state"] == old
    assert client.get(f"/api/designs/{design['id']}/motion").json()["frames"] == 100


def test_bad_sequence_states_are_refused(client, found, camera):
    design = new_design(client)
    segment = found[0]["segments"][0]
    long = [segment] * (60 * 30 // (segment["stop"] - segment["start"]) + 1)
    for state, status, words in [
            (sequence_state(found, camera, segments=long), 422, "at most 60 s"),
            (sequence_state(found, camera, segments=[]), 422, "at least 1"),
            (sequence_state(found, camera, segment=len(found[0]["segments"])), 422, "does not exist"),
            (sequence_state(found, camera, segments=[{**segment, "clip": "nope"}]), 404, "nope"),
            (sequence_state(found, camera, segments=[{**segment, "start": 5000, "stop": 5010}]), 422, "no frames"),
            ({**sequence_state(found, camera), "limbs": {"head": {"window": "02_01@0", "stroke": [],
                                                                  "camera": camera.to_json()}}}, 422, "sequence.limbs"),
            ({**sequence_state(found, camera), "global": {"window": "02_01@0", "placement": {}, "stroke": [],
                                                          "camera": camera.to_json()}}, 422, "not both")]:
        answer = step(client, design, state)
        assert answer.status_code == status and words in answer.json()["detail"], (words, answer.text)


def test_changing_one_segment_keeps_the_others(client, found, camera):
    segments = found[0]["segments"]
    for index in range(len(segments)):
        answer = client.post("/api/query/segment", json={"segments": segments, "index": index,
                                                         "camera": camera.to_json()})
        assert answer.status_code == 200, answer.text
        alternatives = answer.json()["sequences"]
        assert len(alternatives) == 5
        for alternative in alternatives:
            changed = alternative["segments"]
            assert changed[:index] == segments[:index]
            assert changed[index]["clip"] + f"@{changed[index]['start']}" != segments[index]["clip"] + \
                f"@{segments[index]['start']}"
            # Later segments: the same frames of the same clips, with their own turns, joined on anew.
            assert [(s["clip"], s["start"], s["stop"], s["placement"]["yaw"]) for s in changed[index + 1:]] == \
                [(s["clip"], s["start"], s["stop"], s["placement"]["yaw"]) for s in segments[index + 1:]]
            assert len(alternative["polyline"]) == frames(changed)
        costs = [a["distance"] for a in alternatives]
        assert costs == sorted(costs)


def test_extending_from_the_end_keeps_the_sequence_and_adds_segments(client, found, camera):
    segments = found[0]["segments"]
    end = route()[-1]
    on = np.c_[np.linspace(end[0], end[0] + 6, 40), np.zeros(40), np.full(40, end[2]) - np.linspace(0, 2, 40)]
    body = {"points": camera.project(on)[0].tolist(), "camera": camera.to_json(), "segments": segments}
    for partial in (True, False):
        answer = client.post("/api/query/extend", json={**body, "partial": partial})
        assert answer.status_code == 200, answer.text
        longer = answer.json()["sequences"]
        assert len(longer) == 5
        for sequence in longer:
            assert sequence["segments"][:len(segments)] == segments and len(sequence["segments"]) > len(segments)
    shown = client.post("/api/compose/sequence", json={"segments": longer[0]["segments"]}).json()
    # The new segments go on from where the old ones end, toward the stroke's end.
    start = np.asarray(shown["com"][frames(segments)])[[0, 2]]
    finish = np.asarray(shown["com"][-1])[[0, 2]]
    assert np.linalg.norm(start - end[[0, 2]]) < 0.5 and np.linalg.norm(finish - on[-1, [0, 2]]) < 1.0


def test_bad_edit_queries_are_refused(client, found, camera):
    segments = found[0]["segments"]
    long = [segments[0]] * (60 * 30 // (segments[0]["stop"] - segments[0]["start"]) + 1)
    stroke = [[600, 500], [650, 450], [700, 420]]
    for path, body, words in [
            ("segment", {"segments": segments, "index": len(segments), "camera": camera.to_json()}, "past the last"),
            ("segment", {"segments": segments, "index": -1, "camera": camera.to_json()}, "greater than or equal"),
            ("segment", {"segments": [], "index": 0, "camera": camera.to_json()}, "at least 1"),
            ("segment", {"segments": long, "index": 0, "camera": camera.to_json()}, "at most 60 s"),
            ("segment", {"segments": [{**segments[0], "clip": "nope"}], "index": 0, "camera": camera.to_json()},
             "nope"),
            ("extend", {"segments": long, "points": stroke, "camera": camera.to_json()}, "at most 60 s"),
            ("extend", {"segments": segments, "points": [[3, 3]], "camera": camera.to_json()}, "distinct"),
            ("extend", {"segments": segments, "camera": camera.to_json()}, "points")]:
        answer = client.post(f"/api/query/{path}", json=body)
        assert answer.status_code == 422 and words in answer.json()["detail"], (path, words, answer.text)


def test_an_extension_past_a_minute_is_refused(client, camera):
    at = {"translation": [0.0, 0.0, 0.0], "yaw": 0.0}
    segments = [{"clip": "14_02", "start": 0, "stop": 1356, "placement": at},
                {"clip": "14_06", "start": 0, "stop": 444, "placement": at}]  # 60 s: no frame more
    stroke = camera.project(np.c_[np.zeros(20), np.zeros(20), np.linspace(0, 5, 20)])[0].tolist()
    answer = client.post("/api/query/extend", json={"segments": segments, "points": stroke,
                                                    "camera": camera.to_json()})
    assert answer.status_code == 422 and "at most 60 s" in answer.json()["detail"], answer.text
