"""Local retrieval on the body a limb will be grafted onto: every shadow is exactly what ``compose`` gives.

Brute force here never touches the engine's paths: it composes the design
with every window in turn, reads the limb's path off the composite (its
centre of mass and heading, in its body frame, or in the world), projects,
resamples and measures each one, and sorts by (distance, window).

The ranking is on the composite before its balance correction (designs with
``balance=False`` here); a balanced design ranks each window grafted onto
its body as its other limbs balance it, and shows the five it finds on the
balanced composite: their paths are compose's within 1e-4 m, their
distances measured on those paths, best first
(``retrieval/balanced_matches.py``).
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from dualmotion.cli import main
from dualmotion.compose import Design, compose
from dualmotion.compose.floor_contact import FIRM, lowest_foot
from dualmotion.database import LIMBS
from dualmotion.database.build import build_database
from dualmotion.errors import CompositionError
from dualmotion.motion.body_paths import body_paths
from dualmotion.retrieval import left_out, query_local, query_one_stage_limb
from dualmotion.retrieval.frechet import frechet
from dualmotion.retrieval.grafted import grafted_candidates
from dualmotion.sketch import Camera, Orbit, local_camera
from dualmotion.sketch.stroke import clean_stroke, resample

N = 64


def limb_path(db, design: Design, limb: str, frame: str = "body") -> np.ndarray:
    """``limb``'s ``(L, 3)`` path in the composite ``compose`` makes of ``design``."""
    motion = compose(db, design)
    profile = db.profile_of(db.window_index(design.global_window))
    if frame == "world":
        return motion.global_positions()[:, profile.end(limb)]
    return body_paths(motion, profile).limbs[:, LIMBS.index(limb)]


def brute(db, design: Design, limb: str, points, camera: Camera, partial: bool, frame: str = "body"):
    """Distances ``(W,)`` of every window grafted onto ``design`` (inf: cannot be grafted), and how many cannot."""
    stroke = resample(clean_stroke(points), N)
    out, missing = np.full(db.n_windows, np.inf), 0
    for w, window in enumerate(db.window_ids):
        try:
            path = limb_path(db, design.with_limb(limb, window), limb, frame)
        except CompositionError:
            missing += 1
            continue
        pixels, in_front = camera.project(path.astype(np.float32).astype(float))
        if in_front.all():
            out[w] = frechet(stroke, resample(pixels, N), partial)
    return out, missing


def best_k(distances: np.ndarray, k: int) -> tuple[list[int], np.ndarray]:
    order = [int(w) for w in np.lexsort((np.arange(len(distances)), distances)) if np.isfinite(distances[w])][:k]
    return order, distances[order]


def graftable(db, body: str, rng) -> str:
    """A random window at least as long as window ``body``: a limb covers the body's frames."""
    frames = db.window_frames[db.window_index(body)]
    return db.window_ids[rng.choice(np.flatnonzero(db.window_frames >= frames))]


def drawn(path: np.ndarray, camera: Camera, rng) -> np.ndarray:
    """A casual stroke over ``path`` as ``camera`` shows it: fewer points, a shaky hand."""
    pixels = camera.project(path)[0][:: rng.integers(2, 6)]
    return pixels + rng.normal(0, 6, pixels.shape)


@pytest.fixture(scope="module")
def mixed(mocap, tmp_path_factory):
    """Two skeletons: Bandai Namco clips (two subjects of one rig) and a CMU BVH, whose chains differ."""
    bandai = mocap / "bandai-namco" / "dataset-1"
    files = [bandai / f"dataset-1_{name}_normal_001.bvh.gz" for name in ("walk", "punch", "bye")]
    return build_database([*files, mocap / "cmu-bvh" / "01_01.bvh.gz"],
                          tmp_path_factory.mktemp("db") / "mixed.dmdb", stride=20).database


