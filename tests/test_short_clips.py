"""Clips shorter than a window, on the real default database: each is one window of all its frames,
found by its own stroke at the Fréchet distance of its true frames, and made into motions of its own
length everywhere (window motion, compose, export, grafting, sequences, the command line)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dualmotion.cli import main
from dualmotion.compose import Design, compose
from dualmotion.database import LIMBS, Database
from dualmotion.database.build import build_database
from dualmotion.database.storage import read_dmdb, write_dmdb
from dualmotion.errors import CompositionError, DatabaseError
from dualmotion.evaluate.metrics import motion_errors
from dualmotion.evaluate.study import _held
from dualmotion.io import parse_bvh, read_bvh, write_bvh
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval import query_global, query_local
from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.retrieval.sequence import query_sequence
from dualmotion.sketch import Orbit, local_camera
from dualmotion.sketch.stroke import N_SAMPLES, clean_stroke, resample

CAMERA = Orbit((0.0, 0.0, 0.0), 0.6, 0.7, 7.0).camera(1280, 800)
LOCAL = local_camera(2.5, 0.4, 0.3, 800, 600)
# A second of running (32 frames), a walk (86) and a motorcycle ride (64): short clips of three subjects.
SHORT = {"09_03@0": 32, "02_01@0": 86, "127_01@0": 64}
# Before short clips were kept (git show cf4f024~1:src/dualmotion/database/data/default.json).
BEFORE = {"clips": 154, "windows": 6669, "bytes": 27_447_680}


def true_frames(db, w: int) -> np.ndarray:
    """Rows of window ``w``'s real frames, each once."""
    first = db.window_rows()[w, 0]
    return first + np.arange(db.window_frames[w])


def ground_pixels(db, rows: np.ndarray, at=(0.4, 0.0, -0.3)) -> np.ndarray:
    """The centre of mass of frames ``rows`` on the ground from its first, moved to ``at``, in pixels."""
    path = np.asarray(db.com[rows], float) - db.com[rows[0]]
    pixels, in_front = CAMERA.project(path * [1, 0, 1] + at)
    assert in_front.all()
    return pixels


def test_the_default_database_holds_every_clip_of_a_second_under_30_mb(db):
    short = [c for c, clip in enumerate(db.clips) if clip.frames < db.window_length]
    after = {"clips": len(db.clips), "windows": db.n_windows, "bytes": db.path.stat().st_size}
    print(f"\ndefault database: {BEFORE['clips']} -> {after['clips']} clips, {BEFORE['windows']} -> "
          f"{after['windows']} windows, {BEFORE['bytes'] / 1e6:.1f} -> {after['bytes'] / 1e6:.1f} MB")
    assert (db.shortest, len(db.clips), len(short)) == (30, 245, 91)
    assert after["windows"] == BEFORE["windows"] + len(short) and after["bytes"] < 30_000_000
    for c in short:
        windows = np.flatnonzero(db.window_clip == c)
        assert [db.window_ids[w] for w in windows] == [f"{db.clips[c].id}@0"]
        assert db.window_frames[windows[0]] == db.clips[c].frames >= 30
    assert np.all(db.window_frames[db.window_frames < db.window_length] >= db.shortest)
    assert np.all(db.window_frames[np.isin(db.window_clip, short, invert=True)] == db.window_length)


