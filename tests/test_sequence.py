"""Long strokes as sequences of clip segments on the default database: the path followed, junctions unseen."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from fastapi import HTTPException
from fastapi.testclient import TestClient
from scipy.spatial.transform import Rotation

from dualmotion.cli import main
from dualmotion.compose.sequence import compose_sequence, read_design
from dualmotion.compose.sequence_design import read_sequence_design
from dualmotion.compose.transition import BLEND
from dualmotion.errors import CompositionError
from dualmotion.evaluate.simulated_user import NoiseModel, draw_stroke
from dualmotion.io import read_bvh
from dualmotion.motion.mass import centre_of_mass
from dualmotion.retrieval import query_global
from dualmotion.retrieval import sequence as seq
from dualmotion.retrieval.frechet import frechet
from dualmotion.server import create_app
from dualmotion.server.sequence_routes import fitting
from dualmotion.sketch import Orbit
from dualmotion.sketch.stroke import resample
from test_transition import junction_slides


def route() -> np.ndarray:
    """4 m forward, a quarter turn to the left, 3 m on: points on the ground ``(n, 3)``."""
    straight = np.c_[np.zeros(40), np.zeros(40), np.linspace(0, 4, 40)]
    turn = np.linspace(0, np.pi / 2, 20)[1:]
    arc = np.c_[0.6 - 0.6 * np.cos(turn), np.zeros(19), 4 + 0.6 * np.sin(turn)]
    on = np.c_[np.linspace(0.6, 3.6, 30)[1:], np.zeros(29), np.full(29, 4.6)]
    return np.vstack([straight, arc, on])


@pytest.fixture(scope="module")
def camera():
    return Orbit(target=[1.8, 0.0, 2.5], azimuth=-2.4, elevation=0.95, distance=10.0).camera(1280, 800)


# A casual stroke aimed at where the route goes: the pen wobbles, shakes and speeds up and down as
# the study's users do, but the stroke is not drawn a tenth too big or cut short (the study's end and
# scale errors alone would put it half a metre off a 7.6 m route).
AIMED = NoiseModel(end_error=0.02, scale_sd=0.03, offset=0.01)


@pytest.fixture(scope="module")
def best(db, camera):
    stroke = draw_stroke(camera.project(route())[0], np.random.default_rng(2), AIMED)
    matches = seq.query_sequence(db, stroke, camera, k=5)
    return stroke, matches


def motion_of(db, match):
    return compose_sequence(db, match.segments)


def junctions(match) -> list[int]:
    lengths = [s.stop - s.start for s in match.segments]
    return list(np.cumsum(lengths)[:-1])


def test_a_long_route_becomes_a_sequence_that_follows_it(db, best, camera):
    stroke, matches = best
    assert len(matches) == 5 and all(len(m.segments) >= 2 for m in matches)
    assert [m.distance for m in matches] == sorted(m.distance for m in matches)
    motion = motion_of(db, matches[0])
    profile = db.profiles[db.clips[[c.id for c in db.clips].index(matches[0].segments[0].clip)].skeleton]
    com = centre_of_mass(motion.global_positions(), profile)[:, [0, 2]]
    drawn = camera.unproject_to_ground(stroke)[:, [0, 2]]
    assert frechet(resample(com, 64), resample(route()[:, [0, 2]], 64)) <= 0.4
    assert frechet(resample(com, 64), resample(drawn, 64)) <= 0.25
    # The shadow is the composed motion's centre of mass, on the canvas.
    np.testing.assert_allclose(matches[0].polyline, camera.project(com[:, [0, 0, 1]] * [1, 0, 1])[0], atol=1e-6)


def angular_speed(motion) -> np.ndarray:
    """Degrees per frame of every joint's local rotation, ``(F - 1, J)``."""
    q = Rotation.from_quat(motion.rotations[:-1].reshape(-1, 4)).inv() * Rotation.from_quat(
        motion.rotations[1:].reshape(-1, 4))
    return np.degrees(q.magnitude()).reshape(motion.n_frames - 1, -1)