@pytest.mark.parametrize("limb", LIMBS)
def test_top_k_is_brute_force_over_composed_designs(mixed, limb):
    db, rng = mixed, np.random.default_rng(LIMBS.index(limb))
    camera = local_camera(2.6, rng.uniform(-2, 2), rng.uniform(-0.3, 0.6), 700, 500)
    bodies = ["dataset-1_walk_normal_001@0", "01_01@100"]
    for body in bodies:
        others = [o for o in LIMBS if o != limb][:2]
        donor = "dataset-1_bye_normal_001@0" if body.startswith("dataset") else "01_01@200"
        for design in (Design(body, {"translation": [2.0, 0.0, -1.0], "yaw": 1.1}, balance=False),
                       Design(body, limbs={others[0]: donor, others[1]: donor, limb: donor}, balance=False)):
            target = db.window_ids[rng.integers(db.n_windows)]
            try:
                path = limb_path(db, design.with_limb(limb, target), limb)
            except CompositionError:
                path = limb_path(db, design.without_limb(limb), limb)
            points = drawn(path, camera, rng)
            for partial in (False, True):
                expected, missing = brute(db, design, limb, points, camera, partial)
                for k in (1, 5, db.n_windows):
                    matches = query_local(db, limb, points, camera, k=k, partial=partial, design=design)
                    windows, distances = best_k(expected, k)
                    assert [m.window for m in matches] == [db.window_ids[w] for w in windows]
                    # The engine keeps float32 paths made from float32 joint frames, compose float64 ones:
                    # they differ by about 1e-7 m, some 1e-5 px on this canvas (the next test checks
                    # the engine's own paths to the last bit).
                    np.testing.assert_allclose([m.distance for m in matches], distances, atol=1e-3)
                assert left_out(db, limb, design).windows == missing
                # Arms and heads differ between the rigs (CMU's hands have fingers and a thumb); legs
                # have the same four roles in both, so they cross over.
                assert (missing > 0) == (limb not in ("left_foot", "right_foot"))
                assert f"{missing} windows" in left_out(db, limb, design).reason or not missing


def test_paths_are_the_composites_on_the_default_database(db):
    rng = np.random.default_rng(3)
    camera = local_camera(2.5, 0.4, 0.25, 800, 600)
    designs = [Design(db.window_ids[rng.integers(db.n_windows)],
                      {"translation": [rng.uniform(-5, 5), 0.0, rng.uniform(-5, 5)], "yaw": rng.uniform(-3, 3)})
               for _ in range(len(LIMBS))]
    two_chosen = designs[0].with_limb("head", db.window_ids[17]).with_limb("right_foot", db.window_ids[4000])
    for limb, design in [*zip(LIMBS, designs), ("left_hand", two_chosen), ("left_foot", two_chosen)]:
        target = graftable(db, design.global_window, rng)
        points = drawn(limb_path(db, design.with_limb(limb, target), limb), camera, rng)
        matches = query_local(db, limb, points, camera, design=design)
        # One rig for every clip: only windows shorter than the body are left out (short clips').
        shorter = db.window_frames < db.window_frames[db.window_index(design.global_window)]
        assert len(matches) == 5 and left_out(db, limb, design).windows == shorter.sum()
        stroke = resample(clean_stroke(points), N)
        for m in matches:
            composed = limb_path(db, design.with_limb(limb, m.window), limb)
            np.testing.assert_allclose(m.path, composed, atol=1e-4)
            np.testing.assert_allclose(m.polyline, camera.project(composed)[0], atol=1e-2)
            assert m.distance == pytest.approx(frechet(stroke, resample(camera.project(composed)[0], N)), abs=1e-6)
        assert [m.distance for m in matches] == sorted(m.distance for m in matches)
        # The balanced design ranks every window grafted onto its body as its other limbs balance it.
        ranked = grafted_candidates(db, design, limb).candidates
        pixels = camera.project(ranked.points[ranked.row_of[~shorter]].astype(float).reshape(-1, 3))[0]
        distances = np.full(db.n_windows, np.inf)
        distances[~shorter] = [frechet(stroke, resample(p, N)) for p in pixels.reshape((~shorter).sum(), -1, 2)]
        assert {m.window for m in matches} == {db.window_ids[w] for w in best_k(distances, 5)[0]}
        # The ranking without the balance: brute force over every window's grafted path (a sample checked
        # against compose).
        design = replace(design, balance=False)
        grafted = grafted_candidates(db, design, limb).candidates
        kept = np.flatnonzero(~shorter)
        assert np.all(grafted.row_of[kept] >= 0) and np.all(grafted.row_of[shorter] == -1)
        paths = grafted.points[grafted.row_of[kept]].astype(float)
        for i in rng.integers(len(kept), size=8):
            composed = limb_path(db, design.with_limb(limb, db.window_ids[kept[i]]), limb)
            np.testing.assert_allclose(paths[i], composed, atol=1e-4)
        stroke = resample(clean_stroke(points), N)
        pixels = camera.project(paths.reshape(-1, 3))[0].reshape(len(paths), -1, 2)
        distances = np.full(db.n_windows, np.inf)
        distances[kept] = [frechet(stroke, resample(p, N)) for p in pixels]
        windows, distances = best_k(distances, 5)
        uncorrected = query_local(db, limb, points, camera, design=design)
        assert [m.window for m in uncorrected] == [db.window_ids[w] for w in windows]
        np.testing.assert_allclose([m.distance for m in uncorrected], distances, rtol=1e-9)


