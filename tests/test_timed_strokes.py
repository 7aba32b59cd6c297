"""Strokes that carry time: validated, exact top k for the combined distance, untimed answers as before,
and action words that narrow the search exactly.

Brute force here builds every candidate's space-time curve with plain numpy (its own projection,
placement and arc-length resampling with the time carried along), computes every distance with the
kernel run to the end, and sorts by (distance, window).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.compose import Design
from dualmotion.database import LIMBS
from dualmotion.errors import DatabaseError, StrokeError
from dualmotion.retrieval import query_global, query_local, query_one_stage_limb
from dualmotion.retrieval.bounds import summarise, timed_end_bound
from dualmotion.retrieval.candidates import path_length
from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.retrieval.queries import ground_query
from dualmotion.retrieval.index import ground_candidates, world_limb_candidates
from dualmotion.retrieval.sequence import (PACE_FLOOR, _pace, _part_options, _row, paces_asked, query_sequence,
                                          transition_costs)
from dualmotion.retrieval.stroke_parts import MAX_PARTS, PART, PART_TIME, part_cuts, timed_parts
from dualmotion.retrieval.timing import TIME_WEIGHT, window_times
from dualmotion.retrieval.trim import lasting
from dualmotion.retrieval.turn import heading_of, prefix_heading
from dualmotion.retrieval.words import matching_windows
from dualmotion.sketch import Orbit, local_camera
from dualmotion.sketch.stroke import clean_timed_stroke, resample_by
from untimed_answers import answers

N = 64
HERE = Path(__file__).resolve().parent


def timed(points: np.ndarray, seconds: np.ndarray, lam: float) -> np.ndarray:
    """``(N, 3)``: points resampled by arc length (over x, y only), times carried along and scaled."""
    curve = resample_by(np.column_stack([points, seconds - seconds[0]]).astype(float), N, 2)
    curve[:, 2] *= lam
    return curve


def weight(points: np.ndarray, seconds: np.ndarray) -> float:
    """λ: TIME_WEIGHT of the stroke's size (its box's diagonal) per second it lasted."""
    return TIME_WEIGHT * float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) / (seconds[-1] - seconds[0])


def projected(points: np.ndarray, camera) -> tuple[np.ndarray, np.ndarray]:
    pixels, front = camera.project(points.reshape(-1, 3))
    return pixels.reshape(*points.shape[:2], 2), front.reshape(points.shape[:2]).all(axis=1)


def distances(stroke: np.ndarray, pixels: np.ndarray, front: np.ndarray, times: np.ndarray, lam: float,
              partial: bool) -> np.ndarray:
    return np.array([frechet(stroke, timed(p, t, lam), partial) if f else np.inf
                     for p, f, t in zip(pixels, front, times)])


def on_ground(paths: np.ndarray) -> np.ndarray:
    return np.stack([paths[..., 0], np.zeros(paths.shape[:-1]), paths[..., 1]], axis=-1)


def best(d: np.ndarray, k: int, allowed: np.ndarray | None = None) -> tuple[list[int], np.ndarray]:
    if allowed is not None:
        d = np.where(allowed, d, np.inf)
    order = [int(w) for w in np.lexsort((np.arange(len(d)), d)) if np.isfinite(d[w])][:k]
    return order, d[order]


def assert_same(db, matches, d, k, allowed=None):
    windows, expected = best(d, k, allowed)
    assert [m.window for m in matches] == [db.window_ids[w] for w in windows]
    np.testing.assert_allclose([m.distance for m in matches], expected, rtol=1e-9, atol=0)


def drawn(rng, pixels: np.ndarray, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """A hand's stroke over ``pixels`` taking ``seconds``: jitter, uneven pen times."""
    points = pixels + rng.normal(0, 3, pixels.shape)
    gaps = rng.gamma(3.0, 1.0, len(points) - 1)
    return points, np.concatenate([[0.0], np.cumsum(gaps) / gaps.sum() * seconds]) + 12.5  # any clock


