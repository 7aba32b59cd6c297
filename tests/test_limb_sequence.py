"""Limbs over a whole sequence design (issue 10, item 4), on the default database.

Composing: pieces of limb windows grafted over segments and their junctions,
the seams inertialized, feet kept on the floor, through the API, the CLI
and the HTTP endpoints. Querying: a limb stroke over a sequence design is
matched piece by piece on the composite's own frames; each match's path is
what composing it gives, the parts' candidates are exactly what brute force
over every window finds, and the k best are brute force over the parts'
candidates, with nothing outside them below the bound.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import replace

import numpy as np
import pytest
from fastapi.testclient import TestClient

from dualmotion.cli import main
from dualmotion.compose.floor_contact import FIRM, lowest_foot
from dualmotion.compose.pieces import Piece
from dualmotion.compose.sequence import compose_sequence, extend
from dualmotion.compose.sequence_design import SequenceDesign, compose_design, read_sequence_design
from dualmotion.database import LIMBS
from dualmotion.errors import CompositionError, StrokeError
from dualmotion.io import read_bvh
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval import limb_sequence as ls
from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.grafted import on_body
from dualmotion.retrieval.stroke_parts import stretch_parts, timed_parts
from dualmotion.server import create_app
from dualmotion.sketch import local_camera
from dualmotion.sketch.stroke import N_SAMPLES, clean_stroke, resample
from test_sequence import angular_speed

HAND = [{"window": "14_02@100", "at": 50}, {"window": "17_10@200", "at": 150, "frames": 60}]


def sequence(db, pieces) -> SequenceDesign:
    """Segments joined as a sequence search joins them: each continues where the one before leaves off."""
    index = {clip.id: c for c, clip in enumerate(db.clips)}
    segments, motion = [], None
    for clip, start, stop in pieces:
        segment, motion = extend(db, motion, (index[clip], start, stop), {"translation": [0.5, 0.0, 1.0], "yaw": 0.3})
        segments.append(segment)
    return SequenceDesign(tuple(segments))


@pytest.fixture(scope="module")
def three(db):
    """Three walking segments, 240 frames, junctions at 80 and 160."""
    return sequence(db, [("16_15", 0, 80), ("16_31", 0, 80), ("16_17", 0, 80)])


@pytest.fixture(scope="module")
def two(db):
    """Two walking segments, 160 frames: two parts of 80."""
    return sequence(db, [("16_15", 0, 80), ("16_31", 0, 80)])


def with_limbs(design: SequenceDesign, limbs: dict, balance: bool = True) -> dict:
    """The design's JSON with ``limbs``; ``balance=False`` for grafting alone (the balance after it moves the
    pelvis and the body's own legs: test_balance.py)."""
    return {**design.to_json(), "limbs": limbs, **({} if balance else {"balance": False})}


def profile(db):
    return db.profiles[0]


def test_a_hand_over_three_segments_composes_with_its_pieces_and_leaves_the_body(db, three):
    design = read_sequence_design(with_limbs(three, {"left_hand": HAND}, balance=False), "d")
    motion, body = compose_design(db, design), compose_sequence(db, three.segments)
    chain = profile(db).chain("left_hand")
    others = np.setdiff1d(np.arange(len(motion.skeleton)), chain)
    assert motion.n_frames == 240
    np.testing.assert_array_equal(motion.rotations[:, others], body.rotations[:, others])
    np.testing.assert_array_equal(motion.translations, body.translations)
    # Once its junction's blend is over, a piece is its window's rotations, frame for frame; the body
    # takes its own back after the last one.
    for piece, n in zip(HAND, (100, 60)):
        donor = db.window_motion(db.window_index(piece["window"])).rotations[:n, chain]
        last = piece["at"] + n - 1
        np.testing.assert_allclose(np.abs(np.sum(motion.rotations[last, chain] * donor[-1], axis=-1)), 1, atol=1e-9)
    np.testing.assert_allclose(motion.rotations[-1], body.rotations[-1], atol=1e-9)
    # Old designs are what they were.
    plain = compose_design(db, read_sequence_design(with_limbs(three, {}), "d"))
    np.testing.assert_array_equal(plain.rotations, body.rotations)