@pytest.mark.parametrize("window", SHORT)
def test_a_short_windows_rows_walk_its_frames_at_an_even_pace(db, window):
    w = db.window_index(window)
    rows = db.window_rows()[w]
    assert rows.shape == (db.window_length,) and np.all(np.diff(rows) >= 0)
    np.testing.assert_array_equal(np.unique(rows), true_frames(db, w))  # every frame, in order, none beyond
    assert np.bincount(rows - rows[0]).max() <= -(-db.window_length // SHORT[window])  # repeats evenly spread


@pytest.mark.parametrize("window", SHORT)
@pytest.mark.parametrize("space", ["screen", "ground"])
def test_a_short_window_drawn_from_its_own_path_comes_back_first(db, window, space):
    w = db.window_index(window)
    points = ground_pixels(db, true_frames(db, w))
    best = query_global(db, points, CAMERA, space=space)[0]
    assert best.window == window and best.distance < (1e-5 if space == "ground" else 1e-3)


@pytest.mark.parametrize("window", SHORT)
def test_a_short_windows_own_hand_path_finds_it_first_in_the_body_free_local_query(db, window):
    w = db.window_index(window)
    points = LOCAL.project(np.asarray(db.limbs[true_frames(db, w), LIMBS.index("left_hand")], float))[0]
    best = query_local(db, "left_hand", points, LOCAL)[0]
    assert best.window == window and best.distance < 1e-3


@pytest.mark.parametrize("window", SHORT)
def test_a_short_windows_distance_is_the_frechet_distance_of_its_true_frames(db, window):
    """Its repeated rows change nothing: the search resamples every path by arc length."""
    w = db.window_index(window)
    rows = true_frames(db, w)
    rng = np.random.default_rng(int(db.window_frames[w]))
    # A casual stroke: the path drawn with a wobbling hand, so the distance is not zero.
    stroke = ground_pixels(db, rows) + rng.normal(0, 6, (len(rows), 2))
    match = next(m for m in query_global(db, stroke, CAMERA, k=db.n_windows) if m.window == window)
    # Brute force: the true frames alone, placed where the stroke starts on the ground, in pixels.
    start = CAMERA.unproject_to_ground(clean_stroke(stroke)[:1])[0]
    truth = frechet(resample(clean_stroke(stroke), N_SAMPLES), resample(ground_pixels(db, rows, start), N_SAMPLES))
    assert match.distance > 1 and match.distance == pytest.approx(truth, rel=1e-5, abs=1e-3)


@pytest.mark.parametrize("window", SHORT)
def test_a_short_windows_motion_is_its_real_frames(db, window):
    w = db.window_index(window)
    motion = db.window_motion(w)
    assert motion.n_frames == SHORT[window] == db.clips[int(db.window_clip[w])].frames
    paths = body_paths(motion, db.profile_of(w))
    rows = true_frames(db, w)
    np.testing.assert_allclose(paths.com[:, 1], db.com[rows, 1], atol=2e-4)
    np.testing.assert_allclose(paths.com[:, [0, 2]] - paths.com[0, [0, 2]],
                               db.com[rows][:, [0, 2]] - db.com[rows[0], [0, 2]], atol=2e-4)
    np.testing.assert_allclose(paths.limbs, db.limbs[rows], atol=2e-3)


def test_a_short_body_composes_and_exports_at_its_own_length(db, client, tmp_path):
    placement = {"translation": [1.0, 0.0, -2.0], "yaw": 0.7}
    design = Design("02_01@0", placement, {"left_hand": "14_02@10"})
    motion = compose(db, design)
    donor = db.window_index("14_02@10")
    chain = db.profile_of(db.window_index("02_01@0")).chain("left_hand")
    assert motion.n_frames == 86  # the limb covers the body's frames: its window's first 86
    np.testing.assert_array_equal(motion.rotations[:, chain],
                                  db.window_motion(donor).rotations[:86, db.profile_of(donor).chain("left_hand")])
    write_bvh(motion, tmp_path / "short.bvh")
    assert read_bvh(tmp_path / "short.bvh").n_frames == 86
    choice = {"global": {"window": "02_01@0", "placement": placement}, "limbs": {"left_hand": "14_02@10"}}
    assert client.get("/api/windows/09_03@0/motion").json()["frames"] == 32
    assert client.post("/api/compose", json=choice).json()["frames"] == 86
    exported = client.post("/api/export", json=choice)
    assert exported.status_code == 200 and parse_bvh(exported.text, "export.bvh").n_frames == 86
    assert client.post("/api/export.glb", json=choice).status_code == 200


def test_a_limb_window_shorter_than_the_body_is_left_out_with_the_reason(db):
    short = db.window_frames < db.window_length
    long_body = grafted_candidates(db, Design("05_01@0"), "left_hand")
    assert long_body.candidates.points.shape == (db.n_windows - short.sum(), db.window_length, 3)
    assert long_body.left_out.windows == short.sum() == 91
    assert "91 windows are shorter than the body's 100 frames, so their left_hand cannot cover it" \
        in long_body.left_out.reason
    with pytest.raises(CompositionError, match="the left_hand window is 86 frames, shorter than the body's 100"):
        compose(db, Design("05_01@0", limbs={"left_hand": "02_01@0"}))
    # On a body of 86 frames every window of at least 86 frames can be grafted, the shorter ones not.
    on_short = grafted_candidates(db, Design("02_01@0"), "right_foot")
    shorter = int((db.window_frames < 86).sum())
    assert on_short.candidates.points.shape == (db.n_windows - shorter, 86, 3)
    assert on_short.left_out.windows == shorter and "shorter than the body's 86 frames" in on_short.left_out.reason
    assert set(on_short.candidates.original.tolist()) == set(np.flatnonzero(db.window_frames >= 86).tolist())


def test_a_limb_found_on_a_short_body_moves_as_its_shadow(db):
    body = Design("02_01@0")
    target = db.window_index("14_02@10")
    drawn = grafted_candidates(db, body, "left_hand").candidates
    stroke = LOCAL.project(drawn.points[drawn.row_of[target]].astype(float))[0]
    best = query_local(db, "left_hand", stroke, LOCAL, design=body)[0]
    # The stroke traces the ranking's path, before the balance after grafting, which moves the hand a little:
    # the match is measured on the balanced composite it shows (retrieval/balanced_matches.py).
    assert best.window == "14_02@10" and best.distance < 1.0 and len(best.path) == 86
    grafted = compose(db, body.with_limb("left_hand", best.window))
    limb = body_paths(grafted, db.profile_of(db.window_index("02_01@0"))).limbs[:, LIMBS.index("left_hand")]
    np.testing.assert_allclose(best.path, limb, atol=1e-4)
    # A short limb window fits a body no longer than itself.
    assert compose(db, Design("09_03@0", limbs={"head": "02_01@0"})).n_frames == 32


def test_a_sequence_of_one_short_window_is_all_of_it(db):
    w = db.window_index("09_03@0")
    best = query_sequence(db, ground_pixels(db, true_frames(db, w)), CAMERA)[0]
    assert [s.to_json()["clip"] for s in best.segments] == ["09_03"]
    assert (best.segments[0].start, best.segments[0].stop) == (0, 32)


def test_the_command_line_says_what_is_short(db, mocap, tmp_path, capsys):
    assert main(["db", "info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert (info["shortest"], info["short_windows"], len(info["short_clips"])) == (30, 91, 91)
    listed = {c["id"]: c for c in info["clip_list"]}
    assert listed["09_03"] == {"id": "09_03", "frames": 32, "windows": 1, "window_frames": 32}
    assert main(["db", "info"]) == 0
    assert "6,760: 6,669 of 100 frames every 10, 91 shorter" in capsys.readouterr().out
    assert main(["db", "clips", "--grep", "09_03"]) == 0
    assert "1: 09_03@0 (all of it)" in capsys.readouterr().out
    out = tmp_path / "two.dmdb"
    assert main(["db", "build", str(mocap / "cmu-asfamc/09_03.amc.gz"), str(mocap / "cmu-asfamc/05_01.amc.gz"),
                 "-o", str(out), "--shortest", "40"]) == 0
    said = capsys.readouterr().out
    assert "wrote" in said and "left out 1 clips shorter than 40 frames at 30 fps: 09_03" in said
    built = build_database([mocap / "cmu-asfamc/09_03.amc.gz", mocap / "cmu-asfamc/05_01.amc.gz"], out)
    assert (built.short, built.skipped, built.database.window_ids[0]) == (["09_03"], [], "09_03@0")


def test_files_from_before_short_clips_still_open_and_a_short_window_needs_its_header(mocap, tmp_path):
    path = tmp_path / "old.dmdb"
    build_database([mocap / "cmu-asfamc/05_01.amc.gz"], path, shortest=100)
    header, arrays = read_dmdb(path)
    del header["shortest"]  # as every file written before it was
    write_dmdb(path, {k: v for k, v in header.items() if k not in ("arrays", "data_bytes")}, dict(arrays))
    old = Database.open(path)
    assert old.shortest == old.window_length and np.all(old.window_frames == old.window_length)
    build_database([mocap / "cmu-asfamc/09_03.amc.gz"], path)
    header, arrays = read_dmdb(path)
    del header["shortest"]
    write_dmdb(path, {k: v for k, v in header.items() if k not in ("arrays", "data_bytes")}, dict(arrays))
    with pytest.raises(DatabaseError, match="windows run past the end of their clips"):
        Database.open(path)


def test_the_study_measures_a_design_that_ends_early_standing_in_its_last_pose(db):
    design = compose(db, Design("02_01@0"))
    held = _held(design, db.window_length)
    assert held.n_frames == db.window_length and _held(held, 50).n_frames == db.window_length  # never cut
    np.testing.assert_array_equal(held.rotations[:86], design.rotations)
    np.testing.assert_array_equal(held.rotations[86:], np.repeat(design.rotations[-1:], 14, axis=0))
    reference = compose(db, Design("05_01@0"))
    assert motion_errors(held, reference).position_m > 0  # measurable against a whole window


def test_bandai_namco_dashes_of_a_second_are_kept_and_shorter_ones_named(mocap, tmp_path):
    names = ["dash_active", "dash_angry", "dash_normal", "dash_happy"]  # 85, 74, 20 and 117 frames at 30 fps
    files = [mocap / "bandai-namco" / "dataset-1" / f"dataset-1_{name}_001.bvh.gz" for name in names]
    report = build_database(files, tmp_path / "dashes.dmdb")
    db = report.database
    assert report.short == ["dataset-1_dash_active_001", "dataset-1_dash_angry_001"]
    assert report.skipped == ["dataset-1_dash_normal_001"]  # two thirds of a second
    assert db.window_ids[:3] == ["dataset-1_dash_active_001@0", "dataset-1_dash_angry_001@0",
                                 "dataset-1_dash_happy_001@0"]
    assert db.window_frames.tolist() == [85, 74, 100, 100]
    w = db.window_index("dataset-1_dash_angry_001@0")
    best = query_global(db, ground_pixels(db, true_frames(db, w)), CAMERA, space="ground")[0]
    assert best.window == "dataset-1_dash_angry_001@0" and db.window_motion(w).n_frames == 74