def global_view(rng):
    return Orbit((rng.uniform(-1, 1), 0.0, rng.uniform(-1, 1)), rng.uniform(-math.pi, math.pi),
                 rng.uniform(0.5, 1.1), rng.uniform(5, 9)).camera(1280, 800)


def global_stroke(db, rng, camera):
    w = int(rng.integers(db.n_windows))
    start = camera.unproject_to_ground([[640.0, 400.0]])[0]
    pixels, _ = camera.project(on_ground(db.global_trajectories()[w].astype(float)) + start)
    return drawn(rng, pixels, rng.uniform(1.0, 4.0))


# -- times are checked ---------------------------------------------------------------------------------

@pytest.mark.parametrize("times, message", [
    ([0.0, 0.1], "times has 2 values for 3 points"),
    ([0.0, float("nan"), 0.2], "times[1] is nan"),
    ([0.0, 0.1, float("inf")], "times[2] is inf"),
    ([0.0, 0.2, 0.2], "times[2] is 0.2 s, not after times[1]"),
    ([0.3, 0.2, 0.4], "times[1] is 0.2 s, not after times[0]"),
    ("soon", "times must be a list of numbers"),
])
def test_bad_times_are_refused_naming_the_field_and_the_first_bad_index(times, message):
    with pytest.raises(StrokeError, match=re.escape(message)):
        clean_timed_stroke([[0, 0], [10, 0], [20, 5]], times)


@pytest.mark.parametrize("points", [[[5, 5]], [[5, 5], [5, 5]]])
def test_a_timed_stroke_of_one_place_is_refused_as_an_untimed_one_is(points):
    with pytest.raises(StrokeError, match="at least 2 distinct points, got 1"):
        clean_timed_stroke(points, [0.1 * i for i in range(len(points))])


def test_times_start_when_the_pen_first_moves_and_follow_the_points_kept():
    stroke, seconds = clean_timed_stroke([[5, 5], [5, 5], [5, 5], [9, 5], [9, 5], [12, 5]],
                                         [10.0, 10.2, 10.4, 10.5, 10.6, 11.0])
    assert stroke.tolist() == [[5, 5], [9, 5], [12, 5]]
    np.testing.assert_allclose(seconds, [0.0, 0.1, 0.6])


def test_every_query_refuses_bad_times_and_time_scales(db):
    camera = Orbit((0.0, 0.0, 0.0), 0.3, 0.8, 7.0).camera(1280, 800)
    points = [[600, 400], [700, 380], [800, 350]]
    with pytest.raises(StrokeError, match=re.escape("times[2] is 1 s, not after times[1]")):
        query_global(db, points, camera, times=[0, 1, 1])
    with pytest.raises(StrokeError, match="times has 2 values for 3 points"):
        query_local(db, "left_hand", points, local_camera(2.5, 0, 0.2, 800, 600), times=[0, 1])
    with pytest.raises(StrokeError, match=re.escape("times[0] is nan")):
        query_sequence(db, points, camera, times=[float("nan"), 1, 2])


# -- without times, today's answers ---------------------------------------------------------------------

def test_untimed_queries_answer_exactly_as_before_strokes_had_times(db):
    before = json.loads((HERE / "data" / "untimed_answers.json").read_text())
    now = answers(db)
    assert now.keys() == before.keys()
    for name in before:
        assert now[name] == before[name], name  # windows, and distances to the last bit


# -- with times, brute force on the combined distance ---------------------------------------------------