def test_a_grafted_leg_keeps_the_floor_over_the_sequence(db, three):
    design = read_sequence_design(with_limbs(three, {"left_foot": [{"window": "16_22@0", "at": 30}]}), "d")
    motion, body = compose_design(db, design), compose_sequence(db, three.segments)
    low, body_low = lowest_foot(motion, profile(db)), lowest_foot(body, profile(db))
    assert low.min() >= -1e-6
    planted = body_low <= FIRM
    assert planted.sum() > 50
    np.testing.assert_allclose(low[planted], np.maximum(body_low[planted], 0), atol=0.01)


def test_junctions_of_grafted_pieces_turn_no_joint_faster_than_inside_them(db, three):
    limbs = {"left_hand": HAND, "right_foot": [{"window": "16_22@0", "at": 30, "frames": 70},
                                               {"window": "16_15@10", "at": 100}]}
    design = read_sequence_design(with_limbs(three, limbs, balance=False), "d")
    motion, body = compose_design(db, design), compose_sequence(db, three.segments)
    speeds = angular_speed(motion)
    checked = 0
    for limb, pieces in limbs.items():
        chain = profile(db).chain(limb)
        spans = [(p["at"], p["at"] + p.get("frames", min(100, 240 - p["at"]))) for p in pieces]
        # The fastest each chain joint turns inside the pieces, and inside the body's own stretches.
        inside = [angular_speed(db.window_motion(db.window_index(p["window"])).window(0, b - a))[:, chain]
                  for p, (a, b) in zip(pieces, spans)]
        own = angular_speed(body)[:, chain]
        covered = np.zeros(len(own) + 1, bool)
        for a, b in spans:
            covered[a:b] = True
        uncovered = ~(covered[:-1] | covered[1:])
        top = np.max(np.vstack([*inside, own[uncovered]]), axis=0)
        junctions = sorted({a for a, _ in spans if a} | {b for _, b in spans if b < 240})
        for j in junctions:
            # The decay's bound is on rotation vectors, the speed the angle of their composition:
            # they differ by tens of parts in a million (0.0003° of 8.87° per frame here).
            assert (speeds[j - 1:j + 30, chain] <= top * 1.001).all(), (limb, j)
            checked += 1
    assert checked == 6


def test_malformed_limbs_are_refused_naming_the_piece(db, three, tmp_path):
    # (limbs, what the engine says, what the HTTP API says: its models check the shape first)
    cases = [({"left_hand": "14_02@100"}, "maps left_hand to a list of pieces", "body.limbs.left_hand"),
             ({"left_wing": []}, "unknown limb 'left_wing'", "body.limbs.left_wing"),
             ({"left_hand": [{"window": "14_02@100"}]}, 'piece 0 must have "window" and "at"', "at: Field required"),
             ({"left_hand": [{"window": "14_02@100", "at": 1.5}]}, "whole frame numbers", "body.limbs.left_hand.0.at"),
             ({"left_hand": [{"window": "nope@0", "at": 0}]}, "piece 0 .*unknown window 'nope@0'", "nope@0"),
             ({"left_hand": [{"window": "14_02@100", "at": 240}]},
              "starts beyond the design, whose frames are 0 to 239", "starts beyond the design"),
             ({"left_hand": [{"window": "14_02@100", "at": 200, "frames": 60}]}, "run past the design's end",
              "give at most 40"),
             ({"left_hand": [{"window": "14_02@100", "at": 0, "frames": 101}]}, "frames must be 1 to 100", "1 to 100"),
             ({"left_hand": [{"window": "14_02@100", "at": 50}, {"window": "17_10@200", "at": 120}]},
              "piece 1 .*starts inside the piece before it, which runs to frame 149", "runs to frame 149")]
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        for limbs, words, said in cases:
            with pytest.raises(CompositionError, match=words):
                compose_design(db, read_sequence_design(with_limbs(three, limbs), "d.json"))
            for endpoint in ("/api/compose/sequence", "/api/export/sequence"):
                answer = client.post(endpoint, json=with_limbs(three, limbs))
                assert answer.status_code == 422 and said in answer.json()["detail"], (limbs, answer.text)