def test_junctions_keep_planted_feet_and_joint_speeds(db, best):
    held = 0
    for match in best[1]:
        motion = motion_of(db, match)
        profile = db.profiles[next(c for c in db.clips if c.id == match.segments[0].clip).skeleton]
        # The fastest any joint turns inside the segments themselves.
        inside = max(angular_speed(compose_sequence(db, [s])).max() for s in match.segments)
        speeds = angular_speed(motion)
        for j in junctions(match):
            assert speeds[max(0, j - 5):j + 15].max() <= inside
            slides = junction_slides(motion, profile, j, round(BLEND * motion.fps))
            assert all(s < 0.02 for s in slides.values()), slides
            held += len(slides)
    assert held >= 3  # planted feet were there to hold


def test_no_sequence_outside_the_candidates_costs_less_than_the_bound(db, camera):
    stroke = draw_stroke(camera.project(route())[0], np.random.default_rng(8), AIMED)
    few = seq.query_sequence(db, stroke, camera, k=5, candidates=4)
    many = seq.query_sequence(db, stroke, camera, k=40, candidates=40)
    inside = [[(s.clip, s.start) for s in m.segments] for m in few]
    kept = {tuple(segments) for segments in inside}
    bound = few[0].bound
    assert all(m.bound == bound for m in few) and bound > 0
    # A wider search finds the same best ones first, and nothing outside the narrow one below its bound.
    assert all(wide <= narrow + 1e-9 for wide, narrow in zip([m.distance for m in many], [m.distance for m in few]))
    for m in many:
        key = tuple((s.clip, s.start) for s in m.segments)
        if not set(key) <= {pair for segments in inside for pair in segments} and key not in kept:
            assert m.distance >= bound - 1e-9
    assert all(m.exact == (m.distance <= m.bound) for m in few + many)


def test_the_kept_nearest_poses_are_the_k_d_trees_answers(db):
    rows = np.random.default_rng(3).choice(len(db.com) - 2, 50) + 1
    for which, side in (("window starts", -1), ("frames", 1)):
        direct = seq._poses(db, which).query(seq._features(db, rows, side))[0] / np.sqrt(seq.POSE_SIZE)
        first = seq._nearest_pose(db, which, rows)  # looked up
        again = seq._nearest_pose(db, which, np.concatenate([rows[::-1], rows[:5]]))  # kept, repeats and all
        np.testing.assert_array_equal(first, direct)
        np.testing.assert_array_equal(again, np.concatenate([direct[::-1], direct[:5]]))


def test_a_stroke_one_window_covers_behaves_as_the_global_query(db, camera):
    short = draw_stroke(camera.project(route()[:25])[0], np.random.default_rng(2), AIMED)
    sequences = seq.query_sequence(db, short, camera, k=5)
    matches = query_global(db, short, camera, "ground", 5)
    assert [len(s.segments) for s in sequences] == [1] * 5
    assert [(s.segments[0].clip, s.segments[0].start) for s in sequences] == [(m.clip, m.start) for m in matches]
    assert [s.distance for s in sequences] == [m.distance for m in matches]
    assert all(s.exact and s.to_json()["bound"] is None for s in sequences)  # every window was a candidate