@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("space", ["screen", "ground"])
def test_timed_global_equals_brute_force(db, seed, space):
    rng = np.random.default_rng(300 + seed)
    camera = global_view(rng)
    partial = seed % 2 == 1
    points, seconds = global_stroke(db, rng, camera)
    if partial:
        points, seconds = points[:50], seconds[:50]
    stroke_px, clean = clean_timed_stroke(points, seconds)
    matches = query_global(db, points, camera, space, 5, partial, times=seconds)
    # Whole or being drawn, a timed stroke is matched whole to each window's first frames, as many as
    # the pen drew (to within a twentieth: retrieval.trim).
    frames = lasting(db, clean[-1])
    assert frames is not None  # the stroke is drawn in less than a window's time
    if space == "ground":
        path = camera.unproject_to_ground(stroke_px)[:, [0, 2]]
        lam = weight(path, clean)
        assert_same(db, matches, ground_distances(db, timed(path, clean, lam), lam, False, frames), 5)
    else:
        lam = weight(stroke_px, clean)
        start = camera.unproject_to_ground(stroke_px[:1])[0]
        pixels, front = projected(on_ground(prefixes(db, frames)) + start, camera)
        times = window_times(np.minimum(db.window_frames, frames), frames, db.fps)
        assert_same(db, matches, distances(timed(stroke_px, clean, lam), pixels, front, times, lam, False), 5)
    kept = np.minimum([db.window_frames[db.window_index(m.window)] for m in matches], frames)
    assert [m.frames for m in matches] == kept.tolist()
    # While drawing, the shadows are what lifting the pen there gives.
    other = query_global(db, points, camera, space, 5, not partial, times=seconds)
    assert [(m.window, m.distance, m.frames, m.speed) for m in other] == \
        [(m.window, m.distance, m.frames, m.speed) for m in matches]
    assert all(np.array_equal(a.polyline, b.polyline) for a, b in zip(matches, other))


def prefixes(db, frames: int) -> np.ndarray:
    """``(W, frames, 2)`` every window's centre of mass on the ground over its first ``frames`` frames
    (all of a shorter one's, at an even pace), from where it starts: read from the clips' own frames."""
    paths = np.empty((db.n_windows, frames, 2))
    for w in range(db.n_windows):
        c, start = int(db.window_clip[w]), int(db.window_start[w])
        first = db.clips[c].frame_offset + start
        real = min(frames, int(db.window_frames[w]))
        com = db.com[first + np.arange(frames) * real // frames][:, [0, 2]]
        paths[w] = com - com[0]
    return paths


def ground_distances(db, stroke: np.ndarray, lam: float, partial: bool, frames: int | None = None) -> np.ndarray:
    """Every window's distance to a timed ground stroke: its index curve (float32, as the kernels read
    it; of its first ``frames``) turned to the stroke and placed at its start, each point at its time."""
    ground = ground_candidates(db, frames)
    curves, times = ground.points[ground.row_of].astype(float), ground.times[ground.row_of].astype(float)
    reach = path_length(stroke) if partial else np.inf
    yaws = heading_of(stroke - stroke[0], N - 1) - np.array([prefix_heading(c, path_length(c), reach) for c in curves])
    turned = Rotation.from_rotvec(np.outer(np.repeat(yaws, N), [0, 1, 0])).apply(on_ground(curves).reshape(-1, 3))
    placed = turned.reshape(-1, N, 3)[..., [0, 2]] + stroke[0, :2]
    return np.array([frechet(stroke, np.column_stack([c, lam * t]), partial) for c, t in zip(placed, times)])


@pytest.mark.parametrize("frames", [None, 35])
def test_ground_times_are_each_windows_frame_times_resampled_with_its_path(db, frames):
    ground = ground_candidates(db, frames)
    length = frames or db.window_length
    paths = prefixes(db, length)
    times = window_times(np.minimum(db.window_frames, length), length, db.fps).astype(float)
    for w in np.random.default_rng(1).choice(db.n_windows, 40, replace=False):
        expected = resample_by(np.column_stack([paths[w], times[w]]), N, 2)
        np.testing.assert_allclose(ground.points[ground.row_of[w]], expected[:, :2], atol=1e-5)
        np.testing.assert_allclose(ground.times[ground.row_of[w]], expected[:, 2], atol=1e-5)
        last = min(length, db.window_frames[w]) - 1
        assert ground.times[ground.row_of[w], -1] == pytest.approx(last / db.fps, abs=1e-5)


@pytest.mark.parametrize("limb", LIMBS)
def test_timed_local_equals_brute_force_body_free_and_on_a_body(db, limb):
    rng = np.random.default_rng(500 + LIMBS.index(limb))
    camera = local_camera(rng.uniform(1.5, 3.5), rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.6), 800, 600)
    w = int(rng.integers(db.n_windows))
    points, seconds = drawn(rng, camera.project(db.limb_trajectories(limb)[w].astype(float))[0], 3.0)
    stroke_px, clean = clean_timed_stroke(points, seconds)
    lam = weight(stroke_px, clean)
    times = window_times(db.window_frames, db.window_length, db.fps)
    pixels, front = projected(db.limb_trajectories(limb).astype(float), camera)
    for partial in (False, True):
        matches = query_local(db, limb, points, camera, 5, partial, times=seconds)
        assert_same(db, matches, distances(timed(stroke_px, clean, lam), pixels, front, times, lam, partial), 5)
    # The ranking's own distances: a balanced design's whole-stroke matches are measured again on the
    # balanced composite (retrieval/balanced_matches.py, test_grafted.py).
    body = Design(db.window_ids[int(np.flatnonzero(db.window_frames == db.window_length)[40])], balance=False)
    grafted = grafted_candidates(db, body, limb).candidates
    paths = np.full((db.n_windows, db.window_length, 3), np.nan)
    paths[grafted.original] = grafted.points
    pixels, front = projected(np.nan_to_num(paths), camera)
    front &= grafted.row_of >= 0
    body_times = window_times(np.full(db.n_windows, db.window_length), db.window_length, db.fps)  # frames in turn
    matches = query_local(db, limb, points, camera, 5, False, design=body, times=seconds)
    assert_same(db, matches, distances(timed(stroke_px, clean, lam), pixels, front, body_times, lam, False), 5)