def test_the_cli_and_the_http_api_compose_and_export_limbs_over_a_sequence(db, three, tmp_path):
    data = with_limbs(three, {"left_hand": HAND})
    expected = compose_design(db, read_sequence_design(data, "d")).global_positions()
    (tmp_path / "design.json").write_text(json.dumps(data))
    out = tmp_path / "long.bvh"
    assert main(["compose", "--design", str(tmp_path / "design.json"), "-o", str(out)]) == 0
    np.testing.assert_allclose(read_bvh(out).global_positions(), expected, atol=1e-4)
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        shown = client.post("/api/compose/sequence", json=data)
        assert shown.status_code == 200, shown.text
        np.testing.assert_allclose(shown.json()["positions"], expected, atol=1e-4)
        bvh = client.post("/api/export/sequence", json=data)
        assert bvh.status_code == 200 and bvh.text.startswith("HIERARCHY")


def test_a_body_can_be_any_stretch_of_a_composed_motion_exactly(db):
    """One piece over the whole of a 100-frame sequence has no seam: every window's candidate path
    is the composite's limb path once that window is its piece."""
    design = sequence(db, [("16_15", 0, 50), ("16_31", 0, 50)])
    body = compose_sequence(db, design.segments)
    g = db.window_index("16_15@0")
    rng = np.random.default_rng(0)
    for limb in LIMBS:
        candidates = on_body(db, g, body.window(0, 100), body.window(0, 100), limb).candidates
        for w in rng.choice(np.flatnonzero(candidates.row_of >= 0), 6, replace=False):  # long enough to cover it
            # As grafted: the balance after it (test_balance.py) is not in the candidates.
            chosen = replace(design.with_pieces(limb, [Piece(db.window_ids[w], 0, 100)]), balance=False)
            path = body_paths(compose_design(db, chosen), profile(db)).limbs[:, LIMBS.index(limb)]
            np.testing.assert_allclose(candidates.points[candidates.row_of[w]], path, atol=1e-4)


@pytest.fixture(scope="module")
def asked(db, two):
    """A casual left-hand stroke over the two-segment design (as grafted: its matches then report the
    composite the parts' candidates are on; the balanced one is test_balance.py's), and the query's answer."""
    two = replace(two, balance=False)
    target = two.with_pieces("left_hand", [Piece("14_02@100", 0, 80), Piece("14_02@180", 80, 80)])
    path = body_paths(compose_design(db, target), profile(db)).limbs[:, LIMBS.index("left_hand")]
    camera = local_camera(2.5, 0.5, 0.2, 800, 600)
    rng = np.random.default_rng(3)
    stroke = camera.project(path)[0][::3] + rng.normal(0, 4, (54, 2))
    return stroke, camera, ls.query_limb_sequence(db, "left_hand", stroke, camera, two, k=5, candidates=8)


def test_each_match_reports_what_composing_it_gives(db, two, asked):
    stroke, camera, matches = asked
    two = replace(two, balance=False)
    assert len(matches) == 5 and [m.distance for m in matches] == sorted(m.distance for m in matches)
    g = db.window_index("16_15@0")
    body = compose_sequence(db, two.segments)
    agree = []
    for m in matches:
        element = json.loads(json.dumps(m.to_json()))
        assert element["span"] == [0, 160] and [p["at"] for p in element["pieces"]] == [0, 80]
        motion = compose_design(db, read_sequence_design(element, "answer"))
        path = body_paths(motion, profile(db)).limbs[:, LIMBS.index("left_hand")]
        np.testing.assert_allclose(element["path"], path, atol=1e-4)
        np.testing.assert_allclose(m.polyline, camera.project(path)[0], atol=1e-3)
        # Each piece is its part's candidate path on the composite's frames; the second one departs
        # from it only while the seam's blend lasts.
        for piece in m.pieces:
            stretch = body.window(piece.at, piece.at + piece.frames)
            candidates = on_body(db, g, stretch, stretch, "left_hand").candidates
            own = candidates.points[candidates.row_of[db.window_index(piece.window)]]
            off = np.linalg.norm(own - path[piece.at:piece.at + piece.frames], axis=1) > 1e-4
            assert not off[-1] and (piece.at > 0 or not off.any())
            agree.append(1 - off.mean())
    assert np.mean(agree) > 0.75