def test_the_cli_prints_sequences_and_composes_one_as_a_design(db, best, camera, tmp_path, capsys):
    stroke_file = tmp_path / "stroke.json"
    stroke_file.write_text(json.dumps({"points": best[0].tolist(), "camera": camera.to_json()}))
    assert main(["query", "--stage", "global", "--sequence", "--stroke", str(stroke_file), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert len(printed) == 5
    assert set(printed[0]) >= {"segments", "distance", "polyline"}
    assert set(printed[0]["segments"][0]) == {"clip", "start", "stop", "placement"}
    design = tmp_path / "design.json"
    design.write_text(json.dumps(printed[0]))
    out = tmp_path / "long.bvh"
    assert main(["compose", "--design", str(design), "-o", str(out)]) == 0
    expected = compose_sequence(db, read_design(printed[0], "design"))
    np.testing.assert_allclose(read_bvh(out).global_positions(), expected.global_positions(), atol=1e-4)
    assert main(["query", "--stage", "local", "--limb", "head", "--sequence", "--stroke", str(stroke_file)]) == 1
    assert "--stage local --sequence needs --design" in capsys.readouterr().err
    assert main(["compose", "--design", str(design), "--global", "16_15@0", "-o", str(out)]) == 1
    assert "one of them" in capsys.readouterr().err


def test_a_stroke_longer_than_a_minute_of_running_is_refused(db):
    from dualmotion.errors import StrokeError
    from dualmotion.sketch import Camera

    camera = Camera.look_at([0, 400, 1], [0, 0, 0], [0, 1, 0], 60, 1280, 800)  # half a kilometre across
    with pytest.raises(StrokeError, match="at most 200 m"):
        seq.query_sequence(db, [[100, 400], [1200, 400]], camera)


def test_bad_sequence_designs_are_refused_naming_what_is_wrong():
    for bad, words in (({}, "at least one segment"), ({"segments": []}, "at least one segment"),
                       ({"segments": [{"clip": "16_15", "start": 0}]}, "segment 0 must have"),
                       ({"segments": [{"clip": "16_15", "start": 0.5, "stop": 9, "placement": {}}]}, "whole frame"),
                       ({"segments": [{"clip": "16_15", "start": 0, "stop": 9, "placement": {"yaw": 0}}]},
                        "placement"),
                       ({"segments": [{"clip": "a", "start": 0, "stop": 9,
                                       "placement": {"translation": [0, 0, 0], "yaw": 0}}],
                         "limbs": {"head": "x@0"}}, "maps head to a list of pieces")):
        with pytest.raises(CompositionError, match=words):
            read_sequence_design(bad, "d.json")


def test_the_api_offers_the_same(db, best, camera, tmp_path):
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        answer = client.post("/api/query/sequence", json={"points": best[0].tolist(), "camera": camera.to_json()})
        assert answer.status_code == 200, answer.text
        sequences = answer.json()["sequences"]
        assert [s["segments"] for s in sequences] == [m.to_json()["segments"] for m in best[1]]
        design = {"segments": sequences[0]["segments"]}
        shown = client.post("/api/compose/sequence", json=design)
        assert shown.status_code == 200 and shown.json()["frames"] == sum(
            s["stop"] - s["start"] for s in design["segments"])
        bvh = client.post("/api/export/sequence", json=design)
        assert bvh.status_code == 200 and bvh.text.startswith("HIERARCHY")
        long = {"segments": design["segments"] * 40}
        too_long = client.post("/api/compose/sequence", json=long)
        assert too_long.status_code == 422 and "at most 60 s" in too_long.json()["detail"]
        unknown = client.post("/api/compose/sequence", json={"segments": [{**design["segments"][0], "clip": "nope"}]})
        assert unknown.status_code == 422 and "nope" in unknown.json()["detail"]
        empty = client.post("/api/query/sequence", json={"points": [[3, 3]], "camera": camera.to_json()})
        assert empty.status_code == 422 and "distinct" in empty.json()["detail"]


def test_the_api_answers_only_sequences_it_composes(db, best, camera, tmp_path):
    # A stroke drawn for longer than a design may last is refused before any search, saying what to do;
    # one that fits is answered with the sequences of at most MAX_SECONDS, the ones compose takes.
    points = best[0].tolist()
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        slow = {"points": points, "camera": camera.to_json(), "times": np.linspace(0, 80, len(points)).tolist()}
        refused = client.post("/api/query/sequence", json=slow)
        assert refused.status_code == 422
        assert refused.json()["detail"] == ("the stroke lasts 80.0 s as timed; designs are at most 60 s: "
                                            "draw it faster, give a time_scale of at most 0.75, or leave its times out")
        scaled = client.post("/api/query/sequence", json={**slow, "time_scale": 0.25})
        assert scaled.status_code == 200, scaled.text
        for sequence in scaled.json()["sequences"]:
            assert sum(s["stop"] - s["start"] for s in sequence["segments"]) <= 60 * db.fps
            assert client.post("/api/compose/sequence", json={"segments": sequence["segments"]}).status_code == 200
    # Sequences longer than that are left out of the answer; when every one is, the answer is a 422 naming it.
    long = replace(best[1][0], segments=best[1][0].segments * 40)
    assert fitting(db, [long, best[1][1]]) == [best[1][1]]
    with pytest.raises(HTTPException, match="designs are at most 60 s"):
        fitting(db, [long])