def test_timed_one_stage_equals_brute_force(db):
    rng = np.random.default_rng(600)
    camera = Orbit((0.5, 1.0, -0.5), 0.7, 0.3, 5.0).camera(1024, 768)
    placement = {"translation": [0.5, 0.0, -0.5], "yaw": 0.9}
    paths = world_limb_candidates(db, "right_hand")
    world = paths.points[paths.row_of].astype(float)
    placed = Rotation.from_euler("y", 0.9).apply(world.reshape(-1, 3)).reshape(world.shape) + [0.5, 0.0, -0.5]
    pixels, front = projected(placed, camera)
    points, seconds = drawn(rng, pixels[int(rng.integers(db.n_windows))], 2.0)
    stroke_px, clean = clean_timed_stroke(points, seconds)
    lam = weight(stroke_px, clean)
    times = window_times(db.window_frames, db.window_length, db.fps)
    matches = query_one_stage_limb(db, "right_hand", points, camera, placement, k=5, times=seconds)
    assert_same(db, matches, distances(timed(stroke_px, clean, lam), pixels, front, times, lam, False), 5)


def test_a_timed_sequences_parts_take_their_brute_force_best_at_the_pace_drawn(db):
    rng = np.random.default_rng(700)
    camera = Orbit((0.0, 0.0, 4.0), 0.0, 1.2, 16.0).camera(1280, 800)
    route = np.column_stack([np.linspace(0, 1.5, 120), np.zeros(120), np.linspace(0, 10, 120)])
    points, seconds = drawn(rng, camera.project(route)[0], 8.0)
    stroke_px, clean = clean_timed_stroke(points, seconds)
    path = camera.unproject_to_ground(stroke_px)[:, [0, 2]]
    lam = weight(path, clean)
    cuts = part_cuts(path, clean, db.window_length / db.fps)
    parts = timed_parts(np.column_stack([path, clean]), len(cuts) - 1, lam, cuts)
    for part in parts:
        windows, expected = best(ground_distances(db, part, lam, True), 16)
        options = _part_options(db, part, 16, lam)
        assert [o.window for o in options] == windows
        np.testing.assert_allclose([o.distance for o in options], expected, rtol=1e-9)
    found = query_sequence(db, points, camera, k=3, times=seconds)
    assert len(found) == 3 and all(len(m.segments) == len(parts) for m in found)
    assert found[0].distance <= found[1].distance <= found[2].distance