def test_a_timed_limb_stroke_is_cut_where_the_pen_was_as_the_body_reached_each_stretch():
    # A hand drawn over 150 px in 3 s, then over 450 px in 1 s, against stretches of 60, 60 and
    # 30 frames: the pen's times spread over the span as the frames are, 1.6, 1.6 and 0.8 s each.
    x = np.concatenate([np.linspace(0, 150, 151), np.linspace(150, 600, 451)[1:]])
    seconds = np.where(x <= 150, x / 50, 3 + (x - 150) / 450)
    stroke = np.column_stack([x, np.zeros_like(x)])
    parts = stretch_parts(stroke, seconds, [100, 160, 220, 250], 1.0)
    np.testing.assert_allclose([p[-1, 2] for p in parts], [1.6, 1.6, 0.8], atol=1e-6)
    np.testing.assert_allclose([p[[0, -1], 0] for p in parts], [[0, 80], [80, 240], [240, 600]], atol=1e-6)
    # Untimed, the stroke is cut by arc length into equal parts, as before strokes had times.
    np.testing.assert_allclose([p[[0, -1], 0] for p in stretch_parts(stroke, None, [100, 160, 220, 250], 0.0)],
                               [[0, 200], [200, 400], [400, 600]], atol=1e-6)


def test_the_k_best_are_brute_force_over_the_parts_candidates_and_the_bound_holds(db, two, asked):
    stroke, camera, matches = asked
    body = compose_sequence(db, two.segments)
    g = db.window_index("16_15@0")
    parts = [on_body(db, g, body.window(a, b), body.window(a, b), "left_hand").candidates
             for a, b in ((0, 80), (80, 160))]
    strokes = timed_parts(clean_stroke(stroke), 2, 0.0)
    options = ls.part_options(parts, camera, strokes, 8)
    # Each part's candidates are its 8 best windows, by brute force over every window's path.
    everything = []
    for paths, part, (found, distances, _, _) in zip(parts, strokes, options):
        brute = np.full(db.n_windows, np.inf)
        for w in range(db.n_windows):
            pixels = camera.project(paths.points[paths.row_of[w]].astype(float))[0]
            brute[w] = frechet(part, resample(pixels, N_SAMPLES))
        order = np.lexsort((np.arange(db.n_windows), brute))[:8]
        np.testing.assert_allclose(distances, brute[order], atol=1e-6)
        assert set(found.tolist()) == set(order.tolist())
        everything.append(brute)
    # Every pair of candidates, costed and sorted: the same k best.
    joint = ls._transitions(camera, options[0][2], options[1][2], db.fps)
    pairs = sorted((options[0][1][a] + options[1][1][b] + joint[a, b], (a, b))
                   for a, b in itertools.product(range(8), range(8)))[:5]
    assert [[db.window_ids[options[p][0][c]] for p, c in enumerate(choice)] for _, choice in pairs] == \
        [[p.window for p in m.pieces] for m in matches]
    np.testing.assert_allclose([cost for cost, _ in pairs], [m.distance for m in matches], atol=1e-9)
    # A sequence with a window outside a part's candidates costs at least the bound: every such pair,
    # costed with its real junction.
    bound = matches[0].bound
    paths = [np.nan_to_num(np.array([parts[p].points[parts[p].row_of[w]] if parts[p].row_of[w] >= 0
                                     else np.full((80, 3), np.nan) for w in range(db.n_windows)], float))
             for p in range(2)]
    pair = everything[0][:, None] + everything[1][None, :] + ls._transitions(camera, paths[0], paths[1], db.fps)
    pair[np.ix_(options[0][0], options[1][0])] = np.inf  # both kept: what k_best ranked
    pair[parts[0].row_of < 0] = np.inf  # windows too short to graft there are no option
    pair[:, parts[1].row_of < 0] = np.inf
    assert pair.min() >= bound - 1e-9
    assert bound >= min(options[0][1][-1] + options[1][1][0], options[0][1][0] + options[1][1][-1])  # at least as tight
    assert all(m.bound == bound and m.exact == (m.distance <= bound) for m in matches)


