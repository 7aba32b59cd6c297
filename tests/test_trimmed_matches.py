"""A timed stroke's match lasts what the pen drew: each window's beginning of that length, its frames,
shadow and pace, and a design of that body composed, queried on, saved and exported for those frames alone."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dualmotion.cli import main
from dualmotion.compose import Design, compose
from dualmotion.errors import CompositionError
from dualmotion.io import read_bvh
from dualmotion.motion.mass import centre_of_mass
from dualmotion.retrieval import index, query_global, query_local
from dualmotion.retrieval.trim import SHORTEST, lasting
from dualmotion.sketch import Orbit, local_camera

CAMERA = Orbit(target=[0.0, 0.0, 2.0], azimuth=0.3, elevation=0.9, distance=9.0).camera(1280, 800)
HAND_CAMERA = local_camera(2.5, 0.0, 0.2, 800, 600)


def short_walk(metres: float = 1.5, pace: float = 1.3) -> tuple[np.ndarray, np.ndarray]:
    """A gently curving stroke ``metres`` long on the ground, drawn at ``pace`` m/s: pixels and seconds."""
    s = np.linspace(0.0, metres, 60)
    return CAMERA.project(np.column_stack([0.05 * s ** 2, np.zeros(60), s]))[0], s / pace


@pytest.mark.parametrize("space", ["ground", "screen"])
@pytest.mark.parametrize("pace", [1.3, 3.0])
def test_a_short_timed_stroke_gets_motions_as_long_and_as_fast_as_drawn(db, space, pace):
    points, seconds = short_walk(1.5, pace)
    for match in query_global(db, points, CAMERA, space, k=5, times=seconds):
        assert abs(match.frames / db.fps - seconds[-1]) <= 0.3 * seconds[-1] + 2 / db.fps, match
        assert abs(match.speed - pace) <= 0.3 * pace, match
        assert len(match.polyline) <= match.frames * db.window_length / db.window_frames[db.window_index(match.window)] + 1
    # Untimed, the same shape is matched whole: its windows last all their frames.
    for match in query_global(db, points, CAMERA, space, k=5):
        assert match.frames == db.window_frames[db.window_index(match.window)]


@pytest.mark.parametrize("frames", [42, 41, 43])
def test_a_stroke_traced_over_a_windows_beginning_at_its_pace_gets_beginnings_as_long(db, frames):
    w = db.window_index("16_15@0")
    path = db.global_trajectories()[w].astype(float)[:frames]  # its first frames
    ground = np.column_stack([path[:, 0], np.zeros(len(path)), path[:, 1]])
    points = CAMERA.project(ground)[0]
    matches = query_global(db, points, CAMERA, "ground", k=5, times=np.arange(len(path)) / db.fps)
    # Every match is a window's first 42 frames (the length of the series nearest 41 to 43), a walk.
    assert lasting(db, (frames - 1) / db.fps) == 42
    assert [m.frames for m in matches] == [42] * 5
    assert all(abs(m.speed - 1.3) < 0.3 for m in matches), matches
    if frames == 42:  # drawn over as many frames as it is matched by: its own beginning, to the float32
        own = matches[0]
        assert own.window == "16_15@0" and own.distance < 1e-5
        steps = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
        assert own.speed == pytest.approx(steps * db.fps / 41, rel=1e-5)


def test_a_beginning_is_as_long_as_the_pen_drew_to_within_a_twentieth(db):
    for seconds in np.linspace(0.3, 3.2, 300):
        frames = lasting(db, seconds) or db.window_length
        assert abs(frames / (seconds * db.fps + 1) - 1) <= 0.05 or frames == db.window_length
    assert lasting(db, 0.05) == SHORTEST and lasting(db, 3.3) is None and lasting(db, 30.0) is None


def test_a_body_of_a_windows_first_frames_composes_and_is_queried_on_as_those_frames(db):
    design = Design("16_15@0", frames=40)
    assert compose(db, design).n_frames == 40
    whole = compose(db, Design("16_15@0"))
    np.testing.assert_allclose(compose(db, design).global_positions(), whole.global_positions()[:40], atol=1e-9)
    # Limbs are matched as they will move on those 40 frames.
    points = HAND_CAMERA.project(np.column_stack([np.linspace(-0.2, 0.2, 20), np.full(20, 1.0), np.zeros(20)]))[0]
    for match in query_local(db, "left_hand", points, HAND_CAMERA, k=3, design=design):
        assert len(match.path) == 40
    assert compose(db, design.with_limb("left_hand", "14_02@120")).n_frames == 40
    with pytest.raises(CompositionError, match="has 100 frames, not 101"):
        compose(db, Design("16_15@0", frames=101))
    for bad in (1, 0, 2.5, True):
        with pytest.raises(CompositionError, match="at least 2 frames"):
            Design("16_15@0", frames=bad)
    assert SHORTEST >= 2  # no timed match is shorter than a body may be


def test_the_api_answers_compose_and_save_the_frames_a_timed_match_keeps(db, client):
    points, seconds = short_walk()
    body = {"points": points.tolist(), "camera": CAMERA.to_json(), "space": "ground", "times": seconds.tolist()}
    best = client.post("/api/query/global", json=body).json()["matches"][0]
    assert best["frames"] < db.window_length
    choice = {"global": {"window": best["window"], "placement": best["placement"], "frames": best["frames"]},
              "limbs": {}}
    shown = client.post("/api/compose", json=choice)
    assert shown.status_code == 200 and shown.json()["frames"] == best["frames"]
    bvh = client.post("/api/export", json=choice)
    assert bvh.status_code == 200 and f"Frames: {best['frames']}" in bvh.text
    too_many = {**choice, "global": {**choice["global"], "frames": 100_000}}
    refused = client.post("/api/compose", json=too_many)
    assert refused.status_code == 422
    assert refused.json()["detail"] == f"global.frames is 100000: window {best['window']} has " \
                                       f"{db.window_frames[db.window_index(best['window'])]} frames"
    # A design keeps them with its state, and its motion is those frames.
    design = client.post("/api/designs", json={}).json()
    state = {"global": {"window": best["window"], "placement": best["placement"], "frames": best["frames"],
                        "stroke": points.tolist(), "times": seconds.tolist(), "camera": CAMERA.to_json(),
                        "matches": []}}
    saved = client.post(f"/api/designs/{design['id']}/steps", json={"base_revision": design["revision"], "state": state})
    assert saved.status_code == 200, saved.text
    assert saved.json()["state"]["global"]["frames"] == best["frames"]
    kept = saved.json()["revision"]
    wrong = client.post(f"/api/designs/{design['id']}/steps",
                        json={"base_revision": kept, "state": {"global": {**state["global"], "frames": 100_000}}})
    assert wrong.status_code == 422 and "global.frames is 100000" in wrong.json()["detail"]
    assert client.get(f"/api/designs/{design['id']}").json()["revision"] == kept  # nothing stored
    motion = client.get(f"/api/designs/{design['id']}/motion")
    assert motion.status_code == 200 and motion.json()["frames"] == best["frames"]


def test_the_cli_composes_a_windows_first_frames(db, tmp_path, capsys):
    out = tmp_path / "short.bvh"
    assert main(["compose", "--global", "16_15@0", "--frames", "40", "-o", str(out)]) == 0
    assert read_bvh(out).n_frames == 40
    capsys.readouterr()
    stroke = tmp_path / "stroke.json"
    points, seconds = short_walk()
    stroke.write_text(json.dumps({"points": points.tolist(), "times": seconds.tolist(), "camera": CAMERA.to_json()}))
    assert main(["query", "--stage", "global", "--stroke", str(stroke), "--space", "ground", "--json"]) == 0
    best = json.loads(capsys.readouterr().out)[0]
    assert best["frames"] < db.window_length
    assert main(["compose", "--design", str(stroke), "--frames", "40", "-o", str(out)]) == 1
    assert "--frames go with --global" in capsys.readouterr().err


def test_the_cli_queries_limbs_on_a_windows_first_frames(tmp_path, capsys):
    stroke = tmp_path / "hand.json"
    points = HAND_CAMERA.project(np.column_stack([np.linspace(-0.2, 0.2, 20), np.full(20, 1.0), np.zeros(20)]))[0]
    stroke.write_text(json.dumps({"points": points.tolist(), "camera": HAND_CAMERA.to_json()}))
    assert main(["query", "--stage", "local", "--limb", "left_hand", "--body", "16_15@0", "--body-frames", "40",
                 "--stroke", str(stroke), "--json", "-k", "2"]) == 0
    assert [len(m["path"]) for m in json.loads(capsys.readouterr().out)] == [40, 40]


@pytest.mark.parametrize("space", ["ground", "screen"])
def test_a_trimmed_shadow_is_the_motion_its_choice_composes(db, space):
    # Each of the five shadows shows the centre of mass of the body that choosing it composes, frame for
    # frame (a short clip's rows repeat its frames at an even pace), and ends where that body does.
    points, seconds = short_walk()
    for match in query_global(db, points, CAMERA, space, k=5, times=seconds):
        w = db.window_index(match.window)
        motion = compose(db, Design(match.window, match.placement, frames=match.frames))
        assert motion.n_frames == match.frames
        com = centre_of_mass(motion.global_positions(), db.profile_of(w)) * [1.0, 0.0, 1.0]
        rows = np.arange(db.window_length) * db.window_frames[w] // db.window_length
        expected = CAMERA.project(com[rows[rows < match.frames]])[0]
        assert np.abs(expected - match.polyline).max() < 0.5, match.window  # the stored centre of mass is float32


def test_the_indexes_of_beginnings_kept_are_the_last_used(db):
    lengths = [10, 11, 12, 13, 14, 15, 16, 17, 18]
    first = index.global_candidates(db, lengths[0])
    for frames in lengths:
        index.global_candidates(db, frames)
        assert index.global_candidates(db, lengths[0]) is first  # used again: kept
    kept = [key for key in index._kept[db] if isinstance(key, tuple) and key[1] is not None]
    assert len(kept) == index.BEGINNINGS and ("global", lengths[0]) in kept
    assert ("global", lengths[1]) not in kept  # the least recently used went
    assert index.global_candidates(db) is index.global_candidates(db)  # whole windows are always kept