def test_a_timed_stroke_is_cut_finer_only_where_it_was_drawn_slowly():
    # 6 m at 1 m/s, then 12 m at 4 m/s, against a window of 3 s: the walk needs 2 parts (3 s each), the
    # run 3 (4 m each); equal lengths short enough for the walk would cut the run as finely (6 parts).
    along = np.concatenate([np.linspace(0, 6, 601)[:-1], np.linspace(6, 18, 1201)])
    seconds = np.concatenate([along[:600], 6 + (along[600:] - 6) / 4])
    path = np.column_stack([np.zeros_like(along), along])
    cuts = part_cuts(path, seconds, 3.0 / PART_TIME)
    np.testing.assert_allclose(cuts, [0, 3, 6, 10, 14, 18], atol=1e-4)
    parts = timed_parts(np.column_stack([path, seconds]), 5, 1.0, cuts)
    np.testing.assert_allclose([p[-1, 2] for p in parts], [3, 3, 1, 1, 1], atol=1e-4)  # times from each start
    np.testing.assert_allclose([p[[0, -1], 1] for p in parts], np.column_stack([cuts[:-1], cuts[1:]]), atol=1e-9)
    # Drawn at an even pace that a window's time limits, the parts are equal, as long as one window lasts.
    even = part_cuts(path, along / 0.5, 3.0 / PART_TIME)
    np.testing.assert_allclose(np.diff(even), 1.5, atol=1e-4)
    # Untimed, the same path is cut by length alone, as before strokes had times.
    np.testing.assert_allclose(part_cuts(path, None, 3.0), np.linspace(0, 18, 6))
    # Drawn for as long as MAX_PARTS windows last, it gets MAX_PARTS parts; any longer, and its parts would
    # have to last longer than a window, coming back faster than drawn: refused, saying what to do.
    assert len(part_cuts(path, along / 18 * 0.99 * MAX_PARTS * 3.0, 3.0 / PART_TIME)) == MAX_PARTS + 1
    with pytest.raises(StrokeError, match=re.escape(f"the stroke lasts 1800 s over 18 m on the ground: a sequence "
                                                    f"of at most {MAX_PARTS} clips keeps the pen's pace for about "
                                                    f"{MAX_PARTS * 3} s; draw it faster, give a time_scale under 1")):
        part_cuts(path, along * 100, 3.0 / PART_TIME)


def test_a_junction_costs_the_change_of_pace_the_stroke_did_not_ask_for(db):
    # 6 m at 1.4 m/s, then 8 m at 3.5 m/s, cut into 4 parts of 3.5 m.
    along = np.concatenate([np.linspace(0, 6, 60, endpoint=False), np.linspace(6, 14, 80)])
    seconds = np.concatenate([along[:60] / 1.4, 6 / 1.4 + (along[60:] - 6) / 3.5])
    path = np.column_stack([0.01 * along, along])
    asked = paces_asked(path, seconds, np.linspace(0.0, 14.0, 5))
    # At 3.5 m a walk each side, at 10.5 m a run; at 7 m the half second before went 0.3 m walking and
    # 1 m running, the half second after 1.75 m.
    np.testing.assert_allclose(asked, [1.0, (3.5 + PACE_FLOOR) / (2.6 + PACE_FLOOR), 1.0], rtol=1e-3)
    options = _part_options(db, timed_parts(np.column_stack([path, seconds]), 4, 0.0)[1], 8)
    last = np.array([_row(db, o.window) + o.stop - 1 for o in options])
    first = np.array([_row(db, o.window) for o in options])
    ratio = np.log(_pace(db, options, last, -1)[:, None] / _pace(db, options, first, 1)[None])
    # Only the pace term changes: a change the stroke asks for is free, any other costs its log ratio.
    np.testing.assert_allclose(transition_costs(db, options, options, 2.0) - transition_costs(db, options, options),
                               np.abs(ratio + math.log(2.0)) - np.abs(ratio), atol=1e-12)