def test_a_noise_free_stroke_of_the_grafted_path_finds_its_window_first(db):
    rng = np.random.default_rng(5)
    camera = local_camera(2.5, -0.6, 0.3, 800, 600)
    for limb in LIMBS:
        design = Design(db.window_ids[rng.integers(db.n_windows)])
        target = graftable(db, design.global_window, rng)
        points = camera.project(limb_path(db, design.with_limb(limb, target), limb))[0]
        best = query_local(db, limb, points, camera, k=1, design=design)[0]
        # Windows can share a path (overlapping strides of a still pose): the best is at distance ~0.
        assert best.window == target or best.distance < 1e-3


def test_a_grafted_leg_keeps_the_bodys_floor_contact(db):
    rng = np.random.default_rng(9)
    checked = 0
    for _ in range(12):
        body = db.window_ids[rng.integers(db.n_windows)]
        limbs = {"left_foot": graftable(db, body, rng)}
        if rng.random() < 0.5:
            limbs["right_foot"] = graftable(db, body, rng)
        design = Design(body, limbs=limbs)
        profile = db.profile_of(db.window_index(body))
        own = lowest_foot(db.window_motion(db.window_index(body)), profile)
        lowest = lowest_foot(compose(db, design), profile)
        planted = own <= FIRM
        assert np.all(lowest >= -1e-9)
        assert np.all(np.abs(lowest[planted]) <= 0.01)
        checked += planted.sum()
    assert checked > 300


def test_one_stage_paths_are_the_composites_world_paths(db):
    rng = np.random.default_rng(11)
    camera = Orbit(target=[0, 1, 0], azimuth=0.5, elevation=0.4, distance=6).camera(900, 600)
    design = Design(db.window_ids[1234], {"translation": [0.5, 0.0, -0.3], "yaw": 0.4},
                    {"right_foot": db.window_ids[321]})
    for limb in ("left_hand", "left_foot"):
        target = graftable(db, design.global_window, rng)
        points = drawn(limb_path(db, design.with_limb(limb, target), limb, "world"), camera, rng)
        matches = query_one_stage_limb(db, limb, points, camera, design=design)
        assert matches and all(m.placement == design.placement for m in matches)
        for m in matches:
            world = limb_path(db, design.with_limb(limb, m.window), limb, "world")
            np.testing.assert_allclose(m.polyline, camera.project(world)[0], atol=1e-2)