def test_the_limb_query_over_a_sequence_through_the_cli_and_http(db, two, asked, tmp_path, capsys):
    stroke, camera, _ = asked
    (tmp_path / "design.json").write_text(json.dumps(two.to_json()))
    (tmp_path / "stroke.json").write_text(json.dumps({"points": stroke.tolist(), "camera": camera.to_json()}))
    assert main(["query", "--stage", "local", "--sequence", "--limb", "left_hand", "--design",
                 str(tmp_path / "design.json"), "--stroke", str(tmp_path / "stroke.json"), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    expected = ls.query_limb_sequence(db, "left_hand", stroke, camera, two)
    assert [e["pieces"] for e in printed] == [[p.to_json() for p in m.pieces] for m in expected]
    (tmp_path / "best.json").write_text(json.dumps(printed[0]))
    assert main(["compose", "--design", str(tmp_path / "best.json"), "-o", str(tmp_path / "best.bvh")]) == 0
    capsys.readouterr()
    assert main(["query", "--stage", "local", "--sequence", "--limb", "left_hand", "--design",
                 str(tmp_path / "design.json"), "--span", "150:170", "--stroke", str(tmp_path / "stroke.json")]) == 1
    assert "span [150, 170) must lie within the design's frames 0 to 160" in capsys.readouterr().err
    body = {"points": stroke.tolist(), "camera": camera.to_json(), "limb": "left_hand", "design": two.to_json()}
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        answer = client.post("/api/query/sequence", json=body)
        assert answer.status_code == 200, answer.text
        sequences = answer.json()["sequences"]
        assert [s["pieces"] for s in sequences] == [e["pieces"] for e in printed]
        assert set(sequences[0]) >= {"segments", "limbs", "limb", "pieces", "span", "distance", "polyline", "path"}
        chosen = {"segments": sequences[0]["segments"], "limbs": sequences[0]["limbs"]}
        assert client.post("/api/compose/sequence", json=chosen).status_code == 200
        spanned = client.post("/api/query/sequence", json={**body, "span": [40, 120]})
        assert spanned.status_code == 200 and all(
            [p["at"] for p in s["pieces"]] == [40] and len(s["path"]) == 80 for s in spanned.json()["sequences"])
        for bad, words in (({**body, "design": None}, "needs both limb and design"),
                           ({**body, "partial": True}, "partial"),
                           ({**body, "span": [100, 300]}, "must lie within"),
                           ({k: v for k, v in body.items() if k != "limb"}, "needs both limb and design")):
            refused = client.post("/api/query/sequence", json=bad)
            assert refused.status_code == 422 and words in refused.json()["detail"], refused.text
    with pytest.raises(StrokeError, match="at least 10 frames"):
        ls.query_limb_sequence(db, "left_hand", stroke, camera, two, span=(0, 5))


def test_pieces_outside_the_span_stay_and_those_inside_are_replaced(db, two, asked):
    stroke, camera, _ = asked
    design = two.with_pieces("left_hand", [Piece("14_02@100", 0, 30), Piece("17_10@200", 50, 40),
                                           Piece("14_02@300", 130, 30)])
    for m in ls.query_limb_sequence(db, "left_hand", stroke, camera, design, span=(40, 120), k=2):
        assert [p.at for p in m.design.limbs["left_hand"]] == [0, 40, 130]
        assert m.design.limbs["left_hand"][0] == Piece("14_02@100", 0, 30)
        assert m.design.limbs["left_hand"][2] == Piece("14_02@300", 130, 30)
        assert m.design.segments == two.segments and len(m.path) == 80


@pytest.mark.parametrize("limb", ["left_hand", "right_foot"])
def test_a_stroke_traced_from_one_clips_limb_brings_that_clip_back(db, two, limb):
    """Ten strokes, each a clip's limb over both parts (one movement, no seam) traced with a steady
    hand: one of the five answers is that clip within 20 frames of where it was, for most of them
    (measured: 8 of 10 left hands, 6 of 10 right feet; the head's small paths, all alike, are not
    recovered this way)."""
    rng = np.random.default_rng(1)
    clips = [clip for clip in db.clips if clip.frames >= 400]
    found = 0
    for _ in range(10):
        clip = clips[rng.integers(len(clips))]
        start = int(rng.integers(0, (clip.frames - 200) // 10)) * 10
        traced = two.with_pieces(limb, [Piece(f"{clip.id}@{start}", 0, 80), Piece(f"{clip.id}@{start + 80}", 80, 80)])
        path = body_paths(compose_design(db, traced), profile(db)).limbs[:, LIMBS.index(limb)]
        camera = local_camera(2.5, rng.uniform(-1, 1), 0.2, 800, 600)
        stroke = camera.project(path)[0][::2] + rng.normal(0, 3, (80, 2))
        answers = ls.query_limb_sequence(db, limb, stroke, camera, two)
        found += any(all(p.window.split("@")[0] == clip.id and abs(int(p.window.split("@")[1]) - (start + p.at)) <= 20
                         for p in m.pieces) for m in answers)
    assert found >= 5, found