# -- action words -----------------------------------------------------------------------------------------

def test_words_match_the_start_of_a_description_word_in_any_case(db):
    allowed = matching_windows(db, ["Walk"])
    for clip in db.clips:
        windows = db.window_clip == db.clips.index(clip)
        words = re.findall(r"[a-z0-9]+", clip.description.lower())
        assert allowed[windows].all() == any(w.startswith("walk") for w in words), clip.description
    both = matching_windows(db, ["walk", "jump"])
    assert (both == (allowed | matching_windows(db, ["jump"]))).all()


@pytest.mark.parametrize("space", ["screen", "ground"])
def test_the_word_filter_is_exact_within_the_filter(db, space):
    rng = np.random.default_rng(800)
    camera = global_view(rng)
    points, seconds = global_stroke(db, rng, camera)
    allowed = matching_windows(db, ["run", "jog"])
    filtered = query_global(db, points, camera, space, 8, times=seconds, words=["run", "jog"])
    everything = query_global(db, points, camera, space, db.n_windows, times=seconds)
    assert [m.window for m in filtered] == [m.window for m in everything if allowed[db.window_index(m.window)]][:8]
    assert all(m.distance == e.distance for m, e in zip(filtered, [e for e in everything
                                                                    if allowed[db.window_index(e.window)]]))


def test_local_and_sequence_queries_take_words(db):
    camera = local_camera(2.5, 0.0, 0.2, 800, 600)
    points = camera.project(db.limb_trajectories("right_hand")[100].astype(float))[0]
    allowed = matching_windows(db, ["box"])
    matches = query_local(db, "right_hand", points, camera, 5, words=["box"])
    assert matches and all(allowed[db.window_index(m.window)] for m in matches)
    view = Orbit((0.0, 0.0, 4.0), 0.0, 1.2, 16.0).camera(1280, 800)
    route = view.project(np.column_stack([np.zeros(80), np.zeros(80), np.linspace(0, 10, 80)]))[0]
    walking = matching_windows(db, ["walk"])
    for match in query_sequence(db, route, view, k=3, words=["walk"]):
        assert all(walking[db.window_index(f"{s.clip}@{s.start}")] for s in match.segments)


def test_an_unknown_word_is_refused_with_words_that_would_match(db):
    with pytest.raises(DatabaseError, match=r'no clip\'s description has "wlak"; words that would match: walk'):
        matching_windows(db, ["wlak"])
    with pytest.raises(DatabaseError, match=r"words\[1\] is '  ': give a word"):
        matching_windows(db, ["walk", "  "])


def test_the_timed_end_bound_never_exceeds_a_windows_partial_distance(db):
    # The bound reads each window's distance from the start and time against the stroke's last point's
    # (retrieval.bounds.timed_end_bound): it must never pass the true partial distance, whatever the
    # limit it narrows its reading by.
    rng = np.random.default_rng(77)
    ground = ground_candidates(db)
    camera = global_view(rng)
    points, seconds = global_stroke(db, rng, camera)
    stroke_px, clean = clean_timed_stroke(points[:40], seconds[:40])
    path = camera.unproject_to_ground(stroke_px)[:, [0, 2]]
    lam = weight(path, clean)
    stroke = timed(path, clean, lam)
    summary = summarise(stroke, False, ground_query(stroke, True, True), lam)
    exact = ground_distances(db, stroke, lam, True) ** 2
    for w in rng.choice(db.n_windows, 300, replace=False):
        row = ground.row_of[w]
        for limit in (np.inf, exact[w], 0.25 * exact[w]):
            assert timed_end_bound(ground.points[row], ground.times[row], summary, limit) <= exact[w] * (1 + 1e-9)