def test_one_stage_top_k_is_brute_force_with_the_floor_lift(mixed):
    db, rng = mixed, np.random.default_rng(12)
    camera = Orbit(target=[0, 1, 0], azimuth=-0.4, elevation=0.35, distance=5).camera(900, 600)
    design = Design("dataset-1_walk_normal_001@0", {"translation": [1.0, 0.0, 0.5], "yaw": -0.7},
                    {"right_foot": "dataset-1_punch_normal_001@20"}, balance=False)
    points = drawn(limb_path(db, design.with_limb("left_foot", "dataset-1_bye_normal_001@0"), "left_foot", "world"),
                   camera, rng)
    expected, _ = brute(db, design, "left_foot", points, camera, False, "world")
    matches = query_one_stage_limb(db, "left_foot", points, camera, k=6, design=design)
    windows, distances = best_k(expected, 6)
    assert [m.window for m in matches] == [db.window_ids[w] for w in windows]
    np.testing.assert_allclose([m.distance for m in matches], distances, atol=1e-3)


def test_the_api_takes_a_design_and_says_what_was_left_out(mixed, tmp_path):
    from fastapi.testclient import TestClient

    from dualmotion.server import create_app
    db = mixed
    camera = local_camera(2.5, 0.0, 0.2, 800, 600)
    design = Design("01_01@100", limbs={"head": "01_01@200"})
    points = drawn(limb_path(db, design, "head"), camera, np.random.default_rng(1))
    body = {"limb": "head", "points": points.tolist(), "camera": camera.to_json(),
            "design": {"global": {"window": "01_01@100"}, "limbs": {"head": "01_01@200"}}}
    with TestClient(create_app(db, tmp_path / "designs.sqlite")) as client:
        answer = client.post("/api/query/local", json=body)
        assert answer.status_code == 200, answer.text
        result = answer.json()
        expected = query_local(db, "head", points, camera, design=design)
        assert [m["window"] for m in result["matches"]] == [m.window for m in expected]
        np.testing.assert_allclose(result["matches"][0]["path"], expected[0].path, atol=1e-5)
        assert result["left_out"]["windows"] == left_out(db, "head", design).windows > 0
        assert "cannot be grafted" in result["left_out"]["reason"]
        plain = client.post("/api/query/local", json={k: v for k, v in body.items() if k != "design"}).json()
        assert plain["left_out"] == {"windows": 0, "reason": ""}
        unknown = client.post("/api/query/local", json={**body, "design": {"global": {"window": "nope@0"}}})
        assert unknown.status_code == 404 and "nope" in unknown.json()["detail"]
        one_stage = client.post("/api/query/one-stage-limb", json={**body, "design": body["design"]})
        assert one_stage.status_code == 200 and one_stage.json()["matches"]
        neither = client.post("/api/query/one-stage-limb", json={k: v for k, v in body.items() if k != "design"})
        assert neither.status_code == 422 and "placement" in neither.text


def test_the_cli_queries_a_limb_on_a_body(db, tmp_path, capsys):
    camera = local_camera(2.5, 0.3, 0.2, 800, 600)
    design = Design("05_01@0", limbs={"head": "14_02@10"})
    stroke = tmp_path / "stroke.json"
    stroke.write_text(json.dumps({"camera": camera.to_json()}))
    assert main(["trajectory", "--stage", "local", "--limb", "left_foot", "--body", "05_01@0", "--with",
                 "head=14_02@10", "--window", "09_12@350", "--stroke-camera", str(stroke), "--json"]) == 0
    drawn_path = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(drawn_path["points"],
                               camera.project(limb_path(db, design.with_limb("left_foot", "09_12@350"), "left_foot"))[0],
                               atol=1e-6)
    stroke.write_text(json.dumps(drawn_path))
    assert main(["query", "--stage", "local", "--limb", "left_foot", "--body", "05_01@0", "--with", "head=14_02@10",
                 "--stroke", str(stroke), "--json"]) == 0
    matches = json.loads(capsys.readouterr().out)
    assert matches[0]["window"] == "09_12@350" or matches[0]["distance"] < 1e-3
    assert main(["query", "--stage", "local", "--limb", "left_foot", "--with", "head=14_02@10",
                 "--stroke", str(stroke)]) == 1
    assert "--with and --body-frames need --body" in capsys.readouterr().err
    assert main(["query", "--stage", "local", "--limb", "left_foot", "--body", "05_01@0", "--with", "head",
                 "--stroke", str(stroke)]) == 1
    assert "LIMB=CLIP@START" in capsys.readouterr().err
